# Surge speed ADRC, eq. (15) with a tracking differentiator on u_d (Table I, surge row).
# Effort: surge force tau_u [N].  Loaded with from_mapping(ControllerParams, ros__parameters)
# (robcutt_control.pid.selection).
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
    algorithm: adrc     # control law: adrc (the set above) or pid (the pid block)
    pid:                # PID baseline (robcutt_control.pid); same period and effort limits
                        # PI: double pole at k_up = 6.25 rad/s on u' = b_u0 tau
      kp: 625.0               # proportional gain [N/(m/s)]
      ki: 1953.0              # integral gain [N/m]
      kd: 0.0                 # derivative gain, on the measurement [N s/(m/s)]
      derivative_filter: 0.0  # time constant of the measured-rate filter [s]
      derivative_filter_order: 2  # order n of the rate filter 1 / (T_f s + 1)^n
      tracking_time: 0.32     # back-calculation anti-windup time constant [s]
    node:                 # node adapter (robcutt_control.nodes.controller_node)
      stale_timeout: 0.25 # inputs older than this (5 periods) give the safe output [s]
