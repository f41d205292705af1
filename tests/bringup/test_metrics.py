"""Path-following metrics: the landing rule, the approach record and the fin activity."""
import math

import numpy as np
import pytest
from robcutt_bringup.analysis.metrics import (approach_summary, fin_activity, fin_limits_of,
                                              FIN_NAMES, landing_index)
from robcutt_sim.defaults import vehicle_section


T = np.arange(0.0, 30.0, 0.05)


def test_landing_needs_the_whole_dwell_window_inside_the_run():
    errors = np.full_like(T, 0.5)
    errors[T >= 22.4] = 0.01                  # below from 22.4 s to the end (30 s)
    assert T[landing_index(T, errors, 0.05, 5.0)] == pytest.approx(22.4)
    assert landing_index(T, errors, 0.05, 7.6) is None      # 7.55 s to the run's end
    # the same pass cut at 23 s: 0.6 s below, the run does not show a landing
    cut = T < 23.0
    assert landing_index(T[cut], errors[cut], 0.05, 5.0) is None
    # ... unless the run ended at the target: then nothing follows the short window
    assert T[landing_index(T[cut], errors[cut], 0.05, 5.0, ends_at_target=True)] == \
        pytest.approx(22.4)
    # a dip that comes back out does not count; the later full window does
    errors[(T >= 5.0) & (T < 8.0)] = 0.01
    assert T[landing_index(T, errors, 0.05, 5.0)] == pytest.approx(22.4)
    errors[(T >= 5.0) & (T < 10.0)] = 0.01
    assert T[landing_index(T, errors, 0.05, 4.9)] == pytest.approx(5.0)


def test_simulate_time_limit_cuts_the_dwell_window():
    """The run of the issue: paper_n1 with a 23 s limit has no complete 5 s window."""
    from robcutt_bringup.closed_loop import run
    from robcutt_bringup.scenario import load_scenario
    res = run(load_scenario('paper_n1', time_limit=23.0), seed=1)
    assert res.metrics['landed'] is False and res.metrics['landing_time_s'] is None
    assert res.log[-1, 0] <= 23.0 + 1e-9
    assert res.metrics['fin_activity']['after_landing'] is None
    assert set(res.metrics['fin_activity']['whole_run']) == set(FIN_NAMES)


def test_approach_record():
    errors = 1.0 - T / 10.0
    errors[T > 12.0] = 0.3 * np.sin(T[T > 12.0])     # comes back out after first within
    a = approach_summary(T, np.abs(errors), 0.1)
    assert a['first_within_s'] == pytest.approx(9.0, abs=0.06) and a['within_m'] == 0.1
    assert a['max_error_after_first_within_m'] == pytest.approx(0.3, abs=1e-3)
    none = approach_summary(T, np.full_like(T, 0.5), 0.1)
    assert none['first_within_s'] is None and none['max_error_after_first_within_m'] is None


def test_fin_activity_fraction_at_limit_and_total_variation():
    fp = vehicle_section('fins', amplitude_min=math.radians(20.0))
    limits = fin_limits_of(fp)
    assert limits['freq_left_hz'] == (-fp.freq_max, fp.freq_max)
    assert limits['deflection_rad'] == (-fp.deflection_max, fp.deflection_max)
    fins = np.zeros((len(T), 5))
    fins[:, 0] = np.where(T < 6.0, fp.freq_max, 1.0)           # 6 s of 30 at +limit
    fins[:, 1] = np.where(T < 3.0, -fp.freq_max, 0.5)          # 3 s at -limit
    fins[:, 2] = math.radians(25.0)
    fins[:, 3] = fp.phase_max                                  # always at a limit
    fins[:, 4] = 0.2 * np.sin(2 * math.pi * T / 10.0)          # never at the limit
    a = fin_activity(T, fins, limits)
    assert a['freq_left_hz']['at_limit_fraction'] == pytest.approx(6.0 / T[-1], abs=2e-3)
    assert a['freq_right_hz']['at_limit_fraction'] == pytest.approx(3.0 / T[-1], abs=2e-3)
    assert a['amplitude_rad']['at_limit_fraction'] == 0.0
    assert a['phase_rad']['at_limit_fraction'] == pytest.approx(1.0)
    assert a['deflection_rad']['at_limit_fraction'] == 0.0
    # total variation per second: one step of 1.5 Hz in 29.95 s; the sine: 0.8 rad per
    # 10 s period
    assert a['freq_left_hz']['tv_per_s'] == pytest.approx(1.5 / T[-1])
    assert a['deflection_rad']['tv_per_s'] == pytest.approx(0.08, rel=0.01)
    # from a start index on, and a fixed parameter (equal limits) has no fraction
    later = fin_activity(T, fins, limits, start=int(np.searchsorted(T, 10.0)))
    assert later['freq_left_hz']['at_limit_fraction'] == 0.0
    assert later['freq_left_hz']['tv_per_s'] == 0.0
    fixed = fin_activity(T, fins, fin_limits_of(vehicle_section('fins')))
    assert fixed['amplitude_rad']['at_limit_fraction'] is None
    assert set(fixed) == set(FIN_NAMES)
