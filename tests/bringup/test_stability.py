"""Linear stability of Table I on the calibrated plant (robcutt_bringup.analysis.stability).

The linear model is checked against the controller code itself (same efforts to 1e-9 on a
small, unsaturated transient), then the margins of the package defaults are asserted, and
the two findings behind the calibration and the erratum: Table I's printed b_z0 = 0.28 is
unstable on the calibrated plant, and the old 0.5 s thrust lag destabilises every channel.
"""
import dataclasses
import warnings

import numpy as np
import pytest

from robcutt_bringup.analysis import stability as st
from robcutt_bringup.scenario import load_scenario
from robcutt_common.spec import from_mapping
from robcutt_control.adrc import DepthADRC, SurgeADRC
from robcutt_control.pid.selection import ControllerParams

warnings.filterwarnings('ignore', category=Warning, module='scipy')


@pytest.fixture(scope='module')
def scenario():
    return load_scenario('paper_n1')


@pytest.fixture(scope='module')
def rows(scenario):
    return {(case, ch): m for case, ch, m in st.analyse(scenario)}


def _params(scenario, node):
    return from_mapping(ControllerParams, scenario.algorithm_parameters(node)).adrc_params()


def test_linear_model_reproduces_the_depth_controller_code(scenario):
    """The linear model's ESO/law and DepthADRC give the same efforts on the same plant.

    Discrete plant (lag, fractional latency) + ESO/law of the linear model against DepthADRC
    stepping on the same discrete plant.
    """
    plant = st.channel_plant('depth', scenario.parameters['vehicle'])
    params = _params(scenario, 'depth_controller')
    ctrl = st.channel_controller('depth', scenario.parameters['depth_controller'])
    A, B, C = st.discrete_plant(plant, params.period)
    Ac, Bc, Cc, Dc = st.discrete_controller(ctrl)
    x_abs = np.zeros(A.shape[0])
    x_abs[0], x_abs[1] = 0.3, 0.002                 # z 0.3 m, w 2 mm/s
    ref = float((C @ x_abs)[0])                          # TD at rest at the first measurement
    code = DepthADRC(params)
    x_rel = x_abs.copy()
    x_rel[0] -= ref
    s = np.zeros(Ac.shape[0])
    worst = 0.0
    for _ in range(200):
        u_code = code.update(ref, float((C @ x_abs)[0]))
        y_rel = float((C @ x_rel)[0])
        u_lin = float((Cc @ s)[0] + Dc[0, 0] * y_rel)
        s = Ac @ s + Bc[:, 0] * y_rel
        assert abs(u_code) < params.effort_max       # linear region
        worst = max(worst, abs(u_code - u_lin))
        x_abs = A @ x_abs + B[:, 0] * u_code
        x_rel = A @ x_rel + B[:, 0] * u_lin
    assert worst < 1e-9


def test_linear_model_reproduces_the_surge_controller_code(scenario):
    """Surge: the velocity pipeline (difference of the delayed position, low-pass) too."""
    plant = st.channel_plant('surge', scenario.parameters['vehicle'])
    params = _params(scenario, 'surge_controller')
    ctrl = st.channel_controller('surge', scenario.parameters['surge_controller'])
    A, B, C = st.discrete_plant(plant, params.period)
    Ac, Bc, Cc, Dc = st.discrete_controller(ctrl)
    code = SurgeADRC(params)
    x = np.zeros(A.shape[0])
    x[0] = 0.001                                     # u 1 mm/s, the rest at rest
    s = np.zeros(Ac.shape[0])
    worst = 0.0
    ref = 0.0
    first = True
    for _ in range(200):
        y = float((C @ x)[0])
        if first:                                    # ESO reset at y: the linear state
            s[0] = y                                 # starts with zeta1 = y as well
            first = False
        u_code = code.update(ref, y)
        u_lin = float((Cc @ s)[0] + Dc[0, 0] * y)
        s = Ac @ s + Bc[:, 0] * y
        assert abs(u_code) < params.effort_max
        worst = max(worst, abs(u_code - u_lin))
        x = A @ x + B[:, 0] * u_code
    assert worst < 1e-9


