"""paper_n1 closed in-process with injected faults (issue 5).

Bounds asserted, measured first with e.g.
``simulate --scenario paper_n1 --seed S --json --set vehicle.faults.dropout_fraction=0.1``
(seeds 1, 2, 3; numbers in the comments):

The package defaults run Table I on the calibrated plant; its loops have delay margins of
0.075-0.127 s (``stability``) and efforts that switch between their limits.

* 10 % dropped poses: the vehicle lands, reaches the target and ends within gamma_g = 0.1 m
  of it, and its maximum path error after landing stays within the paper's 0.10 m
  (measured 0.086 / 0.082 / 0.081 m).
* 0.05 s extra latency (0.1 s in all, within the delay margins): the same (measured
  0.072 / 0.079 / 0.084 m). With 0.2 s, beyond every linear delay margin, the runs still land
  and reach the target, at 0.089 / 0.098 / 0.104 m.
* Frozen tracker: the fin command is safe within the 0.25 s stale timeout of the freeze and
  until it ends; the first fresh pose after it gives a tracking command again.
* Current step of 0.03 m/s across the helix at t = 60 s: the vehicle stays in the pool and
  still reaches the target; the error after landing grows to 0.242 / 0.248 / 0.232 m, bound
  0.3 m.
* A 0.3 m/s current into the wall: the run ends with 'left the work volume: ...' and the
  last fin command is the safe one.
"""
import numpy as np
import pytest

from robcutt_bringup import closed_loop
from robcutt_bringup.analysis.metrics import path_error_series
from robcutt_bringup.closed_loop import COL
from robcutt_bringup.scenario import load_scenario

# Whole closed-loop runs under faults: the slow tier.
pytestmark = pytest.mark.slow

SEEDS = (1, 2, 3)
GAMMA_G = 0.1            # [m] goal tolerance of paper_n1
PAPER_BOUND = 0.10       # [m] max path error after landing, the paper's pool figure (N = 1)
POOL = ((0.0, 0.0, 0.0), (5.0, 4.0, 1.1))
DROPOUTS = ('vehicle.faults.dropout_fraction=0.1',)
LATENCY = ('vehicle.faults.extra_latency=0.05',)
CURRENT = ('vehicle.faults.current_step_time=60.0', 'vehicle.faults.current_step=[0.0, 0.03]')
FREEZE = ('vehicle.faults.freeze_start=80.0', 'vehicle.faults.freeze_duration=3.0')
ALL_OFF = ('vehicle.faults.dropout_fraction=0.0', 'vehicle.faults.extra_latency=0.0',
           'vehicle.faults.noise_burst_probability=0.0', 'vehicle.faults.freeze_duration=0.0',
           'vehicle.faults.current_step=[0.0, 0.0]')


@pytest.fixture(scope='module')
def runs():
    cache = {}

    def get(overrides, seed=1, time_limit=None):
        key = (tuple(overrides), seed, time_limit)
        if key not in cache:
            cache[key] = closed_loop.run(load_scenario('paper_n1', list(overrides),
                                                       time_limit=time_limit), seed)
        return cache[key]
    return get


def _safe(r) -> np.ndarray:
    """Rows whose applied fin command is the safe one (zero frequency, neutral deflection)."""
    return ((r.column('fin_left_hz') == 0.0) & (r.column('fin_right_hz') == 0.0)
            & (r.column('deflection') == 0.0))


def _assert_lands_and_reaches(r, bound=PAPER_BOUND):
    m = r.metrics
    assert r.end_reason == 'target reached' and m['reached']
    assert m['landed'], f'never landed: initial error {m["initial_error_m"]:.3f} m'
    assert m['final_distance_m'] <= GAMMA_G
    assert m['max_error_after_landing_m'] <= bound


@pytest.mark.parametrize('seed', SEEDS, ids=[f'seed{s}' for s in SEEDS])
def test_ten_percent_dropped_poses_still_land_and_reach_the_target(runs, seed):
    r = runs(DROPOUTS, seed)
    _assert_lands_and_reaches(r)
    lost = np.isnan(r.column('x_meas')).mean()
    assert 0.08 < lost < 0.14                      # 10 % + the tracker's own ~1 %


