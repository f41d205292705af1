"""fhan (ERRATA / Han 2009) against hand-worked values, and the tracking differentiator."""
import math

from hypothesis import given, strategies as st
import numpy as np
import pytest
from robcutt_control.adrc.fhan import fhan, TrackingDifferentiator


@pytest.mark.parametrize('x1, x2, r, h0, expected', [
    # A: |y| <= d and |a| <= d (linear zone of both fsg).
    #    d = 1*0.1^2 = 0.01, a0 = 0.1*0.02 = 0.002, y = 0.004 + 0.002 = 0.006 (< d)
    #    -> a = a0 + y = 0.008 (< d) -> fhan = -r a/d = -0.8
    (0.004, 0.02, 1.0, 0.1, -0.8),
    # B: |y| > d and |a| > d.  d = 0.01, a0 = 0, y = 1
    #    a1 = sqrt(0.01 * (0.01 + 8)) = 0.2830194, a2 = 0 + (0.2830194 - 0.01)/2 = 0.1365097
    #    fsg(1, 0.01) = 0 -> a = a2 > d -> fhan = -r sign(a) = -1
    (1.0, 0.0, 1.0, 0.1, -1.0),
    # C: |y| > d but |a| <= d.  d = 0.01, a0 = 0.1*(-0.25) = -0.025, y = 0.05 - 0.025 = 0.025
    #    a1 = sqrt(0.01 * (0.01 + 0.2)) = sqrt(0.0021) = 0.04582576
    #    a2 = -0.025 + (0.04582576 - 0.01)/2 = -0.00708712 -> |a| < d
    #    fhan = -r a/d = 0.708712
    (0.05, -0.25, 1.0, 0.1, 0.7087122),
    # D: y < 0, |a| > d, r != 1.  d = 0.5*0.2^2 = 0.02, a0 = 0.2*0.5 = 0.1, y = -1.9
    #    a1 = sqrt(0.02 * (0.02 + 15.2)) = sqrt(0.3044) = 0.5517246
    #    a2 = 0.1 - (0.5517246 - 0.02)/2 = -0.1658623 -> fhan = -r sign(a) = +0.5
    (-2.0, 0.5, 0.5, 0.2, 0.5),
    # E: origin.  y = 0: fsg(0, d) = (1 - (-1))/2 = 1 -> a = 0 -> fhan = 0
    (0.0, 0.0, 1.0, 0.1, 0.0),
], ids=['linear-linear', 'sat-sat', 'sat-linear', 'negative-y', 'origin'])
def test_fhan_hand_values(x1, x2, r, h0, expected):
    assert fhan(x1, x2, r, h0) == pytest.approx(expected, abs=1e-6)


@given(st.floats(-10, 10), st.floats(-10, 10), st.floats(0.01, 10), st.floats(0.01, 1))
def test_fhan_is_odd_and_bounded_by_r(x1, x2, r, h0):
    value = fhan(x1, x2, r, h0)
    assert abs(value) <= r * (1 + 1e-12)
    assert fhan(-x1, -x2, r, h0) == pytest.approx(-value, abs=1e-12)


def test_td_step_no_overshoot_and_rate_limited():
    r, h0, h, step = 1.0, 0.1, 0.05, 1.0
    td = TrackingDifferentiator(r, h0, h)
    td.reset(0.0)
    x1s, x2s = [], []
    for _ in range(100):                       # 5 s
        x1, x2 = td.update(step)
        x1s.append(x1)
        x2s.append(x2)
    x1s, x2s = np.array(x1s), np.array(x2s)
    assert x1s.max() <= step + 1e-3                      # no overshoot (within 0.1 %)
    assert abs(x1s[-1] - step) < 1e-3 and abs(x2s[-1]) < 1e-2   # converged by 5 s
    # time-optimal: reaches 99 % by 2 sqrt(step/r) = 2 s plus 0.5 s of discretisation
    assert np.argmax(x1s >= 0.99 * step) * h <= 2.5
    # rate never exceeds the bang-bang peak sqrt(r * step) = 1 (5 % margin)
    assert np.abs(x2s).max() <= 1.05 * math.sqrt(r * step)
    # acceleration |dx2/dt| = |fhan| <= r by construction
    accel = np.diff(np.concatenate([[0.0], x2s])) / h
    assert np.abs(accel).max() <= r + 1e-9


def test_td_reset_and_bad_arguments():
    td = TrackingDifferentiator(0.08, 0.1, 0.05)
    td.reset(2.0, 0.5)
    assert (td.x1, td.x2) == (2.0, 0.5)
    assert td.update(2.0)[0] == pytest.approx(2.0 + 0.05 * 0.5)
    with pytest.raises(ValueError, match='must all be > 0'):
        TrackingDifferentiator(0.0, 0.1, 0.05)