@pytest.mark.parametrize('channel, pm_min, gm_high_min, gm_low_max, delay_min', [
    ('surge', 15.0, 1.5, 0.05, 0.07),
    ('heading', 25.0, 2.0, 0.25, 0.12),
    ('depth', 20.0, 1.8, 0.3, 0.09)])
def test_defaults_are_stable_with_margins(rows, channel, pm_min, gm_high_min, gm_low_max,
                                          delay_min):
    """The defaults are stable, with these measured margins (stability).

    PM 16.7 / 27.7 / 23.7 deg, GM high 1.62 / 2.12 / 1.93, GM low 0.00 / 0.19 / 0.24, delay margin
    0.075 / 0.127 / 0.092 s.
    """
    case = 'defaults (erratum)' if channel == 'depth' else 'Table I as printed'
    m = rows[case, channel]
    assert m.stable and m.spectral_radius < 1.0
    assert m.phase_margin_deg >= pm_min
    assert m.gain_margin_high >= gm_high_min
    assert m.gain_margin_low <= gm_low_max
    assert m.delay_margin_s >= delay_min
    assert 0.9 <= m.gain_ratio <= 1.1               # the convention: b / b0 close to 1


def test_table_one_depth_b0_is_unstable_on_the_calibrated_plant(rows, scenario):
    m = rows['Table I as printed', 'depth']
    assert m.gain_ratio == pytest.approx(1.2 / 50.0 / 0.28, rel=1e-9)
    assert not m.stable and m.spectral_radius > 1.0
    assert m.phase_margin_deg < 0.0
    # the defaults' loop needs several times more gain than the printed b0 leaves it
    assert st.minimum_gain_ratio(scenario, 'depth') > 2.0 * m.gain_ratio


def test_table_one_depth_b0_is_at_best_marginal_on_a_plausible_plant(scenario):
    """The most favourable corner of the plausible ranges (every term at its best end)."""
    m, _ = st.best_plausible_depth(scenario, 0.28)
    assert m.spectral_radius > 0.99                  # at best a barely damped mode
    assert m.phase_margin_deg < 15.0


@pytest.mark.parametrize('channel', st.CHANNELS)
def test_the_old_half_second_thrust_lag_destabilises_every_channel(rows, channel):
    m = rows['defaults, thrust lag 0.5 s', channel]
    assert not m.stable
    assert m.phase_margin_deg < 0.0


def test_an_ideal_plant_has_the_textbook_margins():
    """No lag, no latency, b = b0.

    The surge loop's gain crossover is near k_p-ish and the phase margin is large; a pure delay of
    half the delay margin keeps it stable.
    """
    plant = st.ChannelPlant(25.0, 3.0, 0.0, 0.0, 0.0, 0.0)
    ctrl = st.ChannelController(2, 3.5, 0.02, 6.25, 0.0, 0.5, 0.05)
    m = st.margins(plant, ctrl)
    assert m.stable and m.phase_margin_deg > 45.0
    half = st.margins(dataclasses.replace(plant, latency=0.5 * m.delay_margin_s), ctrl)
    assert half.stable
    over = st.margins(dataclasses.replace(plant, latency=1.3 * m.delay_margin_s), ctrl)
    assert not over.stable


@pytest.mark.slow
def test_cli_prints_the_table_and_rejects_a_bad_flag(capsys):
    assert st.main(['--scenario', 'paper_n1']) == 0
    out = capsys.readouterr().out
    assert 'Table I as printed' in out and 'defaults (erratum)' in out
    with pytest.raises(SystemExit) as exc:
        st.main(['--bogus'])
    assert exc.value.code == 2
    assert st.main(['--scenario', 'no_such_scenario']) == 2
