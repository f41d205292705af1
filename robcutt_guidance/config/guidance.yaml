# LOS guidance (robcutt_guidance.integral_los.GuidanceParams); values of experiment 1 (Sec. VI).
# node.stale_timeout is 5 control periods (robcutt_common.control_rate), not written here.
/**:
  ros__parameters:
    lookahead: 0.3        # gamma, radius of the virtual circle [m]
    goal_tolerance: 0.1   # gamma_g, target reached below this distance [m]
    surge_speed: 0.08     # u_d, desired surge speed [m/s]
    reach_samples: 5      # consecutive poses within gamma_g before the target counts as reached
    approach: tangent     # 'tangent': away from the circle, join it along its tangent
                          # (los.approach_lookahead); 'paper': Algorithm 2's eqs. 8-9
    mode: paper           # 'paper': Algorithm 2's heading, no drift compensation; 'integral': with it
    integral:             # used only in mode 'integral' (robcutt_guidance.integral_los)
      gain: 0.004             # k, adaptation gain of the drift estimate (b, c_x, c_y) [1/s^2]
      crab_max: 0.7           # largest heading correction [rad]
      drift_max: 0.08         # bound on each drift component [m/s]
      along_current_max: 0.5  # bound on the current along the course in the crab relation [x u_d]
      engage_band: 0.1        # the estimates start once |d - R^H| < this (latched per path) [m]
      depth_gain: 0.05        # k_z, integral gain of the depth correction [1/s]
      depth_correction_max: 0.05  # bound on the depth correction [m]
      max_step: 0.25          # longest pose interval integrated at once [s]
      velocity_filter: 0.7    # tau_v, time constant of the filter of the ground velocity and its regressors [s]
      current_gain: 0.1       # lambda_c, gain of the measured current (c_x, c_y); 0: no measurement [1/s]
      surge_gain: 0.2         # lambda_u, gain of the measured ground speed along the heading [1/s]
      sway_gain: 40.0         # lambda_K, gain of the measured sway coefficient K [s]
      sway_time_constant: 4.0 # tau_s, lag of the sway behind the yaw rate (m22/d22 of eq. 1) [s]
      turn_time_constant: 7.0 # tau_p, lag of the path's yaw rate in the sway model from the engagement [s]
      sway_coefficient_max: 0.5   # bound on K, 0 <= K <= this [m]
      under_way: 0.5          # the drift is measured while the ground speed exceeds this x u_d [1]
