"""The fin command's rate limits: a command never asks more than the fins can do.

The fuzzy allocation (Sec. III-B) maps each effort sample on its own, so its F_L, F_R and
theta_B can step by more per period than the fin actuators follow (the README's "Failure
behaviour" gives how often on paper_n1). ``FinRateLimiter`` limits the command at the fin
driver's own rates (``freq_rate_max``, ``deflection_rate_max``), so that

* the command on ``fin_command`` is what the fins actually do. With the driver's rates
  and one command a period the driver's own limit never acts, and the fins move as the
  raw command would have moved them, except after a lost tracking sample (the fins hold
  the limited command through the gap instead of moving on toward the raw one) and up
  to rounding; the approach to the helix amplifies both, so landing times move, the
  error after landing does not;
* after the safe command (stale efforts, a controller that died and was restarted) and
  at start-up, the command ramps up from the resting fins instead of stepping to the demand.

The safe command itself is sent as it is: the fins slow down at their own rate. Amplitude
and phase have no rate limit on the fins and pass through.
"""
from __future__ import annotations

from robcutt_common.fin import FinSetpoint
from robcutt_control.allocation.allocator import AllocationParams


class FinRateLimiter:
    """``limit(target, stamp_ns) -> FinSetpoint`` at ``freq_rate_max``/``deflection_rate_max``.

    Each command moves F_L, F_R and theta_B at most ``rate * dt`` from the previous
    command, with ``dt`` the time between their stamps. The first command after start-up
    or after :meth:`hold` (the safe command) may use one period, however long the pause
    before it: the fins are at rest. A stamp that is not newer than the last one holds the
    last command.
    """

    def __init__(self, params: AllocationParams):
        self.params = params
        self.last: FinSetpoint = params.neutral()   # the fins at rest
        self.last_stamp: int | None = None          # [ns]
        self.resuming = True                        # next span: one period

    def limit(self, target: FinSetpoint, stamp_ns: int) -> FinSetpoint:
        span = self._span(stamp_ns)
        out = self.last.slewed_toward(target, self.params.freq_rate_max * span,
                                      self.params.deflection_rate_max * span)
        if span > 0.0:
            self.last, self.last_stamp, self.resuming = out, stamp_ns, False
        return out

    def hold(self, setpoint: FinSetpoint, stamp_ns: int) -> None:
        """``setpoint`` was sent past the limiter (the safe command): ramp on from it."""
        self.last, self.last_stamp, self.resuming = setpoint, stamp_ns, True

    def _span(self, stamp_ns: int) -> float:
        """Seconds of rate limit this command may use [s]."""
        period = self.params.period
        if self.resuming:              # start-up or after the safe command
            return period
        dt_ns = stamp_ns - self.last_stamp
        if dt_ns <= 0:
            return 0.0
        # one period exactly as the fin driver computes its step (rate * period)
        return period if dt_ns == round(period * 1e9) else dt_ns * 1e-9
