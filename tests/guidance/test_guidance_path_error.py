"""The 3-step path-following error of Sec. VI and the unwrapped progress angle."""
import math

import numpy as np
import pytest
from robcutt_guidance.helix import generate_helix, LEFT_HANDED, RIGHT_HANDED
from robcutt_guidance.path_error import HelixProgress, path_following_error

HANDS = pytest.mark.parametrize('hand', [LEFT_HANDED, RIGHT_HANDED])


def exp2_helix(hand, turns=2):
    return generate_helix((0.806, 1.138, 0.140), (2.3, 0.9, 0.6), (2.3, 2.0), 1.1, turns,
                          hand).helix


@HANDS
@pytest.mark.parametrize('hint', ['exact', 'none'])
def test_zero_on_the_helix(hand, hint):
    h = exp2_helix(hand)
    for s in np.linspace(0.0, h.total_angle, 37):
        err, s_found = path_following_error(h, h.point(s), s + 0.5 if hint == 'exact' else None)
        assert err == pytest.approx(0.0, abs=1e-12)
        assert s_found == pytest.approx(s, abs=1e-9)


@HANDS
@pytest.mark.parametrize('dr, dz', [(0.2, 0.0), (-0.3, 0.0), (0.0, 0.15), (0.1, -0.05)],
                         ids=['out', 'in', 'down', 'out-up'])
def test_known_offset(hand, dr, dz):
    h = exp2_helix(hand)
    ax = np.array(h.axis)
    for s in (0.3, 4.0, 9.5):
        p = h.point(s)
        rel = p[:2] - ax
        q = [*(ax + rel * (1 + dr / h.radius)), p[2] + dz]
        err, s_found = path_following_error(h, q, s)
        assert err == pytest.approx(math.hypot(dr, dz), abs=1e-12)
        assert s_found == pytest.approx(s, abs=1e-9)


@HANDS
def test_turn_picked_by_hint_for_n2(hand):
    h = exp2_helix(hand, turns=2)
    s_true = 2 * math.pi + 0.5                      # on the second turn
    p = h.point(s_true)
    err, s = path_following_error(h, p, progress_hint=s_true + 0.2)
    assert (err, s) == pytest.approx((0.0, s_true), abs=1e-9)
    # The hint of the first turn picks the first turn: the error is one turn's climb.
    err, s = path_following_error(h, p, progress_hint=0.4)
    assert s == pytest.approx(0.5, abs=1e-9)
    assert err == pytest.approx(2 * math.pi * abs(h.slope), abs=1e-12)


def test_clamped_past_the_ends():
    h = exp2_helix(LEFT_HANDED, turns=1)
    ax = np.array(h.axis)
    beyond = h.total_angle + 0.3
    xy = ax + h.radius * np.array([math.cos(h.start_angle + beyond),
                                   math.sin(h.start_angle + beyond)])
    err, s = path_following_error(h, [*xy, h.end_point[2]], beyond)
    assert s == h.total_angle
    np.testing.assert_allclose(err, np.linalg.norm(xy - np.array(h.end_point[:2])))
    err, s = path_following_error(h, h.start, -0.5)
    assert (err, s) == pytest.approx((0.0, 0.0), abs=1e-12)


@HANDS
def test_progress_tracks_the_helix(hand):
    h = exp2_helix(hand, turns=3)
    prog = HelixProgress(h)
    s_all = np.arange(0.0, h.total_angle, 0.1)
    out = [prog.update(*h.point(s)[:2]) for s in s_all]
    np.testing.assert_allclose(out, s_all, atol=1e-9)
    back = [prog.update(*h.point(s)[:2]) for s in s_all[::-1]]     # and back again
    np.testing.assert_allclose(back, s_all[::-1], atol=1e-9)
    prog.reset()
    assert prog.progress == 0.0
    # A first position slightly behind the start gives a small negative progress.
    assert prog.update(*h.point(-0.2)[:2]) == pytest.approx(-0.2, abs=1e-9)


def test_progress_ignores_the_axis():
    h = exp2_helix(LEFT_HANDED)
    prog = HelixProgress(h)
    prog.update(*h.point(0.4)[:2])
    assert prog.update(*h.axis) == pytest.approx(0.4)
