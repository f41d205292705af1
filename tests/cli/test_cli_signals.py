"""Ctrl-C in the command-line tools: answered at once, one line, no traceback.

Issue 22, defect 13: ``sweep --runs 1000000000000`` planned every run in memory first,
did not answer a Ctrl-C for 60 s, then printed a KeyboardInterrupt traceback. Now the
run count is bounded, and a Ctrl-C while a sweep checks its runs, or while its workers
run them, ends it with ``sweep: interrupted (SIGINT)`` and exit 130 (the workers leave
the signal to the parent, which ends the pool).
"""
import signal
import subprocess
import time

import pytest

from robcutt_bringup.launch.processes import executable_path

pytestmark = pytest.mark.slow


def _sweep(*args) -> subprocess.Popen:
    return subprocess.Popen([executable_path('robcutt_bringup', 'sweep'), *args,
                             '--no-progress'], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _interrupt(proc, after: float) -> tuple:
    """SIGINT ``proc`` ``after`` s from now; (exit code, stderr).

    It must end within the 60 s it took before to answer at all.
    """
    try:
        due = time.monotonic() + after
        while time.monotonic() < due and proc.poll() is None:
            time.sleep(0.05)
        assert proc.poll() is None, proc.communicate()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return proc.returncode, err


@pytest.mark.timeout(300)
def test_a_ctrl_c_while_a_large_sweep_checks_its_runs_is_answered():
    """A Ctrl-C while a large sweep checks its runs is answered.

    100 000 runs, each with its own drawn lookahead: checking them all takes minutes; the
    SIGINT comes 3 s after the start.
    """
    proc = _sweep('--runs', '100000', '--draw', 'guidance.lookahead=uniform(0.2,0.4)')
    code, err = _interrupt(proc, 3.0)    # well inside the check of 100 000 runs
    assert code == 130, err[-2000:]
    assert 'Traceback' not in err and err.strip().splitlines()[-1].startswith(
        'sweep: interrupted (SIGINT)'), err[-2000:]


@pytest.mark.timeout(300)
def test_a_ctrl_c_while_the_workers_run_ends_the_pool_quietly():
    proc = _sweep('--runs', '4', '--jobs', '2', '--time-limit', '600')
    assert proc.stdout.readline().strip()       # the machine line: the pool starts next
    code, err = _interrupt(proc, 3.0)
    assert code == 130, err[-2000:]
    assert 'Traceback' not in err and 'KeyboardInterrupt' not in err, err[-2000:]
    assert err.strip().splitlines()[-1].startswith('sweep: interrupted (SIGINT)'), err
