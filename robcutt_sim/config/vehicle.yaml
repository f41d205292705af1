# Simulated RobCutt-II (robcutt_sim): plant, fins, disturbances, tracking system.
# ROS 2 parameter-file layout; the pure modules read the same file through
# robcutt_sim.vehicle.VehicleParams.from_file. SI units throughout, angles in rad.
# Each value: [unit] value, (plausible range), source or derivation. The plant is an
# estimate scaled from open small-vehicle models (Fossen's REMUS 100, published BlueROV2 and
# VideoRay identifications, Lamb's added-mass factors; the paper's refs [24], [25], [27] are
# not public). Values marked CALIBRATED are the best candidate of `calibrate`
# (robcutt_bringup.analysis.calibrate) fitted on experiment 1 (paper_n1's max error after
# landing, mean surge speed and initial error) and the approach grid only, within their
# ranges; experiment 2 is then predicted, not fitted. The record: doc/calibration.md and
# doc/results/calibration.md.
# Not written here: period, the control period h of Sec. VI (robcutt_common.control_rate,
# or the scenario's period), and command_timeout (5 periods).
/**:
  ros__parameters:
    substeps: 2             # [-] fixed RK4 sub-steps per period (dt = 25 ms; within 1e-6 m of
                            #     a 50-sub-step reference, tests/sim/test_sim_accuracy.py)
    initial_pose: [0.498, 0.592, 0.348, 6.172]   # [m, m, m, rad] (x, y, z, psi), Sec. VI exp. 1
    initial_velocity: [0.0, 0.0, 0.0, 0.0]       # [m/s, m/s, m/s, rad/s] (u, v, w, r)

    plant:                  # eq. (1), M and D
      m11: 25.0             # [kg] (23-28) 22 kg vehicle + ~3 kg surge added mass (Lamb k1 ~ 0.1)
      m22: 42.0             # [kg] (35-50) 22 kg + sway added mass ~ 0.85 x displaced mass
      m24: 0.6              # [kg m] (0-1.5) m x_g, manipulator forward (x_g ~ 0.03 m)
      m33: 50.0             # [kg] (40-65) flat body with horizontal fins: heave added mass ~ 1-2 x m
      m44: 2.2              # [kg m^2] (1.8-2.6) I_zz ~ 1.55 (22 kg, 0.8 x 0.3 m box) + N_rdot ~ 0.5
      d11: 3.0              # [kg/s] (1.5-5) drag ~ 0.12 N at 0.07 m/s (C_D ~ 1, 0.05 m^2) + friction
      d22: 10.0             # [kg/s] (6-18) sway/surge damping ratio ~ 3-6 in small-ROV data
      d24: 0.3              # [kg m/s] (0-0.6) small fore-aft asymmetry; D stays positive definite
      d42: 0.3              # [kg m/s] (0-0.6) = d24
      d33: 10.0             # [kg/s] (6-20) ~ 0.3 m^2 plan area (flat-plate heave drag, linearised)
      d44: 0.7              # [N m s] (0.4-1.2) yaw time constant m44/d44 ~ 3 s

    fins:                   # quasi-steady blade-element thrust, robcutt_sim.fins
      thrust_coefficient: 0.28   # [N/Hz^2] (0.15-0.4) K_T per fin at n = 1, A = 30 deg; Lighthill
                                 #   elongated-body order; gives u ~ 0.07 m/s at 0.75 Hz with d11
      amplitude_ref: 0.5235987755982988  # [rad] 30 deg; K_T scales as (A/A_ref)^2 (assumption)
      fin_length: 0.60      # [m] (0.5-0.7) L_f, undulating length (0.8 m body, Sec. VI)
      n_rays: 10            # [-] (8-12) N_r; waves n = (N_r - 1) phi / (2 pi)
      thrust_arm: 0.17      # [m] (0.14-0.2) y_f, thrust lines at +-0.17 m (half body width)
      heave_efficiency: 0.7 # [-] (0.5-0.9) kappa_z; Z = +kappa_z (T_L+T_R) sin(theta_B), z down
                            #     (paper's sign; the z-up form carries a minus)
      thrust_lag: 0.05      # [s] (0.02-0.3) CALIBRATED (exp. 1) first-order lag of each fin's
                            #     thrust: the rays are servo-driven, so a new frequency is on
                            #     the fin within a servo update and the wake settles in a
                            #     fraction of a wave period; Table I's 4-5 rad/s loops need it < ~0.15 s (`stability`)
      ripple_amplitude: 0.0 # [-] (0-0.3) relative thrust ripple at 2F (off)
      freq_max: 2.5         # [Hz] (2-3) |F| limit of the ray servos
      freq_rate_max: 5.0    # [Hz/s] (2-20) CALIBRATED (exp. 1) frequency rate limit of the ray
                            #     servos' sinusoid generator (a 1 Hz change within 0.2 s, about a
                            #     quarter wave period at cruise); fin_allocation's is derived from it
      amplitude_min: 0.5235987755982988  # [rad] 30 deg: the paper keeps A = 30 deg (Sec. VI)
      amplitude_max: 0.5235987755982988  # [rad] 30 deg
      phase_min: 0.5235987755982988      # [rad] 30 deg (n >= 0.75; below ~2/3 wave, mostly heave)
      phase_max: 1.0471975511965976      # [rad] 60 deg
      deflection_max: 0.5235987755982988 # [rad] 30 deg, |theta_B| (Sec. VI: within +-30 deg)
      deflection_rate_max: 2.0943951023931953  # [rad/s] 120 deg/s (1-6 rad/s) CALIBRATED
                            #     (exp. 1) slew of the fin-base servo turning the whole fin
                            #     under load; fin_allocation's deflection_rate_max is derived from it
      phase_initial: 0.6981317007977318  # [rad] 40 deg: n = 1, where K_T is given

    disturbances:           # tuples ordered (surge, sway, heave, yaw) [N, N, N, N m]
      enabled: true
      scale: 1.0            # [-] factor on all forces and the current speed
      bias: [0.02, 0.0, 0.03, 0.005]           # signed; heave > 0: slightly heavy (sinks)
      gm_sigma: [0.02, 0.02, 0.01, 0.003]      # Gauss-Markov stationary std
      gm_corr_time: [20.0, 20.0, 20.0, 20.0]   # [s] notes: 10-30 s
      wave_period: 3.0      # [s] reflected waves in a 5 x 4 m pool (estimate: a few s)
      wave_amplitude0: [0.005, 0.005, 0.003, 0.001]   # amplitude at t = 0 (estimate)
      wave_growth: [5.0e-5, 5.0e-5, 3.0e-5, 1.0e-5]   # [per s] grows with run time (estimate:
                                                      #  ~x4 after 300 s, a two-lap run)
      wave_amplitude_max: [0.03, 0.03, 0.02, 0.005]   # cap (estimate: ~ the bias level)
      current_speed: 0.005  # [m/s] notes: up to 0.01 m/s
      current_direction: 0.0               # [rad] mean direction it flows toward, from +x
      current_direction_sigma: 0.3         # [rad] Gauss-Markov wander of the direction
      current_direction_corr_time: 60.0    # [s] slow variation (estimate)

    tracking:               # global visual tracking system, paper Sec. VI
      sigma_xy: 0.001       # [m] (0.3-10 mm) CALIBRATED (exp. 1): overhead camera over the 5 x 4 m
                            #     pool, ~2.6 mm/px at 1920 px, marker centroid to 0.4 px
      sigma_z: 0.001        # [m] (0.2-5 mm) CALIBRATED (exp. 1): depth of the marker (stereo, or
                            #     an onboard pressure sensor: 0.1 mbar = 1 mm resolution)
      sigma_psi: 0.004363323129985824 # [rad] 0.25 deg (0.1-2 deg) CALIBRATED (exp. 1):
                            #     two markers ~0.4 m apart with 1 mm noise give ~0.2 deg
      latency: 0.05         # [s] (30-100 ms) CALIBRATED (exp. 1): one 20 Hz frame + processing
      dropout_probability: 0.01   # [-] notes: ~1 % dropouts
      burst_probability: 0.0      # [-] dropout bursts off
      burst_duration: 0.5         # [s] length of a burst when on
      outlier_probability: 0.0    # [-] xy outliers off
      outlier_sigma: 0.05         # [m] extra xy error of an outlier when on
      velocity_filter_time_constant: 0.1  # [s] (0-0.3) CALIBRATED (exp. 1) low-pass on the
                                          #     differenced velocities
                                          #     (0 = the paper's plain backward difference,
                                          #     Fig. 11); 0.1 s keeps the surge loop's phase
                                          #     margin (`stability`: 0.3 s makes it unstable)
      max_velocity_gap: 1.0       # [s] longer gaps restart the differentiation
      history_length: 2.0         # [s] true-state history kept for the latency

    faults:                 # seeded fault injection, robcutt_sim.faults (issue 5); all off
      dropout_fraction: 0.0       # [-] extra probability that a pose is lost
      extra_latency: 0.0          # [s] extra age of every delivered pose
      noise_burst_probability: 0.0  # [-] per sample, that a noise burst starts (0 = off)
      noise_burst_duration: 1.0   # [s] length of a burst
      noise_burst_sigma_xy: 0.03  # [m] extra x, y noise std during a burst
      noise_burst_sigma_z: 0.01   # [m] extra depth noise std during a burst
      noise_burst_sigma_psi: 0.08726646259971647  # [rad] 5 deg extra heading noise std
      freeze_start: 0.0           # [s] the tracking system freezes at this time ...
      freeze_duration: 0.0        # [s] ... for this long (0 = off)
      freeze_output: hold         # hold: re-deliver the last sample, old stamp; silent: nothing
      current_step_time: 0.0      # [s] from this time on ...
      current_step: [0.0, 0.0]    # [m/s] ... this earth-frame current (V_x, V_y) is added

    work_volume:            # the pool, robcutt_sim.work_volume; z = depth, down
      enabled: true
      min: [0.0, 0.0, 0.0]  # [m] origin corner
      max: [5.0, 4.0, 1.1]  # [m] 5 x 4 m, 1.1 m deep
      margin: 0.1           # [m] beyond the box by more than this: safe command, run ends

    node:                   # node adapter (robcutt_sim.nodes.vehicle_node)
      seed: 1               # seed of the disturbance and tracking-noise streams
      clock_mode: realtime  # realtime (wall clock, 20 Hz) or lockstep (publish /clock, wait for fins)
      lockstep_timeout: 2.0 # [s] wall time to wait for the fin command of a step
      startup_timeout: 60.0 # [s] wall time to wait for the graph to answer the first pose
      resend_period: 0.2    # [s] re-send period of the first pose in lockstep
      max_steps: 0          # stop after this many steps (0: run until shut down)
      stop_at_target: false # lockstep: the step whose setpoint says target_reached is the last; hold
      time_limit: 0.0       # [s] lockstep: the state at this sim time is the last; hold (0: none)
      fin_command_publishers: fin_allocation  # nodes whose fin_command is applied ("" = any)
      on_foreign_publisher: ignore  # another node publishes fin_command: ignore (drop its commands by
                                    # publisher GID, follow fin_allocation) or safe (safe command)
      wait_for_subscribers: ""  # nodes (e.g. recorder) to subscribe to every output before step 0
      applied_wrench_decimation: 1  # [steps] applied_wrench every n-th step, only while subscribed
      step_record: false    # publish step_record, one per step (bringup sets it; takes setpoint and wrench)
