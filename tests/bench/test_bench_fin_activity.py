"""bench_fin_activity: its factors, and the finding its README table rests on."""
import argparse
import math

import pytest

from robcutt_bringup.bench import fin_activity
from robcutt_bringup.bench.runner import run_case
from robcutt_bringup.scenario import load_scenario


def test_the_factors_change_only_the_noise_and_the_rate_limits():
    base = load_scenario('paper_n1').parameters
    over = fin_activity.noise_overrides('paper_n1', 0.25) + fin_activity.rate_overrides(20.0)
    p = load_scenario('paper_n1', over).parameters
    for key in fin_activity.NOISE_KEYS:
        assert p['vehicle']['tracking'][key] == pytest.approx(
            0.25 * base['vehicle']['tracking'][key])
    assert p['vehicle']['tracking']['latency'] == base['vehicle']['tracking']['latency']
    assert p['vehicle']['fins']['freq_rate_max'] == 20.0
    assert p['fin_allocation']['freq_rate_max'] == 20.0       # derived from the fins'
    for node in ('surge_controller', 'heading_controller', 'depth_controller'):
        assert p[node] == base[node]                    # Table I is untouched
    zero = load_scenario('paper_n1', fin_activity.noise_overrides('paper_n1', 0.0)).parameters
    assert all(zero['vehicle']['tracking'][k] == 0.0 for k in fin_activity.NOISE_KEYS)


def test_the_plan_has_every_factor_pair_and_the_tuned_set():
    args = argparse.Namespace(scenarios=['paper_n1'], freq_rates=[2.5, 20.0],
                              noise_scales=[1.0, 0.0], seeds=[1, 2])
    keys, cases = fin_activity.plan(args)
    assert len(cases) == (2 * 2 + 1) * 2
    assert sorted(set(keys)) == sorted({('paper_n1', 'Table I', s, r)
                                        for s in ('1', '0') for r in ('2.5', '20')}
                                       | {('paper_n1', 'tuned set', '1', 'default')})
    tuned = [c for k, c in zip(keys, cases) if k[1] == 'tuned set']
    assert all(c[4] == fin_activity.TUNED and c[2] == () for c in tuned)


@pytest.mark.slow
def test_table_i_keeps_the_deflection_at_its_limits_unless_noise_and_rate_limit_both_go():
    # paper_n1 seed 1, Table I: with the calibrated noise and a 2.5 Hz/s frequency rate
    # limit the deflection sits at +-30 deg for more than half the time after landing;
    # either factor alone keeps it there a fifth of the time or more (on the plant fitted
    # to experiment 1: 0.57, noise off 0.22, 20 Hz/s 0.24); without both it is calm (0.02).
    def deflection(scale, rate):
        r = run_case('paper_n1', 1, fin_activity.noise_overrides('paper_n1', scale)
                     + fin_activity.rate_overrides(rate))
        assert r['landed'] and r['reached']
        return r['deflection_rad_at_limit_after_landing'], r['yaw_moment_Nm_saturated']

    defaults, noise_only_off, rate_only_up, both = (
        deflection(1.0, 2.5), deflection(0.0, 2.5), deflection(1.0, 20.0),
        deflection(0.0, 20.0))
    assert defaults[0] > 0.25 and defaults[1] > 0.8
    assert noise_only_off[0] > 0.15 and noise_only_off[1] > 0.5
    assert rate_only_up[0] > 0.2
    assert both[0] < 0.10 and both[1] < 0.05
    assert not math.isnan(both[0])
