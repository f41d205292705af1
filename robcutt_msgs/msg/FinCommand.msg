# Wave parameters of RobCutt-II's two undulatory ribbon fins (paper Sec. III-B).
# Produced by the fuzzy control allocation, consumed by the fin driver.
#
# header.stamp is the stamp of the pose that caused this command (carried through
# guidance and control), so stamp-to-arrival latency can be measured.
# header.frame_id is the body frame (x forward, y starboard, z down).
std_msgs/Header header

# F_L, F_R: wave frequency of the left and right fin [Hz]. The sign is the
# direction of the travelling wave: > 0 runs head to tail (forward thrust),
# < 0 tail to head (reverse thrust).
float64 freq_left
float64 freq_right

# A: wave amplitude of both fins [rad].
float64 amplitude

# phi: phase difference between two adjacent fin rays [rad].
float64 phase

# theta_B: deflection angle of both fins about the body x axis [rad].
# > 0 produces heave force towards +z of the body frame (down, deeper).
float64 deflection

# Why this command was produced.
uint8 MODE_TRACKING=0   # normal closed-loop output
uint8 MODE_SAFE=1       # safe command: zero frequency, neutral deflection (stale or invalid input)
uint8 mode
