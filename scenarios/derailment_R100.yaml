# A derailing case: the Manchester wagon through the seed-001 R = 100 m curve at 90 km/h on dry,
# high-friction rail (mu = 0.6). The cant deficiency is far beyond any limit; the leading outer
# wheel climbs its flange (Y/Q near Nadal's limit 0.81 for 70 deg and mu = 0.6) and the run stops
# with the reason "derailment" and a readable MCAP file.
name: derailment_R100
description: Manchester wagon, R = 100 m, 90 km/h, mu = 0.6 (flange climb)
vehicle: ../vehicles/manchester_wagon.yaml
track: ../tracks/seed001_R100.yaml
speed: {value: 90.0, unit: km/h}
distance: 120.0
contact:
  normal_model: hunt_crossley   # Hertz stiffness + Hunt-Crossley damping (seed 001): the rigid track has no other damping of the wheel-rail vertical mode
  hunt_crossley: {restitution: 0.5}   # e at 0.1 m/s impact velocity
  tangential_model: fastsim
  friction: 0.6
  fastsim: {nx: 10, ny: 10}
solver: {method: RK44, step: auto}
output: {rate_hz: 200.0}
