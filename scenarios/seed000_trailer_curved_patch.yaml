# Seed 000's application case with its own contact model: the 11-body trailer at 18.3 m/s with a
# 2 mm lateral misalignment, in a left curve (R = 300 m, our choice: the seed names none), with the
# curved contact patch (seed 000 §2) for the normal problem. The seed's Fig. 4 looks at the right
# (outer) wheel of the leading wheelset at t = 1, 6, 20 and 36.4 s, so the run lasts 37 s:
#   railsim run scenarios/seed000_trailer_curved_patch.yaml
#   railsim plot patches seed000_trailer_curved_patch.mcap --wheelset ws1 --side right --times 1,6,20,36.4
# Tangential forces: FASTSIM strip by strip on the patch (the seed uses a lookup table from
# CONTACT; railsim's table comes with the exact solver, issue 9).
name: seed000_trailer_curved_patch
description: trailer vehicle, 18.3 m/s, 2 mm initial offset, left curve R = 300 m, curved contact patch
vehicle: ../vehicles/trailer.yaml
track: ../tracks/seed000_left_curve.yaml
speed: {value: 18.3, unit: m/s}
duration: 37.0
initial_lateral_offset: 0.002
contact:
  normal_model: curved_patch
  curved_patch: {epsilon: 0.55, strips: 20, restitution: 0.5, tolerance_velocity: 0.01}
  tangential_model: fastsim
  fastsim: {nx: 10}
  friction: 0.3
solver: {method: RK44, step: auto}
output: {rate_hz: 100.0}
