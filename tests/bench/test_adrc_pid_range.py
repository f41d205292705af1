"""The ADRC-against-PID range study of robcutt_bringup.bench.adrc_pid_range.

Its cells, the unsaturated gain set, the verdict and the heat maps, on made-up runs.

The study itself is a command (doc/results/adrc_pid_range.md, hundreds of runs).
"""
import pytest

from robcutt_bringup.bench import adrc_pid_range as rs
from robcutt_bringup.scenario import load_scenario


def test_a_controller_cell_scales_the_parameter_on_the_three_channels():
    params = rs.base_parameters('unsaturated', 'pid')
    over = rs.cell_overrides(params, 'controller', 'pid.kd', 2.0)
    # the surge PI has no k_d: only heading and depth are scaled
    assert [o.split('=')[0] for o in over] == ['heading_controller.pid.kd',
                                               'depth_controller.pid.kd']
    sc = load_scenario(rs.SCENARIO, over, tuning='unsaturated_gains')
    assert sc.parameters['heading_controller']['pid']['kd'] == pytest.approx(
        2.0 * params['heading_controller']['pid']['kd'])
    adrc = rs.base_parameters('table_i', 'adrc')
    assert rs.cell_overrides(adrc, 'controller', 'b0', 1.0) == []
    assert rs.cell_overrides(adrc, 'plant', 'lag', 0.5) == [
        f"vehicle.fins.thrust_lag={adrc['vehicle']['fins']['thrust_lag'] * 0.5!r}"]


def test_the_grid_has_every_parameter_and_factor_of_the_study():
    cells = rs.cells('table_i', 'adrc')
    names = {(kind, name) for kind, name, _, _ in cells}
    assert {n for k, n in names if k == 'controller'} == {'b0', 'omega_o', 'kp'}
    assert {n for k, n in names if k == 'plant'} == set(rs.PLANT)
    assert len(cells) == 3 * 5 + 7 * 5
    assert min(rs.CONTROLLER_FACTORS) == 0.25 and max(rs.CONTROLLER_FACTORS) == 4.0
    assert min(rs.PLANT_FACTORS) == 0.5 and max(rs.PLANT_FACTORS) == 2.0
    study = rs.Study(['table_i'], ['adrc', 'pid'])
    cases = study.cases()
    assert len(cases) == 2 * 50 * len(rs.SEEDS)
    assert len({str(c) for c in cases}) == 2 * 41 * len(rs.SEEDS)   # factor 1: one cell


def test_the_unsaturated_set_keeps_table_i_limits_and_lowers_the_bandwidths():
    table = load_scenario(rs.SCENARIO).parameters
    low = load_scenario(rs.SCENARIO, tuning='unsaturated_gains').parameters
    for node in ('surge_controller', 'heading_controller', 'depth_controller'):
        for key in ('effort_max', 'effort_min', 'b0', 'delta', 'h0'):
            assert low[node][key] == table[node][key]
        assert low[node]['omega_o'] < table[node]['omega_o']
        assert low[node]['kp'] < table[node]['kp']
    h = low['heading_controller']
    omega = h['kp'] ** 0.5               # omega_c of the critically damped PD
    assert h['kd'] == pytest.approx(2.0 * omega) and h['omega_o'] == pytest.approx(2 * omega)
    # the PID by pole placement at the same bandwidth on psi'' = (b0 / effort_max) tau
    from robcutt_control.pid.controllers import pole_placement
    g = pole_placement(h['b0'] / h['effort_max'], omega, order=2, integral_ratio=0.3)
    assert h['pid']['kp'] == pytest.approx(g.kp, rel=1e-4)
    assert h['pid']['kd'] == pytest.approx(g.kd, rel=1e-4)
    assert h['pid']['derivative_filter'] == pytest.approx(g.kd / g.kp / 5.0, rel=0.01)


def _run(ok=True, err=0.06):
    return {'landed': True, 'reached': ok, 'max_error_after_landing_m': err,
            'landing_time_s': 25.0, 'surge_force_N_saturated': 0.0,
            'yaw_moment_Nm_saturated': 0.0, 'heave_force_N_saturated': 0.0}


