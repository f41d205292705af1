"""A node's stop is bounded, and a node that does not stop can say where it is stuck.

Why: the kernel's SIGTERM is all a node gets when its launcher is SIGKILLed; nobody is left
to SIGKILL a node whose stop hangs (robcutt_ros.node_main, STOP_DEADLINE).
"""
import signal
import subprocess
import sys
import time

from graph_tools import start_node, stop, unique_namespace, wait_for_line
import pytest

pytestmark = pytest.mark.graph


def test_a_stop_that_hangs_ends_at_its_deadline_with_the_stacks():
    deadline = 0.5   # [s]
    code = ('import time\n'
            'from robcutt_ros.node_main import arm_stop_deadline\n'
            f'arm_stop_deadline({deadline})\n'
            'arm_stop_deadline(60.0)   # a second call keeps the first deadline\n'
            'def stuck_in_the_stop():\n'
            '    time.sleep(60)\n'
            'stuck_in_the_stop()\n')
    started = time.monotonic()
    done = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                          timeout=30)
    elapsed = time.monotonic() - started
    assert done.returncode == 1
    assert 'Timeout (0:00:00.500000)!' in done.stderr
    assert 'stuck_in_the_stop' in done.stderr          # the stack says where
    assert elapsed >= deadline


def test_sigusr1_writes_the_stacks_to_the_log_and_the_node_goes_on(tmp_path):
    ns = unique_namespace('stacks')
    proc = start_node('robcutt_guidance', 'guidance', ns, {}, tmp_path)
    log = tmp_path / 'guidance.log'
    try:
        wait_for_line(log, 'active')            # spinning (autostart)
        proc.send_signal(signal.SIGUSR1)
        wait_for_line(log, 'most recent call first')
        assert proc.poll() is None              # the dump did not stop it
    finally:
        code = stop(proc)
    assert code == 0, log.read_text()[-2000:]
