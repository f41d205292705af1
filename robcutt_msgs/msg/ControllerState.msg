# Internal state of one controller (ADRC, paper eqs. 15 and 20; or the PID baseline),
# published with its effort. One type serves the surge, heading and depth controllers;
# the fields are in the units of that controller's channel:
#
#   channel   reference / zeta1   td_rate / zeta2   zeta3           effort
#   SURGE     u [m/s]             du/dt [m/s^2]     0 (unused)      tau_u [N]
#   HEADING   psi [rad]           r [rad/s]         f_psi [rad/s^2]  tau_r [N m]
#   DEPTH     z [m, down]         w [m/s]           f_z [m/s^2]      tau_w [N]
#
# For SURGE, zeta2 is the estimate of the total disturbance f_u [m/s^2].
#
# With the PID baseline (parameter algorithm: pid) the same fields carry: td_position =
# the reference as given, td_rate = the filtered measured rate, and zeta1 / zeta2 / zeta3
# = the P / I / D terms of this update, in effort units (N or N m).
# header.stamp is the stamp of the pose that caused this update.
std_msgs/Header header

uint8 SURGE=0
uint8 HEADING=1
uint8 DEPTH=2
uint8 channel

# The setpoint fed to the controller (psi_d, z_d or u_d).
float64 reference

# The measurement used in this update.
float64 measurement

# Tracking differentiator outputs: tracking signal and its derivative.
float64 td_position
float64 td_rate

# Extended state observer estimates zeta1..zeta3.
float64 zeta1
float64 zeta2
float64 zeta3

# Effort before saturation, and the applied (saturated) effort fed to the ESO.
float64 raw_effort
float64 applied_effort

# True while the applied effort is limited by saturation.
bool saturated

# True when this output is the safe output (stale or invalid input).
bool safe