@pytest.mark.parametrize('seed', SEEDS, ids=[f'seed{s}' for s in SEEDS])
def test_five_hundredths_of_a_second_extra_latency_still_lands_and_reaches_the_target(runs, seed):
    r = runs(LATENCY, seed)
    _assert_lands_and_reaches(r)


# Regression: before the controllers bridged lost samples (robcutt_control.channel), a
# dropped pose desynchronised the ESO from the effort applied for two periods; with 10 %
# dropouts the heading loop limit-cycled at ~0.4 m after 40 s (landing 187/335/104 s).
# Now (measured, Table I on the calibrated plant) the runs land at 27.1/27.0/29.2 s.
def test_ten_percent_dropped_poses_keep_the_nominal_tracking_after_landing(runs):
    for seed in SEEDS:
        r = runs(DROPOUTS, seed)
        landed = r.metrics['landing_time_s']
        assert landed < 100.0, f'seed {seed}'
        errors = path_error_series(r.helix_result.helix, r.log[:, COL['x']:COL['z'] + 1])
        assert errors[r.column('t') >= landed].max() <= PAPER_BOUND, f'seed {seed}'


@pytest.mark.parametrize('mode', ['hold', 'silent'])
def test_a_frozen_tracker_makes_the_fins_safe_within_the_stale_timeout_and_recovers(runs,
                                                                                    mode):
    r = runs(FREEZE + (f'vehicle.faults.freeze_output={mode}',))
    t, safe = r.column('t'), _safe(r)
    start, end, timeout = 80.0, 83.0, 0.25
    frozen = (t >= start - 1e-9) & (t < end - 1e-9)
    first_safe = t[safe & frozen][0]
    assert first_safe - start <= timeout + 1e-9            # within the stale timeout
    assert first_safe == pytest.approx(80.25)
    assert np.all(safe[(t >= first_safe - 1e-9) & (t < end - 1e-9)])   # safe till it ends
    assert not np.any(safe[(t > 60.0) & (t < start - 1e-9)])          # tracking before
    after = np.flatnonzero(t >= end - 1e-9)
    assert not safe[after[0]]                               # the first fresh pose recovers
    if mode == 'hold':                                      # the old pose re-delivered
        held = r.column('x_meas')[frozen]
        assert np.all(held == r.column('x_meas')[np.flatnonzero(frozen)[0] - 1])
    else:
        assert np.all(np.isnan(r.column('x_meas')[frozen]))
    assert r.end_reason == 'target reached'
    assert r.metrics['final_distance_m'] <= GAMMA_G


@pytest.mark.parametrize('seed', SEEDS, ids=[f'seed{s}' for s in SEEDS])
def test_a_current_step_across_the_helix_stays_in_the_pool_and_reaches_the_target(runs, seed):
    r = runs(CURRENT, seed)
    m = r.metrics
    assert r.end_reason == 'target reached'
    assert m['final_distance_m'] <= GAMMA_G
    assert m['landed'] and m['max_error_after_landing_m'] <= 0.3
    xyz = r.log[:, COL['x']:COL['z'] + 1]
    assert np.all(xyz >= POOL[0]) and np.all(xyz <= POOL[1])


def test_a_current_into_the_wall_ends_the_run_outside_the_work_volume(runs):
    r = runs(('vehicle.faults.current_step=[0.0, -0.3]',))
    assert r.end_reason.startswith('left the work volume: y = -0.1')
    assert '< min 0.000 m - margin 0.100 m' in r.end_reason
    assert r.summary()['outcome'] == r.end_reason
    assert not r.reached and r.sim_time_s < 10.0
    assert r.column('y')[-1] < -0.1
    assert _safe(r)[-1] and not _safe(r)[-2]               # the last command is the safe one


def test_runs_with_faults_off_are_bit_identical(runs):
    """Default, every fault explicitly off, and an idle injector: the same log, bit for bit.

    The idle injector is on but injects nothing (a freeze after the end of the run).
    """
    base = runs((), 1, 20.0)
    off = runs(ALL_OFF, 1, 20.0)
    idle = runs(('vehicle.faults.freeze_start=100.0', 'vehicle.faults.freeze_duration=1.0'),
                1, 20.0)
    assert len(base.log) == 401
    np.testing.assert_array_equal(base.log, off.log)
    np.testing.assert_array_equal(base.log, idle.log)
    assert base.end_reason == 'time limit' and base.summary()['outcome'] == 'time limit'
