"""Where an event-driven node takes "now" from: the node clock, or its input stamps.

ROS-free. Parameter ``node.time_source`` of the guidance, the three controllers, the
allocation and the markers: ``clock`` (default), the node clock (wall time, or ``/clock``
with ``use_sim_time``); ``stamps``, the newest header stamp of the inputs the node has
received (:class:`StampClock`: it never goes back), so the node needs no ``/clock``. "Now"
serves the stale-input checks, the reported input ages and the node's own stamps
(``/diagnostics``).

Details: doc/nodes-and-topics.md#time, doc/nodes-and-topics.md#stamps-as-time-time_source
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
