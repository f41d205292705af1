"""The calibration procedure of robcutt_bringup.analysis.calibrate.

Its overrides, residuals, score, the hold-out ranking and the CLI.

The full fit (hundreds of runs) is a command, not a test; here its pieces are checked on
made-up run figures, and a loaded scenario shows that a candidate's overrides reach the
vehicle.
"""
import math

import pytest

from robcutt_bringup.analysis import calibrate as cal
from robcutt_bringup.scenario import load_scenario


def _run(name, seed, max_err, u, landed=True, reached=True, after=0.12, initial=1.187):
    return {'scenario': name, 'seed': seed, 'landed': landed, 'reached': reached,
            'landing_time_s': 40.0 if landed else None,
            'max_error_after_landing_m': max_err if landed else None,
            'max_error_after_first_within_m': after, 'initial_error_m': initial,
            'mean_u_after_landing_mps': u if landed else None}


def test_candidate_overrides_set_the_fins_the_tracking_and_the_allocation_follows():
    over = cal.candidate_overrides({'vehicle.fins.thrust_lag': 0.05,
                                    'vehicle.fins.freq_rate_max': 2.5,
                                    'vehicle.fins.deflection_rate_max': math.radians(120.0),
                                    'noise': 'mid'})
    sc = load_scenario('paper_n1', over)
    v, a = sc.parameters['vehicle'], sc.parameters['fin_allocation']
    assert v['fins']['thrust_lag'] == 0.05
    assert v['fins']['freq_rate_max'] == a['freq_rate_max'] == 2.5
    assert v['fins']['deflection_rate_max'] == a['deflection_rate_max'] == math.radians(120)
    assert (v['tracking']['sigma_xy'], v['tracking']['sigma_z']) == (0.002, 0.002)
    assert v['tracking']['sigma_psi'] == pytest.approx(math.radians(0.5))
    assert v['tracking']['velocity_filter_time_constant'] == 0.1


def test_the_conservative_noise_level_is_the_tuning_file():
    from robcutt_bringup.scenario import load_scenario
    over = cal.candidate_overrides({'noise': 'conservative'})
    via_set = load_scenario('paper_n1', over).parameters['vehicle']['tracking']
    via_file = load_scenario('paper_n1', tuning=cal.CONSERVATIVE).parameters['vehicle'][
        'tracking']
    for key in cal.TRACKING_KEYS:
        assert via_set[key] == via_file[key]
    assert (via_file['sigma_xy'], via_file['latency']) == (0.007, 0.075)
    assert len(cal.candidates()) == 2 * 4 * 2 * 3


def test_residuals_are_relative_to_the_paper_and_the_bounds_are_hard():
    runs = [_run('paper_n1', 1, 0.08, 0.084), _run('paper_n1', 2, 0.09, 0.076),
            _run('paper_n2', 1, 0.12, 0.066), _run('paper_n2', 2, 0.08, 0.066)]
    res, miss, rough, score = cal.residuals(runs)
    assert res['paper_n1.max_error'] == pytest.approx((0.09 - 0.10) / 0.10)   # worst seed
    assert res['paper_n1.mean_u'] == pytest.approx(0.0)
    assert res['paper_n2.max_error'] == pytest.approx((0.12 - 0.16) / 0.16)
    assert res['paper_n2.mean_u'] == pytest.approx(0.1)
    assert res['paper_n1.initial_error'] == pytest.approx((1.187 - 1.2) / 1.2)
    assert 'paper_n2.initial_error' not in res
    only_2, miss_2, _, score_2 = cal.residuals(runs, ('paper_n2',))   # a fit on experiment 2
    assert set(only_2) == {'paper_n2.max_error', 'paper_n2.mean_u'} and miss_2 == 0
    assert score_2 == pytest.approx(only_2['paper_n2.max_error'] ** 2 + 0.1 ** 2)
    assert (miss, rough) == (0, 0)
    assert score == pytest.approx(sum(v * v for v in res.values()))
    # one run over the paper's bound, one that never lands, one rough landing
    worse = runs[:3] + [_run('paper_n2', 2, 0.0, 0.0, landed=False)]
    worse[0] = _run('paper_n1', 1, 0.11, 0.08, after=0.3)
    res2, miss2, rough2, score2 = cal.residuals(worse)
    assert (miss2, rough2) == (2, 1)
    assert score2 > 2 * cal.PENALTY


@pytest.mark.parametrize('argv, needle', [(['--workers', '0'], '--workers'),
                                          (['--seeds', 'one'], '--seeds'),
                                          (['--json', '/nonexistent/dir/c.json'], '--json')])
def test_cli_rejects_bad_arguments(argv, needle, capsys):
    try:
        code = cal.main(argv)
    except SystemExit as exc:       # argparse's usage error
        code = exc.code
    assert code == 2
    assert needle in capsys.readouterr().err


