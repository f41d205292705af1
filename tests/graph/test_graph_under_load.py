"""The graph on a loaded machine: two busy processes beside every run of this module.

1. Lockstep paper_n1 through the graph, recorded: the trajectory, the summary and the
   report of the bag equal the in-process run (same rows, poses within 1e-9, same
   metrics), and the launcher says it missed nothing (``--strict`` would exit 5).
2. SIGINT to the launcher, five times in a row at different points of a run: exit 130,
   a summary marked interrupted, no traceback, no child left.
3. The launcher stopped (SIGSTOP) for 400 lockstep steps: its monitor still gets every
   message.
"""
import json
import os
import signal
import subprocess

from graph_tools import launcher_pids, pid_gone
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from robcutt_bringup.launch.processes import executable_path
from robcutt_bringup.run.trajectory import read_csv
from robcutt_common import topics
from robcutt_ros import qos
from rosgraph_msgs.msg import Clock

pytestmark = pytest.mark.graph

METRIC_KEYS = ('landed', 'landing_time_s', 'reached', 'max_error_after_landing_m',
               'rms_error_after_landing_m', 'final_distance_m', 'initial_error_m')
POSE_COLUMNS = ('t', 'x', 'y', 'z', 'psi', 'u', 'v', 'w', 'r',
                'x_meas', 'y_meas', 'z_meas', 'psi_meas',
                'fin_left_hz', 'fin_right_hz', 'amplitude', 'phase', 'deflection')


@pytest.fixture(scope='module')
def busy():
    """Keep two cores busy, one ``yes > /dev/null`` process each, as long as the module runs.

    Both processes are killed afterwards.
    """
    procs = [subprocess.Popen(['yes'], stdout=subprocess.DEVNULL) for _ in range(2)]
    yield procs
    for p in procs:
        p.kill()
        p.wait()


@pytest.mark.timeout(900)
def test_lockstep_under_load_with_recording_equals_the_in_process_run(busy, tmp_path):
    assert all(p.poll() is None for p in busy)
    graph = subprocess.run([executable_path('robcutt_bringup', 'bringup'), '--scenario',
                            'paper_n1', '--clock', 'lockstep', '--json', '--quiet', '--strict',
                            '--record', str(tmp_path / 'bag'),
                            '--trajectory', str(tmp_path / 'graph.csv'),
                            '--run-dir', str(tmp_path / 'run')],
                           capture_output=True, text=True, timeout=800)
    assert all(p.poll() is None for p in busy)          # the load lasted the whole run
    assert graph.returncode == 0, graph.stderr[-3000:]
    assert 'WARNING' not in graph.stderr
    local = subprocess.run([executable_path('robcutt_bringup', 'simulate'), '--scenario',
                            'paper_n1', '--json', '--trajectory', str(tmp_path / 'local.csv')],
                           capture_output=True, text=True, timeout=300, check=True)
    report = subprocess.run([executable_path('robcutt_bringup', 'report'),
                             str(tmp_path / 'bag'), '--out', str(tmp_path / 'report')],
                            capture_output=True, text=True, timeout=300)
    assert report.returncode == 0, report.stderr[-3000:]
    g_sum, l_sum = json.loads(graph.stdout), json.loads(local.stdout)
    g, loc = read_csv(str(tmp_path / 'graph.csv')), read_csv(str(tmp_path / 'local.csv'))
    bag = json.loads((tmp_path / 'report' / 'metrics.json').read_text())

    assert g_sum['missed_messages'] == {} and g_sum['missing_steps'] == 0
    assert g_sum['outcome'] == l_sum['outcome'] == 'target reached'
    assert len(g['t']) == len(loc['t']) == bag['samples'] > 2000
    for col in POSE_COLUMNS:
        np.testing.assert_allclose(g[col], loc[col], rtol=0, atol=1e-9, equal_nan=True,
                                   err_msg=col)
    assert g_sum['sim_time_s'] == pytest.approx(l_sum['sim_time_s'], abs=1e-9)
    assert bag['duration_s'] == pytest.approx(l_sum['sim_time_s'], abs=1e-9)
    for key in METRIC_KEYS:
        for name, value in (('graph summary', g_sum[key]), ('bag report', bag['metrics'][key])):
            if isinstance(value, float):
                assert value == pytest.approx(l_sum[key], abs=1e-9), (name, key)
            else:
                assert value == l_sum[key], (name, key)


# sim time [s] at which each of the five runs gets its SIGINT: 0 = as soon as the
# vehicle process exists (the launcher may still be waiting for the graph)
SIGINT_AT = (0.0, 0.5, 3.0, 8.0, 15.0)


