"""The global visual tracking system of Sec. VI, simulated.

The paper measures the pose of RobCutt-II with an overhead camera system and derives the body
velocities by differentiating the tracked positions, which makes them noisy (its Fig. 11).  The
simulator reproduces that pipeline rather than handing out perfect velocities:

1. **Latency**: the measurement delivered at control time t shows the true state at
   t - latency, interpolated (cubic Hermite, on the poses and their kinematic rates) in
   the stored history of integration sub-step states
   (clamped to the oldest stored state at start-up).  ``Measurement.stamp`` is t, the time the
   sample is *delivered*, as a driver without hardware time-stamps would stamp it; the age of
   the pose is ``Measurement.latency``.
2. **Noise**: white Gaussian noise sigma_xy on x and y, sigma_z on z, sigma_psi on psi; psi is
   reported in [0, 2 pi).  Optional outliers (large xy jumps) are off by default.
3. **Dropouts**: each sample is lost with probability ``dropout_probability`` (``measure``
   returns None); optional bursts of lost samples are off by default.
4. **Velocities**: plain backward difference of the noisy earth-frame positions and the
   unwrapped noisy heading over the real time since the previous delivered sample (so a dropout
   widens the gap), optionally low-passed by a first-order filter of time constant
   ``velocity_filter_time_constant`` (0 disables it), then rotated into the body frame with
   the measured heading: u = x' cos psi + y' sin psi, v = -x' sin psi + y' cos psi, w = z',
   r = psi'.  Unfiltered, the std of u is about sqrt(2) sigma_xy / h.
5. **Injected faults** (optional, :mod:`robcutt_sim.faults`): ``measure(t, faults)`` adds the
   faults of that sample (extra dropouts, extra latency, burst noise, a frozen tracker) on top
   of the above, after this object's own random draws, so its stream stays the same.
"""
from __future__ import annotations

import bisect
import dataclasses
import math

import numpy as np

from robcutt_common.angles import wrap_to_pi
from robcutt_common.spec import required, validate

_DEG = math.pi / 180.0
_TWO_PI = 2.0 * math.pi


@dataclasses.dataclass(frozen=True)
class TrackingParams:
    """Noise, latency and dropouts of the tracking system (notes: simulator-parameters.md)."""

    sigma_xy: float = required('position noise std in x and y (0.3-10 mm, calibrated)',
                               'm',
                               min=0.0)
    sigma_z: float = required('depth noise std (0.2-5 mm, calibrated)', 'm', min=0.0)
    sigma_psi: float = required('heading noise std (0.1-2 deg, calibrated)', 'rad',
                                min=0.0)
    latency: float = required('age of the pose when delivered (30-100 ms)', 's',
                              min=0.0)
    dropout_probability: float = required('probability that a sample is lost (notes: ~1%)',
                                          '', min=0.0, max=1.0)
    burst_probability: float = required('probability per sample that a burst of lost '
                                        'samples starts (0 = off)', '', min=0.0, max=1.0)
    burst_duration: float = required('duration of a dropout burst', 's', min=0.0)
    outlier_probability: float = required('probability that a sample is an xy outlier '
                                          '(0 = off)', '', min=0.0, max=1.0)
    outlier_sigma: float = required('std of the extra xy error of an outlier', 'm', min=0.0)
    velocity_filter_time_constant: float = required(
        'first-order low-pass on the differenced velocities; 0 = plain backward '
        'difference as in the paper', 's', min=0.0)
    max_velocity_gap: float = required('a longer gap between delivered samples restarts '
                                       'the differentiation (velocity_valid false)', 's',
                                       min=0.0, min_exclusive=True)
    history_length: float = required('length of true-state history kept for the latency',
                                     's', min=0.0, min_exclusive=True)

    def __post_init__(self):
        validate(self)
        if self.history_length <= self.latency:
            raise ValueError(f'TrackingParams: history_length = {self.history_length} s must '
                             f'exceed latency = {self.latency} s')


