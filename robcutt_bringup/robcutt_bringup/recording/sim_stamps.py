"""Receive times on the sim clock for a recorder that takes its topics from many queues.

ROS-free. ``ros2 bag record --use-sim-time`` stamps a message with the sim time at which it
arrived: the newest ``/clock`` value received before it. :class:`SimClockStamper` orders by
the middleware's receive timestamp (rmw's ``received_timestamp``): a message is held until a
``/clock`` received after it has been taken, then stamped with the newest ``/clock`` received
at or before it, whatever order the executor took the queues in.

Details: doc/bags.md#sim-clock-stamps-sim_stamps
"""
from __future__ import annotations

import bisect


class SimClockStamper:
    """Stamp recorded messages with the sim time of their arrival.

    ``add_clock`` and ``add_message`` return the ``(stamp [ns], item)`` pairs that are
    ready to write, in the order they became ready; ``flush`` returns the rest.
    """

    def __init__(self, history: int = 4096):
        if history < 1:
            raise ValueError(f'history {history}: must be >= 1 [/clock messages]')
        self.history = history        # /clock messages kept at least [messages]
        self._clock_received = []     # receive times [ns] of the /clock messages taken
        self._clock_values = []       # their values [ns]
        self._held = []               # (receive time [ns], item), waiting for a later /clock

    @property
    def started(self) -> bool:
        """Whether a ``/clock`` message was taken."""
        return bool(self._clock_values)

    @property
    def held(self) -> int:
        return len(self._held)

    def _value_at(self, received: int) -> int:
        i = bisect.bisect_right(self._clock_received, received)
        return self._clock_values[max(i - 1, 0)]

    def add_clock(self, value: int, received: int) -> list:
        """Return a ``/clock`` message of ``value`` [ns], received at ``received`` [ns]."""
        if self._clock_values and received and received < self._clock_received[-1]:
            received = self._clock_received[-1]    # keep the history sorted
        if self._clock_values:
            value = max(value, self._clock_values[-1])   # the sim clock never goes back
        self._clock_received.append(received)
        self._clock_values.append(value)
        ready = [(r, item) for r, item in self._held if r < received or not received]
        self._held = [(r, item) for r, item in self._held if not (r < received or not received)]
        out = [(self._value_at(r), item) for r, item in ready]
        self._prune()
        return out

    def add_message(self, item, received: int) -> list:
        """Any other message, received at ``received`` [ns] (0: unknown)."""
        if self._clock_values and (not received or received < self._clock_received[-1]):
            return [(self._value_at(received) if received else self._clock_values[-1], item)]
        self._held.append((received, item))
        return []

    def flush(self) -> list:
        """Return the held messages, stamped with the newest ``/clock`` before them (0: none)."""
        out = [(self._value_at(r) if self._clock_values else 0, item) for r, item in self._held]
        self._held = []
        return out

    def _prune(self) -> None:
        """Keep the newest ``history`` /clock messages.

        A message taken later than that many /clock messages after its arrival gets the
        oldest kept value.
        """
        if len(self._clock_values) > 2 * self.history:
            del self._clock_received[:-self.history]
            del self._clock_values[:-self.history]