@pytest.mark.timeout(900)
def test_sigint_under_load_five_times_gives_a_clean_exit_and_a_summary(busy, probe, tmp_path):
    for i, at in enumerate(SIGINT_AT):
        # Each run in its own namespace, its sim time from its own ground truth: a
        # subscription shared by the runs (/clock) still held the samples of the run
        # before, which went on to 9.35 s while its launcher stopped, and the next run
        # got its SIGINT before it had any data.
        namespace = f'load{i}'
        clock = []
        truth = probe.node.create_subscription(
            Odometry, f'/{namespace}/{topics.GROUND_TRUTH}',
            lambda m, clock=clock: clock.append(m.header.stamp.sec
                                                + m.header.stamp.nanosec * 1e-9),
            qos.CONTROL)
        run_dir = tmp_path / f'run{i}'
        launcher = subprocess.Popen(
            [executable_path('robcutt_bringup', 'bringup'), '--scenario', 'paper_n1',
             '--clock', 'lockstep', '--json', '--quiet', '--run-dir', str(run_dir),
             '--namespace', namespace,
             '--domain-id', os.environ['ROS_DOMAIN_ID'], '--allow-shared-domain',
             '--record', str(tmp_path / f'bag{i}')],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            pids = launcher_pids(run_dir, timeout=120)
            if at > 0:
                assert probe.spin_until(lambda: clock and clock[-1] >= at, 180, [launcher]), \
                    f'run {i}: sim time never reached {at} s'
            launcher.send_signal(signal.SIGINT)
            out, err = launcher.communicate(timeout=60)
        finally:
            probe.node.destroy_subscription(truth)
            if launcher.poll() is None:
                launcher.kill()
                launcher.wait()
        assert launcher.returncode == 128 + signal.SIGINT, f'run {i}: {err[-3000:]}'
        assert 'Traceback' not in err, f'run {i}: {err[-3000:]}'
        assert all(pid_gone(pid) for pid in pids.values()), f'run {i}'
        if at > 0:      # it had data: a summary of the run so far
            summary = json.loads(out)
            assert summary['outcome'] == 'interrupted'
            assert summary['sim_time_s'] >= at - 0.05
        else:           # perhaps no step yet: a summary, or a line saying there is none
            assert out.strip() or 'no data to summarise (interrupted)' in err, err[-3000:]
            if out.strip():
                assert json.loads(out)['outcome'] == 'interrupted'


@pytest.mark.timeout(900)
def test_a_monitor_stopped_for_20_s_of_sim_time_loses_nothing(busy, probe, tmp_path):
    """The launcher (its monitor) is stopped (SIGSTOP) for 400 steps and loses nothing.

    The lockstep graph runs on meanwhile: the writers keep what it has not acknowledged
    (``qos.CONTROL``'s depth), so after SIGCONT it has every message and its trajectory equals the
    in-process run.
    """
    clock = []
    probe.node.create_subscription(Clock, '/clock', lambda m: clock.append(
        m.clock.sec + m.clock.nanosec * 1e-9), qos.CLOCK)
    run_dir = tmp_path / 'run'
    launcher = subprocess.Popen(
        [executable_path('robcutt_bringup', 'bringup'), '--scenario', 'paper_n1',
         '--clock', 'lockstep', '--json', '--quiet', '--time-limit', '45',
         '--run-dir', str(run_dir), '--trajectory', str(tmp_path / 'graph.csv'),
         '--domain-id', os.environ['ROS_DOMAIN_ID'], '--allow-shared-domain'],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        launcher_pids(run_dir, timeout=120)
        assert probe.spin_until(lambda: clock and clock[-1] >= 5.0, 180, [launcher])
        launcher.send_signal(signal.SIGSTOP)
        stopped_at = clock[-1]
        try:
            assert probe.spin_until(lambda: clock[-1] >= stopped_at + 20.0, 180), \
                'the graph did not run on while the launcher was stopped'
        finally:
            launcher.send_signal(signal.SIGCONT)
        out, err = launcher.communicate(timeout=300)
    finally:
        if launcher.poll() is None:
            launcher.kill()
            launcher.wait()
    assert launcher.returncode == 3, err[-3000:]                 # the time limit
    assert 'WARNING' not in err, err[-3000:]
    summary = json.loads(out)
    assert summary['missed_messages'] == {} and summary['missing_steps'] == 0
    local = subprocess.run([executable_path('robcutt_bringup', 'simulate'), '--scenario',
                            'paper_n1', '--time-limit', '45', '--json', '--trajectory',
                            str(tmp_path / 'local.csv')],
                           capture_output=True, text=True, timeout=300)
    assert local.returncode == 3, local.stderr[-3000:]
    g, loc = read_csv(str(tmp_path / 'graph.csv')), read_csv(str(tmp_path / 'local.csv'))
    assert len(g['t']) == len(loc['t']) == 901
    for col in POSE_COLUMNS:
        np.testing.assert_allclose(g[col], loc[col], rtol=0, atol=1e-9, equal_nan=True,
                                   err_msg=col)
