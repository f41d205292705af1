"""Algorithm 2 (eqs. 6-10): analytic cases and a closed-loop kinematic run."""
import math

from hypothesis import given, strategies as st
import numpy as np
import pytest
from robcutt_common.angles import wrap_to_pi
from robcutt_guidance.defaults import los_defaults
from robcutt_guidance.helix import generate_helix, LEFT_HANDED, RIGHT_HANDED
from robcutt_guidance.los import LosGuidance, unwrap_foresight

HANDS = pytest.mark.parametrize('hand', [LEFT_HANDED, RIGHT_HANDED])


def los_params(**changes):
    """Algorithm 2 as printed (approach 'paper'), the other values of guidance.yaml."""
    return los_defaults(**{'approach': 'paper', **changes})


AXIS, R, TARGET = (2.3, 2.0), 1.1, (2.3, 0.9, 0.6)
EXP1_START, EXP1_PSI = (0.498, 0.592, 0.348), 6.172
GAMMA = 0.3
BETA = 2 * math.asin(GAMMA / (2 * R))      # progress of a chord of length gamma [rad]


def make(hand, turns, start=EXP1_START):
    h = generate_helix(start, TARGET, AXIS, R, turns, hand).helix
    return h, LosGuidance(h, los_params(lookahead=GAMMA))


def drive_along(g, h, s_end, step=0.05):
    """Move a point along the helix from 0 to s_end; return the last output."""
    out = None
    for s in np.append(np.arange(0.0, s_end, step), s_end):
        out = g.update(*h.point(s))
    return out


def polar(p):
    return math.atan2(p[1] - AXIS[1], p[0] - AXIS[0])


@HANDS
@pytest.mark.parametrize('turns', [0, 1, 3])
def test_on_the_helix_lookahead_is_gamma_ahead(hand, turns):
    h, g = make(hand, turns)
    for frac in (0.1, 0.5, 0.8):
        s = frac * (h.total_angle - BETA)
        g.reset()
        out = drive_along(g, h, s)
        p = h.point(s)
        assert not out.fallback
        assert out.alpha_total == pytest.approx(s, abs=1e-9)
        assert math.dist(out.lookahead[:2], p[:2]) == pytest.approx(GAMMA, abs=1e-9)
        assert out.alpha_for == pytest.approx(s + BETA, abs=1e-9)
        np.testing.assert_allclose(out.lookahead, h.point(s + BETA), atol=1e-9)
        bearing = math.atan2(out.lookahead[1] - p[1], out.lookahead[0] - p[0])
        assert abs(wrap_to_pi(out.psi_d - bearing)) < 1e-9
        assert out.path_error == pytest.approx(0.0, abs=1e-9)
        assert out.surge_speed == 0.08 and not out.reached


@HANDS
@pytest.mark.parametrize('rho', [0.2, 0.5, 1.5, 3.0], ids=['inside-deep', 'inside', 'outside',
                                                           'far-outside'])
def test_fallback_on_line_through_axis(hand, rho):
    h, g = make(hand, 2)
    phi = 0.7
    v = (AXIS[0] + rho * math.cos(phi), AXIS[1] + rho * math.sin(phi), 0.4)
    out = g.update(*v)
    assert out.fallback
    np.testing.assert_allclose(out.lookahead[:2], (AXIS[0] + R * math.cos(phi),
                                                   AXIS[1] + R * math.sin(phi)), atol=1e-12)
    toward_axis = rho > R
    bearing = phi + math.pi if toward_axis else phi
    assert abs(wrap_to_pi(out.psi_d - bearing)) < 1e-9


@HANDS
@pytest.mark.parametrize('rho', [R - 0.2, R + 0.1, R + 0.29])
def test_two_intersections_forward_is_chosen(hand, rho):
    h, g = make(hand, 2)
    phi = h.start_angle + h.sign * 1.0       # one radian along the helix
    v = (AXIS[0] + rho * math.cos(phi), AXIS[1] + rho * math.sin(phi), 0.4)
    out = g.update(*v)
    assert not out.fallback
    la = out.lookahead
    # Eqs. (6)-(7): on the virtual circle and on the projection circle.
    assert math.dist(la[:2], v[:2]) == pytest.approx(GAMMA, abs=1e-9)
    assert math.dist(la[:2], AXIS) == pytest.approx(R, abs=1e-9)
    # The other intersection is the mirror image about the line axis-vehicle: behind.
    ahead = h.sign * wrap_to_pi(polar(la) - phi)
    assert ahead > 0.05
    assert out.alpha_for == pytest.approx(out.alpha_total + ahead, abs=1e-9)


@pytest.mark.parametrize('turns', [2, 3])
@HANDS
def test_z_d_follows_the_right_turn(hand, turns):
    h, g = make(hand, turns)
    s_all = np.arange(0.0, h.total_angle, 0.02)
    outs = [g.update(*h.point(s)) for s in s_all]
    z_d = np.array([o.z_d for o in outs])
    expected = h.start[2] + h.slope * np.minimum(s_all + BETA, h.total_angle)
    np.testing.assert_allclose(z_d, expected, atol=1e-9)
    lead = (z_d - h.point(s_all)[:, 2]) / h.slope          # look-ahead span, in radians
    assert lead.min() >= -1e-9 and lead.max() <= BETA + 1e-9
    assert np.all(np.diff([o.alpha_for for o in outs]) >= -1e-12)


