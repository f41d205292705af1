# Fuzzy allocation (Sec. III-B) of (tau_u, tau_r, tau_w) to F_L, F_R, A, phi, theta_B.
# Loaded with from_mapping(AllocationParams, ros__parameters).  Angles in rad.
# Not written here: the input scales surge_force_max, yaw_moment_max, heave_force_max are
# the controllers' effort_max (robcutt_control.defaults.input_scales); the rate limits
# freq_rate_max, deflection_rate_max are the fin driver's, vehicle.fins of robcutt_sim's
# config/vehicle.yaml (robcutt_control.defaults.rate_limits); period
# (robcutt_common.control_rate, or the scenario's period) and node.stale_timeout (5 periods).
/**:
  ros__parameters:
    freq_max: 2.5              # |F_L|, |F_R| limit [Hz]
    amplitude_min: 0.3490658503988659      # 20 deg, small demands (principle 4) [rad]
    amplitude_max: 0.5235987755982988      # 30 deg [rad]
    amplitude_nominal: 0.5235987755982988  # 30 deg, the paper's amplitude [rad]
    phase_min: 0.5235987755982988          # 30 deg, n = 0.75 waves [rad]
    phase_max: 1.0471975511965976          # 60 deg, n = 1.5 waves [rad]
    phase_nominal: 0.6981317007977318      # 40 deg, n = 1 wave [rad]
    deflection_max: 0.5235987755982988     # 30 deg, |theta_B| limit [rad]
    thrust_coefficient: 0.28   # design model K_T per fin [N/Hz^2]
    fin_length: 0.6            # design model L_f [m]
    n_rays: 10                 # design model N_r
    thrust_arm: 0.17           # design model y_f [m]
    heave_efficiency: 0.7      # design model kappa_z
    cruise_frequency: 0.75     # cruise frequency, first frequency term [Hz]
    cruise_speed: 0.074        # cruise speed at cruise_frequency [m/s]
    wave_reversal: true        # negative surge demand reverses the common wave (braking)
    deflection_fade_thrust: 0.05  # |S| below which theta_B fades to 0: sin = H S/(S^2+S0^2) [N]
    surge_priority: 0.5        # surge demand fraction yielded to yaw/heave (principle 3)
