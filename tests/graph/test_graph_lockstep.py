"""The whole graph in lockstep: paper_n1 through seven node processes, launched by bringup.

1. It reaches the target within gamma_g with the paper's error bound after landing.
2. It reproduces the in-process run of the same seed bit for bit over the whole run:
   the same rows, every logged quantity equal (not just close). Table I's efforts switch
   between their limits, so the closed loop amplifies any rounding difference (one unit
   in the last place of a heading grows until the runs part); only the same
   floating-point operations on both paths keep the runs together, which this checks.
"""
import json
import subprocess

import numpy as np
import pytest

from robcutt_bringup.launch.processes import executable_path
from robcutt_bringup.run.trajectory import read_csv

pytestmark = pytest.mark.graph


@pytest.fixture(scope='module')
def graph_and_inprocess(tmp_path_factory):
    tmp = tmp_path_factory.mktemp('lockstep')
    graph = subprocess.run([executable_path('robcutt_bringup', 'bringup'), '--scenario',
                            'paper_n1', '--clock', 'lockstep', '--json', '--quiet',
                            '--trajectory', str(tmp / 'graph.csv'), '--run-dir',
                            str(tmp / 'run')], capture_output=True, text=True, timeout=600)
    assert graph.returncode == 0, graph.stderr[-3000:]
    local = subprocess.run([executable_path('robcutt_bringup', 'simulate'), '--scenario',
                            'paper_n1', '--json', '--trajectory', str(tmp / 'local.csv')],
                           capture_output=True, text=True, timeout=300, check=True)
    return (json.loads(graph.stdout), read_csv(str(tmp / 'graph.csv')),
            json.loads(local.stdout), read_csv(str(tmp / 'local.csv')))


def test_lockstep_paper_n1_reaches_the_target_within_the_paper_bound(graph_and_inprocess):
    summary = graph_and_inprocess[0]
    assert summary['clock'] == 'lockstep'
    assert summary['reached'] and summary['outcome'] == 'target reached'
    assert summary['final_distance_m'] <= 0.1                  # gamma_g
    assert summary['landed']
    assert summary['max_error_after_landing_m'] <= 0.10        # the paper's pool figure


def test_lockstep_graph_reproduces_the_in_process_run(graph_and_inprocess):
    g_sum, g, l_sum, loc = graph_and_inprocess
    assert len(g['t']) == len(loc['t']) > 1000
    for col in ('t', 'x', 'y', 'z', 'psi', 'u', 'v', 'w', 'r',
                'x_meas', 'y_meas', 'z_meas', 'psi_meas',
                'fin_left_hz', 'fin_right_hz', 'amplitude', 'phase', 'deflection'):
        np.testing.assert_array_equal(g[col], loc[col], err_msg=col)   # NaN equals NaN
    assert np.isnan(loc['x_meas']).any()          # the run has dropouts, and they agree
    for s in (g_sum, l_sum):
        assert s['landed'] and s['reached']
        assert s['max_error_after_landing_m'] <= 0.10
