# The gains of the thesis's TORO experiments (Section 4.2.2): k_l,sa = 1, k_l,la = 0.5,
# k_f = 1 in SS and 0.5 in DS, normal walking speed, commanded-error learning.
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
