"""Signals honoured from a node's first line to the launcher's last (issue 22, defects 3-5).

1. Every node executable, started as the launcher starts it (SIGINT/SIGTERM blocked
   until its entry point's handler is in place), gets SIGINT 0.1, 0.3 and 1 s after
   its start and ends within 5 s: exit 0, no traceback. Before, a SIGINT in the first
   ~0.3 s raised inside an import (a traceback), or was lost for a process that
   inherited it ignored (a shell's background job) and the node ran on. The same with an
   inherited SIG_IGN: the entry point's handler replaces it.
2. SIGTERM to the launcher while it starts its nodes: exit 143, no traceback in any
   node's log (a KeyboardInterrupt traceback in vehicle.log before).
3. SIGINT to the launcher after the run ended, during the stop: the stop and the summary
   finish, then exit 130 (3, the run's own code, before).
"""
import json
import os
import signal
import subprocess
import time

from graph_tools import launcher_domain, pid_gone, unique_namespace
import pytest
from robcutt_bringup.launch.processes import _terminate_with_parent, executable_path
from robcutt_bringup.launch.processes import NodeProcess

pytestmark = pytest.mark.graph

END_WITHIN = 5.0          # [s] from the signal to the exit (the bound)
DELAYS = (0.1, 0.3, 1.0)  # [s] from the start to the signal
# (package, executable, arguments before --ros-args)
EXECUTABLES = (('robcutt_sim', 'vehicle', []), ('robcutt_guidance', 'guidance', []),
               ('robcutt_guidance', 'path_generator', []), ('robcutt_guidance', 'markers', []),
               ('robcutt_control', 'surge_controller', []),
               ('robcutt_control', 'heading_controller', []),
               ('robcutt_control', 'depth_controller', []),
               ('robcutt_control', 'fin_allocation', []), ('robcutt_bringup', 'recorder', []),
               ('robcutt_bringup', 'container', ['guidance', 'fin_allocation']))


def _node_process(tmp_path, package: str, executable: str, arguments: list,
                  delay: float) -> NodeProcess:
    """Start a node as the launcher does (processes.NodeProcess), in a fresh namespace."""
    ros = ['-r', f'__ns:=/{unique_namespace("sig")}']
    if executable == 'recorder':
        ros += ['-p', f'output:={tmp_path / f"bag_{delay}"}']
    return NodeProcess(executable, package, executable, ros,
                       str(tmp_path / f'{executable}_{delay}.log'), arguments=arguments)


def _signal_after(process, delay: float, sig=signal.SIGINT) -> float:
    """Send ``sig`` ``delay`` s after the process started; return the time it was sent."""
    due = time.monotonic() + delay
    while time.monotonic() < due:
        time.sleep(0.005)
    process.send_signal(sig)
    return time.monotonic()


def _ended_within(process, sent: float, bound: float) -> float | None:
    """Wait at most ``bound`` s from ``sent`` for the exit; its delay, or None (killed)."""
    try:
        process.wait(max(0.0, sent + bound - time.monotonic()))
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
        return None
    return time.monotonic() - sent


@pytest.mark.timeout(900)
@pytest.mark.parametrize('package, executable, arguments', EXECUTABLES,
                         ids=[e for _, e, _ in EXECUTABLES])
def test_an_early_sigint_ends_every_node_within_5_s(tmp_path, package, executable,
                                                    arguments):
    """One after the other (a loaded machine must not stretch the start itself)."""
    results = {}
    for delay in DELAYS:
        node = _node_process(tmp_path, package, executable, arguments, delay)
        node.start(dict(os.environ))
        sent = _signal_after(node.process, delay)
        results[delay] = (_ended_within(node.process, sent, END_WITHIN),
                          node.process.returncode, open(node.log_path).read())
    for delay, (took, code, log) in results.items():
        assert took is not None, f'{executable}: still running {END_WITHIN} s after a ' \
            f'SIGINT {delay} s after its start:\n{log[-1500:]}'
        assert code == 0 and 'Traceback' not in log, (delay, code, log[-1500:])


def _ignoring_sigint() -> None:
    _terminate_with_parent()                       # the launcher's start: blocked
    signal.signal(signal.SIGINT, signal.SIG_IGN)   # what a shell gives a background job


@pytest.mark.timeout(300)
@pytest.mark.parametrize('executable, package', [('vehicle', 'robcutt_sim'),
                                                 ('heading_controller', 'robcutt_control')])
