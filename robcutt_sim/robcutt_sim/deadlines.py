"""Deadlines of the control loop, counted where the fins are driven (ROS-free).

The fin driver applies, at each step, the newest fin command (or the safe command of its
watchdog, ``robcutt_sim.watchdog``). Two figures say whether the loop kept its deadlines: a
**late step** (a step made before the fin command answering its pose had arrived) and a
**safe output from stale input** (a step whose fins got a safe command because an input was
stale). Why the fins got what they got is one of :data:`APPLIED`, the ``applied`` field of
``robcutt_msgs/StepRecord``.

Details: doc/performance.md#counted-at-the-fins-deadlines
"""
from __future__ import annotations

import dataclasses

# StepRecord.applied
APPLIED_COMMAND, APPLIED_SAFE_COMMAND, WATCHDOG_STALE, WATCHDOG_NO_COMMAND = 0, 1, 2, 3
FOREIGN_PUBLISHER, OUTSIDE_WORK_VOLUME = 4, 5
APPLIED = {APPLIED_COMMAND: 'command', APPLIED_SAFE_COMMAND: "allocation's safe command",
           WATCHDOG_STALE: 'watchdog: stale command', WATCHDOG_NO_COMMAND:
           'watchdog: no command yet', FOREIGN_PUBLISHER: 'safe: foreign publisher',
           OUTSIDE_WORK_VOLUME: 'safe: outside the work volume'}
STALE_SAFE = (APPLIED_SAFE_COMMAND, WATCHDOG_STALE)


def applied_reason(has_command: bool, watchdog_safe: bool, command_safe: bool,
                   foreign: bool = False, outside: bool = False) -> int:
    """Why the fins got what they got at a step (one of :data:`APPLIED`).

    ``has_command``: a command was received; ``watchdog_safe``: the watchdog replaced it
    (or its absence) by the safe command; ``command_safe``: the command itself is the
    allocation's safe one (``MODE_SAFE``); ``foreign`` / ``outside``: the vehicle's own
    overrides, which win.
    """
    if outside:
        return OUTSIDE_WORK_VOLUME
    if foreign:
        return FOREIGN_PUBLISHER
    if watchdog_safe:
        return WATCHDOG_STALE if has_command else WATCHDOG_NO_COMMAND
    return APPLIED_SAFE_COMMAND if command_safe else APPLIED_COMMAND


@dataclasses.dataclass
class DeadlineCount:
    """Steps, late steps and safe outputs from stale input of one run."""

    steps: int = 0
    late_steps: int = 0
    stale_safe_steps: int = 0

    def step(self, pose_stamp: int | None, command_stamp: int | None, applied: int) -> bool:
        """Count one step; return True if it is late.

        ``pose_stamp`` [ns]: the stamp of the fresh pose this step answers (None: the sample
        was dropped or held, no answer is due); ``command_stamp`` [ns]: the stamp of the
        newest command received (None: none); ``applied``: :func:`applied_reason`.
        """
        self.steps += 1
        late = pose_stamp is not None and command_stamp != pose_stamp
        self.late_steps += late
        self.stale_safe_steps += applied in STALE_SAFE
        return late

    def late_fraction(self) -> float:
        """Late steps / steps (0 before the first step)."""
        return self.late_steps / self.steps if self.steps else 0.0


def deadline_summary(steps: int, late_steps: int, stale_safe_steps: int,
                     period: float) -> dict:
    """Return the ``deadlines`` object of a run summary (JSON-ready); ``period`` [s]."""
    return {'steps': int(steps), 'late_steps': int(late_steps),
            'late_fraction': late_steps / steps if steps else 0.0,
            'stale_safe_outputs': int(stale_safe_steps),
            'late_after_s': float(period)}
