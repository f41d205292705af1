"""The calibration procedure of robcutt_bringup.analysis.calibrate.

Its overrides, residuals, score and CLI. The full fit (160 runs) is a command, not a test; here its
pieces are checked on made-up run figures, and a loaded scenario shows that a candidate's overrides
reach the vehicle.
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
            'mean_u_after_landing': u if landed else None}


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
    runs = [{'yaw_at_limit': 0.9, 'deflection_at_limit_after_landing': 0.3},
            {'yaw_at_limit': 0.5, 'deflection_at_limit_after_landing': None},
            {'yaw_at_limit': 0.1, 'deflection_at_limit_after_landing': 0.05}]
    yaw, defl = cal.activity(runs)
    assert yaw == pytest.approx(0.5)
    assert defl == pytest.approx(0.3)
    assert cal.activity(runs[1:2]) == (pytest.approx(0.5), None)


def test_a_run_reports_its_yaw_saturation_and_deflection_at_the_limit():
    r = cal.run_metrics(('paper_n1', 1, ['vehicle.fins.freq_rate_max=20.0']
                         + cal.candidate_overrides({'noise': 'low'})))
    assert 0.0 <= r['yaw_at_limit'] <= 1.0
    assert 0.0 <= r['deflection_at_limit_after_landing'] <= 1.0
    assert r['landed'] and r['reached']


def test_approach_failures_group_the_runs_by_cell():
    def r(cell, seed, after, t):
        return {'cell': cell, 'seed': seed, 'landed': True, 'landing_time_s': t,
                'approach': {'within_m': 0.1, 'first_within_s': 20.0,
                             'max_error_after_first_within_m': after}}
    runs = [r((0, 'left'), s, 0.1, 27.0 + s) for s in (1, 2, 3)]
    runs += [r((1, 'right'), s, 0.1, t) for s, t in ((1, 25.0), (2, 40.0), (3, 26.0))]
    runs += [r((2, 'left'), s, 0.2 if s == 2 else 0.1, 27.0) for s in (1, 2, 3)]
    failing = cal.approach_failures(runs)
    assert [cell for cell, _ in failing] == [(1, 'right'), (2, 'left')]
    assert 'spread 15.00 s' in failing[0][1][0]
    assert '0.200 m after first within' in failing[1][1][0]
