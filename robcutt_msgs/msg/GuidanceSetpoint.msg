# Output of the LOS guidance system, Algorithm 2 (paper eqs. 6-10), one per pose.
#
# header.stamp is the stamp of the pose it was computed from.
# header.frame_id is the earth-fixed frame (x, y horizontal, z = depth, positive down).
std_msgs/Header header

# psi_d: desired heading, eq. 10, in [0, 2 pi) [rad], measured from +x towards +y.
float64 heading

# z_d: desired depth, the depth of the foresight point [m, positive down].
float64 depth

# u_d: desired surge speed [m/s, body x]; 0 once the target is reached.
float64 surge_speed

# P_los: the foresight (look-ahead) point [m, earth frame].
geometry_msgs/Point lookahead

# alpha_total: accumulated rotation angle of the vehicle around the axis [rad].
float64 alpha_total

# alpha_for: rotation angle of the foresight point, on the right turn [rad].
float64 alpha_for

# True when eqs. 8-9 gave the foresight point (no circle intersection).
bool fallback

# Path-following error, the 3-step distance of Sec. VI [m].
float64 path_error

# 3-D distance from the vehicle to the end of the helix (the target) [m].
float64 distance_to_target

# Fraction of the helix' total angle done, in [0, 1].
float64 progress

# True once the distance to the target fell below gamma_g (latched).
bool target_reached

# Drift compensation of guidance.mode 'integral' (robcutt_guidance.integral_los);
# all zero / false in mode 'paper'.
# b_hat: estimated drift to the right of the course, turning with the vehicle
# (sideslip in the turn) [m/s].
float64 drift_lateral

# (c_x, c_y)_hat: estimated water current, earth frame; z is 0 [m/s].
geometry_msgs/Vector3 current

# Heading correction: heading = bearing of eq. 10 - crab_angle [rad].
float64 crab_angle

# c_z: depth correction: depth = line 9's depth + depth_correction [m, positive down].
float64 depth_correction

# True while the crab angle is at its limit or an estimate at its bound (anti-windup).
bool heading_compensation_saturated

# True while the depth correction is at its bound.
bool depth_compensation_saturated

# u_m: measured ground speed along the heading [m/s].
float64 surge_measured

# K: measured sway coefficient, sway = -K x (yaw rate through the sway lag) [m].
float64 sway_coefficient

# True once the vehicle has come within engage_band of the projection circle (latched per
# path): the compensation acts on the heading and the depth from then on.
bool compensation_engaged
