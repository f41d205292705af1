"""Helpers of the topic-level tests.

A private rclpy context, deadline loops, nodes started from their `ros2 run` location. Imported by
the tests as a plain module.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import time

from geometry_msgs.msg import PoseStamped
import rclpy
from rclpy.executors import SingleThreadedExecutor
from robcutt_bringup.launch.processes import executable_path
from robcutt_common import topics
from robcutt_common.conversions import stamp_to_ns
from robcutt_guidance.helix_msg import helix_to_msg
from robcutt_msgs.msg import GuidanceSetpoint, HelicalPath
from robcutt_ros import qos
import yaml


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


def call_service(probe, proc, srv_type, name: str, request, timeout: float = 30.0):
    """Call service ``name`` from the probe once it is ready; return the response.

    Node process ``proc`` must stay up.

    A request unanswered for ``ATTEMPT`` s is sent again, as the launcher's lifecycle driver
    does: ``service_is_ready()`` says the client matched the server, not that the server
    matched the client's reply reader, and on a loaded machine the reply can go out before
    it has, and is lost (a CI run waited 10 s for one ``get_parameters`` answer). The
    requests of these tests are idempotent (a get, or a set to one value).
    """
    from robcutt_bringup.launch.lifecycle_driver import ATTEMPT
    client = probe.node.create_client(srv_type, name)
    deadline = time.monotonic() + timeout
    assert probe.spin_until(client.service_is_ready, timeout, [proc]), f'{name}: not ready'
    while True:
        future = client.call_async(request)
        wait = min(ATTEMPT, deadline - time.monotonic())
        if probe.spin_until(future.done, max(0.0, wait), [proc]):
            return future.result()
        client.remove_pending_request(future)
        assert time.monotonic() < deadline, f'{name}: no answer within {timeout} s'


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


def launcher_pids(run_dir, timeout: float = 60.0, want: str = 'vehicle') -> dict:
    """Return the launcher's ``<run-dir>/pids.json`` (node -> pid) once it lists ``want``."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            pids = json.loads((run_dir / 'pids.json').read_text())
            if want in pids:
                return pids
        except (OSError, ValueError):
            pass
        time.sleep(0.1)
    raise AssertionError(f'the launcher did not start the {want} within {timeout} s')


def wait_for_line(path, text: str, timeout: float = 60.0) -> None:
    """Wait until the log file ``path`` contains ``text``."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            if text in path.read_text():
                return
        except OSError:
            pass
        time.sleep(0.1)
    raise AssertionError(f'{path.name} never said {text!r}')


def launcher_domain() -> list:
    """Arguments that put a launcher on this test run's domain, so a ``Probe`` sees its graph.

    ``--allow-shared-domain``: earlier tests of this run create robcutt nodes in-process
    (unique namespaces) in the same domain, and their participants can outlive the test in
    the discovery graph; the launcher would refuse the domain for them.
    """
    return ['--domain-id', os.environ['ROS_DOMAIN_ID'], '--allow-shared-domain']


def tracking_commands(probe, namespace: str = 'robcutt') -> list:
    """Return a list that fills with the tracking ``FinCommand``s of the graph in ``namespace``.

    A condition to wait on: the control loop is running.
    """
    from robcutt_common import topics
    from robcutt_msgs.msg import FinCommand
    from robcutt_ros import qos
    got: list = []
    probe.node.create_subscription(
        FinCommand, f'/{namespace}/{topics.FIN_COMMAND}',
        lambda m: got.append(m) if m.mode == FinCommand.MODE_TRACKING else None, qos.CONTROL)
    return got


def pid_gone(pid: int) -> bool:
    """No process ``pid`` any more."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    return False


