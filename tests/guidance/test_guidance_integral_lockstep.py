"""Mode 'integral' through the node graph in lockstep equals the in-process run.

One code path: the guidance node and the in-process ControlStack call the same
IntegralLosGuidance with the same stamps and headings (the node's heading goes through
the pose's quaternion and back, a rounding of 1e-16 rad).
"""
import json
import math
import subprocess

import numpy as np
import pytest

from robcutt_bringup.launch.processes import executable_path
from robcutt_bringup.run.trajectory import read_csv

pytestmark = pytest.mark.graph

SETTINGS = ['guidance.mode=integral', 'vehicle.disturbances.current_speed=0.02',
            f'vehicle.disturbances.current_direction={math.pi / 2!r}',
            'vehicle.disturbances.current_direction_sigma=0.0']


def _set_args():
    out = []
    for s in SETTINGS:
        out += ['--set', s]
    return out


def test_integral_mode_lockstep_graph_equals_in_process(tmp_path):
    common = ['--scenario', 'paper_n2', '--seed', '2', '--time-limit', '120', '--json']
    graph = subprocess.run([executable_path('robcutt_bringup', 'bringup'), *common,
                            '--clock', 'lockstep', '--quiet', *_set_args(),
                            '--trajectory', str(tmp_path / 'graph.csv'),
                            '--run-dir', str(tmp_path / 'run')],
                           capture_output=True, text=True, timeout=600)
    assert graph.returncode in (0, 3), graph.stderr[-3000:]      # 3: time limit
    local = subprocess.run([executable_path('robcutt_bringup', 'simulate'), *common,
                            *_set_args(), '--trajectory', str(tmp_path / 'local.csv')],
                           capture_output=True, text=True, timeout=300)
    assert local.returncode in (0, 3), local.stderr[-3000:]
    g, loc = read_csv(str(tmp_path / 'graph.csv')), read_csv(str(tmp_path / 'local.csv'))
    assert len(g['t']) == len(loc['t']) > 2000
    for col in ('x', 'y', 'z', 'psi', 'fin_left_hz', 'fin_right_hz', 'deflection'):
        np.testing.assert_allclose(g[col], loc[col], rtol=0, atol=1e-6, equal_nan=True,
                                   err_msg=col)
    g_sum, l_sum = json.loads(graph.stdout), json.loads(local.stdout)
    assert g_sum['landed'] == l_sum['landed'] is True
    assert g_sum['max_error_after_landing_m'] == pytest.approx(
        l_sum['max_error_after_landing_m'], abs=1e-6)
