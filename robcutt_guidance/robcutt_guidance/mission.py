"""One helix-following mission (the ``FollowHelix`` goal): its helix and its outcome.

ROS-free. The path generator node turns a goal into :func:`goal_parameters`, feeds
every guidance output of the goal's helix into a :class:`MissionRecord`, and answers
the action with :meth:`MissionRecord.result`.

The landing rule is the one of the run metrics (Sec. VI, Fig. 10): the vehicle has
landed on the helix from the first sample from which the path-following error stays
below ``landing_threshold`` for ``landing_dwell`` seconds (:func:`landing_index`, used
by ``robcutt_bringup.analysis.metrics`` as well). The mission evaluates it on the error the
guidance computed from the tracked pose (the 3-step error of
``robcutt_guidance.path_error``), the only one a real vehicle has.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Sequence

import numpy as np

from robcutt_common.spec import param, validate
from robcutt_guidance.helix import HANDEDNESS, PathGeneratorParams

# Why a mission ended (the FollowHelix result's REASON_* constants, in this order).
REACHED, CANCELED, PREEMPTED, SHUTDOWN = 'reached', 'canceled', 'preempted', 'shutdown'
REASONS = (REACHED, CANCELED, PREEMPTED, SHUTDOWN)


@dataclasses.dataclass(frozen=True)
class LandingRule:
    """When the vehicle counts as landed on the helix (Sec. VI)."""

    landing_threshold: float = param(0.05, 'path error under which the vehicle counts as '
                                     'landed on the helix', 'm', min=0.0, min_exclusive=True,
                                     max=10.0)
    landing_dwell: float = param(5.0, 'time the error must stay under the threshold to '
                                 'count as landed (the whole window inside the run)', 's',
                                 min=0.0, max=86400.0)

    def __post_init__(self):
        validate(self)


def landing_index(t: np.ndarray, errors: np.ndarray, threshold: float, dwell: float,
                  ends_at_target: bool = False):
    """First index from which the error stays below ``threshold`` for ``dwell`` seconds.

    The whole dwell window must lie inside the run: a window cut short by the end of the
    run (a time limit, a stop) does not count, whatever the error does in it, since the
    run does not show what follows.  Only when the run ends because the vehicle reached
    the target (``ends_at_target``) is there nothing left to follow, and a window that
    stays below the threshold up to that end counts. Returns None when the vehicle never
    lands.
    """
    t = np.asarray(t, dtype=float)
    below = np.asarray(errors) < threshold
    n = len(below)
    # index of the next sample at or above the threshold, for every sample
    next_above = np.full(n + 1, n)
    for i in range(n - 1, -1, -1):
        next_above[i] = next_above[i + 1] if below[i] else i
    for i in np.flatnonzero(below):
        j = next_above[i]
        if t[j - 1] - t[i] >= dwell or (j == n and ends_at_target):
            return int(i)
    return None


def landing_stats(t, errors, threshold: float, dwell: float,
                  ends_at_target: bool = False) -> tuple:
    """Return ``(landing index or None, max [m], RMS [m])`` of the error from the landing on.

    The landing is :func:`landing_index`'s; the statistics are None when the vehicle never
    lands.
    """
    errors = np.asarray(errors, dtype=float)
    i = (landing_index(np.asarray(t, dtype=float), errors, threshold, dwell, ends_at_target)
         if len(errors) else None)
    if i is None:
        return None, None, None
    after = errors[i:]
    return i, float(after.max()), float(math.sqrt(np.mean(after ** 2)))


def goal_parameters(params: PathGeneratorParams, target: Sequence[float],
                    axis: Sequence[float] = (), radius: float = 0.0,
                    turns: Sequence[int] = (), handedness: str = '') -> PathGeneratorParams:
    """Return the path generator's parameters with a goal's fields; 0 / empty keeps a parameter.

    Raises ValueError naming the field for a malformed goal (the helix itself is
    checked when it is generated).
    """
    target = tuple(float(v) for v in target)
    if len(target) != 3 or not all(math.isfinite(v) for v in target):
        raise ValueError(f'target {target}: must be 3 finite numbers [m]')
    changes = {'target': target}
    axis = tuple(float(v) for v in axis)
    if axis:
        if len(axis) != 2 or not all(math.isfinite(v) for v in axis):
            raise ValueError(f'axis {axis}: must be empty or 2 finite numbers [m]')
        changes['axis'] = axis
    if radius != 0.0:
        if not (math.isfinite(radius) and radius > 0.0):
            raise ValueError(f'radius {radius}: must be > 0 [m] (0 = the parameter)')
        changes['radius'] = float(radius)
    if len(turns) > 1:
        raise ValueError(f'turns {list(turns)}: must be empty or one number')
    if len(turns) == 1:
        changes['turns'] = int(turns[0])
    if handedness:
        if handedness not in HANDEDNESS:
            raise ValueError(f'handedness {handedness!r}: must be one of {HANDEDNESS}')
        changes['handedness'] = handedness
    return dataclasses.replace(params, **changes)


def check_surge_speed(surge_speed: float) -> float:
    """Return a goal's u_d [m/s]: 0 (the guidance's parameter) or a finite positive speed."""
    from robcutt_guidance.los import SPEED_MAX
    if surge_speed != 0.0 and not (math.isfinite(surge_speed) and
                                   0.0 < surge_speed <= SPEED_MAX):
        raise ValueError(f'surge_speed {surge_speed}: must be in (0, {SPEED_MAX}] [m/s] '
                         '(0 = the parameter)')
    return float(surge_speed)


@dataclasses.dataclass(frozen=True)
class MissionResult:
    reached: bool
    reason: str                       # one of REASONS
    message: str
    landed: bool
    landing_time: float               # [s] from the first sample; NaN if never landed
    max_error_after_landing: float    # [m]; NaN if never landed
    rms_error_after_landing: float    # [m]; NaN if never landed
    duration: float                   # [s] from the first to the last sample


class MissionRecord:
    """The guidance outputs of one goal's helix, and the landing as it happens."""

    def __init__(self, rule: LandingRule):
        self.rule = rule
        self._t: list = []       # sample times [s], increasing
        self._errors: list = []  # path-following error of each sample [m]
        self._run_start = None   # index where the current run below the threshold began
        self.landed = False      # the dwell was completed (strictly, for the feedback)
        self.reached = False

    def __len__(self) -> int:
        return len(self._t)

    def add(self, t: float, path_error: float, reached: bool) -> bool:
        """Add one guidance output at time t [s]; returns the landed flag.

        A sample that is not later than the last one, or has a non-finite error, is
        ignored.
        """
        if (self._t and t <= self._t[-1]) or not math.isfinite(path_error):
            return self.landed
        self._t.append(float(t))
        self._errors.append(float(path_error))
        if path_error < self.rule.landing_threshold:
            if self._run_start is None:
                self._run_start = len(self._t) - 1
            if t - self._t[self._run_start] >= self.rule.landing_dwell:
                self.landed = True
        else:
            self._run_start = None
        self.reached = self.reached or bool(reached)
        return self.landed

    def result(self, reason: str, message: str = '') -> MissionResult:
        """Return the outcome, with the landing of :func:`landing_index` over every sample."""
        if reason not in REASONS:
            raise ValueError(f'reason {reason!r}: must be one of {REASONS}')
        nan = float('nan')
        t = np.asarray(self._t)
        errors = np.asarray(self._errors)
        i, max_error, rms_error = landing_stats(t, errors, self.rule.landing_threshold,
                                                self.rule.landing_dwell,
                                                ends_at_target=reason == REACHED)
        return MissionResult(
            reached=self.reached, reason=reason, message=message, landed=i is not None,
            landing_time=float(t[i] - t[0]) if i is not None else nan,
            max_error_after_landing=nan if max_error is None else max_error,
            rms_error_after_landing=nan if rms_error is None else rms_error,
            duration=float(t[-1] - t[0]) if len(t) else 0.0)
