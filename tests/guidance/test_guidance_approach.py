"""The ``tangent`` approach of the LOS guidance (``approach_lookahead``).

Against the paper's eqs. (8)-(9) fallback.
"""
import dataclasses
import math

import numpy as np
import pytest
from robcutt_common.angles import wrap_to_pi
from robcutt_guidance.defaults import los_defaults
from robcutt_guidance.helix import generate_helix, LEFT_HANDED, RIGHT_HANDED
from robcutt_guidance.los import approach_lookahead, LosGuidance

HANDS = pytest.mark.parametrize('hand', [LEFT_HANDED, RIGHT_HANDED])
AXIS, R, TARGET = (2.3, 2.0), 1.1, (2.3, 0.9, 0.6)
START = (0.498, 0.592, 0.348)
GAMMA = 0.3


def make(hand, approach):
    h = generate_helix(START, TARGET, AXIS, R, 2, hand).helix
    return h, LosGuidance(h, los_defaults(lookahead=GAMMA, approach=approach))


def test_lookahead_is_the_tangent_length_away_from_the_circle_and_gamma_near_it():
    for d in (1.5, 2.0, 3.0):
        assert approach_lookahead(d, R, GAMMA) == pytest.approx(math.sqrt(d * d - R * R))
    for d in (0.2, 0.5):
        assert approach_lookahead(d, R, GAMMA) == pytest.approx(math.sqrt(R * R - d * d))
    for d in (R, R + 0.03, R - 0.03):
        assert approach_lookahead(d, R, GAMMA) == GAMMA
    # continuous in d (no jump where it leaves gamma), and always an intersection
    d = np.linspace(1e-3, 4.0, 4001)
    g = np.array([approach_lookahead(v, R, GAMMA) for v in d])
    assert np.abs(np.diff(g)).max() < 0.02
    assert np.all(np.abs(R - g) <= d + 1e-12) and np.all(d <= R + g + 1e-12)


@HANDS
@pytest.mark.parametrize('rho', [1.6, 2.5])
def test_outside_the_foresight_point_is_the_tangent_point_ahead(hand, rho):
    """From outside, the foresight point is the tangent point on the helix's side.

    The bearing to it is perpendicular to its radius and runs the path's way.
    """
    h, g = make(hand, 'tangent')
    phi = 0.7
    v = (AXIS[0] + rho * math.cos(phi), AXIS[1] + rho * math.sin(phi), 0.4)
    out = g.update(*v)
    assert not out.fallback
    p = np.array(out.lookahead[:2])
    radius = p - AXIS
    assert np.linalg.norm(radius) == pytest.approx(R, abs=1e-9)
    line = p - v[:2]
    assert abs(np.dot(radius, line)) < 1e-9                      # tangent
    assert polar_gap(phi, p) == pytest.approx(h.sign * math.acos(R / rho), abs=1e-9)
    # the path's direction at that point and the bearing agree
    tangent = h.sign * np.array([-radius[1], radius[0]])
    assert np.dot(tangent, line) > 0.0
    bearing = math.atan2(line[1], line[0])
    assert abs(wrap_to_pi(out.psi_d - bearing)) < 1e-9
    # the paper's Algorithm 2 aims at the circle point on the line through the axis
    _, paper = make(hand, 'paper')
    assert paper.update(*v).fallback


@HANDS
@pytest.mark.parametrize('rho', [0.2, 0.6])
def test_inside_the_vehicle_heads_along_its_concentric_circle(hand, rho):
    h, g = make(hand, 'tangent')
    phi = -1.2
    v = (AXIS[0] + rho * math.cos(phi), AXIS[1] + rho * math.sin(phi), 0.4)
    out = g.update(*v)
    assert not out.fallback
    line = np.array(out.lookahead[:2]) - v[:2]
    radial = np.array([math.cos(phi), math.sin(phi)])
    assert abs(np.dot(radial, line)) < 1e-9                      # perpendicular to radius
    assert polar_gap(phi, out.lookahead) == pytest.approx(h.sign * math.acos(rho / R),
                                                          abs=1e-9)


@HANDS
def test_near_the_circle_the_tangent_approach_is_algorithm_2(hand):
    h, tangent = make(hand, 'tangent')
    _, paper = make(hand, 'paper')
    for s in np.linspace(0.0, 3.0, 61):
        p = h.point(s)
        for off in (-0.035, 0.0, 0.035):     # |d^2 - R^2| <= gamma^2
            q = (AXIS[0] + (1 + off / R) * (p[0] - AXIS[0]),
                 AXIS[1] + (1 + off / R) * (p[1] - AXIS[1]), p[2])
            a, b = tangent.update(*q), paper.update(*q)
            assert dataclasses.astuple(a) == dataclasses.astuple(b)


def test_approach_parameter_is_checked():
    with pytest.raises(ValueError, match='approach'):
        los_defaults(approach='spiral')


def polar_gap(phi_v, p):
    """Angle from the vehicle's polar angle to the point's, in (-pi, pi]."""
    return wrap_to_pi(math.atan2(p[1] - AXIS[1], p[0] - AXIS[0]) - phi_v)
