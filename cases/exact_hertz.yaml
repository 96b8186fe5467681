# One contact problem by Kalker's exact theory (steady rolling, same material on both sides): a Hertz
# geometry from curvature sums, 10 kN, longitudinal and lateral creepage with spin.
#   railsim contact solve cases/exact_hertz.yaml --plots exact_png
# prints the forces, the adhesion and slip areas, the largest surface shear stress and the frictional power,
# and writes exact_png/exact_hertz_contact1.png (pressure, tractions, stick/slip map, power density).
geometry: {type: curvatures, A: 1.087, B: 1.667}
material: {E: 2.1e11, nu: 0.28}
normal_force: 1.0e4          # N
creepage: {xi: -0.0005, eta: 0.0003, phi: 0.3}   # -, -, 1/m
friction: 0.3
speed: 20.0                  # m/s (frictional power)
normal_model: exact
tangential_model: exact
exact: {nx: 48, ny: 48, margin: 1.25}