def test_activity_is_the_mean_yaw_saturation_and_the_worst_deflection_share():
    runs = [{'yaw_moment_Nm_saturated': 0.9, 'deflection_rad_at_limit_after_landing': 0.3},
            {'yaw_moment_Nm_saturated': 0.5, 'deflection_rad_at_limit_after_landing': None},
            {'yaw_moment_Nm_saturated': 0.1, 'deflection_rad_at_limit_after_landing': 0.05}]
    yaw, defl = cal.activity(runs)
    assert yaw == pytest.approx(0.5)
    assert defl == pytest.approx(0.3)
    assert cal.activity(runs[1:2]) == (pytest.approx(0.5), None)


def test_a_run_reports_its_mean_speed_yaw_saturation_and_deflection_at_the_limit():
    from robcutt_bringup.bench.runner import run_case
    r = run_case('paper_n1', 1, ['vehicle.fins.freq_rate_max=20.0']
                 + cal.candidate_overrides({'noise': 'low'}))
    assert 0.0 <= r['yaw_moment_Nm_saturated'] <= 1.0
    assert 0.0 <= r['deflection_rad_at_limit_after_landing'] <= 1.0
    assert r['landed'] and r['reached']
    assert 0.05 < r['mean_u_after_landing_mps'] < 0.1
    assert 0.0 < r['max_abs_deflection_rad'] <= math.radians(30.0) + 1e-12


class _Exp(cal.Experiment):
    """An Experiment on made-up runs whose approach grid fails for chosen candidates."""

    def __init__(self, errors, failing, no_approach=False):
        args = type('A', (), {'no_approach': no_approach, 'seeds': [1]})()
        self.args, self.cands, self.approach, self.asked = args, [{}] * len(errors), {}, []
        self.runs = [[_run('paper_n1', 1, e1, 0.08), _run('paper_n2', 1, e2, 0.06)]
                     for e1, e2 in errors]
        self._failing = failing

    def approach_of(self, i):
        self.asked.append(i)
        self.approach[i] = [((0, 'left'), ['x'])] if i in self._failing else []
        return self.approach[i]


def test_each_fit_scores_its_own_experiment_and_checks_the_approach_lazily():
    errors = [(0.08, 0.05), (0.095, 0.16), (0.05, 0.12)]      # [m] (paper_n1, paper_n2)
    exp = _Exp(errors, failing=set())
    assert exp.rank('paper_n2') == [1, 2, 0] and exp.asked == [1]   # 0.16 m: the paper's
    # experiment 1: candidate 1 (0.095 m) fits best but fails the approach grid
    exp = _Exp(errors, failing={1})
    assert exp.rank('paper_n1') == [0, 2, 1] and exp.asked == [1, 0]
    assert exp.score(1, 'paper_n1') > cal.APPROACH_PENALTY
    assert _Exp(errors, {1}, no_approach=True).rank('paper_n1') == [1, 0, 2]


def test_fin_values_that_miss_a_bound_on_the_conservative_noise_are_penalised():
    cands = cal.candidates()
    exp = _Exp([(0.05, 0.05)] * len(cands), failing=set())
    exp.cands = cands
    low = cands.index({**cands[0], 'noise': 'low'})
    cons = cands.index({**cands[0], 'noise': 'conservative'})
    exp.runs[cons] = [_run('paper_n1', 1, 0.11, 0.08), _run('paper_n2', 1, 0.05, 0.06)]
    assert exp.robust_misses(low, 'paper_n1') == 1 and exp.robust_misses(low, 'paper_n2') == 0
    assert exp.robust_misses(cons, 'paper_n1') == 0          # its own miss counts already
    assert exp.score(low, 'paper_n1') >= cal.ROBUST_PENALTY


def test_approach_failures_group_the_runs_by_cell():
    """run_case results of the approach grid, read through approach_grid.metrics_of."""
    from robcutt_bringup.analysis import approach_grid

    def r(cell, seed, after, t):
        result = {'landed': True, 'landing_time_s': t, 'approach_within_m': 0.1,
                  'first_within_s': 20.0, 'max_error_after_first_within_m': after}
        return {'cell': cell, 'seed': seed, **approach_grid.metrics_of(result)}
    runs = [r((0, 'left'), s, 0.1, 27.0 + s) for s in (1, 2, 3)]
    runs += [r((1, 'right'), s, 0.1, t) for s, t in ((1, 25.0), (2, 40.0), (3, 26.0))]
    runs += [r((2, 'left'), s, 0.2 if s == 2 else 0.1, 27.0) for s in (1, 2, 3)]
    failing = cal.approach_failures(runs)
    assert [cell for cell, _ in failing] == [(1, 'right'), (2, 'left')]
    assert 'spread 15.00 s' in failing[0][1][0]
    assert '0.200 m after first within' in failing[1][1][0]


def test_an_approach_case_is_the_grid_cell_of_paper_n1():
    from robcutt_bringup.analysis import approach_grid
    scenario, seed, overrides, limit = approach_grid.case(3, 'right', 2, ['a.b=1'])
    assert (scenario, seed, limit) == ('paper_n1', 2, approach_grid.TIME_LIMIT)
    assert overrides[:2] == ('path_generator.turns=3', 'path_generator.handedness=right')
    assert overrides[-1] == 'a.b=1'
