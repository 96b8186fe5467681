# The Manchester contact benchmark's wheelset case (Shackleton & Iwnicki, VSD 46, 2008): the
# benchmark's S1002 wheel on its UIC60 rail (the .prr file is already inclined 1:40), lateral
# shifts 0 to 10 mm, 10 kN on each wheel (the height and roll are solved), mu = 0.3, V = 2 m/s,
# G = 82 GPa, nu = 0.28; free rolling at the nominal radius. Set yaw_mrad for a yawed case.
#   railsim contact solve cases/mbench_wheelset_sweep.yaml -o mbench_sweep
# writes mbench_sweep.csv and mbench_sweep.parquet (one row per shift, both wheels).
wheelset:
  wheel: MBench_S1002_v3
  rail: MBench_UIC60_v3
  inclination: "1:40"        # ignored for the pre-inclined benchmark rail
  gauge_mm: 1435
  back_to_back_mm: 1360
  nominal_radius_mm: 460
  lateral_shift_mm: {start: 0.0, stop: 10.0, step: 0.5}
  yaw_mrad: 0.0
  wheel_load: 10000.0        # N per wheel
material: {G: 8.2e10, nu: 0.28}
friction: 0.3
speed: 2.0                   # m/s
pitch_creepage: 0.0          # 1 - omega r0 / V
normal_model: hertz
tangential_model: fastsim
fastsim: {nx: 20, ny: 20}
