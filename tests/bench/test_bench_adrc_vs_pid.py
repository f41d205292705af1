"""bench_adrc_vs_pid: its conditions and its table (the benchmark itself is not a test)."""
import math

import pytest

from robcutt_bringup.bench import adrc_vs_pid
from robcutt_bringup.scenario import load_scenario


def test_conditions_change_only_the_vehicle():
    assert adrc_vs_pid.condition_overrides('paper_n1', 'default') == []
    assert adrc_vs_pid.condition_overrides('paper_n1', 'none') == [
        'vehicle.disturbances.enabled=false']
    sc = load_scenario('paper_n1', adrc_vs_pid.condition_overrides('paper_n1', 'current'))
    d = sc.parameters['vehicle']['disturbances']
    assert (d['current_speed'], d['current_direction_sigma']) == (0.02, 0.0)
    assert d['current_direction'] == pytest.approx(math.pi / 2)
    base = load_scenario('paper_n2').parameters
    for cond, factor in (('mass_damping+30', 1.3), ('mass_damping-30', 0.7)):
        over = adrc_vs_pid.condition_overrides('paper_n2', cond)
        assert all(o.startswith('vehicle.plant.') for o in over)
        scaled = load_scenario('paper_n2', over).parameters
        for key in adrc_vs_pid.PLANT_KEYS:
            assert scaled['vehicle']['plant'][key] == pytest.approx(
                factor * base['vehicle']['plant'][key])
        for node in ('surge_controller', 'heading_controller', 'depth_controller'):
            assert scaled[node] == base[node]           # the controllers are unchanged
    with pytest.raises(ValueError, match='condition'):
        adrc_vs_pid.condition_overrides('paper_n1', 'storm')


def test_aggregate_and_table():
    def run(landed, t, e, rms):
        return {'landed': landed, 'reached': True, 'landing_time_s': t,
                'max_error_after_landing_m': e, 'rms_error_after_landing_m': rms,
                'surge_force_N_rms': 0.4, 'yaw_moment_Nm_rms': 0.2, 'heave_force_N_rms': 0.05,
                'surge_force_N_tv_per_s': 1.0, 'yaw_moment_Nm_tv_per_s': 0.5,
                'heave_force_N_tv_per_s': 0.25}
    a = adrc_vs_pid.aggregate([run(True, 50.0, 0.06, 0.03), run(True, 60.0, 0.08, 0.05),
                               run(False, None, None, None)])
    assert (a['runs'], a['landed'], a['reached']) == (3, 2, 3)
    assert a['landing_time_s'] == 55.0 and a['max_error_after_landing_m'] == 0.08
    assert a['rms_error_after_landing_m'] == pytest.approx(0.04)
    assert a['effort_tv_per_s'] == pytest.approx(1.75)
    table = adrc_vs_pid.markdown_table([(('paper_n1', 'default', 'pid'), a)]).splitlines()
    assert len(table) == 3 and table[1].count('---') == table[0].count('|') - 1
    assert table[2].startswith('| paper_n1 | default | PID | 2/3 | 3/3 | 55.0 | 0.080 |')
