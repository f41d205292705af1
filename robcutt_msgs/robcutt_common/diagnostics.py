"""The status each robcutt node reports on ``/diagnostics`` (ROS-free).

A node fills a :class:`Health` with what it knows (lifecycle state, age of its newest
input, safe mode, drops, restarts, its own key values) and :func:`status` turns it into
a level, a message and the key values of one ``diagnostic_msgs/DiagnosticStatus``, named
``"<node name>: <task>"`` with the hardware id ``robcutt`` (the ``diagnostic_updater``
conventions, by which rqt_robot_monitor and Foxglove group them):

* ERROR: stale input on a node that acts on it, the node in its safe mode while active,
  a second node publishing on an input that must have one (``topics.SINGLE_PUBLISHER``;
  on a guarded input its messages are dropped, and the status says so);
* WARN: not active; active but no input yet; stale input on a node that only watches
  it; saturated more than ``SATURATION_WARN`` of ``SATURATION_WINDOW``; mission on hold;
* OK otherwise.
"""
from __future__ import annotations

import collections
import dataclasses
import math

OK, WARN, ERROR, STALE = 0, 1, 2, 3      # diagnostic_msgs/DiagnosticStatus levels
HARDWARE_ID = 'robcutt'
PERIOD = 1.0                             # [s] of wall time between two reports
SATURATION_WINDOW = 10.0                 # [s] of the saturation fraction
SATURATION_WARN = 0.5                    # [-] fraction above which the status warns


class SaturationWindow:
    """Fraction of the updates in the last ``window`` seconds that were saturated."""

    def __init__(self, window: float = SATURATION_WINDOW):
        self.window = window
        self._samples = collections.deque()   # (t [s], saturated)
        self._count = 0

    def add(self, t: float, saturated: bool) -> None:
        self._samples.append((t, bool(saturated)))
        self._count += bool(saturated)
        while self._samples and self._samples[0][0] <= t - self.window:
            self._count -= self._samples.popleft()[1]

    def fraction(self) -> float:
        """In [0, 1]; NaN before the first update."""
        return self._count / len(self._samples) if self._samples else math.nan


@dataclasses.dataclass
class Health:
    """What a node knows about itself, for one report."""

    node: str                           # node name
    task: str                           # what it does, e.g. 'heading ADRC'
    state: str = 'active'               # lifecycle state label
    input_age: float | None = None      # [s] age of the newest input; None: none yet
    stale_timeout: float | None = None  # [s]; None: the node has no freshness rule
    acts_on_input: bool = True          # stale input is an ERROR (else a WARN)
    safe: bool = False                  # in its safe mode (safe output / safe fins)
    safe_reason: str = ''
    saturation: float = math.nan        # fraction of the last SATURATION_WINDOW [-]
    dropped: int = 0                    # inputs dropped (non-finite) since start
    restarts: int = 0                   # restarts from the measurement since start
    hold: bool = False                  # the mission is on hold (fins safe by request)
    # input topic -> the nodes publishing it, where more than one does (they should not)
    extra_publishers: dict = dataclasses.field(default_factory=dict)
    # guarded input topic -> the other nodes publishing there now, whose messages the
    # node drops (robcutt_ros.message_source.PublisherGuard), and what it dropped so far
    foreign_publishers: dict = dataclasses.field(default_factory=dict)
    foreign_dropped: dict = dataclasses.field(default_factory=dict)   # topic -> {node: n}
    values: dict = dataclasses.field(default_factory=dict)   # the node's own key values


def status(h: Health) -> tuple:
    """``(level, name, message, [(key, value), ...])`` of one report."""
    name = f'{h.node}: {h.task}'
    values = [('lifecycle state', h.state)]
    if h.input_age is not None:
        values.append(('input age [s]', f'{h.input_age:.3f}'))
    elif h.stale_timeout is not None:
        values.append(('input age [s]', 'no input yet'))
    if h.stale_timeout is not None:
        values.append(('stale timeout [s]', f'{h.stale_timeout:g}'))
    values += [('safe mode', str(h.safe)), ('messages dropped', str(h.dropped)),
               ('restarts', str(h.restarts))]
    if not math.isnan(h.saturation):
        values.append((f'saturation fraction ({SATURATION_WINDOW:g} s)',
                       f'{h.saturation:.3f}'))
    values += [(f'publishers on {topic}', ', '.join(nodes))
               for topic, nodes in sorted(h.extra_publishers.items())]
    values += [(f'dropped on {topic}', ', '.join(f'{p}: {n}' for p, n in sorted(by.items())))
               for topic, by in sorted(h.foreign_dropped.items())]
    values += [(k, _text(v)) for k, v in h.values.items()]

    stale = (h.stale_timeout is not None and h.input_age is not None
             and h.input_age > h.stale_timeout)
    if h.state != 'active':
        return WARN, name, f'{h.state}: computes nothing', values
    if stale and h.acts_on_input:
        return ERROR, name, f'stale input ({h.input_age:.2f} s old): safe output', values
    if h.safe and not h.hold:
        return ERROR, name, f'safe mode: {h.safe_reason or "safe output"}', values
    if h.extra_publishers or h.foreign_publishers:
        return ERROR, name, '; '.join(
            [f'second publisher on {topic}: {", ".join(nodes)}'
             for topic, nodes in sorted(h.extra_publishers.items())]
            + [f'{", ".join(nodes)} on {topic}: its messages are dropped'
               for topic, nodes in sorted(h.foreign_publishers.items())]), values
    if stale:
        return WARN, name, f'stale input ({h.input_age:.2f} s old)', values
    if h.stale_timeout is not None and h.input_age is None:
        return WARN, name, 'active, no input yet', values
    if h.hold:
        return WARN, name, 'mission on hold: fins in the safe command', values
    if not math.isnan(h.saturation) and h.saturation > SATURATION_WARN:
        return WARN, name, (f'saturated {100 * h.saturation:.0f}% of the last '
                            f'{SATURATION_WINDOW:g} s'), values
    return OK, name, 'ok', values


def _text(v) -> str:
    if isinstance(v, float):
        return f'{v:.6g}'
    return str(v)
