"""A lean graph: the diagnostics-only topics cost nothing nobody reads.

1. ControllerState is published only while subscribed, and the control path (the effort)
   is the same either way.
2. The vehicle's applied_wrench: only while subscribed, at every n-th step
   (``node.applied_wrench_decimation``); the plant steps the same either way.
3. The launcher's monitor subscribes only to the topics of its summary, and still names a
   second publisher on the others (pose, efforts, applied_wrench), from the graph.
"""
import gc
import subprocess
import time

from geometry_msgs.msg import PoseStamped, WrenchStamped
from graph_tools import unique_namespace
from nav_msgs.msg import Odometry
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from robcutt_bringup.launch.graph_monitor import GraphMonitor, MONITOR, SUMMARY_TOPICS
from robcutt_bringup.launch.launch_plan import EXPECTED_PUBLISHERS
from robcutt_bringup.launch.processes import executable_path
from robcutt_common import topics
from robcutt_common.conversions import ns_to_stamp, stamp_to_ns
from robcutt_control.nodes.controller_node import ControllerNode, DEPTH
from robcutt_msgs.msg import ControllerState, GuidanceSetpoint
from robcutt_ros import qos
from robcutt_ros.message_source import SourcedSubscription
from robcutt_sim.defaults import vehicle_defaults
from robcutt_sim.nodes.vehicle_node import VehicleNode
from robcutt_sim.vehicle import SimulatedVehicle

pytestmark = pytest.mark.graph


class CountingPublisher:
    """The node's state publisher, counting what it is asked to send."""

    def __init__(self, pub):
        self.pub, self.sent = pub, 0

    def get_subscription_count(self) -> int:
        return self.pub.get_subscription_count()

    def publish(self, msg) -> None:
        self.sent += 1
        self.pub.publish(msg)


def _close(nodes: list) -> None:
    """Destroy the test's nodes, then its context."""
    for n in reversed(nodes):
        n.destroy_node()
    rclpy.try_shutdown()


@pytest.fixture(autouse=True)
def _no_node_left():
    """No node of a test stays in the domain's graph after it.

    A later launcher on this domain (``--domain-id``) would refuse one with a robcutt node's name.
    A destroyed lifecycle node stays in the graph until its object is collected (rclpy's lifecycle
    services form reference cycles), so collect once the test's frame is gone.
    """
    yield
    gc.collect()


def _stamp(msg) -> int:
    return stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)


