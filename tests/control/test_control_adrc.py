"""Surge, heading and depth ADRC: parameters, step responses, wrap, saturation."""
import dataclasses
import math
from pathlib import Path

from control_plants import (assert_turns_the_short_way, rotating_reference_run,
                            run_first_order, run_second_order, settling_time,
                            unreachable_surge_run)
import numpy as np
import pytest
from robcutt_common.angles import wrap_to_pi
from robcutt_common.control_rate import CONTROL_PERIOD
from robcutt_common.spec import algorithm_parameters, is_required, ros_parameters
from robcutt_control.adrc import (AdrcParams, ControllerStateData, DepthADRC, HeadingADRC,
                                  SurgeADRC)
from robcutt_control.defaults import adrc_defaults, config_path
import yaml

# the package defaults: each channel's config/<channel>_controller.yaml (Table I)
SURGE_DEFAULTS, HEADING_DEFAULTS, DEPTH_DEFAULTS = (adrc_defaults(c)
                                                    for c in ('surge', 'heading', 'depth'))
TABLE_I = ('delta', 'h0', 'omega_o', 'b0', 'kp', 'kd')
GAINS = [0.5, 1.0, 2.0]   # true b / b0


# ---------------------------------------------------------------- parameters, config
def test_adrc_params_have_no_defaults_of_their_file():
    """Table I and the effort limits live in the config files only.

    A set without one is refused, by name.
    """
    given = [f.name for f in dataclasses.fields(AdrcParams) if is_required(f)]
    assert set(given) == {*TABLE_I, 'effort_min', 'effort_max'}
    row = {name: getattr(HEADING_DEFAULTS, name) for name in given}
    for name in given:
        partial = {k: v for k, v in row.items() if k != name}
        with pytest.raises(ValueError, match=f'AdrcParams.{name}: must be given'):
            AdrcParams(**partial)
    assert AdrcParams(**row).period == CONTROL_PERIOD      # the one default period


@pytest.mark.parametrize('channel', ['surge', 'heading', 'depth'])
def test_defaults_are_read_from_the_installed_config_file(channel):
    """adrc_defaults reads share/robcutt_control/config/<channel>_controller.yaml.

    The file (not a code default) decides every Table I value.
    """
    doc = yaml.safe_load(Path(config_path(f'{channel}_controller')).read_text())
    params = algorithm_parameters(ros_parameters(doc))
    defaults = adrc_defaults(channel)
    for name in TABLE_I:
        assert getattr(defaults, name) == params[name], name
    assert (defaults.effort_min, defaults.effort_max) == (params['effort_min'],
                                                          params['effort_max'])
    assert 'period' not in params and defaults.period == CONTROL_PERIOD


@pytest.mark.parametrize('kwargs, match', [
    ({'b0': 0.0}, 'b0'), ({'omega_o': -1.0}, 'omega_o'), ({'period': 0.0}, 'period'),
    ({'effort_min': 1.0, 'effort_max': -1.0}, 'must not exceed'),
    ({'omega_o': 50.0}, 'Euler'), ({'kp': float('nan')}, 'finite')])
def test_invalid_params_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        dataclasses.replace(HEADING_DEFAULTS, **kwargs)


def test_wrap_to_pi():
    assert wrap_to_pi(math.pi) == pytest.approx(math.pi)
    assert wrap_to_pi(-math.pi) == pytest.approx(math.pi)
    assert wrap_to_pi(0.1 - 6.2) == pytest.approx(0.1 - 6.2 + 2 * math.pi)
    assert wrap_to_pi(7 * math.pi + 0.3) == pytest.approx(-math.pi + 0.3)
    assert -math.pi < wrap_to_pi(-3 * math.pi) <= math.pi


def test_reset_and_state():
    c = HeadingADRC(HEADING_DEFAULTS)
    c.reset(0.4)
    s = c.state
    assert isinstance(s, ControllerStateData)
    assert (s.td_position, s.td_rate, s.zeta1, s.zeta2, s.zeta3) == (0.4, 0, 0.4, 0, 0)
    surge = SurgeADRC(SURGE_DEFAULTS)
    assert surge.update(0.08, 0.0) == 0.0       # auto-reset; the TD starts at u = 0
    for _ in range(40):                         # 2 s against a plant that does not move
        tau = surge.update(0.08, 0.0)
    st = surge.state
    assert st.zeta3 == 0.0 and st.applied_effort == tau and st.td_position > 0.0
    assert st.raw_effort > st.applied_effort == SURGE_DEFAULTS.effort_max   # saturated
    with pytest.raises(ValueError, match='finite'):
        surge.update(float('nan'), 0.0)


