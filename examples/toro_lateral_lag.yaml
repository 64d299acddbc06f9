# The gains question of docs/python.md's notebook (examples/gain_selection.ipynb): a TORO-like
# robot walking at T_iter = 2.4 s whose contact force lags about 15 ms, its mass possibly off by
# 10 %, learning from the measured VRP error with k_f = 1 in both phases.
walking:
  t_ss: 0.9      # [s]
  t_ds: 0.3      # [s]
  dt_ilc: 0.01   # [s]
  turn_angle: 0  # [deg] per iteration
model:
  b: 0.3112      # [s]
  kxi: 4.0       # [1/s]
  actuation_lag: 0.015   # [s], the nominal lag
learning:
  kf_ss: 1.0
  kf_ds: 1.0
  kl_sagittal: 1.0
  kl_lateral: 0.5
  mode: measured
uncertainty:
  mass_error: [-0.1, 0.1]
  actuation_lag: [0.01, 0.02]   # s
