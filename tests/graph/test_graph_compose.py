"""Composition: the control chain and the vehicle as nodes of one process (bringup --compose).

1. A composed lockstep run gives the trajectory of the separate-process run (1e-9).
2. Ctrl-C mid-run (real time, recording) stops the container within the launcher's stop
   bounds; the bag is valid and no fin command lacks its pose.
3. The ``container`` executable composes a subset and answers bad arguments with exit 2.
"""
import json
import signal
import subprocess

from graph_tools import (bag_stamps, launcher_domain, sigint_when_tracking, tracking_commands,
                         wait_for_line)
import numpy as np
import pytest
from robcutt_bringup.launch.processes import executable_path
from robcutt_bringup.run.trajectory import read_csv
from rosbags.highlevel import AnyReader

pytestmark = pytest.mark.graph

COLUMNS = ('t', 'x', 'y', 'z', 'psi', 'x_meas', 'y_meas', 'z_meas', 'psi_meas', 'u', 'v',
           'w', 'r', 'fin_left_hz', 'fin_right_hz', 'amplitude', 'phase', 'deflection')


def _lockstep(tmp, name, *extra):
    proc = subprocess.run([executable_path('robcutt_bringup', 'bringup'), '--scenario',
                           'paper_n1', '--clock', 'lockstep', '--time-limit', '40', '--json',
                           '--quiet', '--trajectory', str(tmp / f'{name}.csv'), '--run-dir',
                           str(tmp / name), *extra], capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 3, proc.stderr[-3000:]      # 3: time limit, not reached
    return json.loads(proc.stdout), read_csv(str(tmp / f'{name}.csv'))


def test_composed_lockstep_reproduces_the_separate_processes(tmp_path):
    c_sum, composed = _lockstep(tmp_path, 'composed', '--compose')
    s_sum, separate = _lockstep(tmp_path, 'separate')
    pids = json.loads((tmp_path / 'composed' / 'pids.json').read_text())
    assert set(pids) == {'container'}                      # one process for the seven nodes
    log = (tmp_path / 'composed' / 'container.log').read_text()
    for node in ('path_generator', 'guidance', 'surge_controller', 'heading_controller',
                 'depth_controller', 'fin_allocation', 'vehicle'):
        assert f'[robcutt.{node}]' in log                  # the same node names
    # Every step up to the time limit (where the launcher stops the graph past it depends
    # on its loop, not on composition). The launcher's monitor may miss messages on a
    # loaded machine; the true state at a step depends on every fin command before it,
    # so equal truth on the steps both monitors saw, the last one included, means equal
    # runs. Where both monitors saw every step, every column is compared.
    steps = {}
    for name, log in (('composed', composed), ('separate', separate)):
        t = np.round(np.asarray(log['t']) / 0.05).astype(int)
        steps[name] = {k: i for i, k in enumerate(t) if k <= 800}   # 0..40 s at 20 Hz
        assert len(steps[name]) >= 0.9 * 801 and 800 in steps[name], name
    common = sorted(set(steps['composed']) & set(steps['separate']))
    complete = len(common) == 801
    for col in COLUMNS if complete else ('t', 'x', 'y', 'z', 'psi', 'u', 'v', 'w', 'r'):
        a = np.asarray(composed[col])[[steps['composed'][k] for k in common]]
        b = np.asarray(separate[col])[[steps['separate'][k] for k in common]]
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-9, equal_nan=True, err_msg=col)
    # the run really moves and commands the fins (the comparison is not of rest states)
    assert np.ptp(separate['x']) > 0.3 and np.ptp(separate['fin_left_hz']) > 1.0
    assert c_sum['reached'] == s_sum['reached'] is False


def test_sigint_stops_the_composed_graph_promptly_and_the_bag_is_valid(tmp_path, probe):
    """Promptly: within the launcher's stop bounds plus 2 s, as for separate processes."""
    bag = tmp_path / 'bag'
    seen = tracking_commands(probe)
    launcher = subprocess.Popen(
        [executable_path('robcutt_bringup', 'bringup'), '--quiet', '--scenario', 'paper_n1',
         '--clock', 'realtime', '--compose', '--record', str(bag), '--run-dir',
         str(tmp_path / 'run'), *launcher_domain()], stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True)
    sigint_when_tracking(launcher, probe, seen, tmp_path / 'run', want='container')
    with AnyReader([bag]) as reader:
        commands = bag_stamps(reader, 'fin_command', lambda m: m.mode == m.MODE_TRACKING)
        poses = bag_stamps(reader, 'pose')
        topics = {c.topic for c in reader.connections}
    assert len(commands) >= 40
    assert set(commands) <= set(poses)                 # no fin command without its pose
    between = [p for p in poses if commands[0] <= p <= commands[-1]]
    missing = set(between) - set(commands)
    # Nothing lost up to the stop, but for poses the chain answered too late: one process
    # that a loaded machine stalls longer than the stale timeout makes the controllers give
    # a safe output for those inputs (logged), by design; never more than a few.
    assert len(missing) <= 0.05 * len(between), sorted(missing)
    if missing:
        assert 'safe output' in (tmp_path / 'run' / 'container.log').read_text()
    for topic in ('guidance/setpoint', 'surge/effort', 'heading/state', 'wrench',
                  'ground_truth', 'helical_path'):
        assert f'/robcutt/{topic}' in topics           # the same graph as separate nodes


def test_container_composes_a_subset_and_rejects_bad_arguments(tmp_path):
    exe = executable_path('robcutt_bringup', 'container')
    for bad, text in ((['nosuchnode'], 'invalid choice'), ([], 'required'),
                      (['guidance', 'guidance'], 'named twice'),
                      (['guidance', '--startup-timeout', '0'], 'startup-timeout')):
        proc = subprocess.run([exe, *bad], capture_output=True, text=True, timeout=60)
        assert proc.returncode == 2 and text in proc.stderr, (bad, proc.stderr)
    proc = subprocess.run([exe, '--help'], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and 'path_generator' in proc.stdout
    # everything but the vehicle (as with a real vehicle's driver elsewhere): it runs
    # until SIGINT, then exits 0
    log = tmp_path / 'subset.log'
    with open(log, 'w') as out:
        proc = subprocess.Popen([exe, 'guidance', 'fin_allocation', '--ros-args', '-r',
                                 '__ns:=/compose_subset'], stdout=out, stderr=subprocess.STDOUT)
    try:
        wait_for_line(log, 'fin allocation parameters')
        assert proc.poll() is None
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=10) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
    text = log.read_text()
    assert '[compose_subset.guidance]' in text and '[compose_subset.fin_allocation]' in text
    assert 'vehicle' not in text
