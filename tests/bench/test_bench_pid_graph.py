"""The PID choice through the node graph.

The controller nodes pick the same law as the in-process ControlStack, so a lockstep graph run with
``algorithm: pid`` reproduces the in-process run of the same seed (poses and fin commands within
1e-9).
"""
import json
import subprocess

import numpy as np
import pytest

from robcutt_bringup.launch.processes import executable_path
from robcutt_bringup.run.trajectory import read_csv

pytestmark = pytest.mark.graph

PID = []
for _node in ('surge_controller', 'heading_controller', 'depth_controller'):
    PID += ['--set', f'{_node}.algorithm=pid']


def test_lockstep_graph_with_pid_reproduces_the_in_process_run(tmp_path):
    # the tuned PID gains (the optional set): the package's PID blocks are not re-tuned for
    # the calibrated plant, and a loop whose efforts switch parts the two runs' roundings
    common = ['--scenario', 'paper_n1', '--time-limit', '40', '--seed', '2', '--json',
              '--tuning', 'simulated_vehicle_gains'] + PID
    graph = subprocess.run([executable_path('robcutt_bringup', 'bringup'), '--clock',
                            'lockstep', '--quiet', '--trajectory', str(tmp_path / 'g.csv'),
                            '--run-dir', str(tmp_path / 'run')] + common,
                           capture_output=True, text=True, timeout=600)
    assert graph.returncode == 3, graph.stderr[-3000:]     # time limit, target not reached
    local = subprocess.run([executable_path('robcutt_bringup', 'simulate'),
                            '--trajectory', str(tmp_path / 'l.csv')] + common,
                           capture_output=True, text=True, timeout=300)
    assert local.returncode == 3, local.stderr[-2000:]     # the same outcome in-process
    g, loc = read_csv(str(tmp_path / 'g.csv')), read_csv(str(tmp_path / 'l.csv'))
    n = len(loc['t'])
    assert n == 801 and len(g['t']) >= n      # the graph may log the step it stopped on
    for col in ('t', 'x', 'y', 'z', 'psi', 'u', 'r', 'x_meas', 'psi_meas',
                'fin_left_hz', 'fin_right_hz', 'deflection'):
        np.testing.assert_allclose(g[col][:n], loc[col], rtol=0, atol=1e-9, equal_nan=True,
                                   err_msg=col)
    # and it is the PID: the nodes logged their choice at start-up
    for node in ('surge_controller', 'heading_controller', 'depth_controller'):
        logs = ''.join(p.read_text() for p in (tmp_path / 'run').glob(f'*{node}*.log'))
        assert 'algorithm=pid' in logs, node
    assert json.loads(graph.stdout)['seed'] == json.loads(local.stdout)['seed'] == 2
