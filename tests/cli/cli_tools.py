"""Run an installed executable as a user would, and check a bad-input answer."""
import os
import signal
import subprocess

from robcutt_bringup.launch.processes import executable_path

BRINGUP = 'robcutt_bringup'


def run(package, executable, *args, cwd=None, timeout=60, env=None):
    """Run ``package executable args``; returns the CompletedProcess (text)."""
    return subprocess.run([executable_path(package, executable), *args], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL, env=env)


def interrupt(package, executable, *args, started, timeout=60):
    """Start ``package executable args``, then interrupt it with SIGINT (Ctrl-C).

    Call ``started(proc)`` first (it returns once the run is under way), then send SIGINT and wait
    up to ``timeout`` [s] for the exit.

    Returns the CompletedProcess (text); the process is killed if anything fails first.
    """
    proc = subprocess.Popen([executable_path(package, executable), *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        started(proc)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=timeout)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)


def assert_rejected(proc, *needles, code=2):
    """Exit ``code``, no traceback, and a message holding every needle."""
    out = proc.stdout + proc.stderr
    assert 'Traceback' not in out, out
    assert proc.returncode == code, out
    for needle in needles:
        assert needle in out, out
    return out


def error_line(proc, prog):
    """Return the one ``prog: ...`` reason line on stderr."""
    lines = [ln for ln in proc.stderr.splitlines() if ln.startswith(f'{prog}:')]
    assert len(lines) == 1, proc.stderr
    return lines[0]


def write(tmp_path, name, text):
    path = os.path.join(tmp_path, name)
    with open(path, 'w') as f:
        f.write(text)
    return path
