"""The paper's two pool experiments, closed in-process with noise and disturbances.

The package defaults run: Table I (depth b0: the erratum, doc/errata.md)
on the calibrated plant, no tuning file. Bounds: the paper's pool figures (Sec. VI) are
0.10 m (N = 1) and 0.16 m (N = 2) of maximum path-following error after landing; the
vehicle must also end within gamma_g of the target. Seeds 1-3 of each, because one lucky
seed proves little.
"""
import json
import subprocess

import numpy as np
import pytest

from robcutt_bringup import closed_loop
from robcutt_bringup.run.trajectory import HEADER, read_csv
from robcutt_bringup.scenario import load_scenario
from robcutt_common.spec import from_mapping
from robcutt_control.defaults import controller_defaults
from robcutt_control.pid.selection import ControllerParams

# Whole closed-loop runs of both paper scenarios: the slow tier.
pytestmark = pytest.mark.slow

CASES = [pytest.param(name, bound, seed, id=f'{name}-seed{seed}')
         for name, bound in (('paper_n1', 0.10), ('paper_n2', 0.16)) for seed in (1, 2, 3)]


@pytest.fixture(scope='module')
def runs():
    cache = {}

    def get(name, seed):
        if (name, seed) not in cache:
            cache[name, seed] = closed_loop.run(load_scenario(name), seed)
        return cache[name, seed]
    return get


def test_the_scenarios_run_table_one_without_a_tuning_file():
    """The paper scenarios override no controller parameter.

    They run the package's config files (Table I). The allocation's scales:
    tests/bringup/test_derived_parameters.
    """
    for name in ('paper_n1', 'paper_n2'):
        scenario = load_scenario(name)
        for channel in ('surge', 'heading', 'depth'):
            built = from_mapping(ControllerParams,
                                 scenario.algorithm_parameters(f'{channel}_controller'))
            assert built == controller_defaults(channel), (name, channel)


@pytest.mark.parametrize('name, bound, seed', CASES)
def test_lands_follows_within_the_paper_bound_and_reaches_the_target(runs, name, bound, seed):
    r = runs(name, seed)
    m = r.metrics
    gamma_g = load_scenario(name).parameters['guidance']['goal_tolerance']
    assert m['landed'], f'never landed: initial error {m["initial_error_m"]:.3f} m'
    assert m['reached']
    assert m['final_distance_m'] <= gamma_g
    assert m['max_error_after_landing_m'] <= bound
    assert m['rms_error_after_landing_m'] <= 0.5 * bound
    assert m['landing_time_s'] < 120.0


@pytest.mark.parametrize('name, bound, seed', CASES)
def test_never_exceeds_0_15_m_after_first_coming_within_0_1_m(runs, name, bound, seed):
    e = runs(name, seed).column('guidance_error')
    first = int(np.argmax(e < 0.1))
    assert e[first] < 0.1
    assert np.nanmax(e[first:]) <= 0.15


def test_the_fin_command_never_steps_beyond_the_fins_rate_limits(runs):
    """The allocation's demand can step by Hz a period.

    The command is limited to the fin driver's rates (robcutt_control.allocation.rate_limit).
    """
    r = runs('paper_n1', 2)
    fins = load_scenario('paper_n1').parameters['vehicle']['fins']
    h = 0.05
    fresh = ~np.isnan(r.column('x_meas'))
    one_period = fresh[1:] & fresh[:-1]        # a command in both rows, 0.05 s apart
    assert one_period.mean() > 0.95
    for name, limit in (('fin_left_hz', fins['freq_rate_max'] * h),
                        ('fin_right_hz', fins['freq_rate_max'] * h),
                        ('deflection', fins['deflection_rate_max'] * h)):
        steps = np.abs(np.diff(r.column(name)))[one_period]
        assert steps.max() <= limit + 1e-12, name
        assert steps.max() > 0.9 * limit, name          # the limit is reached, not idle


def test_the_helix_is_the_paper_s(runs):
    h = runs('paper_n2', 2).helix_result.helix
    np.testing.assert_allclose(h.axis, (2.3, 2.0))
    np.testing.assert_allclose(h.total_angle, 13.613, atol=1e-3)     # eq. 22
    np.testing.assert_allclose(h.slope, 0.034, atol=5e-4)
    assert runs('paper_n1', 1).helix_result.helix.turns == 1


