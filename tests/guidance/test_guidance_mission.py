"""The FollowHelix mission's pure pieces.

Goal fields, the landing as it happens, the result's statistics (the same landing rule as the run
metrics).
"""
import math

import numpy as np
import pytest
from robcutt_bringup.analysis.metrics import summarize
from robcutt_guidance.defaults import path_generator_defaults
from robcutt_guidance.mission import (CANCELED, check_surge_speed, goal_parameters, landing_index,
                                      landing_stats, LandingRule, MissionRecord, REACHED)


def test_goal_fields_left_at_zero_or_empty_keep_the_parameters():
    base = path_generator_defaults()
    p = goal_parameters(base, (1.0, 2.0, 0.5))
    assert p.target == (1.0, 2.0, 0.5)
    assert (p.axis, p.radius, p.turns, p.handedness) == (base.axis, base.radius, base.turns,
                                                         base.handedness)
    p = goal_parameters(base, (1.0, 2.0, 0.5), axis=(0.5, 0.5), radius=0.7, turns=(0,),
                        handedness='right')
    assert (p.axis, p.radius, p.turns, p.handedness) == ((0.5, 0.5), 0.7, 0, 'right')


@pytest.mark.parametrize('kwargs, word', [
    ({'target': (1.0, math.nan, 0.0)}, 'target'),
    ({'target': (1.0, 2.0)}, 'target'),
    ({'target': (1.0, 2.0, 0.5), 'axis': (1.0,)}, 'axis'),
    ({'target': (1.0, 2.0, 0.5), 'radius': -0.5}, 'radius'),
    ({'target': (1.0, 2.0, 0.5), 'turns': (1, 2)}, 'turns'),
    ({'target': (1.0, 2.0, 0.5), 'handedness': 'up'}, 'handedness'),
])
def test_a_malformed_goal_is_refused_naming_the_field(kwargs, word):
    with pytest.raises(ValueError, match=word):
        goal_parameters(path_generator_defaults(), **kwargs)


def test_surge_speed_zero_means_the_parameter_and_negative_is_refused():
    assert check_surge_speed(0.0) == 0.0
    assert check_surge_speed(0.12) == 0.12
    for bad in (-0.1, math.inf, math.nan):
        with pytest.raises(ValueError, match='surge_speed'):
            check_surge_speed(bad)


def _series(seed: int, n: int = 400):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 0.05
    # an error that falls below 0.05 m with bursts back above it
    errors = 0.3 * np.exp(-t / 3.0) + 0.02 + 0.04 * (rng.random(n) < 0.03) \
        + 0.005 * rng.standard_normal(n)
    return t, errors


@pytest.mark.parametrize('seed', range(8))
def test_the_live_landed_flag_agrees_with_the_landing_index(seed):
    t, errors = _series(seed)
    rule = LandingRule(landing_threshold=0.05, landing_dwell=2.0)
    record = MissionRecord(rule)
    flags = [record.add(ti, ei, False) for ti, ei in zip(t, errors)]
    below = errors < 0.05
    # brute force: a run below the threshold that ends at sample j and lasted the dwell
    window_at = [any(below[i:j + 1].all() and t[j] - t[i] >= 2.0
                     for i in range(max(0, j - 60), j + 1)) for j in range(len(t))]
    assert flags == list(np.logical_or.accumulate(window_at))
    first = flags.index(True)
    i = landing_index(t, errors, 0.05, 2.0)
    assert t[first] - t[i] == pytest.approx(2.0, abs=0.051)   # the same window


def test_the_result_uses_the_run_metrics_landing_rule_on_the_same_errors():
    t, errors = _series(3)
    rule = LandingRule(landing_threshold=0.05, landing_dwell=2.0)
    record = MissionRecord(rule)
    for ti, ei in zip(t + 10.0, errors):          # the mission's clock starts at 10 s
        record.add(ti, ei, False)
    record.add(t[-1] + 10.05, 0.01, True)
    result = record.result(REACHED, 'done')
    i, max_after, rms_after = landing_stats(np.append(t, t[-1] + 0.05),
                                            np.append(errors, 0.01), 0.05, 2.0,
                                            ends_at_target=True)
    assert result.reached and result.landed and result.reason == REACHED
    assert result.landing_time == pytest.approx(t[i], abs=1e-9)
    assert result.max_error_after_landing == max_after
    assert result.rms_error_after_landing == pytest.approx(rms_after, rel=1e-12)
    assert result.max_error_after_landing == pytest.approx(
        max(errors[i:].max(), 0.01), abs=1e-12)
    assert result.duration == pytest.approx(t[-1] + 0.05, abs=1e-9)


def test_the_run_metrics_and_the_mission_give_one_landing():
    """metrics.summarize takes its landing from the same landing_stats."""
    from robcutt_guidance.helix import generate_helix
    helix = generate_helix((0.5, 0.6, 0.35), (2.3, 0.9, 0.6), (2.3, 2.0), 1.1, 1,
                           'left').helix
    xyz = np.asarray(helix.sample(max_spacing=0.02))[:300]
    xyz = xyz + np.array([0.0, 0.0, 0.03])         # 3 cm below the helix everywhere
    t = np.arange(len(xyz)) * 0.05
    m = summarize(helix, t, xyz, np.zeros((len(t), 3)), np.zeros((len(t), 5)), False,
                  0.05, 2.0)
    assert m['landed'] and m['landing_time_s'] == 0.0
    assert m['max_error_after_landing_m'] == pytest.approx(0.03, abs=2e-3)


def test_ignored_samples_and_a_mission_that_never_lands():
    record = MissionRecord(LandingRule())
    assert not record.add(1.0, 0.2, False)
    assert not record.add(1.0, 0.01, False)         # not later: ignored
    assert not record.add(1.05, math.nan, False)    # non-finite: ignored
    assert len(record) == 1
    result = record.result(CANCELED, 'by the client')
    assert not result.landed and math.isnan(result.landing_time)
    assert math.isnan(result.max_error_after_landing) and not result.reached
    with pytest.raises(ValueError, match='reason'):
        record.result('bored')