def test_end_lookahead_is_the_helix_end_and_reached_latches():
    h, _ = make(LEFT_HANDED, 1)
    g = LosGuidance(h, los_params(lookahead=GAMMA, reach_samples=1))
    out = drive_along(g, h, h.total_angle - 0.05)
    assert out.alpha_for == h.total_angle
    np.testing.assert_allclose(out.lookahead, h.end_point)
    assert out.reached and out.surge_speed == 0.0
    out = g.update(*h.point(1.0))                 # moving away does not clear the latch
    assert out.reached and out.surge_speed == 0.0
    g.reset()
    assert not g.update(*h.point(1.0)).reached


def test_deterministic():
    h, g1 = make(RIGHT_HANDED, 2)
    g2 = LosGuidance(h, los_params(lookahead=GAMMA))
    pts = np.random.default_rng(0).uniform(0.0, 4.0, size=(200, 3))
    assert [g1.update(*p) for p in pts] == [g2.update(*p) for p in pts]


@given(st.floats(0.0, 2 * math.pi, exclude_max=True), st.floats(-3.0, 40.0))
def test_unwrap_equals_algorithm2_loop(alpha_for, alpha_total):
    low = alpha_total - math.pi / 4
    out = unwrap_foresight(alpha_for, alpha_total)
    assert low - 1e-12 <= out < low + 2 * math.pi + 1e-12
    assert abs(math.remainder(out - alpha_for, 2 * math.pi)) < 1e-9
    if alpha_for < low + 2 * math.pi:
        a = alpha_for
        while a < low:                            # Algorithm 2, lines 6-8
            a += 2 * math.pi
        assert out == pytest.approx(a, abs=1e-9)


def test_behind_the_start_depth_is_the_start_depth():
    """The loop alone would put a point just behind S^H almost a turn ahead."""
    h, g = make(LEFT_HANDED, 2)
    out = g.update(*h.point(-0.3))                # foresight at progress -0.3 + beta < 0
    assert out.alpha_total == pytest.approx(-0.3)
    assert out.z_d == pytest.approx(h.start[2])


@pytest.mark.parametrize('kwargs, match', [({'lookahead': 0.0}, 'lookahead'),
                                           ({'goal_tolerance': -0.1}, 'goal_tolerance'),
                                           ({'surge_speed': -0.01}, 'surge_speed')],
                         ids=['lookahead', 'goal_tolerance', 'surge_speed'])
def test_params_validated(kwargs, match):
    with pytest.raises(ValueError, match=match):
        los_params(**kwargs)


def test_lookahead_must_fit_the_circle():
    h, _ = make(LEFT_HANDED, 1)
    with pytest.raises(ValueError, match='lookahead'):
        LosGuidance(h, los_params(lookahead=2.5))


def run_unicycle(hand, turns, dt=0.05, r_max=0.3, k_psi=1.0):
    """Perfect heading following with a limited turn rate; depth a rate-limited lag."""
    h, g = make(hand, turns)
    x, y, z = EXP1_START
    psi = EXP1_PSI
    t_max = float(h.arc_length(h.total_angle)) / 0.08 * 1.5 + 120.0
    log = []
    t = 0.0
    while t < t_max:
        out = g.update(x, y, z)
        log.append((t, psi % (2 * math.pi), out))
        if out.reached:
            break
        r = max(-r_max, min(r_max, k_psi * wrap_to_pi(out.psi_d - psi)))
        psi += r * dt
        x += out.surge_speed * math.cos(psi) * dt
        y += out.surge_speed * math.sin(psi) * dt
        z += max(-0.05, min(0.05, 1.0 * (out.z_d - z))) * dt
        t += dt
    return h, log


@pytest.mark.parametrize('turns', range(6), ids=[f'N{n}' for n in range(6)])
@HANDS
def test_unicycle_run_crosses_zero_heading_and_reaches_target(hand, turns):
    h, log = run_unicycle(hand, turns)
    t = np.array([e[0] for e in log])
    psi = np.array([e[1] for e in log])
    outs = [e[2] for e in log]
    psi_d = np.array([o.psi_d for o in outs])
    assert outs[-1].reached
    assert outs[-1].distance_to_target < 0.1
    # The heading crossed 2*pi -> 0 early in the run.
    early = t < 20.0
    assert psi[early].max() > 6.0 and psi[early].min() < 0.5
    err = np.abs([wrap_to_pi(a - b) for a, b in zip(psi_d, psi)])
    assert err[t > 10.0].max() < math.pi / 2
    # psi_d is an absolute angle in [0, 2*pi), continuous modulo 2*pi: no 2*pi jumps.  (The
    # largest step, ~0.14 rad, is where the virtual circle first touches the circle.)
    assert psi_d.min() >= 0.0 and psi_d.max() < 2 * math.pi
    assert max(abs(wrap_to_pi(b - a)) for a, b in zip(psi_d[:-1], psi_d[1:])) < 0.25
    # The vehicle landed on the path (started ~1.19 m off) and stayed on it.
    path_err = np.array([o.path_error for o in outs])
    assert path_err[0] > 1.0
    landed = t >= t[np.argmax(path_err < 0.1)]
    assert t[landed][0] < 20.0
    assert path_err[landed].max() < 0.1 and path_err[-1] < 0.05
    steady = t > t[landed][0] + 20.0
    assert not steady.any() or path_err[steady].max() < 0.05
    # Reached at the end of the helix, not on an earlier turn: < gamma_g of arc remains.
    assert (1.0 - outs[-1].progress) * h.total_angle * h.radius < 0.1


