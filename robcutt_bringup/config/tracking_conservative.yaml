# The conservative tracking-system set: the simulated global visual tracking before the
# calibration lowered it (doc/calibration.md). Applied with `simulate --tuning
# tracking_conservative` (or `bringup --tuning ...`); `calibrate` offers it as a candidate
# noise level, `sensitivity` runs Table I on it, and tests/bringup/test_conservative_noise.py
# holds Table I within the paper's bounds on it (seeds 1-3, both experiments).
# Everything not written here is vehicle.yaml's.
vehicle:
  tracking:
    sigma_xy: 0.007       # [m] 7 mm, the upper half of the 5-10 mm an overhead camera gives
    sigma_z: 0.003        # [m] 3 mm
    sigma_psi: 0.02617993877991494   # [rad] 1.5 deg
    latency: 0.075        # [s] 75 ms: one 20 Hz frame plus slow processing
    velocity_filter_time_constant: 0.3   # [s] low-pass on the differenced velocities
