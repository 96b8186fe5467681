# Hunting on straight track: Manchester wagon with a 2 mm initial lateral offset. Above the
# critical speed the offset grows into a limit cycle (hunting); below it, it decays.
# Vary the speed with --set speed.value=...
name: hunting_straight
description: Manchester wagon, straight track, 2 mm offset, 70 m/s
vehicle: ../vehicles/manchester_wagon.yaml
track: ../tracks/straight.yaml
speed: {value: 70.0, unit: m/s}
duration: 5.0
initial_lateral_offset: 0.002
contact:
  normal_model: hunt_crossley   # Hertz stiffness + Hunt-Crossley damping (seed 001): the rigid track has no other damping of the wheel-rail vertical mode
  hunt_crossley: {restitution: 0.5}   # e at 0.1 m/s impact velocity
  tangential_model: fastsim
  friction: 0.3
  fastsim: {nx: 10, ny: 10}
solver: {method: RK44, step: auto}
output: {rate_hz: 200.0}
