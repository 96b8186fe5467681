# Seed 001's curve-negotiation study (Civil-Comp Conf. vol. 1, paper 21.23, 2022, Figs. 3-4):
# the Manchester wagon on the 120 m track (30 m tangent, 50 m transition, 40 m left curve) with
# R = 450 m and R = 100 m; speed, friction and wheel diameter varied one at a time around
# V = 10 km/h, mu = 0.1, d0 = 660 mm (nominal radius 0.33 m).
#   railsim batch scenarios/seed001_study.yaml -j 2
#   railsim plot study seed001_study
name: seed001_study
description: >-
  Seed 001: angle of attack and flange-contact lead of the Manchester wagon through R = 450 m and
  R = 100 m, speed 10-60 km/h, friction 0.1-0.4, wheel diameter 660-900 mm, one factor at a time.
scenario: seed001_R450.yaml
design: one_at_a_time
base: {speed.value: 10, contact.friction: 0.1, vehicle.wheelsets.*.nominal_radius: 0.33}
factors:
  speed.value: [10, 20, 30, 40, 50, 60]                          # km/h (the scenario's unit)
  contact.friction: [0.1, 0.2, 0.3, 0.4]
  vehicle.wheelsets.*.nominal_radius: [0.33, 0.37, 0.41, 0.45]   # d0 = 660, 740, 820, 900 mm
cross:
  track: [../tracks/seed001_R450.yaml, ../tracks/seed001_R100.yaml]
mcap: true
