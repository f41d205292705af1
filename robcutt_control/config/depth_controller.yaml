# Depth ADRC, Sec. V-D (eq. (20) form on z; Table I, depth row).  Effort: heave force
# tau_w [N], positive down (+z).  Loaded with from_mapping(AdrcParams, ros__parameters).
# Note: with SI efforts the plant's b_z = 1/m33 = 0.02 is ~0.07 b_z0 (slow but stable).
/**:
  ros__parameters:
    delta: 0.02         # TD acceleration limit delta_z [m/s^2]
    h0: 0.1             # TD filtering factor h_z0 [s]
    omega_o: 5.0        # ESO bandwidth omega_oz [rad/s]
    b0: 0.28            # nominal control gain b_z0
    kp: 16.0            # proportional gain k_zp [1/s^2]
    kd: 9.6             # derivative gain k_zd [1/s]
    period: 0.05        # control period h_z [s]
    effort_min: -0.6    # heave force limit [N]
    effort_max: 0.6     # heave force limit [N]
    node:                 # node adapter (robcutt_control.nodes.controller_node)
      stale_timeout: 0.25 # inputs older than this (5 periods) give the safe output [s]
