"""PID baseline: parameters, pole placement, step responses, anti-windup, heading wrap."""
import dataclasses
import math
from pathlib import Path

from control_plants import (assert_turns_the_short_way, H, rotating_reference_run, run_first_order,
                            run_second_order, settling_time, unreachable_surge_run)
import numpy as np
import pytest
from robcutt_control.adrc import ControllerStateData
from robcutt_control.defaults import controller_defaults
from robcutt_control.pid import DepthPID, HeadingPID, PidGains, PidParams, pole_placement, SurgePID
import yaml

ROOT = Path(__file__).resolve().parents[2]
TUNING = ROOT / 'robcutt_bringup' / 'config' / 'simulated_vehicle_gains.yaml'
GAINS = [0.5, 1.0, 2.0]   # true b / design b

# The tuned set of simulated_vehicle_gains.yaml, as designed (its comment): design b,
# pole_placement arguments, effort limit of the channel.
DESIGN = {
    'surge_controller': (0.04, {'omega': 0.3, 'order': 1, 'integral_ratio': 1.0}, 0.6),
    'heading_controller': (0.45, {'omega': 0.5, 'order': 2, 'integral_ratio': 1.0,
                                  'derivative_filter': 0.15}, 0.35),
    'depth_controller': (0.02, {'omega': 0.2, 'order': 2, 'integral_ratio': 0.3,
                                'derivative_filter': 0.5}, 0.3),
}


def tuned(node: str) -> PidParams:
    b, kwargs, limit = DESIGN[node]
    return PidParams.from_gains(pole_placement(b, **kwargs), H, -limit, limit)


# ---------------------------------------------------------------- parameters, config
@pytest.mark.parametrize('channel', ['surge', 'heading', 'depth'])
def test_config_files_select_adrc_and_share_the_limits_with_pid(channel):
    params = controller_defaults(channel)
    assert params.algorithm == 'adrc'
    p = params.pid_params()
    assert (p.period, p.effort_min, p.effort_max) == (
        params.period, params.effort_min, params.effort_max)   # the ADRC's limits


@pytest.mark.parametrize('node', sorted(DESIGN))
def test_tuning_file_holds_the_documented_design(node):
    block = yaml.safe_load(TUNING.read_text())[node]
    design = pole_placement(DESIGN[node][0], **DESIGN[node][1])
    for f in dataclasses.fields(PidGains):
        expected = getattr(design, f.name)
        # the tuning file goes over the package file, which holds every gain
        package = controller_defaults(node.split('_')[0]).pid
        got = block['pid'].get(f.name, getattr(package, f.name))
        assert got == pytest.approx(expected, rel=5e-3, abs=1e-12), f.name   # 3-4 digits
    assert block['effort_max'] == DESIGN[node][2] == -block['effort_min']


@pytest.mark.parametrize('kwargs, match', [
    ({'tracking_time': 0.01}, 'tracking_time'), ({'kp': -1.0}, 'kp'),
    ({'effort_min': 1.0, 'effort_max': -1.0}, 'must not exceed'),
    ({'derivative_filter_order': 3}, 'derivative_filter_order'),
    ({'ki': float('inf')}, 'finite'), ({'period': 0.0}, 'period')])
def test_invalid_params_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        dataclasses.replace(tuned('heading_controller'), **kwargs)


def test_invalid_algorithm_raises():
    with pytest.raises(ValueError, match='algorithm'):
        dataclasses.replace(controller_defaults('heading'), algorithm='lqr')


@pytest.mark.parametrize('b, omega, d, order, rho', [
    (0.04, 0.3, 0.0, 1, 1.0), (0.04, 0.3, 0.12, 1, 0.3), (0.45, 0.5, 0.0, 2, 1.0),
    (0.45, 0.5, 0.32, 2, 0.3), (0.02, 0.2, 0.2, 2, 0.3)])
def test_pole_placement_puts_the_poles_where_asked(b, omega, d, order, rho):
    g = pole_placement(b, omega, d=d, order=order, integral_ratio=rho)
    if order == 1:     # s^2 + (d + b kp) s + b ki
        poles = np.roots([1.0, d + b * g.kp, b * g.ki])
        expected = [-omega, -rho * omega]
        assert g.tracking_time == pytest.approx(g.kp / g.ki)
    else:              # s^3 + (d + b kd) s^2 + b kp s + b ki
        poles = np.roots([1.0, d + b * g.kd, b * g.kp, b * g.ki])
        expected = [-omega, -omega, -rho * omega]
        assert g.tracking_time == pytest.approx(math.sqrt(g.kd / g.ki))
    np.testing.assert_allclose(np.sort(poles.real), np.sort(expected), atol=2e-3 * omega)
    np.testing.assert_allclose(poles.imag, 0.0, atol=5e-3 * omega)