def test_earlier_turn_near_the_target_is_not_reached():
    """N = 3 climbs 2*pi*slope = 0.076 m < gamma_g per turn: one turn early is not the end."""
    h, g = make(LEFT_HANDED, 3)
    assert 2 * math.pi * h.slope < 0.1
    out = drive_along(g, h, h.total_angle - 2 * math.pi)
    assert out.distance_to_target < 0.1
    assert not out.reached and out.surge_speed == 0.08


def test_reached_needs_reach_samples_consecutive_poses():
    h, g = make(LEFT_HANDED, 1)          # default: 5 poses within gamma_g
    near = h.point(h.total_angle - 0.02)  # 0.022 m from the end, inside gamma_g
    far = h.point(h.total_angle - 0.5)
    drive_along(g, h, h.total_angle - 0.5)
    outs = [g.update(*near) for _ in range(4)]
    assert not any(o.reached for o in outs)
    assert not g.update(*far).reached      # leaving gamma_g restarts the count
    outs = [g.update(*near) for _ in range(5)]
    assert [o.reached for o in outs] == [False] * 4 + [True]


@HANDS
@pytest.mark.parametrize('radius, gamma, rho', [(1.1, 1.5, 0.2), (1.1, 2.1, 0.5),
                                                (0.5, 0.9, 0.1)])
def test_fallback_inside_a_virtual_circle_that_holds_the_circle(hand, radius, gamma, rho):
    """With gamma > R and rho < gamma - R, the far circle point is the closest (eqs. 8-9)."""
    h = generate_helix(EXP1_START, TARGET, AXIS, radius, 2, hand).helix
    g = LosGuidance(h, los_params(lookahead=gamma))
    phi = 0.7
    v = (AXIS[0] + rho * math.cos(phi), AXIS[1] + rho * math.sin(phi), 0.4)
    out = g.update(*v)
    assert out.fallback
    far = (AXIS[0] - radius * math.cos(phi), AXIS[1] - radius * math.sin(phi))
    np.testing.assert_allclose(out.lookahead[:2], far, atol=1e-12)
    # Gap to the virtual circle: gamma - R - rho (0.2 for R=1.1, gamma=1.5, rho=0.2),
    # against gamma - R + rho (0.6) for the near point.
    gap = abs(math.dist(out.lookahead[:2], v[:2]) - gamma)
    assert gap == pytest.approx(gamma - radius - rho, abs=1e-12)
    for k in range(360):                        # no circle point is closer
        a = math.radians(k)
        p = (AXIS[0] + radius * math.cos(a), AXIS[1] + radius * math.sin(a))
        assert abs(math.dist(p, v[:2]) - gamma) >= gap - 1e-12


def test_check_radius_is_the_shared_cross_check():
    los_params(lookahead=2.19).check_radius(1.1)
    with pytest.raises(ValueError, match=r'lookahead \(gamma\) = 2.5 m must be < 2\*R_h'):
        los_params(lookahead=2.5).check_radius(1.1)


@HANDS
def test_set_params_keeps_progress(hand):
    """A live parameter change acts from the current position; progress is not reset."""
    h, g = make(hand, 2)
    s = 0.6 * h.total_angle
    before = drive_along(g, h, s)
    assert before.progress > 0.5
    g.set_params(los_params(lookahead=0.35))
    after = g.update(*h.point(s + 0.01))
    assert after.alpha_total == pytest.approx(s + 0.01, abs=1e-9)
    assert after.progress == pytest.approx((s + 0.01) / h.total_angle, abs=1e-9)
    assert after.path_error == pytest.approx(0.0, abs=1e-9)
    # The new gamma is used: the foresight point is 0.35 m ahead.
    assert math.dist(after.lookahead[:2], h.point(s + 0.01)[:2]) == pytest.approx(0.35,
                                                                                  abs=1e-9)
    # A fresh guidance on the same helix (what the node did before) loses the progress.
    fresh = LosGuidance(h, los_params(lookahead=0.35)).update(*h.point(s + 0.01))
    assert fresh.alpha_total < s - 2.0


def test_set_params_rejects_a_lookahead_that_does_not_fit():
    h, g = make(LEFT_HANDED, 1)
    drive_along(g, h, 1.0)
    with pytest.raises(ValueError, match='lookahead'):
        g.set_params(los_params(lookahead=2.5))
    assert g.params.lookahead == GAMMA
