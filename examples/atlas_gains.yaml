# Gains for the humanoid plant (Atlas in DART, docs/humanoid.md): the thesis's walking timing of
# Section 4.1, the controller's b for Atlas's CoM at 1.10 m (the thesis's 0.3112 s is TORO's), the
# thesis's k_f 1 in SS / 0.5 in DS, k_l = 1 on both axes, the force-sensor VRP of its simulation.
#   oilc validate --plant humanoid --gains examples/atlas_gains.yaml
walking:
  t_ss: 0.9      # [s]
  t_ds: 0.3      # [s]
  dt_ilc: 0.01   # [s]
model:
  b: 0.3348589   # [s], sqrt(1.10 m / g)
  kxi: 4.0       # [1/s]
learning:
  kf_ss: 1.0
  kf_ds: 0.5
  kl_sagittal: 1.0
  kl_lateral: 1.0
  mode: measured
measurement: force-sensor
control:
  sample_time: 0.001   # [s]
