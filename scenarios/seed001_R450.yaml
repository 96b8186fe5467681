# Seed 001 curving case: Manchester wagon on the 120 m track (30 m tangent, 50 m transition,
# 40 m left curve R = 450 m), Hertz + FASTSIM. The seed's study varies the speed 10-60 km/h,
# friction 0.1-0.4 and wheel diameter: e.g. `railsim run scenarios/seed001_R450.yaml --set speed.value=10`.
# This is the README's main job (about 5 s simulated; the run stops when the leading wheelset
# reaches the end of the track).
name: seed001_R450
description: Manchester wagon, seed-001 track with R = 450 m, 60 km/h
vehicle: ../vehicles/manchester_wagon.yaml
track: ../tracks/seed001_R450.yaml
speed: {value: 60.0, unit: km/h}
distance: 120.0
initial_lateral_offset: 0.0
contact:
  normal_model: hunt_crossley   # Hertz stiffness + Hunt-Crossley damping (seed 001): the rigid track has no other damping of the wheel-rail vertical mode
  hunt_crossley: {restitution: 0.5}   # e at 0.1 m/s impact velocity
  tangential_model: fastsim
  friction: 0.3
  fastsim: {nx: 10, ny: 10}
solver: {method: auto, step: auto}   # implicit where RK44 would need steps below 0.3 ms (low speed), else RK44
output: {rate_hz: 200.0}
