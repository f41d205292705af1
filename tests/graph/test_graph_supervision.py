"""The launcher supervises its nodes: one killed node stops the run, named, promptly.

Promptly: within the launcher's stop bounds (the vehicle first, the chain at most
STOP_GRACE later, each SIGKILLed after STOP_TIMEOUT) plus 2 s for the launcher's own
drain, summary and exit on a loaded machine; on an idle one it takes well under 1 s.
"""
import os
import signal
import subprocess
import time

from graph_tools import launcher_domain, launcher_pids, tracking_commands
import pytest
from robcutt_bringup.launch.launcher import STOP_GRACE, STOP_TIMEOUT
from robcutt_bringup.launch.processes import executable_path
from robcutt_ros.node_main import STOP_DEADLINE

BOUND = STOP_GRACE + STOP_TIMEOUT + 2.0   # [s] from the kill to the launcher's exit

pytestmark = pytest.mark.graph


@pytest.mark.parametrize('victim', ['guidance', 'heading_controller'])
def test_killing_one_node_stops_the_launcher_non_zero_naming_it(tmp_path, probe, victim):
    run_dir = tmp_path / 'run'
    commands = tracking_commands(probe)
    launcher = subprocess.Popen([executable_path('robcutt_bringup', 'bringup'), '--scenario',
                                 'paper_n1', '--clock', 'realtime', '--quiet',
                                 '--run-dir', str(run_dir), *launcher_domain()],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        pids = launcher_pids(run_dir)
        # the loop is running: a second of tracking commands at 20 Hz
        assert probe.spin_until(lambda: len(commands) >= 20, 60, [launcher])
        killed_at = time.monotonic()
        os.kill(pids[victim], signal.SIGKILL)
        out, err = launcher.communicate(timeout=10)
        elapsed = time.monotonic() - killed_at
    finally:
        if launcher.poll() is None:
            launcher.kill()
    assert launcher.returncode == 1
    assert f'node {victim} exited with code -9' in err
    assert elapsed < BOUND, f'launcher took {elapsed:.2f} s'  # detected, others stopped, exited
    for name, pid in pids.items():                  # every child is gone
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)


def _stacks_of(run_dir, alive: dict) -> str:
    """Where each survivor is stuck: SIGUSR1 makes it write its stacks to its log."""
    sizes = {}
    for name, pid in alive.items():
        log = run_dir / f'{name}.log'
        sizes[name] = log.stat().st_size if log.exists() else 0
        os.kill(pid, signal.SIGUSR1)
    deadline = time.monotonic() + 3.0
    while time.monotonic() < deadline and any(
            'most recent call first' not in (run_dir / f'{n}.log').read_text()[sizes[n]:]
            for n in alive if (run_dir / f'{n}.log').exists()):
        time.sleep(0.1)
    return '\n'.join(f'--- {n}.log after the kill:\n'
                     + (run_dir / f'{n}.log').read_text()[sizes[n]:][-4000:]
                     for n in alive if (run_dir / f'{n}.log').exists())


def test_nodes_do_not_outlive_a_killed_launcher(tmp_path, probe):
    """SIGKILL of the launcher itself: every node gets SIGTERM from the kernel and ends.

    Each ends within its own stop deadline (STOP_DEADLINE, then stacks and exit 1), plus 2 s
    for a loaded machine.
    """
    run_dir = tmp_path / 'run'
    commands = tracking_commands(probe)
    launcher = subprocess.Popen([executable_path('robcutt_bringup', 'bringup'), '--scenario',
                                 'paper_n1', '--clock', 'realtime', '--quiet',
                                 '--run-dir', str(run_dir), *launcher_domain()],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    pids = launcher_pids(run_dir)
    assert probe.spin_until(lambda: len(commands) >= 10, 60, [launcher])   # running
    launcher.kill()
    launcher.wait()
    deadline = time.monotonic() + STOP_DEADLINE + 2.0
    alive = dict(pids)
    while alive and time.monotonic() < deadline:
        for name, pid in list(alive.items()):
            try:
                os.kill(pid, 0)
            except ProcessLookupError:
                del alive[name]
        time.sleep(0.1)
    stacks = _stacks_of(run_dir, alive) if alive else ''
    for pid in alive.values():          # do not leave them behind if the test fails
        os.kill(pid, signal.SIGKILL)
    assert not alive, f'still running after the launcher died: {sorted(alive)}\n{stacks}'