def test_an_inherited_sig_ign_does_not_make_a_node_deaf(tmp_path, executable, package):
    """A SIGINT 0.3 s after a node starts from a script ends it.

    ``vehicle & sleep 0.3; kill -INT $!`` in a script: the shell starts the job with SIGINT
    ignored, which rclpy's late handler took over only after its start-up, so a SIGINT before
    was lost. The entry point installs its handler over SIG_IGN. Started with the signals
    blocked (a blocked signal is kept even while ignored), the SIGINT 0.3 s after the start
    waits for that handler, however slow the start on a loaded machine; without the block, one
    that comes before the interpreter reaches the entry point's first line is lost
    (doc/failure-behaviour.md, "Limits").
    """
    log = open(tmp_path / 'node.log', 'w')
    proc = subprocess.Popen([executable_path(package, executable), '--ros-args', '-r',
                             f'__ns:=/{unique_namespace("ign")}'], stdout=log,
                            stderr=subprocess.STDOUT, preexec_fn=_ignoring_sigint)
    sent = _signal_after(proc, 0.3)
    took = _ended_within(proc, sent, END_WITHIN)
    text = (tmp_path / 'node.log').read_text()
    assert took is not None, f'still running {END_WITHIN} s after the SIGINT:\n{text[-1500:]}'
    assert proc.returncode == 0 and 'Traceback' not in text, text[-1500:]


def _bringup(tmp_path, *args) -> subprocess.Popen:
    return subprocess.Popen([executable_path('robcutt_bringup', 'bringup'), '--scenario',
                             'paper_n1', '--run-dir', str(tmp_path / 'run'),
                             *launcher_domain(), *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _pids(run_dir) -> dict:
    try:
        return json.loads((run_dir / 'pids.json').read_text())
    except (OSError, ValueError):
        return {}


@pytest.mark.timeout(300)
def test_sigterm_while_the_launcher_starts_its_nodes_leaves_no_traceback(tmp_path):
    launcher = _bringup(tmp_path, '--quiet')
    run_dir = tmp_path / 'run'
    try:
        deadline = time.monotonic() + 120
        while not _pids(run_dir) and time.monotonic() < deadline and launcher.poll() is None:
            time.sleep(0.01)
        pids = _pids(run_dir)
        assert pids and 'vehicle' not in pids, pids        # the start is under way
        launcher.send_signal(signal.SIGTERM)
        _, err = launcher.communicate(timeout=60)
    finally:
        if launcher.poll() is None:
            launcher.kill()
    assert launcher.returncode == 143, err[-2000:]
    for pid in _pids(run_dir).values():
        assert pid_gone(pid)
    logs = {p.name: p.read_text() for p in run_dir.glob('*.log')}
    assert logs
    for name, text in logs.items():
        assert 'Traceback' not in text and 'KeyboardInterrupt' not in text, (name, text)
    assert 'Traceback' not in err


@pytest.mark.timeout(600)
def test_sigint_during_the_stop_after_the_run_gives_130_after_the_summary(tmp_path):
    """A SIGINT during the drain still gives the summary, then exit 130.

    The run ends at its time limit; once the vehicle has exited (the launcher is stopping the
    chain and the recorder, then drains), SIGINT: the summary still comes, then exit 130.
    """
    launcher = _bringup(tmp_path, '--clock', 'lockstep', '--time-limit', '20', '--json',
                        '--quiet', '--record', str(tmp_path / 'bag'))
    run_dir = tmp_path / 'run'
    try:
        deadline = time.monotonic() + 400
        while 'vehicle' not in _pids(run_dir) and time.monotonic() < deadline:
            assert launcher.poll() is None
            time.sleep(0.05)
        vehicle = _pids(run_dir)['vehicle']
        while not pid_gone(vehicle) and time.monotonic() < deadline:
            time.sleep(0.005)
        assert pid_gone(vehicle) and launcher.poll() is None
        launcher.send_signal(signal.SIGINT)
        out, err = launcher.communicate(timeout=120)
    finally:
        if launcher.poll() is None:
            launcher.kill()
    assert launcher.returncode == 130, err[-2000:]
    assert 'SIGINT after the run ended (time limit), during the stop: exit 130' in err
    summary = json.loads(out)
    assert summary['outcome'] == 'time limit' and summary['sim_time_s'] == pytest.approx(20.0)
    assert 'Traceback' not in err
