"""Table I within the paper's bounds on the conservative tracking noise, not only the calibrated.

``robcutt_bringup/config/tracking_conservative.yaml`` is the tracking system before the
calibration lowered it (sigma_xy 7 mm, sigma_z 3 mm, sigma_psi 1.5 deg, 75 ms latency,
0.3 s velocity filter). The result must not hinge on the fitted noise: on that set Table I
(the package defaults) still lands, reaches the target and keeps the paper's maximum error
after landing, 0.10 m (N = 1) and 0.16 m (N = 2), on seeds 1-3 of both experiments
(doc/calibration.md; the whole table: ``sensitivity``, doc/results/sensitivity.md).
"""
import pytest

from robcutt_bringup.analysis import sensitivity
from robcutt_bringup.bench.runner import run_case
from robcutt_bringup.scenario import load_scenario

pytestmark = pytest.mark.slow


def test_the_conservative_set_is_the_noisier_one():
    calibrated = load_scenario('paper_n1').parameters['vehicle']['tracking']
    conservative = load_scenario('paper_n1', tuning=sensitivity.CONSERVATIVE).parameters[
        'vehicle']['tracking']
    for key in ('sigma_xy', 'sigma_z', 'sigma_psi', 'latency'):
        assert conservative[key] > calibrated[key], key


@pytest.mark.parametrize('seed', [1, 2, 3])
@pytest.mark.parametrize('name, bound', list(sensitivity.EXPERIMENTS.items()))
def test_table_i_keeps_the_paper_bounds_on_the_conservative_noise(name, bound, seed):
    r = run_case(name, seed, (), None, sensitivity.CONSERVATIVE)
    assert r['landed'] and r['reached']
    assert r['max_error_after_landing_m'] <= bound
    assert r['final_distance_m'] <= 0.1