def test_deterministic():
    a = run_second_order(HeadingADRC(HEADING_DEFAULTS), 0.45, 1.0, 10.0)[1]
    b = run_second_order(HeadingADRC(HEADING_DEFAULTS), 0.45, 1.0, 10.0)[1]
    assert np.array_equal(a, b)


# ---------------------------------------------------------------- step responses
# Plants: surge u' = b tau - 0.12 u (d11/m11), heading psi'' = b tau - 0.32 r (d44/m44),
# depth z'' = b tau - 0.2 w (d33/m33), true b = k b0 / effort_max per N or N m (b0 is per
# normalised effort), default (Table I) parameters.
# Bounds (stated): surge overshoot <= 2 %, 2 %-settling <= 10 s (30 s at 0.5 b0, where
# holding 0.08 m/s needs 0.48 N of the 0.5 N limit); heading overshoot <= 10 %, settling to
# 0.02 rad <= 15 s; depth overshoot <= 2 %, settling to 6 mm <= 10 s.
@pytest.mark.parametrize('k', GAINS, ids=lambda k: f'b={k}b0')
def test_surge_step(k):
    t, u, tau = run_first_order(SurgeADRC(SURGE_DEFAULTS), k * SURGE_DEFAULTS.b0_per_effort,
                                0.08, 40.0)
    assert u.max() <= 0.08 * 1.02
    assert settling_time(t, u, 0.08, 0.02 * 0.08) <= (30.0 if k < 1 else 10.0)
    assert np.abs(tau).max() <= SURGE_DEFAULTS.effort_max


@pytest.mark.parametrize('k', GAINS, ids=lambda k: f'b={k}b0')
def test_heading_step(k):
    t, psi, tau = run_second_order(HeadingADRC(HEADING_DEFAULTS),
                                   k * HEADING_DEFAULTS.b0_per_effort, 1.0, 40.0)
    assert psi.max() <= 1.10
    assert settling_time(t, psi, 1.0, 0.02) <= 15.0
    assert np.abs(tau).max() <= HEADING_DEFAULTS.effort_max


@pytest.mark.parametrize('k', GAINS, ids=lambda k: f'b={k}b0')
def test_depth_step(k):
    t, z, tau = run_second_order(DepthADRC(DEPTH_DEFAULTS), k * DEPTH_DEFAULTS.b0_per_effort,
                                 0.3, 40.0, y0=0.0, d=0.2)
    # at 0.5 b0 the effort is saturated for most of the step (0.012 m/s^2 of authority):
    # the overshoot grows to 12 %, stated bound 15 %
    assert z.max() <= 0.3 * (1.15 if k < 1 else 1.02)
    assert settling_time(t, z, 0.3, 0.006) <= (20.0 if k < 1 else 10.0)


@pytest.mark.parametrize('k', GAINS, ids=lambda k: f'b={k}b0')
def test_heading_rejects_constant_disturbance(k):
    # 0.005 N m bias on m44 = 2.2 kg m^2: f = 0.0023 rad/s^2; zero steady error.
    t, psi, _ = run_second_order(HeadingADRC(HEADING_DEFAULTS),
                                 k * HEADING_DEFAULTS.b0_per_effort, 0.5, 60.0, f=0.005 / 2.2)
    assert abs(psi[-1] - 0.5) < 1e-3


# ---------------------------------------------------------------- heading wrap
@pytest.mark.parametrize('psi_d', [0.1, 0.1 + 2 * math.pi, 0.1 - 2 * math.pi])
def test_heading_turns_the_short_way_across_zero(psi_d):
    assert_turns_the_short_way(HeadingADRC(HEADING_DEFAULTS), psi_d, 30.0, overshoot=0.1)


def test_heading_tracks_a_reference_rotating_through_2pi():
    """psi_d(t) = 6.0 + 0.05 t (mod 2 pi) for 60 s: three crossings are not needed, one is."""
    t, psi, err = rotating_reference_run(HeadingADRC(HEADING_DEFAULTS))
    assert np.abs(err[t > 20]).max() < 0.05
    assert psi.max() - psi.min() < 0.05 * 60 + 0.1       # no extra revolution


def test_heading_many_revolutions_stay_bounded():
    c = HeadingADRC(HEADING_DEFAULTS)
    states = []
    ref = lambda t: math.fmod(0.2 * t, 2 * math.pi)   # noqa: E731, a full turn every 31 s
    run_second_order(c, 0.45, ref, 200.0, wrap=True, states=states)
    assert max(abs(s.zeta1) for s in states) < 3 * math.pi
    assert max(abs(s.td_position) for s in states) < 3 * math.pi


