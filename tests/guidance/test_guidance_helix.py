"""Algorithm 1 and eqs. (2)-(5): the check values of eq. (22), input errors, properties."""
import math

from hypothesis import assume, given, settings, strategies as st
import numpy as np
import pytest
from robcutt_guidance.helix import generate_helix, Helix, HelixResult, LEFT_HANDED, RIGHT_HANDED

EXP2 = {'start': (0.806, 1.138, 0.140), 'target': (2.3, 0.9, 0.6), 'axis': (2.3, 2.0),
        'radius': 1.1, 'turns': 2}


def test_eq22_left_handed():
    res = generate_helix(handedness=LEFT_HANDED, **EXP2)
    h = res.helix
    assert isinstance(res, HelixResult) and res.target_on_circle
    np.testing.assert_allclose(h.axis, (2.3, 2.0))
    np.testing.assert_allclose(h.radius * np.array(h.q0), (-0.953, -0.550), atol=1e-3)
    np.testing.assert_allclose(h.alpha, math.pi / 3, atol=1e-3)       # ERRATA: alpha_temp = pi/3
    np.testing.assert_allclose(h.total_angle, 13.613, atol=1e-3)
    np.testing.assert_allclose(h.theta([0.0, h.total_angle]), [0.0, 13.613], atol=1e-3)
    np.testing.assert_allclose(h.slope, 0.034, atol=5e-4)
    np.testing.assert_allclose(h.start, (2.3 - 0.953, 2.0 - 0.550, 0.140), atol=1e-3)
    np.testing.assert_allclose(res.end_point, (2.3, 0.9, 0.6), atol=1e-9)


def test_eq22_right_handed_goes_the_other_way():
    h = generate_helix(handedness=RIGHT_HANDED, **EXP2).helix
    np.testing.assert_allclose(h.alpha, 2 * math.pi - math.pi / 3, atol=1e-3)   # line 6
    assert h.theta(1.0) == -1.0
    # A quarter turn clockwise from the start offset (-0.953, -0.550) is toward (-0.550, +0.953).
    p = h.point(math.pi / 2)
    np.testing.assert_allclose(p[:2], (2.3 - 0.550, 2.0 + 0.953), atol=1e-3)


def test_target_off_circle_is_moved_onto_it():
    res = generate_helix(EXP2['start'], (2.3, 0.5, 0.6), (2.3, 2.0), 1.1, 1, LEFT_HANDED)
    assert not res.target_on_circle
    assert 'not on the projection circle' in res.message
    np.testing.assert_allclose(res.end_point, (2.3, 0.9, 0.6), atol=1e-9)
    np.testing.assert_allclose(res.helix.end_point, res.end_point)


def test_target_within_tolerance_counts_as_on_circle():
    res = generate_helix(EXP2['start'], (2.3, 0.9005, 0.6), (2.3, 2.0), 1.1, 1, LEFT_HANDED,
                         on_circle_tolerance=1e-3)
    assert res.target_on_circle


def test_target_in_start_direction():
    start, axis = (0.0, 0.0, 0.0), (1.0, 0.0)
    for hand in (LEFT_HANDED, RIGHT_HANDED):
        h = generate_helix(start, (-1.0, 0.0, 1.0), axis, 0.5, 1, hand).helix
        assert h.alpha == 0.0 and h.total_angle == pytest.approx(2 * math.pi)


@pytest.mark.parametrize('kwargs, match', [
    ({'start': (2.3, 2.0, 0.1)}, r'start .*axis'),
    ({'target': (2.3, 2.0, 0.6)}, r'target .*axis'),
    ({'radius': 0.0}, r'radius .*> 0'),
    ({'radius': -1.0}, r'radius .*> 0'),
    ({'radius': float('nan')}, r'radius .*finite'),
    ({'turns': 1.5}, r'turns .*integer'),
    ({'turns': -1}, r'turns .*>= 0'),
    ({'turns': True}, r'turns .*integer'),
    ({'start': (float('nan'), 1.0, 0.0)}, r'start .*finite'),
    ({'target': (2.3, 0.9, float('inf'))}, r'target .*finite'),
    ({'axis': (2.3,)}, r'axis .*2 elements'),
    ({'handedness': 'up'}, r'handedness .*one of'),
    ({'turns': 0, 'start': (0.0, 0.0, 0.0), 'axis': (2.0, 2.0), 'target': (1.0, 1.0, 0.6)},
     r'target .*start direction'),
], ids=['start-on-axis', 'target-on-axis', 'radius-zero', 'radius-negative', 'radius-nan',
        'turns-float', 'turns-negative', 'turns-bool', 'start-nan', 'target-inf', 'axis-short',
        'handedness', 'zero-span'])
def test_invalid_inputs(kwargs, match):
    args = {'start': (0.806, 1.138, 0.140), 'target': (2.3, 0.9, 0.6), 'axis': (2.3, 2.0),
            'radius': 1.1, 'turns': 1, 'handedness': LEFT_HANDED}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        generate_helix(**args)


