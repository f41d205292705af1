"""Simple discrete test plants for the ADRC and PID tests (zero-order hold, 10 Euler substeps).

first-order  x' = b tau - d x + f          (surge: x = u)
second-order y'' = b tau - d y' + f        (heading, depth)
"""
from __future__ import annotations

import math

import numpy as np

from robcutt_common.angles import wrap_to_pi

H = 0.05          # control period [s]
SUBSTEPS = 10


def run_first_order(ctrl, b, reference, duration, x0=0.0, d=0.12, f=0.0, blocked_until=0.0,
                    states=None):
    """Run the closed loop; return arrays t, x, applied effort.

    ``blocked_until`` holds x; ``states`` (a list) collects ``ctrl.state`` after every update.
    """
    x = x0
    rows = []
    for k in range(int(round(duration / H))):
        t = k * H
        ref = reference(t) if callable(reference) else reference
        tau = ctrl.update(ref, x)
        if states is not None:
            states.append(ctrl.state)
        if t >= blocked_until:
            for _ in range(SUBSTEPS):
                x += H / SUBSTEPS * (b * tau - d * x + f)
        rows.append((t + H, x, tau))
    a = np.array(rows)
    return a[:, 0], a[:, 1], a[:, 2]


def run_second_order(ctrl, b, reference, duration, y0=0.0, d=0.32, f=0.0, wrap=False,
                     blocked_until=0.0, states=None):
    """Run the closed loop; return t, y (unwrapped), applied effort.  ``wrap`` feeds y mod 2pi."""
    y, r = y0, 0.0
    rows = []
    for k in range(int(round(duration / H))):
        t = k * H
        ref = reference(t) if callable(reference) else reference
        meas = math.fmod(y, 2 * math.pi) % (2 * math.pi) if wrap else y
        tau = ctrl.update(ref, meas)
        if states is not None:
            states.append(ctrl.state)
        if t >= blocked_until:
            for _ in range(SUBSTEPS):
                r += H / SUBSTEPS * (b * tau - d * r + f)
                y += H / SUBSTEPS * r
        rows.append((t + H, y, tau))
    a = np.array(rows)
    return a[:, 0], a[:, 1], a[:, 2]


SURGE_B = 0.04    # surge plant gain of the windup tests [m/s^2 per N]


def unreachable_surge_run(ctrl, duration):
    """Run surge asked for 0.5 m/s (beyond the effort limit's steady speed), then 0.08 m/s.

    The first demand holds for 10 s. Returns t, u and the controller's state after every update.
    """
    states = []
    t, u, _ = run_first_order(ctrl, SURGE_B, lambda t: 0.5 if t < 10 else 0.08, duration,
                              states=states)
    return t, u, states


HEADING_B = 0.45   # heading plant gain of the wrap tests [rad/s^2 per N m]


def assert_turns_the_short_way(ctrl, psi_d, duration, overshoot):
    """Assert that the heading turns the short way, overshoots little and settles.

    psi = 6.2 rad -> psi_d = 0.1 rad (mod 2 pi) is +0.183 rad, not -6.1 rad: psi never turns the
    long way, overshoots by at most ``overshoot`` of the turn, and settles.
    """
    t, psi, _ = run_second_order(ctrl, HEADING_B, psi_d, duration, y0=6.2, wrap=True)
    target = 0.1 + 2 * math.pi
    assert psi.min() >= 6.2 - 1e-3                 # never turns the long way
    assert psi.max() <= target + overshoot * 0.183
    assert abs(psi[-1] - target) < 2e-3


def rotating_reference_run(ctrl, duration=60.0):
    """Run psi_d(t) = 6.0 + 0.05 t (mod 2 pi), crossing 2 pi once.

    Returns t, psi (unwrapped) and the wrapped tracking error.
    """
    def ref(t):
        return math.fmod(6.0 + 0.05 * t, 2 * math.pi)
    t, psi, _ = run_second_order(ctrl, HEADING_B, ref, duration, y0=6.0, wrap=True)
    err = np.array([wrap_to_pi(ref(tt) - p) for tt, p in zip(t, psi)])
    return t, psi, err


def settling_time(t, y, target, tol):
    """First time after which |y - target| <= tol for good (inf if never)."""
    outside = np.nonzero(np.abs(y - target) > tol)[0]
    if len(outside) == 0:
        return 0.0
    if outside[-1] == len(y) - 1:
        return math.inf
    return float(t[outside[-1] + 1])
