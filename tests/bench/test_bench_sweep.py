"""The sweep command: draws, the plan, and a 4-run smoke test of its statistics."""
import json
import re
import subprocess

import numpy as np
import pytest

from robcutt_bringup.bench import runner, sweep
from robcutt_bringup.launch.processes import executable_path


def test_draw_parsing_and_errors():
    d = sweep.Draw('vehicle.plant.m11=uniform(20, 30)')
    assert (d.name, d.dist, d.args) == ('vehicle.plant.m11', 'uniform', [20, 30])
    c = sweep.Draw('heading_controller.algorithm=choice(adrc, pid)')
    assert c.override('pid') == 'heading_controller.algorithm="pid"'
    for bad, match in [('vehicle.plant.m11=beta(1,2)', 'expected'),
                       ('vehicle.plant.m11=uniform(3)', 'two numbers'),
                       ('vehicle.plant.m11=uniform(3,1)', 'LO <= HI'),
                       ('vehicle.plant.m11=normal(1,-1)', 'SIGMA'),
                       ('nosuchnode.x=uniform(0,1)', 'NODE')]:
        with pytest.raises(ValueError, match=match):
            sweep.Draw(bad)


def test_plan_is_deterministic_per_run_index():
    draws = [sweep.Draw('vehicle.plant.m11=uniform(20,30)'),
             sweep.Draw('vehicle.plant.d44=normal(0.7,0.05)')]
    a = sweep.plan('paper_n1', 5, draws, ['guidance.lookahead=0.3'], first_seed=7)
    b = sweep.plan('paper_n1', 3, draws, ['guidance.lookahead=0.3'], first_seed=7)
    assert a[:3] == b                              # run i's draws depend on i alone
    assert [c[1] for c in a] == [7, 8, 9, 10, 11]
    m11 = [float(c[2][1].split('=')[1]) for c in a]
    assert all(20 <= v <= 30 for v in m11) and len(set(m11)) == 5
    assert all(c[2][0] == 'guidance.lookahead=0.3' for c in a)


def test_statistics_of_known_values():
    runs = [{'landed': i < 3, 'reached': True, **dict.fromkeys(sweep.METRICS)}
            for i in range(4)]
    for i, r in enumerate(runs):
        r['max_error_after_landing_m'] = [0.04, 0.06, 0.05, None][i]
    s = sweep.statistics(runs)
    assert s['landed'] == {'n': 4, 'true': 3}
    e = s['max_error_after_landing_m']
    assert e['n'] == 3 and e['median'] == pytest.approx(0.05) and e['worst'] == 0.06
    assert e['p95'] == pytest.approx(0.05 + 0.9 * 0.01)        # linear interpolation
    assert s['landing_time_s'] == {'n': 0, 'median': None, 'p95': None, 'worst': None}


def _table(stdout: str) -> dict:
    rows = {}
    for line in stdout.splitlines():
        cells = [c.strip() for c in line.strip().strip('|').split('|')]
        if len(cells) == 5 and cells[0] in sweep.METRICS + sweep.COUNTS:
            rows[cells[0]] = cells[1:]
    return rows


@pytest.mark.slow
def test_sweep_smoke_4_runs_statistics_match_the_runs(tmp_path):
    out = tmp_path / 'sweep.json'
    proc = subprocess.run(
        [executable_path('robcutt_bringup', 'sweep'), '--scenario', 'paper_n1', '--runs', '4',
         '--jobs', '2', '--time-limit', '70', '--first-seed', '3',
         '--draw', 'vehicle.plant.m11=uniform(20,30)', '--json', str(out)],
        capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    doc = json.loads(out.read_text())
    runs = doc['runs']
    assert [r['seed'] for r in runs] == [3, 4, 5, 6]
    assert all(r['sim_time_s'] <= 70.0 + 1e-9 for r in runs)
    table = _table(proc.stdout)
    assert set(table) == set(sweep.METRICS + sweep.COUNTS)
    for key in sweep.COUNTS:
        true = sum(bool(r[key]) for r in runs)
        assert table[key] == ['4', '', '', f'{true} of 4']
    for key in sweep.METRICS:
        values = np.array([r[key] for r in runs if r[key] is not None], dtype=float)
        assert table[key][0] == str(values.size)
        if values.size == 0:
            assert table[key][1:] == ['n/a', 'n/a', 'n/a']
            continue
        expected = [np.median(values), np.percentile(values, 95), values.max()]
        assert table[key][1:] == [f'{v:.4f}' for v in expected], key
        assert doc['stats'][key]['worst'] == values.max()
    # each run is the pure function of its arguments: run 2 again, alone
    again = runner.run_case('paper_n1', 5, runs[2]['overrides'], 70.0)
    for key, value in runs[2].items():
        if key != 'wall_time_s':
            assert again[key] == value, key
    assert re.search(r'4 runs in \d+ s wall on 2 processes', proc.stdout)


def test_sweep_rejects_a_bad_parameter():
    proc = subprocess.run([executable_path('robcutt_bringup', 'sweep'), '--runs', '2',
                           '--set', 'guidance.lookahead=-1'], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 2 and 'lookahead' in proc.stderr