@dataclasses.dataclass(frozen=True)
class Measurement:
    """One tracking sample: earth-frame pose and body velocities from differencing."""

    stamp: float          # delivery time t [s]
    x: float              # [m], earth frame
    y: float              # [m]
    z: float              # depth [m], positive down
    psi: float            # heading [rad] in [0, 2 pi), from +x toward +y
    u: float              # surge [m/s], body frame, from differences
    v: float              # sway [m/s]
    w: float              # heave [m/s], positive down
    r: float              # yaw rate [rad/s]
    position_valid: bool  # pose fields hold a sample
    velocity_valid: bool  # velocity fields hold a difference (false on the first sample)
    latency: float        # age of the pose at delivery [s]


class TrackingSystem:
    """Simulated tracking: feed it ``record(t, state)``, ask it ``measure(t)``.

    ``state`` is ``[x, y, z, psi, u, v, w, r]`` with psi continuous (unwrapped).
    ``rng`` is a ``numpy.random.Generator`` owned by this object.
    """

    def __init__(self, params: TrackingParams, rng: np.random.Generator):
        self.params = params
        self._rng = rng
        self._times: list[float] = []
        self._poses: list[tuple] = []
        self.reset()

    def reset(self) -> None:
        self._times.clear()
        self._poses.clear()
        self._prev = None            # (stamp, x, y, z, psi_unwrapped) of last delivered sample
        self._rate = None            # filtered earth-frame rates (x', y', z', psi')
        self._burst_until = -math.inf
        self._last_t = None
        self._last_result = None
        self._last_delivered = None  # last fresh sample, re-delivered by a frozen tracker
        self.dropouts = 0
        self.samples = 0

    def record(self, t: float, state) -> None:
        """Store the true state ``[x, y, z, psi, u, v, w, r]`` at time t (t non-decreasing)."""
        self.record_pose(t, *(float(c) for c in state[:8]))

    def record_pose(self, t: float, x: float, y: float, z: float, psi: float,
                    u: float, v: float, w: float, r: float) -> None:
        """Store the true state at time t (t non-decreasing), psi unwrapped.

        The pose is kept with its rates by the kinematics of eq. (1) (x' = u cos psi -
        v sin psi, y' = u sin psi + v cos psi, z' = w, psi' = r), for the cubic Hermite
        interpolation of :meth:`true_pose_at`.  The history keeps at least
        ``history_length`` before the newest sample; it is cut once it holds twice that,
        so a sample costs an append, not a search.
        """
        times = self._times
        if times and t < times[-1]:
            raise ValueError(f'TrackingSystem.record: t = {t} s is before {times[-1]} s')
        c, s = math.cos(psi), math.sin(psi)
        times.append(t)
        self._poses.append((x, y, z, psi, u * c - v * s, u * s + v * c, w, r))
        keep_from = t - self.params.history_length
        if times[0] < keep_from - self.params.history_length:
            cut = bisect.bisect_left(times, keep_from)
            if cut > 1:
                del times[:cut - 1]
                del self._poses[:cut - 1]

    def true_pose_at(self, t: float) -> np.ndarray:
        """Return the true (x, y, z, psi) at time t, interpolated in the history (clamped).

        Between two stored states the interpolation is cubic Hermite on the poses and their
        kinematic rates, so its error is of fourth order in the sub-step and a latency that
        falls between sub-steps costs no accuracy.
        """
        return np.array(self._pose_at(t))

    def _pose_at(self, t: float) -> tuple:
        if not self._times:
            raise ValueError('TrackingSystem: no state recorded yet')
        times = self._times
        if t <= times[0]:
            return self._poses[0][:4]
        if t >= times[-1]:
            return self._poses[-1][:4]
        i = bisect.bisect_right(times, t)
        t0, t1 = times[i - 1], times[i]
        p0, p1 = self._poses[i - 1], self._poses[i]
        dt = t1 - t0
        a = (t - t0) / dt
        a2 = a * a
        a3 = a2 * a
        h01 = 3.0 * a2 - 2.0 * a3            # cubic Hermite basis
        h00 = 1.0 - h01
        h10 = (a3 - 2.0 * a2 + a) * dt
        h11 = (a3 - a2) * dt
        return tuple(h00 * p0[j] + h10 * p0[j + 4] + h01 * p1[j] + h11 * p1[j + 4]
                     for j in range(4))

    def measure(self, t: float, faults=None) -> Measurement | None:
        """Return the sample delivered at control time t, or None on a dropout.

        ``faults`` (a :class:`robcutt_sim.faults.SampleFaults`, or None) are the injected
        faults of this sample. Asking twice for the same t returns the same result without
        new random draws.
        """
        if self._last_t is not None and t == self._last_t:
            return self._last_result
        if self._last_t is not None and t < self._last_t:
            raise ValueError(f'TrackingSystem.measure: t = {t} s is before {self._last_t} s')
        p, rng = self.params, self._rng
        self.samples += 1
        # Draw every random number each sample so the stream does not depend on outcomes.
        u_drop, u_burst, u_out = rng.uniform(size=3)
        noise = rng.standard_normal(4)
        outlier = rng.standard_normal(2)
        if u_burst < p.burst_probability and t >= self._burst_until:
            self._burst_until = t + p.burst_duration
        dropped = u_drop < p.dropout_probability or t < self._burst_until
        result = None
        if faults is not None and faults.frozen:
            result = self._last_delivered if faults.hold else None
        elif dropped or (faults is not None and faults.drop):
            self.dropouts += 1
        else:
            result = self._sample(t, noise, outlier if u_out < p.outlier_probability else None,
                                  faults)
            self._last_delivered = result
        self._last_t, self._last_result = t, result
        return result

    def _sample(self, t, noise, outlier, faults=None) -> Measurement:
        p = self.params
        latency = p.latency if faults is None else p.latency + faults.extra_latency
        true = self._pose_at(t - latency)
        x = true[0] + p.sigma_xy * noise[0]
        y = true[1] + p.sigma_xy * noise[1]
        z = true[2] + p.sigma_z * noise[2]
        psi_meas = true[3] + p.sigma_psi * noise[3]
        if faults is not None:
            x, y, z = x + faults.extra_noise[0], y + faults.extra_noise[1], \
                z + faults.extra_noise[2]
            psi_meas += faults.extra_noise[3]
        if outlier is not None:
            x += p.outlier_sigma * outlier[0]
            y += p.outlier_sigma * outlier[1]
        psi_wrapped = psi_meas % _TWO_PI
        if psi_wrapped >= _TWO_PI:   # rounding of a tiny negative angle
            psi_wrapped = 0.0
        velocity_valid = False
        rate = np.zeros(4)
        if self._prev is not None and 0.0 < t - self._prev[0] <= p.max_velocity_gap:
            t0, x0, y0, z0, psi0 = self._prev
            gap = t - t0
            raw = np.array([(x - x0) / gap, (y - y0) / gap, (z - z0) / gap,
                            wrap_to_pi(psi_wrapped - psi0) / gap])
            tc = p.velocity_filter_time_constant
            if tc > 0.0 and self._rate is not None:
                rate = self._rate + (1.0 - math.exp(-gap / tc)) * (raw - self._rate)
            else:
                rate = raw
            self._rate = rate
            velocity_valid = True
        else:
            self._rate = None
        self._prev = (t, x, y, z, psi_wrapped)
        c, s = math.cos(psi_wrapped), math.sin(psi_wrapped)
        u = rate[0] * c + rate[1] * s
        v = -rate[0] * s + rate[1] * c
        return Measurement(stamp=float(t), x=float(x), y=float(y), z=float(z),
                           psi=float(psi_wrapped), u=float(u), v=float(v), w=float(rate[2]),
                           r=float(rate[3]), position_valid=True,
                           velocity_valid=velocity_valid, latency=latency)
