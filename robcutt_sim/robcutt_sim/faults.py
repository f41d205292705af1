"""Seeded fault injection for the simulated tracking system and pool.

Models what a pool test of RobCutt-II meets beyond the nominal tracking errors of
:mod:`robcutt_sim.tracking` (whose own ~1 % dropouts, noise and 75 ms latency stay as they are):

* **dropped poses**: each sample is lost with probability ``dropout_fraction`` (Bernoulli, so
  the lost fraction over a run is ``dropout_fraction`` on average);
* **extra latency**: the delivered pose is ``extra_latency`` older (a slow camera pipeline or
  network); the stamp stays the delivery time, as for the nominal latency;
* **noise bursts**: with probability ``noise_burst_probability`` per sample a burst of
  ``noise_burst_duration`` starts, during which white Gaussian noise of
  ``noise_burst_sigma_*`` is added to the pose (glare, partial occlusion of the markers); the
  differenced velocities see it too;
* **frozen tracker**: from ``freeze_start`` for ``freeze_duration`` the tracker delivers no new
  sample. ``freeze_output = hold`` re-delivers its last sample unchanged, *stamp included*
  (a driver re-publishing its last buffered frame: consumers see a stale stamp, which the
  stamp checks downstream and the fin driver's watchdog turn into the safe command);
  ``silent`` delivers nothing (a dead link). A tracker that re-stamps a frozen frame with new
  stamps is not modelled: no stamp check can see it, it needs a content check downstream;
* **current step**: from ``current_step_time`` on, the earth-frame current gets
  ``current_step`` [m/s] added (a pump switched on in the pool).

Every fault is off at its default; :func:`any_active` tells whether a set injects anything.
Randomness comes from a generator owned by :class:`FaultInjector`, an independent stream
(``SeedSequence(seed).spawn(3)[2]`` in :class:`robcutt_sim.vehicle.SimulatedVehicle`), which
draws the same count of numbers every sample, so the faults never perturb the disturbance and
tracking streams and a run with faults off is bit for bit the run without this module.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from robcutt_common.spec import required, validate

_DEG = math.pi / 180.0
HOLD, SILENT = 'hold', 'silent'


@dataclasses.dataclass(frozen=True)
class FaultParams:
    """Fault-injection settings (``faults:`` in ``config/vehicle.yaml``); all off by default."""

    dropout_fraction: float = required('extra probability that a pose is lost', '',
                                       min=0.0, max=1.0)
    extra_latency: float = required('extra age of every delivered pose', 's', min=0.0)
    noise_burst_probability: float = required('probability per sample that a noise burst '
                                              'starts (0 = off)', '', min=0.0, max=1.0)
    noise_burst_duration: float = required('duration of a noise burst', 's', min=0.0)
    noise_burst_sigma_xy: float = required('extra x, y noise std during a burst', 'm',
                                           min=0.0)
    noise_burst_sigma_z: float = required('extra depth noise std during a burst', 'm',
                                          min=0.0)
    noise_burst_sigma_psi: float = required('extra heading noise std during a burst',
                                            'rad', min=0.0)
    freeze_start: float = required('time the tracking system freezes', 's', min=0.0)
    freeze_duration: float = required('how long it stays frozen (0 = off)', 's', min=0.0)
    freeze_output: str = required('while frozen: hold = re-deliver the last sample with its '
                                  'old stamp; silent = deliver nothing', choices=(HOLD, SILENT),
                                  kind=str)
    current_step_time: float = required('time the current step starts', 's', min=0.0)
    current_step: tuple = required('earth-frame current (V_x, V_y) added from '
                                   'current_step_time on', 'm/s', kind=tuple, length=2)

    def __post_init__(self):
        validate(self)
        if len(self.current_step) != 2:
            raise ValueError(f'FaultParams.current_step = {self.current_step!r}: must be '
                             f'(V_x, V_y)')


def any_active(p: FaultParams) -> bool:
    """Return True if ``p`` injects at least one fault."""
    return (p.dropout_fraction > 0.0 or p.extra_latency > 0.0
            or p.noise_burst_probability > 0.0 or p.freeze_duration > 0.0
            or any(v != 0.0 for v in p.current_step))


@dataclasses.dataclass(frozen=True)
class SampleFaults:
    """The faults acting on the tracking sample delivered at one control time."""

    drop: bool                 # the sample is lost
    frozen: bool               # the tracker is frozen (see FaultParams.freeze_output)
    hold: bool                 # frozen and re-delivering its last sample
    extra_latency: float       # [s] added to the age of the pose
    extra_noise: np.ndarray    # (dx [m], dy [m], dz [m], dpsi [rad]) added to the pose


class FaultInjector:
    """Draws the faults of each control time; ``rng`` is a ``numpy.random.Generator``."""

    def __init__(self, params: FaultParams, rng: np.random.Generator):
        self.params = params
        self._rng = rng
        self._burst_until = -math.inf   # [s] end of the current noise burst
        self.dropped = 0                # samples lost to dropout_fraction
        self.frozen = 0                 # samples not delivered fresh because frozen
        self.burst_samples = 0          # samples with burst noise

    def sample(self, t: float) -> SampleFaults:
        """Return the faults at control time t [s]; call once per delivered-or-lost sample."""
        p, rng = self.params, self._rng
        # A fixed count of draws per sample: the stream does not depend on outcomes.
        u_drop, u_burst = rng.uniform(size=2)
        noise = rng.standard_normal(4)
        if u_burst < p.noise_burst_probability and t >= self._burst_until:
            self._burst_until = t + p.noise_burst_duration
        in_burst = t < self._burst_until
        frozen = p.freeze_duration > 0.0 and p.freeze_start <= t < p.freeze_start + \
            p.freeze_duration
        drop = u_drop < p.dropout_fraction
        sigma = np.array([p.noise_burst_sigma_xy, p.noise_burst_sigma_xy,
                          p.noise_burst_sigma_z, p.noise_burst_sigma_psi])
        extra = sigma * noise if in_burst else np.zeros(4)
        self.dropped += bool(drop and not frozen)
        self.frozen += bool(frozen)
        self.burst_samples += bool(in_burst and not frozen and not drop)
        return SampleFaults(drop=bool(drop), frozen=bool(frozen),
                            hold=bool(frozen and p.freeze_output == HOLD),
                            extra_latency=p.extra_latency, extra_noise=extra)

    def current(self, t: float, current_xy) -> np.ndarray:
        """Return the earth-frame current [m/s] at t [s] with the step added once it started."""
        c = np.asarray(current_xy, dtype=float)
        if t >= self.params.current_step_time:
            c = c + np.asarray(self.params.current_step, dtype=float)
        return c