def _study(adrc_fail=(), pid_fail=()):
    """Return a filled Study of both sets: each cell 3/3, those named (law, name, factor) 0/3."""
    study = rs.Study(list(rs.GAIN_SETS), list(rs.LAWS))
    results = []
    for (g, law), cells in study.cells.items():
        fails = adrc_fail if law == 'adrc' else pid_fail
        for kind, name, factor, _ in cells:
            bad = (name, factor) in fails
            results += [_run(not bad) for _ in rs.SEEDS]
    study.fill(results)
    return study


def test_widest_range_is_the_run_of_passing_factors_around_1():
    f = rs.CONTROLLER_FACTORS
    assert rs.widest_range(dict(zip(f, [1, 1, 1, 1, 1])), f) == 'x0.25-x4'
    assert rs.widest_range(dict(zip(f, [1, 0, 1, 1, 0.67])), f) == 'x1-x2'
    assert rs.widest_range(dict(zip(f, [1, 1, 0.33, 1, 1])), f) == 'none'


def test_the_verdict_follows_the_cells():
    wide_adrc = _study(pid_fail={('pid.kp', 4.0), ('pid.ki', 0.25)})
    text = rs.verdict(wide_adrc)
    assert text.startswith('The twin supports the claim')
    assert 'PID keeps all 3 seeds within 0.1 m in 13 of its 15' in text
    assert 'k_p x0.25-x2' in text
    narrow_adrc = _study(adrc_fail={('b0', 0.25)})
    assert rs.verdict(narrow_adrc).startswith('The twin does not support the claim')
    assert rs.verdict(_study()).startswith('The twin does not separate the laws')


def test_the_page_has_the_verdict_the_design_points_and_the_heat_maps(tmp_path):
    study = _study(adrc_fail={('lag', 2.0)})
    images = rs.write_figures(study, str(tmp_path))
    assert sorted(images) == ['table_i', 'unsaturated']
    assert all((tmp_path / name).stat().st_size > 10_000 for name in images.values())
    body = rs.page_body(study, images)
    assert body.splitlines()[0] == rs.verdict(study)
    assert '![unsaturated](adrc_pid_range_unsaturated.png)' in body
    assert '| lag | 3/3, 0.06 | 3/3, 0.06 | 3/3, 0.06 | 3/3, 0.06 | 0/3, x |' in body


def test_a_reduced_grid_runs_fewer_seeds_and_says_so():
    study = rs.Study(['unsaturated'], ['adrc'], seeds=[1])
    cases = study.cases()
    assert len(cases) == 50 and {c[1] for c in cases} == {1}
    study.fill([_run(True) for _ in cases])
    text = rs.verdict(study)
    assert 'ADRC keeps its seed within 0.1 m in 15 of its 15' in text


@pytest.mark.slow
def test_the_range_study_runs_as_a_sweep_on_the_dask_engine(tmp_path):
    # The study's cases are plain run_case tuples, so the engines of bench.runner.run_many
    # spread them: two cells of the grid on a Dask LocalCluster give the process pool's runs.
    from robcutt_bringup.bench import case_cache
    study = rs.Study(['table_i'], ['adrc'], seeds=[1])
    cases = [c for c in study.cases() if c[2] == tuple(rs.algorithm_overrides('adrc'))][:1]
    cases += [study.cases()[0]]
    runs = {engine: case_cache.run_cached(
        cases, case_cache.CaseCache(str(tmp_path / f'{engine}.jsonl')), 2, engine)
        for engine in ('dask', 'processes')}
    for a, b in zip(runs['dask'], runs['processes']):
        assert a['max_error_after_landing_m'] == b['max_error_after_landing_m']
        assert a['landing_time_s'] == b['landing_time_s']


def test_a_reduced_grid_says_so_on_its_page():
    study = rs.Study(['unsaturated'], ['adrc'], seeds=[1])
    study.fill([_run(True) for _ in study.cases()])
    body = rs.page_body(study, {})
    assert body.startswith('**Reduced grid**: seeds 1 of the full 1, 2, 3')
