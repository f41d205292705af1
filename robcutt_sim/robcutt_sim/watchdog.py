"""Fin-command watchdog of the fin driver: a stale command never reaches the fins.

The driver applies the newest fin command only while it is fresh: when its stamp (the
pose it was computed from) is older than ``timeout``, the fins get the safe command
(zero frequency, neutral deflection) instead. A real vehicle's driver needs the same
rule; the simulated vehicle and the in-process loop share this one.
"""
from __future__ import annotations

from robcutt_common.fin import FinSetpoint


def select_command(command: FinSetpoint | None, command_stamp: float | None, now: float,
                   timeout: float, safe: FinSetpoint) -> tuple:
    """``(setpoint to apply, is_safe)`` for the newest command received at ``now`` [s]."""
    if command is None or command_stamp is None:
        return safe, True
    if now - command_stamp > timeout + 1e-9 or not command.is_finite():
        return safe, True
    return command, False
