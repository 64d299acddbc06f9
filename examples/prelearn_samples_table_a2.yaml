# The sample set of Table A.2 as a file for `oilc prelearn build --samples`: sagittal straight
# walking d_sa in {-10, 15} cm, lateral straight walking d_la in {-8, 8} cm, circle walking Delta
# alpha in {-10, 10} deg (15 cm steps), each at T_iter 2.0 s (T_SS 0.8 s, T_DS 0.2 s) and 2.4 s
# (0.9 s, 0.3 s). Units: walking.t_ss, walking.t_ds s; walking.step_length, walking.step_lateral m;
# walking.turn_angle deg. Building from this file gives the same database as the default set,
# byte for byte (tests/prelearn_test.cc). Copy it and edit the walks to build your own.
samples:
  - label: SSW d_sa -0.10 m T_SS 0.8 T_DS 0.2
    walking: {t_ss: 0.8, t_ds: 0.2, step_length: -0.10, step_lateral: 0, turn_angle: 0}
  - label: SSW d_sa 0.15 m T_SS 0.8 T_DS 0.2
    walking: {t_ss: 0.8, t_ds: 0.2, step_length: 0.15, step_lateral: 0, turn_angle: 0}
  - label: LSW d_la -0.08 m T_SS 0.8 T_DS 0.2
    walking: {t_ss: 0.8, t_ds: 0.2, step_length: 0, step_lateral: -0.08, turn_angle: 0}
  - label: LSW d_la 0.08 m T_SS 0.8 T_DS 0.2
    walking: {t_ss: 0.8, t_ds: 0.2, step_length: 0, step_lateral: 0.08, turn_angle: 0}
  - label: circle -10 deg T_SS 0.8 T_DS 0.2
    walking: {t_ss: 0.8, t_ds: 0.2, step_length: 0.15, step_lateral: 0, turn_angle: -10}
  - label: circle 10 deg T_SS 0.8 T_DS 0.2
    walking: {t_ss: 0.8, t_ds: 0.2, step_length: 0.15, step_lateral: 0, turn_angle: 10}
  - label: SSW d_sa -0.10 m T_SS 0.9 T_DS 0.3
    walking: {t_ss: 0.9, t_ds: 0.3, step_length: -0.10, step_lateral: 0, turn_angle: 0}
  - label: SSW d_sa 0.15 m T_SS 0.9 T_DS 0.3
    walking: {t_ss: 0.9, t_ds: 0.3, step_length: 0.15, step_lateral: 0, turn_angle: 0}
  - label: LSW d_la -0.08 m T_SS 0.9 T_DS 0.3
    walking: {t_ss: 0.9, t_ds: 0.3, step_length: 0, step_lateral: -0.08, turn_angle: 0}
  - label: LSW d_la 0.08 m T_SS 0.9 T_DS 0.3
    walking: {t_ss: 0.9, t_ds: 0.3, step_length: 0, step_lateral: 0.08, turn_angle: 0}
  - label: circle -10 deg T_SS 0.9 T_DS 0.3
    walking: {t_ss: 0.9, t_ds: 0.3, step_length: 0.15, step_lateral: 0, turn_angle: -10}
  - label: circle 10 deg T_SS 0.9 T_DS 0.3
    walking: {t_ss: 0.9, t_ds: 0.3, step_length: 0.15, step_lateral: 0, turn_angle: 10}