def test_helix_validates_its_fields():
    h = generate_helix(handedness=LEFT_HANDED, **EXP2).helix
    with pytest.raises(ValueError, match='alpha'):
        Helix(h.axis, h.radius, h.start, h.q0, 2 * math.pi, h.turns, h.handedness, h.height)
    with pytest.raises(ValueError, match='q0'):
        Helix(h.axis, h.radius, h.start, (1.0, 1.0), h.alpha, h.turns, h.handedness, h.height)
    with pytest.raises(ValueError, match='start'):
        Helix(h.axis, h.radius, (0.0, 0.0, 0.0), h.q0, h.alpha, h.turns, h.handedness, h.height)


def test_sample():
    h = generate_helix(handedness=LEFT_HANDED, **EXP2).helix
    pts = h.sample(max_spacing=0.05)
    assert np.linalg.norm(np.diff(pts, axis=0), axis=1).max() <= 0.05
    np.testing.assert_allclose(pts[0], h.start)
    np.testing.assert_allclose(pts[-1], h.end_point)
    assert h.sample(n=7).shape == (7, 3)
    with pytest.raises(ValueError, match='exactly one'):
        h.sample()


coord = st.floats(-5.0, 5.0)


@st.composite
def helix_inputs(draw):
    axis = (draw(coord), draw(coord))
    radius = draw(st.floats(0.2, 5.0))
    rho_s, phi_s = draw(st.floats(0.01, 10.0)), draw(st.floats(-math.pi, math.pi))
    rho_g, phi_g = draw(st.floats(0.01, 10.0)), draw(st.floats(-math.pi, math.pi))
    start = (axis[0] + rho_s * math.cos(phi_s), axis[1] + rho_s * math.sin(phi_s), draw(coord))
    target = (axis[0] + rho_g * math.cos(phi_g), axis[1] + rho_g * math.sin(phi_g), draw(coord))
    turns = draw(st.integers(0, 5))
    hand = draw(st.sampled_from([LEFT_HANDED, RIGHT_HANDED]))
    return start, target, axis, radius, turns, hand


def expected_alpha(start, target, axis, hand):
    """Independent of eq. (4): the angle swept from the start to the target direction."""
    phi_s = math.atan2(start[1] - axis[1], start[0] - axis[0])
    phi_g = math.atan2(target[1] - axis[1], target[0] - axis[0])
    d = phi_g - phi_s if hand == LEFT_HANDED else phi_s - phi_g
    return d % (2 * math.pi)


@settings(max_examples=200, deadline=None)
@given(helix_inputs())
def test_helix_properties(inputs):
    start, target, axis, radius, turns, hand = inputs
    a_exp = expected_alpha(start, target, axis, hand)
    assume(turns > 0 or min(a_exp, 2 * math.pi - a_exp) > 1e-6)
    h = generate_helix(start, target, axis, radius, turns, hand).helix
    ax = np.array(axis)
    # Starts on the ray from the axis through the start's projection, at z_s.
    u_s = (np.array(start[:2]) - ax) / np.linalg.norm(np.array(start[:2]) - ax)
    np.testing.assert_allclose(h.point(0.0), [*(ax + radius * u_s), start[2]], atol=1e-9)
    # Ends in the target's direction at z_g.
    u_g = (np.array(target[:2]) - ax) / np.linalg.norm(np.array(target[:2]) - ax)
    np.testing.assert_allclose(h.end_point, [*(ax + radius * u_g), target[2]], atol=1e-8)
    # Angle span alpha + 2*pi*N with alpha in [0, 2*pi).
    assert 0.0 <= h.alpha < 2 * math.pi
    assert abs(math.remainder(h.alpha - a_exp, 2 * math.pi)) < 1e-9
    assert h.total_angle == pytest.approx(h.alpha + 2 * math.pi * turns, abs=1e-12)
    np.testing.assert_allclose(h.slope, (target[2] - start[2]) / h.total_angle)
    # Points on the cylinder; depth linear in the progress angle (eq. 5).
    s = np.linspace(0.0, h.total_angle, 20001)
    pts = h.point(s)
    np.testing.assert_allclose(np.linalg.norm(pts[:, :2] - ax, axis=1), radius, rtol=1e-9)
    np.testing.assert_allclose(pts[:, 2], start[2] + h.slope * s, atol=1e-9)
    # Arc length (closed form) equals the length of a fine polyline.
    poly = np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()
    np.testing.assert_allclose(h.arc_length(h.total_angle), poly, rtol=1e-5)
    # Handedness: left turns counter-clockwise seen from above, right clockwise.
    t = h.tangent(s[::1000])
    rel = pts[::1000, :2] - ax
    assert np.all(np.sign(rel[:, 0] * t[:, 1] - rel[:, 1] * t[:, 0]) == h.sign)
    # Tangent: unit, along the finite difference.
    np.testing.assert_allclose(np.linalg.norm(t, axis=1), 1.0)
    fd = (h.point(s[::1000] + 1e-6) - h.point(s[::1000] - 1e-6))
    fd /= np.linalg.norm(fd, axis=1, keepdims=True)
    np.testing.assert_allclose(t, fd, atol=1e-6)
