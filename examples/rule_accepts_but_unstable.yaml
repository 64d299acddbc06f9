# |k_f - k_l| = 0.999 < 1, so the thesis's rule (3.39) accepts these gains, but with 240
# waypoints at T_iter = 2.4 s the system is unstable from k_l = 1.99858 on (see
# `oilc boundary --waypoints 240 --t-iter 2.4 --kf 1`).
walking: {t_ss: 0.9, t_ds: 0.3, dt_ilc: 0.01}
learning: {kf_ss: 1.0, kf_ds: 1.0, kl_sagittal: 1.999, kl_lateral: 1.999}