def _spin_until(executor, condition, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, what
        executor.spin_once(timeout_sec=0.05)


def _listened(node, nodes: list, counted: str) -> tuple:
    """Spin ``node`` beside a listener node, counting the publisher ``counted``.

    Both are kept in ``nodes`` for :func:`_close`; the node's publisher attribute ``counted`` is
    replaced by a CountingPublisher.

    Returns (executor, listener).
    """
    listener = Node('lean_listener')
    nodes.append(listener)
    executor = SingleThreadedExecutor()
    for n in (node, listener):
        executor.add_node(n)
    setattr(node, counted, CountingPublisher(getattr(node, counted)))
    return executor, listener


def _feed(ctrl, k: int) -> None:
    sp, od = GuidanceSetpoint(), Odometry()
    for m in (sp, od):
        m.header.stamp.sec, m.header.stamp.nanosec = ns_to_stamp((k + 1) * 50_000_000)
    sp.depth, od.pose.pose.position.z = 0.5, 0.3 + 0.001 * k
    ctrl._input('setpoint', sp)
    ctrl._input('odometry', od)


def test_controller_state_only_while_somebody_subscribes():
    ns = unique_namespace('lean')
    rclpy.init(args=['--ros-args', '-r', f'__ns:=/{ns}', '-p', 'node.stale_timeout:=1e10'])
    nodes = []
    try:
        ctrl = ControllerNode(DEPTH)
        nodes.append(ctrl)
        ctrl.autostart()                    # managed: configure + activate (publishers made)
        executor, listener = _listened(ctrl, nodes, 'pub_state')
        for k in range(10):                 # nobody subscribes to depth/state
            _feed(ctrl, k)
        efforts = [_stamp(ctrl.last_outputs[0])]
        assert efforts == [10 * 50_000_000]          # the control path ran every step
        assert ctrl.pub_state.sent == 0
        states = []
        listener.create_subscription(ControllerState, f'/{ns}/{topics.DEPTH_STATE}',
                                     states.append, qos.CONTROL)
        _spin_until(executor, lambda: ctrl.pub_state.get_subscription_count() > 0, 20,
                    'the state subscription never matched')
        for k in range(10, 20):
            _feed(ctrl, k)
        assert ctrl.pub_state.sent == 10
        _spin_until(executor, lambda: len(states) >= 10, 20,
                    'fewer than 10 states arrived within 20 s')
        assert [_stamp(s) for s in states] == [(k + 1) * 50_000_000 for k in range(10, 20)]
        assert all(s.channel == ControllerState.DEPTH and not s.safe for s in states)
    finally:
        _close(nodes)


@pytest.mark.parametrize('decimation', [1, 3])
def test_applied_wrench_only_while_subscribed_and_at_every_nth_step(decimation):
    ns = unique_namespace('lean_wrench')
    rclpy.init(args=['--ros-args', '-r', f'__ns:=/{ns}', '-p', 'node.clock_mode:=lockstep',
                     '-p', f'node.applied_wrench_decimation:={decimation}'])
    nodes = []
    try:
        vehicle = VehicleNode()
        nodes.append(vehicle)
        vehicle.autostart()                  # managed: configure + activate
        h = vehicle._params.period
        executor, listener = _listened(vehicle, nodes, 'pub_wrench')
        for _ in range(12):                  # nobody subscribes to applied_wrench
            vehicle.advance()
        assert vehicle.pub_wrench.sent == 0
        got = []
        sub = SourcedSubscription(listener, WrenchStamped, f'/{ns}/{topics.APPLIED_WRENCH}',
                                  qos.OBSERVER, lambda m, src: got.append((m, src)))
        _spin_until(executor, lambda: vehicle.pub_wrench.get_subscription_count() > 0, 20,
                    'the applied_wrench subscription never matched')
        for _ in range(12):                  # steps 13 .. 24
            vehicle.advance()
        want = [k for k in range(13, 25) if k % decimation == 0]
        assert vehicle.pub_wrench.sent == len(want)
        _spin_until(executor, lambda: len(got) >= len(want), 20,
                    f'{len(got)} of {len(want)} applied_wrench messages arrived')
        assert [_stamp(m) for m, _ in got] == [round(k * h * 1e9) for k in want]
        # the writer's own count: nothing was sent before the subscriber came
        assert [src.sequence for _, src in got] == list(range(1, len(want) + 1))
        # the same plant, stepped 24 times with the safe command (no command received)
        plant = SimulatedVehicle(vehicle_defaults(), vehicle.settings.seed)
        for _ in range(24):
            plant.step(vehicle._safe)
        assert vehicle.vehicle.true_state.tolist() == plant.true_state.tolist()
        last = got[-1][0].wrench
        assert [last.force.x, last.force.z, last.torque.z] == plant.last_tau.tolist()
        sub.destroy()
    finally:
        _close(nodes)


@pytest.mark.parametrize('value', ['0', '-2'])
def test_a_bad_applied_wrench_decimation_stops_the_vehicle_naming_it(value):
    out = subprocess.run([executable_path('robcutt_sim', 'vehicle'), '--ros-args', '-p',
                          f'node.applied_wrench_decimation:={value}'],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2, out.stderr + out.stdout
    text = out.stderr + out.stdout
    assert f'applied_wrench_decimation = {value} steps: must be >= 1 steps' in text
    assert 'Traceback' not in text


def test_the_monitor_takes_only_its_summary_topics_and_checks_the_rest_from_the_graph():
    ns = unique_namespace('lean_monitor')
    rclpy.init(args=['--ros-args', '-r', f'__ns:=/{ns}'])
    nodes = []
    try:
        monitor = GraphMonitor(EXPECTED_PUBLISHERS)
        intruder = Node('intruder', namespace=f'/{ns}')
        observer = Node('observer')
        nodes += [monitor, intruder, observer]
        executor = SingleThreadedExecutor()
        for n in (monitor, intruder, observer):
            executor.add_node(n)
        unsubscribed = (topics.POSE, topics.APPLIED_WRENCH, topics.SURGE_EFFORT,
                        topics.HEADING_EFFORT, topics.DEPTH_EFFORT)
        assert set(unsubscribed) | set(SUMMARY_TOPICS) == set(EXPECTED_PUBLISHERS)

        def subscribed(topic: str) -> bool:
            return any(i.node_name == MONITOR for i in
                       observer.get_subscriptions_info_by_topic(f'/{ns}/{topic}'))
        _spin_until(executor, lambda: all(subscribed(t) for t in SUMMARY_TOPICS), 20,
                    'the monitor never showed its summary subscriptions')
        assert not any(subscribed(t) for t in unsubscribed)
        # silent publishers of another node: seen in the graph, no message needed
        for topic, msg_type in ((topics.POSE, PoseStamped), (topics.SURGE_EFFORT, WrenchStamped),
                                (topics.APPLIED_WRENCH, WrenchStamped)):
            intruder.create_publisher(msg_type, topic, qos.CONTROL)
        reported = []
        want = {(f'/{ns}/{t}', f'/{ns}/intruder', f'/{ns}/vehicle' if t != topics.SURGE_EFFORT
                 else f'/{ns}/surge_controller')
                for t in (topics.POSE, topics.SURGE_EFFORT, topics.APPLIED_WRENCH)}

        def all_reported() -> bool:
            reported.extend(monitor.check_graph())
            return set(reported) >= want
        _spin_until(executor, all_reported, 20, 'the intruder was not named')
        assert sorted(reported) == sorted(want)      # each once, nothing else
        assert monitor.check_graph() == []
        assert monitor.foreign_publishers() == {
            f'/{ns}/{t}': [f'/{ns}/intruder'] for t in
            sorted((topics.POSE, topics.SURGE_EFFORT, topics.APPLIED_WRENCH))}
        assert monitor.foreign_messages() == {}       # none sent, none counted
    finally:
        _close(nodes)
