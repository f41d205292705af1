"""The launcher supervises its nodes: one killed node stops the run, named, within 2 s."""
import os
import signal
import subprocess
import time

import pytest

from graph_tools import launcher_pids
from robcutt_bringup.processes import executable_path

pytestmark = pytest.mark.graph


@pytest.mark.parametrize('victim', ['guidance', 'heading_controller'])
def test_killing_one_node_stops_the_launcher_non_zero_naming_it(tmp_path, victim):
    run_dir = tmp_path / 'run'
    launcher = subprocess.Popen([executable_path('robcutt_bringup', 'bringup'), '--scenario',
                                 'paper_n1', '--clock', 'realtime', '--quiet',
                                 '--run-dir', str(run_dir)],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        pids = launcher_pids(run_dir)
        time.sleep(2.0)                                  # the loop is running
        assert launcher.poll() is None
        killed_at = time.monotonic()
        os.kill(pids[victim], signal.SIGKILL)
        out, err = launcher.communicate(timeout=10)
        elapsed = time.monotonic() - killed_at
    finally:
        if launcher.poll() is None:
            launcher.kill()
    assert launcher.returncode == 1
    assert f'node {victim} exited with code -9' in err
    assert elapsed < 2.0, f"launcher took {elapsed:.2f} s"   # detected, others stopped, exited
    for name, pid in pids.items():                  # every child is gone
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)


def test_nodes_do_not_outlive_a_killed_launcher(tmp_path):
    """SIGKILL of the launcher itself: every node gets SIGTERM from the kernel and ends."""
    run_dir = tmp_path / 'run'
    launcher = subprocess.Popen([executable_path('robcutt_bringup', 'bringup'), '--scenario',
                                 'paper_n1', '--clock', 'realtime', '--quiet',
                                 '--run-dir', str(run_dir)],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    pids = launcher_pids(run_dir)
    time.sleep(1.0)
    launcher.kill()
    launcher.wait()
    deadline = time.monotonic() + 5.0
    alive = dict(pids)
    while alive and time.monotonic() < deadline:
        for name, pid in list(alive.items()):
            try:
                os.kill(pid, 0)
            except ProcessLookupError:
                del alive[name]
        time.sleep(0.1)
    for pid in alive.values():          # do not leave them behind if the test fails
        os.kill(pid, signal.SIGKILL)
    assert not alive, f'still running after the launcher died: {sorted(alive)}'