# ---------------------------------------------------------------- saturation, no windup
class _SaturationUnaware:
    """Baseline with windup.

    The controller believes its effort is unlimited (its ESO is fed the raw effort) while the
    actuator clips it.
    """

    def __init__(self, cls, params):
        self._limit = params.effort_max
        self._c = cls(dataclasses.replace(params, effort_min=-1e6, effort_max=1e6,
                                          b0=params.b0_per_effort * 1e6))

    def update(self, reference, measurement):
        return float(np.clip(self._c.update(reference, measurement), -self._limit,
                             self._limit))

    @property
    def state(self):
        return self._c.state


# Half the default effort limits, b0 per SI effort unit kept at 0.28 (b0 = 0.28 x limit):
# a plant with little authority for its step, where windup would show.
@pytest.mark.parametrize('cls, params, b, d, ref', [
    (HeadingADRC, dataclasses.replace(HEADING_DEFAULTS, effort_min=-0.3, effort_max=0.3,
                                      b0=0.28 * 0.3), 0.45, 0.32, 1.0),
    (DepthADRC, dataclasses.replace(DEPTH_DEFAULTS, effort_min=-0.6, effort_max=0.6,
                                    b0=0.28 * 0.6), 0.28, 0.2, 0.3)],
    ids=['heading', 'depth'])
def test_no_windup_after_10s_blocked(cls, params, b, d, ref):
    """Plant blocked for 10 s with the full step error, effort pinned at the limit.

    Fed the applied effort, the ESO's disturbance estimate settles at -b0 tau_max (what
    makes b0 tau + f = 0 for the blocked plant) and stays bounded; on release the
    response overshoots at most 5 % of the step more than the unblocked step response
    (windup-free expectation).  The saturation-unaware baseline overshoots > 100 %.
    """
    states = []
    t, y, tau = run_second_order(cls(params), b, ref, 40.0, d=d, blocked_until=10.0,
                                 states=states)
    blocked = t <= 10.0
    assert np.all(np.abs(tau[blocked][20:]) == params.effort_max)     # saturated
    z3 = np.array([s.zeta3 for s in states])
    assert z3[blocked][-1] == pytest.approx(-params.b0, rel=0.02)
    assert np.abs(z3).max() <= 1.5 * params.b0
    assert max(abs(s.zeta2) for s in states) <= 0.5
    _, y_free, _ = run_second_order(cls(params), b, ref, 30.0, d=d)
    assert y.max() - ref <= (y_free.max() - ref) + 0.05 * ref
    assert settling_time(t, y, ref, 0.02 * ref) <= 10.0 + 10.0
    _, y_wound, _ = run_second_order(_SaturationUnaware(cls, params), b, ref, 40.0, d=d,
                                     blocked_until=10.0)
    assert y_wound.max() - ref > 1.0 * ref


def test_surge_no_windup_against_unreachable_reference():
    """0.5 m/s (unreachable: 1 N holds 0.33 m/s) for 10 s, then back to 0.08 m/s."""
    t, u, states = unreachable_surge_run(SurgeADRC(SURGE_DEFAULTS), 40.0)
    after = t > 10
    # windup-free: speed falls back to 0.08 m/s once the reference does; at most the
    # undershoot of a fresh 0.08 m/s approach plus the 1 N braking limit
    assert settling_time(t, u, 0.08, 0.0016) <= 10 + 25
    assert u[after].min() >= 0.08 * 0.95
    assert max(abs(s.zeta2) for s in states) <= 0.04 * 1.0 + 0.12 * 0.34 + 0.02 * 1.0


@pytest.mark.parametrize('cls, defaults', [(SurgeADRC, SURGE_DEFAULTS),
                                           (DepthADRC, DEPTH_DEFAULTS)], ids=['surge', 'depth'])
def test_a_lost_sample_is_predicted_not_ignored(cls, defaults):
    """periods=2 equals an update whose ESO ran one period on the model alone."""
    a, b = cls(defaults), cls(defaults)
    for k in range(20):
        a.update(0.5, 0.01 * k)
        b.update(0.5, 0.01 * k)
    skipped = a.update(0.5, 0.25, periods=2)
    b._td.update(0.5)                     # what periods=2 must do first
    b._eso.predict(b._applied)
    once = b.update(0.5, 0.25)
    assert skipped == once
    assert a.state == b.state
    c = cls(defaults)                     # and it differs from pretending no time passed
    for k in range(20):
        c.update(0.5, 0.01 * k)
    c.update(0.5, 0.25)
    assert c.state.zeta1 != a.state.zeta1
