# Seed 000 trailer case: the 11-body trailer (4 wheelsets, 4 axleboxes, 2 bogie frames, carbody)
# at 18.3 m/s with a 2 mm lateral misalignment that starts some hunting, in a left curve.
name: seed000_trailer
description: trailer vehicle, 18.3 m/s, 2 mm initial offset, left curve R = 300 m
vehicle: ../vehicles/trailer.yaml
track: ../tracks/seed000_left_curve.yaml
speed: {value: 18.3, unit: m/s}
duration: 20.0
initial_lateral_offset: 0.002
contact:
  normal_model: hunt_crossley   # Hertz stiffness + Hunt-Crossley damping (seed 001): the rigid track has no other damping of the wheel-rail vertical mode
  hunt_crossley: {restitution: 0.5}   # e at 0.1 m/s impact velocity
  tangential_model: polach
  friction: 0.3
solver: {method: RK44, step: auto}
output: {rate_hz: 200.0}
