# A controller set whose efforts stay off their limits, for the ADRC-against-PID range
# study (`bench_adrc_pid_range`, doc/adrc-vs-pid.md). Applied with `simulate --tuning
# unsaturated_gains`. Table I's efforts switch between their limits on this plant, so both
# laws run as relays there and their gains hardly matter (`stability` prints the RMS effort
# the tracking noise alone causes, in limits); this set lowers the bandwidths until the noise
# leaves room for control. Effort limits, b0 and the tracking differentiators
# (delta, h0) are Table I's; everything not written here is the package default.
#
# ADRC (the rule, from `stability`'s linear noise figure on the calibrated plant):
# closed-loop bandwidth omega_c (heading, depth: k_p = omega_c^2, k_d = 2 omega_c, critical
# damping; surge: k_p = omega_c) and observer bandwidth omega_o = 2 omega_c, with omega_c
# the largest of {0.25, 0.5, 0.75, 1, 1.5, 2} rad/s whose RMS effort from the tracking
# noise alone is at most 0.1 of the limit: surge 0.5, heading 1.0, depth 0.5 rad/s
# (`bench_adrc_pid_range` prints each channel's figure).
#
# PID (robcutt_control.pid.pole_placement): the same bandwidth on the same nominal model,
# x' = b tau (surge, PI) and x'' = b tau (heading, depth, PID) with b = b0 / effort_max
# (0.04 /N, 0.467 /(N m), 0.02 /N); closed-loop poles (s + omega_c)^n (s + 0.3 omega_c), so
# that the PD part is the ADRC's critically damped one and the integral pole is slower;
# the measured-rate filter T_f = T_d / 5 (T_d = k_d / k_p); tracking time by Astrom and
# Hagglund's rule (T_i for PI, sqrt(T_i T_d) for PID). The surge PI has no filter on its
# P path (the ADRC's observer is one), so at the ADRC's 0.5 rad/s the differenced
# velocity's noise keeps its effort at a limit much of the time; it is designed one grid
# step lower, at 0.25 rad/s.
# The measured share of the steps at a limit, both laws: doc/results/adrc_pid_range.md.
surge_controller:
  kp: 0.5                   # [1/s] omega_c
  omega_o: 1.0              # [rad/s] 2 omega_c
  pid:                      # PI, poles -0.25, -0.075 rad/s on u' = 0.04 tau_u
    kp: 8.125               # [N/(m/s)]
    ki: 0.46875             # [N/m]
    kd: 0.0
    derivative_filter: 0.0  # [s]
    tracking_time: 17.33    # [s] = T_i
heading_controller:
  kp: 1.0                   # [1/s^2] omega_c^2
  kd: 2.0                   # [1/s] 2 omega_c
  omega_o: 2.0              # [rad/s] 2 omega_c
  pid:                      # PID, poles -1, -1, -0.3 rad/s on psi'' = 0.467 tau_r
    kp: 3.4286              # [N m/rad]
    ki: 0.64286             # [N m/(rad s)]
    kd: 4.9286              # [N m s/rad]
    derivative_filter: 0.29 # [s] T_d / 5, second order
    tracking_time: 2.769    # [s] = sqrt(T_i T_d)
depth_controller:
  kp: 0.25                  # [1/s^2] omega_c^2
  kd: 1.0                   # [1/s] 2 omega_c
  omega_o: 1.0              # [rad/s] 2 omega_c
  pid:                      # PID, poles -0.5, -0.5, -0.15 rad/s on z'' = 0.02 tau_w
    kp: 20.0                # [N/m]
    ki: 1.875               # [N/(m s)]
    kd: 57.5                # [N s/m]
    derivative_filter: 0.58 # [s] T_d / 5, second order
    tracking_time: 5.538    # [s] = sqrt(T_i T_d)
