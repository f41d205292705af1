"""Join inputs that belong to one pose, by the stamp carried through the graph.

Every message of the control chain carries the stamp of the pose that caused it. A
node with several inputs (a controller: setpoint + odometry; the allocation: three
efforts) computes once per stamp, as soon as it holds every input with that stamp.
A stamp older than or equal to the last one computed is ignored (out of order or a
duplicate), so each pose is computed at most once and in order. A repeat of the last
stamp calls ``on_repeat`` instead, so that a node can re-send the output it already
computed (the lockstep vehicle re-sends its first pose until the graph answers).
ROS-free.
"""
from __future__ import annotations

from typing import Any, Callable, Sequence


class StampJoin:
    """Collect named inputs per stamp [ns]; call ``on_complete(stamp, inputs)`` once."""

    def __init__(self, names: Sequence[str], on_complete: Callable[[int, dict], None],
                 on_repeat: Callable[[int], None] | None = None, max_pending: int = 20):
        self._names = tuple(names)
        self._on_complete = on_complete
        self._on_repeat = on_repeat
        self._max_pending = max_pending
        self._pending: dict = {}
        self.last_stamp: int | None = None
        self.ignored = 0   # inputs dropped as out of order or duplicate

    def reset(self) -> None:
        self._pending.clear()
        self.last_stamp = None

    def add(self, name: str, stamp: int, value: Any) -> bool:
        """Add one input; return True if it completed a stamp (and the callback ran)."""
        if name not in self._names:
            raise KeyError(f'StampJoin: unknown input {name!r}; known: {self._names}')
        if self.last_stamp is not None and stamp <= self.last_stamp:
            if stamp == self.last_stamp and self._on_repeat is not None:
                self._on_repeat(stamp)
            else:
                self.ignored += 1
            return False
        slot = self._pending.setdefault(stamp, {})
        slot[name] = value
        if len(slot) < len(self._names):
            while len(self._pending) > self._max_pending:
                del self._pending[min(self._pending)]
            return False
        self.last_stamp = stamp
        for old in [s for s in self._pending if s <= stamp]:
            del self._pending[old]
        self._on_complete(stamp, slot)
        return True
