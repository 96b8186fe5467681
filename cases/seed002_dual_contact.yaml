# Seed 002's dual contact: one wheel touching the rail at two points at once, the flange root and the
# tread, 10 kN on the wheel at 35 m/s, solved by Kalker's exact theory. Seed 002 poses it for an S78 wheel
# on a UIC60 switch (blade and stock rail); neither profile is available here, so the Manchester benchmark's
# S1002 on its UIC60 rail (1:40) at the shift and yaw of its A-2.2 case where it has two contacts (5 mm,
# 12 mrad) stands in. The wheel's load is shared by the two patches as the common lowering of the wheelset
# and each patch's own compliance decide; the output compares that split of the vertical forces with seed
# 002's rule F1/F2 = (delta1/delta2)^1.5 on the vertical penetrations (eq. 10), which assumes equal
# stiffness of the two contacts.
#   railsim contact solve cases/seed002_dual_contact.yaml --plots dual_contact_png
geometry:
  type: profiles
  wheel: MBench_S1002_v3
  rail: MBench_UIC60_v3
  inclination: "1:40"
  lateral_shift_mm: 5.0
  yaw_mrad: 12.0
  side: left
material: {G: 8.2e10, nu: 0.28}
normal_force: 1.0e4          # N, on the wheel (both patches)
creepage: {xi: -0.0005, eta: 0.0005, phi: 0.0}
friction: 0.3
speed: 35.0                  # m/s
normal_model: exact
tangential_model: exact
exact: {nx: 40, ny: 40, margin: 1.5}