def test_pole_placement_rejects_bad_input():
    with pytest.raises(ValueError, match='must be > 0'):
        pole_placement(0.0, 1.0)
    with pytest.raises(ValueError, match='order'):
        pole_placement(1.0, 1.0, order=3)
    with pytest.raises(ValueError, match='negative gain'):
        pole_placement(1.0, 0.1, d=1.0, order=1)


# ---------------------------------------------------------------- law, state
def test_state_holds_the_terms_and_saturation():
    c = HeadingPID(tuned('heading_controller'))
    c.reset(0.0)
    tau = c.update(1.0, 0.0)          # a step of 1 rad: P alone, no D kick (measurement)
    s = c.state
    assert isinstance(s, ControllerStateData)
    assert (s.zeta1, s.zeta2, s.zeta3) == (pytest.approx(c.params.kp), 0.0, 0.0)
    assert s.raw_effort == pytest.approx(s.zeta1 + s.zeta2 + s.zeta3)
    assert tau == s.applied_effort == c.params.effort_max < s.raw_effort
    assert s.td_position == s.reference == 1.0 and s.td_rate == 0.0
    c.update(1.0, 0.01)               # the measurement moves: D acts, against the motion
    assert c.state.zeta3 < 0.0 and c.state.td_rate > 0.0
    with pytest.raises(ValueError, match='finite'):
        c.update(float('nan'), 0.0)


def test_first_update_resets_and_runs_are_deterministic():
    a = run_second_order(HeadingPID(tuned('heading_controller')), 0.45, 1.0, 10.0)[1]
    b = run_second_order(HeadingPID(tuned('heading_controller')), 0.45, 1.0, 10.0)[1]
    assert np.array_equal(a, b)
    c = SurgePID(tuned('surge_controller'))
    assert not c.initialised
    c.update(0.08, 0.05)
    assert c.initialised and c.state.zeta3 == 0.0


@pytest.mark.parametrize('order', [1, 2])
def test_rate_filter_converges_to_the_slope(order):
    p = dataclasses.replace(tuned('depth_controller'), derivative_filter_order=order)
    c = DepthPID(p)
    c.reset(0.0)
    for k in range(1, 400):           # a ramp of 0.01 m/s, 20 s >> T_f = 0.5 s
        c.update(0.0, 0.01 * k * H)
    assert c.state.td_rate == pytest.approx(0.01, rel=1e-6)


# ---------------------------------------------------------------- step responses
# Plants (control_plants): surge u' = b tau - 0.12 u, heading psi'' = b tau - 0.32 r,
# depth z'' = b tau - 0.2 w, true b = k x design b, tuned set above, no actuator lag.
# The PID overshoots more than the ADRC (whose TD shapes the reference): a PID with an
# integral on a plant with an integrator overshoots a step; the gains were tuned for the
# slowly moving references of the helix, not for steps.
# Bounds (stated): surge overshoot <= 3 %, settling to 2 % <= 15 s (0.5 b: 0.6 N holds
# 0.08 m/s with little to spare), |tau| <= 0.6 N; heading overshoot <= 20 % (the integral
# of a PID on a type-1 plant), settling to 0.02 rad <= 25 s; depth (0.3 m, a large step:
# 0.3 N saturates for tens of seconds) overshoot <= 20 %, settling to 6 mm <= 100 s.
@pytest.mark.parametrize('k', GAINS, ids=lambda k: f'b={k}b')
def test_surge_step(k):
    t, u, tau = run_first_order(SurgePID(tuned('surge_controller')), k * 0.04, 0.08, 60.0)
    assert u.max() <= 0.08 * 1.03
    assert settling_time(t, u, 0.08, 0.02 * 0.08) <= 15.0
    assert np.abs(tau).max() <= 0.6


@pytest.mark.parametrize('k', GAINS, ids=lambda k: f'b={k}b')
def test_heading_step(k):
    t, psi, tau = run_second_order(HeadingPID(tuned('heading_controller')), k * 0.45, 1.0,
                                   60.0)
    assert psi.max() <= 1.20
    assert settling_time(t, psi, 1.0, 0.02) <= 25.0
    assert np.abs(tau).max() <= 0.35


@pytest.mark.parametrize('k', GAINS, ids=lambda k: f'b={k}b')
def test_depth_step(k):
    t, z, tau = run_second_order(DepthPID(tuned('depth_controller')), k * 0.02, 0.3, 150.0,
                                 d=0.2)
    assert z.max() <= 0.3 * 1.20
    assert settling_time(t, z, 0.3, 0.006) <= 100.0
    assert np.abs(tau).max() <= 0.3


