# Surge speed ADRC, eq. (15) with a tracking differentiator on u_d (Table I, surge row).
# Effort: surge force tau_u [N].  Loaded with from_mapping(AdrcParams, ros__parameters).
/**:
  ros__parameters:
    delta: 0.009        # TD acceleration limit delta_u [m/s^2]
    h0: 0.1             # TD filtering factor h_u0 [s]
    omega_o: 3.5        # ESO bandwidth omega_ou [rad/s]
    b0: 0.02            # nominal control gain b_u0 (tuned number, ERRATA "Units of b0")
    kp: 6.25            # proportional gain k_up [1/s]
    kd: 0.0             # unused by the surge channel
    period: 0.05        # control period h_u [s]
    effort_min: -1.0    # surge force limit [N]
    effort_max: 1.0     # surge force limit [N]
    node:                 # node adapter (robcutt_control.nodes.controller_node)
      stale_timeout: 0.25 # inputs older than this (5 periods) give the safe output [s]
