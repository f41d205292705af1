# Controller and allocation settings tuned for the SIMULATED RobCutt-II (robcutt_sim's
# config/vehicle.yaml), applied by scenarios that name this file under scenario.tuning.
# Each package's config/ keeps the paper's Table I values as its defaults.
#
# Why Table I does not carry over: its b0 values are tuned numbers in the paper's own
# input units (ERRATA, "Units of b0"), and its bandwidths (heading k_p 16, k_d 9.6, i.e.
# 4 rad/s) assume an actuator much faster than our fin model, whose thrust lags by 0.5 s
# and whose frequency is rate-limited to 2 Hz/s. In simulation Table I limit-cycles with
# every effort at its limit (measured: `simulate --scenario paper_n1 --set ...` with these
# overrides removed never lands).
#
# How these were chosen (in-process runs of paper_n1 and paper_n2 with the default noise
# and disturbances, seeds 1-5):
#   * b0 = 1/m of each channel with SI efforts (surge 1/m11, heading 1/m44, depth 1/m33),
#     so the ESO sees a true gain ratio b/b0 near 1;
#   * closed-loop bandwidths below the 0.5 s thrust lag: surge k_p 0.3 1/s, heading
#     omega_c 1 rad/s (k_p = omega_c^2, k_d = 2 omega_c), depth omega_c 0.4 rad/s;
#   * ESO bandwidths 1.5 rad/s, low enough that 1.5 deg heading noise and differentiated
#     velocities do not saturate the efforts;
#   * effort limits a little above what the helix needs, so that a reversal of the yaw
#     moment is a small swing of the fin frequencies (the allocation's input scales follow
#     the limits). Table I's TD settings (delta, h0) are kept.
surge_controller:
  b0: 0.04
  kp: 0.3
  omega_o: 1.5
  effort_min: -0.6
  effort_max: 0.6
heading_controller:
  b0: 0.45
  kp: 1.0
  kd: 2.0
  omega_o: 1.5
  effort_min: -0.35
  effort_max: 0.35
depth_controller:
  b0: 0.02
  kp: 0.16
  kd: 0.8
  omega_o: 1.5
  effort_min: -0.3
  effort_max: 0.3
fin_allocation:
  surge_force_max: 0.6
  yaw_moment_max: 0.35
  heave_force_max: 0.3
