"""Helpers of the topic-level tests: a private rclpy context, deadline loops, nodes
started from their `ros2 run` location. Imported by the tests as a plain module."""
from __future__ import annotations

import os
import signal
import subprocess
import time

import rclpy
import yaml
from rclpy.executors import SingleThreadedExecutor

from robcutt_bringup.processes import executable_path


class Probe:
    """A test-side node in its own context, with a deadline-based spin."""

    def __init__(self, name: str, namespace: str = ''):
        self.context = rclpy.context.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, namespace=namespace, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def spin_until(self, condition, timeout: float, processes=()) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if condition():
                return True
            self.executor.spin_once(timeout_sec=0.02)
            for p in processes:
                assert p.poll() is None, f'node process exited with {p.returncode}'
        return condition()

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def start_node(package: str, executable: str, namespace: str, params: dict, tmp_path,
               name: str | None = None) -> subprocess.Popen:
    """Start one node process from <prefix>/lib/<pkg>/<exe> with a parameter file."""
    path = tmp_path / f'{executable}.params.yaml'
    path.write_text(yaml.safe_dump({'/**': {'ros__parameters': params}}))
    log = open(tmp_path / f'{executable}.log', 'w')
    args = [executable_path(package, executable), '--ros-args', '-r', f'__ns:=/{namespace}',
            '--params-file', str(path)]
    if name:
        args += ['-r', f'__node:={name}']
    return subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)


def stop(process: subprocess.Popen, timeout: float = 5.0) -> int:
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGINT)
        try:
            process.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
    return process.returncode


def unique_namespace(prefix: str) -> str:
    return f'{prefix}_{os.getpid()}_{int(time.monotonic() * 1000) % 100000}'
