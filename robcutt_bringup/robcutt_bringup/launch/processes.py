"""Node processes of one run: start each from its ``ros2 run`` location, supervise, stop.

Each node runs as its own OS process, started exactly as ``ros2 run <pkg> <exe>``
would: the executable ``<prefix>/lib/<pkg>/<exe>`` of the package's ament prefix.
Children get their own process group, so a Ctrl-C in the terminal reaches only the
launcher, which then stops them in order.

Priorities: the recorder runs ``OBSERVER_NICE`` steps nicer than the control chain, so
load delays it and not the loop (the launcher does not: its monitor takes one small
record per step, and a niced launcher delayed its supervision and its stop under
load); ``bringup --realtime-priority N`` starts the
control chain under ``SCHED_FIFO`` priority N, once :func:`realtime_refusal` found that
this user may.
"""
from __future__ import annotations

import ctypes
import dataclasses
import os
import signal
import subprocess
import sys
import time

from ament_index_python.packages import get_package_prefix
from robcutt_common.stop_signals import block_in_child


def _terminate_with_parent() -> None:
    """Ask the kernel to end this process with its parent (run in the child).

    Get SIGTERM if the launcher dies (even by SIGKILL), so no node is left running without its
    supervisor (Linux prctl PR_SET_PDEATHSIG). SIGINT and SIGTERM start blocked: the node's
    entry point unblocks them once its handler is in place (robcutt_common.stop_signals), so
    a stop sent while its interpreter starts is held, not lost or raised inside ``site``.
    """
    libc = ctypes.CDLL('libc.so.6', use_errno=True)
    libc.prctl(1, signal.SIGTERM)   # PR_SET_PDEATHSIG = 1
    block_in_child()


OBSERVER_NICE = 10   # nice increment of the recorder


def realtime_refusal(priority: int, user=None, python: str = sys.executable) -> str | None:
    """Why this user may not run a process under SCHED_FIFO ``priority``; None if it may.

    Tried in a short-lived child, so nothing here changes (``user``, ``python``: run it
    as that user, with that interpreter; for tests).
    """
    code = (f'import os; os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param({priority}))')
    try:
        out = subprocess.run([python, '-c', code], capture_output=True, text=True,
                             timeout=30, user=user)
    except (OSError, subprocess.SubprocessError) as exc:
        return f'cannot test it ({exc})'
    if out.returncode == 0:
        return None
    reason = (out.stderr.strip().splitlines() or ['refused'])[-1].split(': ', 1)[-1]
    reason = reason.split('] ', 1)[-1] if reason.startswith('[Errno') else reason
    return (f'{reason}: real-time scheduling needs CAP_SYS_NICE or an RLIMIT_RTPRIO of at '
            f'least {priority} (ulimit -r; /etc/security/limits.conf rtprio)')


def executable_path(package: str, executable: str) -> str:
    """Where ``ros2 run package executable`` finds the program."""
    path = os.path.join(get_package_prefix(package), 'lib', package, executable)
    if not os.access(path, os.X_OK):
        raise FileNotFoundError(f'{package} {executable}: no executable at {path}')
    return path


@dataclasses.dataclass
class NodeProcess:
    name: str
    package: str
    executable: str
    ros_args: list
    log_path: str
    process: subprocess.Popen | None = None
    stopping: bool = False
    stop_time: float | None = None   # time.monotonic() when it was seen to have exited
    arguments: list = dataclasses.field(default_factory=list)   # before --ros-args
    nice: int = 0                    # nice increment (the recorder: OBSERVER_NICE)
    fifo_priority: int | None = None   # SCHED_FIFO priority (--realtime-priority)

    def _prepare_child(self) -> None:
        """Run in the child before exec: die with the launcher, then the priority."""
        _terminate_with_parent()
        if self.nice:
            os.nice(self.nice)
        if self.fifo_priority is not None:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(self.fifo_priority))

    def start(self, env: dict) -> None:
        cmd = [executable_path(self.package, self.executable), *self.arguments, '--ros-args',
               *self.ros_args]
        log = open(self.log_path, 'a')   # a restart appends to the same log
        self.process = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT,
                                        stdin=subprocess.DEVNULL, start_new_session=True,
                                        preexec_fn=self._prepare_child)
        log.close()

    def poll(self):
        return None if self.process is None else self.process.poll()

    def signal(self, sig) -> None:
        if self.process is not None and self.process.poll() is None:
            self.stopping = True
            try:
                os.killpg(self.process.pid, sig)
            except ProcessLookupError:
                pass

    def log_tail(self, lines: int = 5) -> str:
        try:
            with open(self.log_path) as f:
                return ''.join(f.readlines()[-lines:])
        except OSError:
            return ''


def stop_all(groups: list, timeout: float, grace: float | None = None,
             timeouts: dict | None = None) -> dict:
    """Stop the groups of processes in order.

    SIGINT, then SIGKILL ``timeout`` s later (``timeouts``: name -> a longer or shorter one for
    that process).

    A group gets its SIGINT once every process of the group before it has exited, or,
    with ``grace``, at the latest ``grace`` s after that group's SIGINT (a node stops
    publishing well before its process has finished exiting, which takes a second on
    a loaded machine). Returns name -> exit code.
    """
    codes = {}
    signalled = []                       # (group, SIGKILL deadline)
    for group in groups:
        if signalled:
            before, kill_at = signalled[-1]
            until = kill_at if grace is None else min(kill_at, time.monotonic() + grace)
            while time.monotonic() < until and any(
                    p.process is not None and p.process.poll() is None for p in before):
                time.sleep(0.01)
        for p in group:
            p.signal(signal.SIGINT)
        signalled.append((group, time.monotonic() + timeout))
    for group, kill_at in signalled:
        for p in group:
            if p.process is None:
                continue
            own = (timeouts or {}).get(p.name)
            if own is not None:
                kill_at_p = kill_at - timeout + own
            else:
                kill_at_p = kill_at
            try:
                p.process.wait(max(0.0, kill_at_p - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.signal(signal.SIGKILL)
                p.process.wait()
            codes[p.name] = p.process.returncode
            p.stop_time = time.monotonic()
    return codes