def sigint_when_tracking(launcher: subprocess.Popen, probe, seen: list, run_dir,
                         want: str = 'vehicle', commands: int = 100) -> str:
    """SIGINT the launcher once ``seen`` holds ``commands`` tracking commands.

    ``seen`` is a :func:`tracking_commands` list; that many commands are several seconds of the
    loop at 20 Hz. Asserts that the launcher exits 130 within its stop bounds plus 2 s and that
    every child it started is gone; returns its stderr.
    """
    from robcutt_bringup.launch.launcher import STOP_GRACE, STOP_TIMEOUT
    try:
        pids = launcher_pids(run_dir, want=want)
        assert probe.spin_until(lambda: len(seen) >= commands, 120, [launcher])
        t0 = time.monotonic()
        launcher.send_signal(signal.SIGINT)
        _, err = launcher.communicate(timeout=15)
        elapsed = time.monotonic() - t0
    finally:
        if launcher.poll() is None:
            launcher.kill()
    assert launcher.returncode == 128 + signal.SIGINT, err
    assert elapsed < STOP_GRACE + STOP_TIMEOUT + 2.0, f'{elapsed:.2f} s: {err[-1500:]}'
    assert all(pid_gone(pid) for pid in pids.values())
    return err


def bag_stamps(reader, suffix: str, keep=lambda m: True) -> list:
    """Sorted distinct header stamps (sec, nanosec) of ``/robcutt/<suffix>`` in ``reader``.

    ``reader`` is a rosbags ``AnyReader``; only the messages for which ``keep(msg)`` count.
    """
    conns = [c for c in reader.connections if c.topic == f'/robcutt/{suffix}']
    return sorted({(m.header.stamp.sec, m.header.stamp.nanosec) for m in
                   (reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages(conns))
                   if keep(m)})


def first_per_stamp(messages) -> dict:
    """Map each header stamp [ns] to its first message: ``{stamp: message}``.

    A node re-sends its last output on a repeated input.
    """
    out: dict = {}
    for m in messages:
        out.setdefault(stamp_to_ns(m.header.stamp.sec, m.header.stamp.nanosec), m)
    return out


def guidance_io(probe, namespace: str, helix) -> tuple:
    """Wire ``probe`` to the guidance node in ``namespace``.

    Publish ``helix`` (a :func:`generate_helix` result) on its latched path topic and collect its
    setpoints.

    Returns (the setpoints, a list that fills as they arrive; the pose publisher).
    """
    got: list = []
    probe.node.create_subscription(GuidanceSetpoint, f'/{namespace}/{topics.SETPOINT}',
                                   got.append, qos.CONTROL)
    path_pub = probe.node.create_publisher(HelicalPath, f'/{namespace}/{topics.HELICAL_PATH}',
                                           qos.LATCHED)
    pose_pub = probe.node.create_publisher(PoseStamped, f'/{namespace}/{topics.POSE}',
                                           qos.CONTROL)
    path_pub.publish(helix_to_msg(helix, HelicalPath().header))
    return got, pose_pub


GRAPH_NODES = (('path_generator', 'robcutt_guidance'), ('guidance', 'robcutt_guidance'),
               ('surge_controller', 'robcutt_control'),
               ('heading_controller', 'robcutt_control'),
               ('depth_controller', 'robcutt_control'), ('fin_allocation', 'robcutt_control'),
               ('vehicle', 'robcutt_sim'))


def start_realtime_graph(namespace: str, tmp_path, scenario: str = 'paper_n1',
                         common: dict | None = None) -> dict:
    """Start the seven nodes of a scenario as processes in real time; return name -> Popen.

    The vehicle runs on its wall-clock timer; each node gets ``common`` added to its parameters.
    """
    from robcutt_bringup.scenario import load_scenario
    sc = load_scenario(scenario)
    procs = {}
    for name, package in GRAPH_NODES:
        params = dict(sc.parameters[name], **(common or {}))
        if name == 'vehicle':
            params['node'] = dict(params.get('node', {}), clock_mode='realtime', seed=1)
        if name == 'path_generator':
            params['mission'] = {'landing_threshold': sc.metrics.landing_threshold,
                                 'landing_dwell': sc.metrics.landing_dwell}
        procs[name] = start_node(package, name, namespace, params, tmp_path)
    return procs