def test_a_run_is_deterministic_for_a_seed(runs):
    a = runs('paper_n1', 1)
    b = closed_loop.run(load_scenario('paper_n1'), 1)
    np.testing.assert_array_equal(a.log, b.log)
    c = closed_loop.run(load_scenario('paper_n1', time_limit=20.0), 7)
    assert not np.allclose(a.log[:len(c.log), 1:4], c.log[:, 1:4])


def test_disturbances_and_noise_are_in_the_loop(runs):
    """The bound above is met with the noise on: the measured pose differs from truth."""
    r = runs('paper_n1', 1)
    dx = r.column('x_meas') - r.column('x')
    dropped = np.isnan(dx)
    assert 0.001 < dropped.mean() < 0.05          # ~1% dropouts
    sigma = load_scenario('paper_n1').parameters['vehicle']['tracking']['sigma_xy']
    assert sigma < np.nanstd(dx) < sigma + 0.01   # the noise plus the latency


def test_simulate_cli_json_and_trajectory(tmp_path):
    csv = tmp_path / 'traj.csv'
    out = subprocess.run(['simulate', '--scenario', 'paper_n1', '--time-limit', '20',
                          '--json', '--trajectory', str(csv)],
                         capture_output=True, text=True, timeout=120,
                         executable=_simulate())
    assert out.returncode == 3, out.stderr       # time limit without the target, as bringup
    summary = json.loads(out.stdout)
    assert summary['reached'] is False and summary['outcome'] == 'time limit'
    for key in ('scenario', 'seed', 'helix', 'landed', 'landing_time_s',
                'max_error_after_landing_m', 'rms_error_after_landing_m',
                'final_distance_m', 'reached', 'sim_time_s', 'wall_time_s'):
        assert key in summary
    assert summary['scenario'] == 'paper_n1' and summary['seed'] == 1
    assert summary['sim_time_s'] == pytest.approx(20.0)
    for key in ('axis', 'radius', 'start', 'alpha', 'total_angle', 'slope', 'handedness'):
        assert key in summary['helix']
    cols = read_csv(str(csv))
    assert tuple(cols) == HEADER
    assert len(cols['t']) == 401
    np.testing.assert_allclose(np.diff(cols['t']), 0.05, atol=1e-9)
    assert cols['x'][0] == pytest.approx(0.498) and cols['psi'][0] == pytest.approx(6.172)
    seen = ~np.isnan(cols['x_meas'])
    assert seen.sum() > 350
    assert np.max(np.abs(cols['x_meas'][seen] - cols['x'][seen])) < 0.05


def test_simulate_rejects_a_bad_override():
    out = subprocess.run(['simulate', '--set', 'guidance.lookahead=-1'], capture_output=True,
                         text=True, timeout=60, executable=_simulate())
    assert out.returncode != 0
    assert 'lookahead' in out.stderr


def _simulate() -> str:
    from robcutt_bringup.launch.processes import executable_path
    return executable_path('robcutt_bringup', 'simulate')


def test_an_override_in_exponent_form_is_a_number_and_a_word_is_rejected_by_name():
    # YAML 1.1 reads 1e9 (no dot) as a string; the override still means the number
    s = load_scenario('paper_n1', ['vehicle.fins.freq_rate_max=1e9'])
    assert s.parameters['vehicle']['fins']['freq_rate_max'] == 1e9
    assert s.parameters['fin_allocation']['freq_rate_max'] == 1e9     # derived from it
    with pytest.raises(ValueError, match=r"AllocationParams.cruise_speed = 'fast': must be a "
                                         r'number'):
        closed_loop.check_parameters(load_scenario('paper_n1',
                                                   ['fin_allocation.cruise_speed=fast']))


def test_headings_and_times_are_logged_as_the_graph_reads_them():
    """The quaternion round trip moves some headings by one unit in the last place.

    The in-process loop reads them through it, as the graph's receivers do.
    """
    import math
    from robcutt_common.conversions import (ns_to_seconds, quaternion_to_yaw,
                                            yaw_through_quaternion, yaw_to_quaternion)
    psi = np.random.default_rng(0).uniform(0.0, 2.0 * math.pi, 2000)
    through = np.array([yaw_through_quaternion(p) for p in psi])
    assert np.all(through == [quaternion_to_yaw(*yaw_to_quaternion(p)) for p in psi])
    assert np.any(through != psi)              # not the identity: the reason it is used
    assert np.max(np.abs(through - psi)) < 1e-14
    assert ns_to_seconds(2_150_000_000) == 2.15 != 2_150_000_000 * 1e-9
