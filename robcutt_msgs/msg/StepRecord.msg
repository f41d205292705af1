# One control step of the simulated vehicle, as its fin driver made it (simulation only).
# Published by the vehicle once per step when node.step_record is true (bringup sets it):
# the launcher's progress, summary and trajectory are made of these records alone, and so
# are the deadline figures (late steps, safe commands from stale input).
#
# header.stamp is the stamp of the step's pose (sim time in lockstep, wall time in real
# time); header.frame_id is the earth frame. The values are those of the in-process log
# (robcutt_bringup.run.run_log.LOG_COLUMNS), one row per step, before the vehicle steps.
std_msgs/Header header

# k: the steps made before this one (0, 1, 2, ...); a gap is a record lost.
uint32 step

# True state x, y, z [m, earth frame], psi [rad], u, v, w [m/s, body], r [rad/s].
float64[8] truth

# The tracking sample of this step, the same eight values (NaN: dropped).
float64[8] measured

# The guidance setpoint of this pose: psi_d [rad], z_d [m], u_d [m/s], path error [m]
# (the last one received when this pose has none; NaN before the first).
float64[4] setpoint

# The allocation's combined demand of this pose: tau_u [N], tau_r [N m], tau_w [N]
# (the last one received when this pose has none; 0 before the first).
float64[3] effort

# The fin wave parameters applied from this step on: F_L, F_R [Hz], A, phi, theta_B [rad].
float64[5] fins

# Progress along the helix [0, 1] and distance to the target [m], of the setpoint above.
float64 progress
float64 distance_to_target
# True once a setpoint said the target is reached (latched).
bool target_reached

# Why the fins got what they got at this step.
uint8 APPLIED_COMMAND=0       # the allocation's tracking command
uint8 APPLIED_SAFE_COMMAND=1  # the allocation's safe command (stale or missing efforts)
uint8 WATCHDOG_STALE=2        # the fin driver's safe command: the newest command too old
uint8 WATCHDOG_NO_COMMAND=3   # the fin driver's safe command: no command received yet
uint8 FOREIGN_PUBLISHER=4     # the safe command: another node publishes fin_command
uint8 OUTSIDE_WORK_VOLUME=5   # the safe command: the vehicle left the work volume
uint8 applied

# True when this step was made before the fin command of its pose arrived: a late step
# (in real time the next tick came first; in lockstep the step timed out).
bool late
# Age of the applied command at this step: step time - command stamp [s] (NaN: none).
float64 command_age

# Run totals so far, including this step: steps, late steps, and steps whose fins got a
# safe command because an input was stale (WATCHDOG_STALE or APPLIED_SAFE_COMMAND).
uint32 steps
uint32 late_steps
uint32 stale_safe_steps

# Fin commands dropped by the fin driver so far, per foreign publisher ('/ns/node').
string[] dropped_from
uint32[] dropped_counts