def test_heading_rejects_constant_disturbance():
    # 0.005 N m bias on m44 = 2.2 kg m^2: the integral removes the steady error.
    t, psi, _ = run_second_order(HeadingPID(tuned('heading_controller')), 0.45, 0.5, 90.0,
                                 f=0.005 / 2.2)
    assert abs(psi[-1] - 0.5) < 1e-3


# ---------------------------------------------------------------- anti-windup
@pytest.mark.parametrize('cls, node, b, d, ref', [
    (HeadingPID, 'heading_controller', 0.45, 0.32, 1.0),
    (DepthPID, 'depth_controller', 0.02, 0.2, 0.3)], ids=['heading', 'depth'])
def test_no_windup_after_10s_blocked(cls, node, b, d, ref):
    """Plant blocked for 10 s with the full step error, effort pinned at the limit.

    Back-calculation keeps the integral term within twice the effort limit, and on
    release the response overshoots at most 5 % of the step more than the unblocked
    step response. The same PID without anti-windup (T_t = 1e9 s) winds up: its
    integral passes 10 s x ki x error, and it overshoots by more than 40 % of the step.
    """
    params = tuned(node)
    states = []
    t, y, tau = run_second_order(cls(params), b, ref, 100.0, d=d, blocked_until=10.0,
                                 states=states)
    blocked = t <= 10.0
    assert np.all(np.abs(tau[blocked][20:]) == params.effort_max)     # saturated
    assert max(abs(s.zeta2) for s in states) <= 2.0 * params.effort_max
    _, y_free, _ = run_second_order(cls(params), b, ref, 100.0, d=d)
    assert y.max() - ref <= (y_free.max() - ref) + 0.05 * ref
    assert settling_time(t, y, ref, 0.02 * ref) <= settling_time(t, y_free, ref,
                                                                 0.02 * ref) + 12.0
    wound_states = []
    _, y_wound, _ = run_second_order(cls(dataclasses.replace(params, tracking_time=1e9)), b,
                                     ref, 100.0, d=d, blocked_until=10.0,
                                     states=wound_states)
    assert wound_states[200].zeta2 > 0.9 * 10.0 * params.ki * ref
    assert y_wound.max() - ref > 0.4 * ref


def test_surge_no_windup_against_unreachable_reference():
    """0.5 m/s (unreachable: 0.6 N holds 0.2 m/s) for 10 s, then back to 0.08 m/s."""
    t, u, states = unreachable_surge_run(SurgePID(tuned('surge_controller')), 60.0)
    assert max(abs(s.zeta2) for s in states) <= 2.0 * 0.6
    assert settling_time(t, u, 0.08, 0.0016) <= 10 + 25
    assert u[t > 10].min() >= 0.08 * 0.9


# ---------------------------------------------------------------- heading wrap
@pytest.mark.parametrize('psi_d', [0.1, 0.1 + 2 * math.pi, 0.1 - 2 * math.pi])
def test_heading_turns_the_short_way_across_zero(psi_d):
    assert_turns_the_short_way(HeadingPID(tuned('heading_controller')), psi_d, 40.0,
                               overshoot=0.25)


def test_heading_tracks_a_reference_rotating_through_2pi():
    """psi_d(t) = 6.0 + 0.05 t (mod 2 pi) for 60 s; psi crosses 2 pi once."""
    t, psi, err = rotating_reference_run(HeadingPID(tuned('heading_controller')))
    assert np.abs(err[t > 20]).max() < 0.02       # a PID with integral tracks the ramp
    assert psi.max() - psi.min() < 0.05 * 60 + 0.1       # no extra revolution


def test_heading_many_revolutions_stay_bounded():
    c = HeadingPID(tuned('heading_controller'))
    states = []
    ref = lambda t: math.fmod(0.2 * t, 2 * math.pi)   # noqa: E731, a full turn every 31 s
    run_second_order(c, 0.45, ref, 200.0, wrap=True, states=states)
    assert max(abs(s.td_rate) for s in states) < 0.5          # no 2 pi spikes in the rate
    # On the ramp the integral holds what the D term (on the measurement, -kd r) and the
    # damping take: kd 0.2 + 0.32 0.2 / 0.45 = 0.81 N m. It stays there, turn after turn.
    integral = np.array([s.zeta2 for s in states])
    assert integral[-1] == pytest.approx(c.params.kd * 0.2 + 0.32 * 0.2 / 0.45, rel=0.02)
    assert np.abs(integral[len(integral) // 2:] - integral[-1]).max() < 0.02
