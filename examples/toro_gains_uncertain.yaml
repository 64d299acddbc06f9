# The TORO gains of examples/toro_gains.yaml with an uncertainty box: a robot up to 10 % lighter
# or 20 % heavier than its model, a CoM height estimate off by up to 5 cm, a contact-force lag up to 20 ms.
walking:
  t_ss: 0.9      # [s]
  t_ds: 0.3      # [s]
  dt_ilc: 0.01   # [s]
  turn_angle: 0  # [deg] per iteration
model:
  b: 0.3112      # [s]
  kxi: 4.0       # [1/s]
learning:
  kf_ss: 1.0
  kf_ds: 0.5
  kl_sagittal: 1.0
  kl_lateral: 0.5
  mode: commanded
uncertainty:
  mass_error: [-0.1, 0.2]
  height_error: [-0.05, 0.05]   # m
  actuation_lag: [0, 0.02]      # s
