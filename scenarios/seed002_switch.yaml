# Seed 002's switch in a vehicle run: the Manchester wagon at 35 m/s (seed 002's speed) over the
# switch panel of tracks/seed002_switch.yaml (right rail: blade tip at 30 m, full head width at
# 42 m). Each wheelset's right wheel runs on the stock rail, meets the rising blade beside it
# (two contacts on one wheel, stock rail and blade) and ends on the blade; the rail sections are
# interpolated at every wheelset's station at every right-hand side. The quasi-static load split
# over the same passage against seed 002's (delta1/delta2)^1.5 rule: railsim track switch-passage.
#   railsim run scenarios/seed002_switch.yaml
name: seed002_switch
description: Manchester wagon, 35 m/s, over a switch panel on the right rail (seed 002)
vehicle: ../vehicles/manchester_wagon.yaml
track: ../tracks/seed002_switch.yaml
speed: {value: 35.0, unit: m/s}
distance: 52.0
contact:
  # the non-Hertzian multi-point model: a wheel on the stock rail and the blade has two patches
  # that grow and shrink continuously (a point model (Hertz) is continuous too, since a merging
  # contact hands its approach over, but its ellipses do not follow the patches' shapes)
  normal_model: curved_patch
  curved_patch: {strips: 20}
  tangential_model: fastsim
  friction: 0.3
  fastsim: {nx: 10, ny: 10}
solver: {method: auto, step: auto}
output: {rate_hz: 1000.0}
