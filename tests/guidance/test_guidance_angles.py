"""Eq. (4)/(10) implemented literally with ssgn, against the closed form of ERRATA.md."""
import math

from hypothesis import assume, given, strategies as st
import numpy as np
import pytest
from robcutt_common.angles import wrap_to_pi
from robcutt_guidance.angles import angle_eq4, ssgn, wrap_to_2pi


def closed_form(x, y):
    """ERRATA.md: eq. (4) == atan2(y, x) + pi taken into [0, 2*pi)."""
    return (math.atan2(y, x) + math.pi) % (2 * math.pi)


@pytest.mark.parametrize('value, expected', [(0.0, 1.0), (-0.0, 1.0), (2.5, 1.0), (-1e-12, -1.0)],
                         ids=['zero', 'minus-zero', 'positive', 'negative'])
def test_ssgn(value, expected):
    assert ssgn(value) == expected


@pytest.mark.parametrize('x, y, expected', [
    (1.0, 0.0, math.pi), (0.0, 1.0, 1.5 * math.pi), (-1.0, 0.0, 0.0), (0.0, -1.0, 0.5 * math.pi),
    (1.0, 1.0, 1.25 * math.pi), (-1.0, 1.0, 1.75 * math.pi), (-1.0, -1.0, 0.25 * math.pi),
    (1.0, -1.0, 0.75 * math.pi)],
    ids=['+x', '+y', '-x', '-y', 'q1', 'q2', 'q3', 'q4'])
def test_eq4_known_values(x, y, expected):
    assert angle_eq4(x, y) == pytest.approx(expected, abs=1e-12)


@given(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3))
def test_eq4_equals_closed_form(x, y):
    assume(math.hypot(x, y) > 1e-9)
    a = angle_eq4(x, y)
    assert 0.0 <= a < 2 * math.pi
    assert abs(wrap_to_pi(a - closed_form(x, y))) < 1e-12


@given(st.floats(-100.0, 100.0))
def test_wraps(a):
    w2, w1 = wrap_to_2pi(a), wrap_to_pi(a)
    assert 0.0 <= w2 < 2 * math.pi
    assert -math.pi < w1 <= math.pi
    np.testing.assert_allclose([math.cos(w2), math.sin(w2)], [math.cos(a), math.sin(a)],
                               atol=1e-12)
    np.testing.assert_allclose([math.cos(w1), math.sin(w1)], [math.cos(a), math.sin(a)],
                               atol=1e-12)


def test_wrap_to_2pi_tiny_negative_is_below_2pi():
    assert wrap_to_2pi(-1e-17) < 2 * math.pi
