"""The launcher's supervisor: processes, restarts, stop signals and the ordered stop.

Ctrl-C / SIGTERM only set a flag (:data:`STOP`) that :func:`spin` checks after each
spin, raising :class:`Interrupted` there and nowhere else: a handler that raised could
surface inside rclpy's ``take_message`` and crash the launcher. The order the nodes
start in is :mod:`robcutt_bringup.launch.start_order`'s.
"""
from __future__ import annotations

import json
import os
import signal
import sys
import time

import rclpy
from rclpy.signals import SignalHandlerOptions

from robcutt_bringup.launch.goal_client import GoalClient
from robcutt_bringup.launch.graph_monitor import GraphMonitor
from robcutt_bringup.launch.lifecycle_driver import LifecycleDriver
from robcutt_bringup.launch.processes import stop_all
from robcutt_ros.node_main import make_executor

STOP_TIMEOUT = 1.5        # [s] per shutdown group before SIGKILL
STOP_GRACE = 0.3          # [s] at most between the vehicle's SIGINT and the chain's
RECORDER_STOP_TIMEOUT = 15.0   # [s] the recorder drains and finishes the bag: not killed early
NEVER_RESTARTED = ('vehicle', 'recorder')   # their exit always ends the run


class Interrupted(Exception):
    def __init__(self, signum: int):
        self.signum = signum


class StopRequest:
    """SIGINT/SIGTERM -> a flag, checked by the run loop between spins.

    The handler only records the signal: raising from it could surface inside rclpy's
    ``take_message`` (a pybind11 call) and crash the launcher with a RuntimeError.
    """

    def __init__(self):
        self.signum: int | None = None

    def __call__(self, signum, frame) -> None:
        if self.signum is None:
            self.signum = signum

    def check(self) -> None:
        if self.signum is not None:
            raise Interrupted(self.signum)


STOP = StopRequest()


def spin(executor, timeout: float) -> None:
    """Spin once, then check for a stop (the only place Interrupted is raised)."""
    executor.spin_once(timeout_sec=timeout)
    STOP.check()


class GraphSession:
    """The launcher's own ROS side, opened in order, closed by ``close()``.

    Its signal handlers, the context, the monitor node and its executor, the lifecycle
    and goal clients.
    """

    def __init__(self, namespace: str, expected: dict, names: list, goal: bool,
                 steps_path: str | None = None):
        STOP.signum = None
        # The handler stays installed until close(): a second Ctrl-C while stopping
        # must not raise in the middle of the stop or the summary.
        self.handlers = {s: signal.signal(s, STOP) for s in (signal.SIGINT, signal.SIGTERM)}
        # The launcher handles SIGINT/SIGTERM itself (stop the nodes in order, finish the
        # bag); rclpy's own handler would shut the context down under it.
        rclpy.init(args=['--ros-args', '-r', f'__ns:=/{namespace}'],
                   signal_handler_options=SignalHandlerOptions.NO)
        self.monitor = GraphMonitor(expected, steps_path)
        self.executor = make_executor()     # $ROBCUTT_EXECUTOR, as the nodes
        self.executor.add_node(self.monitor)
        self.goal_client = GoalClient(self.monitor, spin=spin) if goal else None
        self.lifecycle = LifecycleDriver(self.monitor, names, spin=spin)

    def close(self) -> None:
        self.monitor.destroy_node()
        rclpy.try_shutdown()
        for s, h in self.handlers.items():
            signal.signal(s, h)


class Supervisor:
    """The started processes (``started``, in start order): start, restart, stop.

    ``on_node_exit`` 'restart' restarts a control-chain node that exits, at most
    ``max_restarts`` times in the run; otherwise (and for the vehicle and the recorder)
    an exit ends the run. ``<run_dir>/pids.json`` follows every start.
    """

    def __init__(self, env: dict, run_dir: str, say, on_node_exit: str = 'stop',
                 max_restarts: int = 0):
        self.env, self.run_dir, self.say = env, run_dir, say
        self.on_node_exit, self.max_restarts = on_node_exit, max_restarts
        self.started: list = []
        self.restarts = 0

    def start(self, process, write_pids: bool = True) -> None:
        process.start(self.env)
        self.started.append(process)
        if write_pids:
            self.write_pids()

    def write_pids(self) -> None:
        """Write ``<run-dir>/pids.json``: node name -> process id, for operators and tests.

        Written to a temporary file and renamed, so a reader never sees half a file.
        """
        path = os.path.join(self.run_dir, 'pids.json')
        with open(path + '.tmp', 'w') as f:
            json.dump({p.name: p.process.pid for p in self.started}, f)
        os.replace(path + '.tmp', path)

    def _may_restart(self, process) -> bool:
        return (self.on_node_exit == 'restart' and process.name not in NEVER_RESTARTED
                and self.restarts < self.max_restarts)

    def exited(self, bring_up_again=lambda process: None) -> tuple | None:
        """Return (name, exit code) of the first process that exited on its own, or None.

        One the policy restarts is started again, and ``bring_up_again(process)`` then
        brings its node up (it may raise TransitionFailed).
        """
        for p in self.started:
            code = p.poll()
            if code is None or p.stopping:
                continue
            if not self._may_restart(p):
                return p.name, code
            self.restarts += 1
            print(f'bringup: node {p.name} exited with code {code}; restarting it '
                  f'({self.restarts}/{self.max_restarts})', file=sys.stderr, flush=True)
            p.start(self.env)
            self.write_pids()
            bring_up_again(p)
        return None

    def stop(self) -> dict:
        """Stop every started process in order; return name -> exit code.

        The beat (the vehicle) first, so nothing new enters the chain (it stops stepping
        within one spin of its SIGINT); then, once it exited or after STOP_GRACE, the
        chain and the recorder together: the recorder drains its queues until they stay
        empty (0.2 s) before it finishes the bag, so it still takes the chain's last
        messages.
        """
        vehicle = [p for p in self.started if p.name == 'vehicle']
        rest = [p for p in self.started if p.name != 'vehicle']
        t_stop = time.monotonic()
        codes = stop_all([vehicle, rest], STOP_TIMEOUT, STOP_GRACE,
                         {'recorder': RECORDER_STOP_TIMEOUT})
        stopped = [p for p in self.started if p.stop_time is not None]
        self.say('bringup: stopped ' + ', '.join(f'{p.name} {p.stop_time - t_stop:.2f} s'
                                                 for p in stopped))
        return codes
