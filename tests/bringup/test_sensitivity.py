"""The sensitivity tables (robcutt_bringup.analysis.sensitivity): the cases, the verdicts, CLI.

The tables themselves are a command (doc/results/sensitivity.md); here the variants are
checked against the parameter files and the verdict on made-up runs.
"""
import math

import pytest

from robcutt_bringup.analysis import sensitivity as sens
from robcutt_bringup.scenario import load_scenario


def _variants():
    return {(g, label.split(':')[0]): (over, tuning) for g, label, over, tuning in
            sens.variants()}


def test_every_group_and_value_of_the_issue_is_there():
    groups = {}
    for group, label, _, _ in sens.variants():
        groups.setdefault(group, []).append(label)
    assert list(groups) == ['tracking noise', 'thrust lag', 'frequency rate limit', 'masses',
                            'damping', 'masses and damping']
    assert len(groups['thrust lag']) == len(sens.LAGS) == 6
    assert [lab.split(' ')[0] for lab in groups['frequency rate limit']] == [
        '2.5', '5', '10', '20']
    assert groups['masses'] == ['x0.7', 'x1.4']


def test_a_default_value_runs_without_an_override_and_the_others_reach_the_vehicle():
    v = _variants()
    default_lag = load_scenario('paper_n1').parameters['vehicle']['fins']['thrust_lag']
    assert v[('thrust lag', f'{default_lag:g} s (default)')] == ([], None)
    over, _ = v[('frequency rate limit', '10 Hz/s')]
    params = load_scenario('paper_n1', over).parameters
    assert params['vehicle']['fins']['freq_rate_max'] == 10.0
    assert params['fin_allocation']['freq_rate_max'] == 10.0     # the limiter follows
    over, tuning = v[('tracking noise', 'conservative')]
    assert over == [] and tuning == sens.CONSERVATIVE
    base = load_scenario('paper_n1').parameters['vehicle']
    over, _ = v[('masses and damping', 'x1.4')]
    scaled = load_scenario('paper_n1', over).parameters['vehicle']['plant']
    for key in sens.MASSES + sens.DAMPING:
        assert scaled[key] == pytest.approx(1.4 * base['plant'][key])
    over, _ = v[('tracking noise', 'calibrated x0.5')]
    half = load_scenario('paper_n1', over).parameters['vehicle']['tracking']
    assert half['sigma_psi'] == pytest.approx(0.5 * base['tracking']['sigma_psi'])
    assert half['latency'] == base['tracking']['latency']
    assert all(len(sens.cases(x)) == 6 for x in sens.variants())


def _runs(n1, n2, landed=True):
    return ([{'scenario': 'paper_n1', 'landed': landed, 'reached': True,
              'max_error_after_landing_m': e, 'landing_time_s': 27.0} for e in n1]
            + [{'scenario': 'paper_n2', 'landed': True, 'reached': True,
                'max_error_after_landing_m': e, 'landing_time_s': 21.0} for e in n2])


def test_the_verdict_names_the_values_that_miss_a_bound():
    rows = [('0.05 s', _runs([0.07, 0.08, 0.09], [0.06, 0.07, 0.08])),
            ('0.5 s', _runs([0.07, 0.137, 0.09], [0.06, 0.07, 0.17]))]
    text = sens.verdict('thrust lag', rows)
    assert 'depends on this value' in text and '0.5 s' in text and '0.05 s' not in text
    assert 'paper_n1 0.090-0.137 m' in text and 'paper_n2 0.080-0.170 m' in text
    assert 'Every value keeps' in sens.verdict('lag', rows[:1])
    table = sens.group_table(rows)
    assert '| 0.5 s | 0.070 / 0.137 / 0.090 | 27.0 / 27.0 / 27.0 |' in table
    assert table.rstrip().endswith('| **no** |')
    assert not sens.within(_runs([0.05], [0.05], landed=False))


def test_noise_label_gives_the_units():
    trk = {'sigma_xy': 0.007, 'sigma_z': 0.003, 'sigma_psi': math.radians(1.5),
           'latency': 0.075, 'velocity_filter_time_constant': 0.3}
    assert sens._noise_label(trk) == ('sigma_xy 7 mm, sigma_z 3 mm, sigma_psi 1.5 deg, '
                                      'latency 75 ms, velocity filter 0.3 s')


def test_cli_rejects_a_bad_flag(capsys):
    with pytest.raises(SystemExit) as exc:
        sens.main(['--jobs', '0'])
    assert exc.value.code == 2 and '--jobs' in capsys.readouterr().err
