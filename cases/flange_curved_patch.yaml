# Flange-root contact of S1002 on 60E1 (1:40) with the wheelset 6.5 mm towards the left rail,
# 30 kN on the left wheel, solved with seed 000's curved contact patch and FASTSIM strip by strip.
# Try normal_model: hertz or kik_piotrowski for the same contact.
geometry:
  type: profiles
  wheel: S1002
  rail: 60E1
  inclination: "1:40"
  lateral_shift_mm: 6.5
  side: left
material: {E: 2.1e11, nu: 0.28}
normal_force: 3.0e4          # N, on the chosen wheel (all its contacts together)
creepage: {xi: 0.001, eta: 0.0, phi: 0.0}
friction: 0.3
normal_model: curved_patch
curved_patch: {epsilon: 0.55, strips: 20}
tangential_model: fastsim
fastsim: {nx: 20}
