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
