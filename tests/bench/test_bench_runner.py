"""The ``--json`` file of the table benchmarks: one writer, one layout.

The table benchmarks: bench_adrc_vs_pid, bench_fin_activity, bench_guidance_modes.
"""
import json

from robcutt_bringup.bench import runner

ROWS = [(('paper_n1', 'default', 'adrc'), {'runs': 3, 'landed': 3, 'landing_time_s': 41.5}),
        (('paper_n2', 'none', 'pid'), {'runs': 3, 'landed': 2, 'landing_time_s': None})]
RUNS = [{'scenario': 'paper_n1', 'seed': 1, 'landed': True},
        {'scenario': 'paper_n2', 'seed': 2, 'landed': False}]


def test_write_json_writes_the_row_key_as_a_list(tmp_path):
    path = tmp_path / 'rows.json'
    runner.write_json(str(path), ROWS, RUNS, 12.5)
    expected = {'rows': [{'key': ['paper_n1', 'default', 'adrc'], 'runs': 3, 'landed': 3,
                          'landing_time_s': 41.5},
                         {'key': ['paper_n2', 'none', 'pid'], 'runs': 3, 'landed': 2,
                          'landing_time_s': None}],
                'runs': RUNS, 'wall_time_s': 12.5}
    assert path.read_text() == json.dumps(expected, indent=1)


def test_write_json_writes_named_key_fields(tmp_path):
    path = tmp_path / 'rows.json'
    runner.write_json(str(path), ROWS, RUNS, 12.5,
                      key_names=('scenario', 'condition', 'algorithm'))
    doc = json.loads(path.read_text())
    assert doc['rows'][1] == {'scenario': 'paper_n2', 'condition': 'none', 'algorithm': 'pid',
                              'runs': 3, 'landed': 2, 'landing_time_s': None}
    assert list(doc['rows'][0]) == ['scenario', 'condition', 'algorithm', 'runs', 'landed',
                                    'landing_time_s']
    assert doc['runs'] == RUNS and doc['wall_time_s'] == 12.5
