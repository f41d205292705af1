"""Where an event-driven node takes "now" from: the node clock, or its input stamps.

ROS-free. Parameter ``node.time_source`` of the nodes that compute on their inputs (the
guidance, the three controllers, the allocation, the markers):

* ``clock`` (default): the node clock, ``get_clock().now()``: wall time, or the sim
  time of ``/clock`` with ``use_sim_time``. What a node started by ``ros2 run`` and the
  real-time graph use.
* ``stamps``: the newest header stamp of the inputs the node has received
  (:class:`StampClock`: it never goes back). The node then needs no ``/clock``
  subscription: in lockstep the vehicle publishes sim time k*h in the stamp of every
  pose and everything downstream carries the stamp of its pose, so the stamps *are* the
  sim time. The launcher runs these nodes so in lockstep, and ``/clock`` reaches only
  the nodes that need it.

What "now" is used for: the stale-input checks (an input older than
``node.stale_timeout`` at "now" makes the output safe), the reported input ages and the
stamps of what the node stamps itself (``/diagnostics``).

In stamps mode a stale input is one whose stamp lags the newest stamp the node has seen
by more than the timeout, e.g. a setpoint that arrives for a pose five periods older
than the newest odometry. A source that stops altogether stops the node's time with it:
nothing downstream goes stale by the clock alone. That is what a lockstep graph needs
(the vehicle does not step before the fin command of its pose, so the sim time does not
run on without the chain), and in real time the ``clock`` source keeps the wall-clock
checks.
"""
from __future__ import annotations

PARAMETER = 'node.time_source'
CLOCK = 'clock'
STAMPS = 'stamps'
TIME_SOURCES = (CLOCK, STAMPS)
DESCRIPTION = (f'where the node takes "now" for its stale-input checks, input ages and own '
               f'stamps: {CLOCK} (the node clock; sim time with use_sim_time) or {STAMPS} '
               f'(the newest input header stamp; no /clock needed)')


def check_time_source(value) -> str:
    """Return ``value`` if it names a time source; ValueError naming the parameter if not."""
    if value not in TIME_SOURCES:
        raise ValueError(f'{PARAMETER} = {value!r}: must be one of '
                         f'{", ".join(TIME_SOURCES)}')
    return value


class StampClock:
    """The newest stamp [ns] observed so far: a clock that only input stamps move.

    ``now_ns`` is None before the first stamp. An older stamp than ``now_ns`` (an
    out-of-order or late message) leaves it where it is and is counted in ``behind``.
    """

    def __init__(self):
        self.now_ns: int | None = None
        self.behind = 0     # stamps observed older than now_ns

    def observe(self, stamp_ns: int) -> bool:
        """Take the stamp [ns] of an input; return True if it moved the clock forward."""
        stamp_ns = int(stamp_ns)
        if self.now_ns is not None and stamp_ns <= self.now_ns:
            if stamp_ns < self.now_ns:
                self.behind += 1
            return False
        self.now_ns = stamp_ns
        return True

    def reset(self) -> None:
        """Forget the time (a node cleaned up for a new run, which may start again at 0)."""
        self.now_ns = None
        self.behind = 0
