"""The fin driver's publisher guard, in-process and with no executor spinning.

A dropped foreign command makes its publisher present at once (it does not wait for the
next graph check), and the vehicle runs the graph check from its own steps, so neither
depends on how an executor schedules its timers.
"""
import time

from rclpy.parameter import Parameter

from robcutt_common import topics
from robcutt_common.conversions import ns_to_stamp
from robcutt_msgs.msg import FinCommand
from robcutt_ros import qos
from robcutt_ros.message_source import PublisherGuard, Source
from robcutt_sim.nodes.vehicle_node import GRAPH_CHECK_PERIOD, VehicleNode

ALLOWED, INTRUDER = b'A' * 16, b'B' * 16
OWNERS = {ALLOWED: ('/', 'fin_allocation'), INTRUDER: ('/', 'intruder')}


def _guard(node, taken: list) -> PublisherGuard:
    guard = PublisherGuard(node, FinCommand, topics.FIN_COMMAND, qos.CONTROL,
                           ['/fin_allocation'], taken.append)
    guard.directory.owner = OWNERS.get          # the graph, as the test says it is
    return guard


def test_a_dropped_foreign_command_makes_its_publisher_present_at_once(context):
    import rclpy
    node = rclpy.create_node('guard_under_test', context=context)
    try:
        taken = []
        guard = _guard(node, taken)
        guard._on_message(FinCommand(), Source(ALLOWED, 1, 0))
        assert len(taken) == 1 and not guard.foreign_present
        guard._on_message(FinCommand(), Source(INTRUDER, 1, 0))
        assert len(taken) == 1 and guard.dropped == {'/intruder': 1}
        assert guard.foreign_present            # no check_graph in between
        # the graph lists it: still there; the graph no longer lists it: gone
        guard.directory.publishers = lambda: dict(OWNERS)
        guard.check_graph()
        assert guard.foreign_present
        guard.directory.publishers = lambda: {ALLOWED: OWNERS[ALLOWED]}
        guard.check_graph()
        assert not guard.foreign_present
        guard._on_message(FinCommand(), Source(INTRUDER, 2, 0))
        assert guard.foreign_present and guard.dropped == {'/intruder': 2}
        guard.subscription.destroy()
    finally:
        node.destroy_node()


def test_the_vehicle_checks_the_graph_before_its_steps_with_no_executor(context):
    vehicle = VehicleNode(context=context, namespace='fin_guard_steps',
                          parameter_overrides=[Parameter('node.clock_mode',
                                                         value='lockstep')])
    try:
        vehicle.autostart()
        checks = []
        vehicle.fin_guard.check_graph = lambda: checks.append(time.monotonic())
        start = time.monotonic()
        steps = 0
        while len(checks) < 4 and time.monotonic() - start < 20.0:   # a deadline
            vehicle.advance()
            steps += 1
        assert len(checks) == 4, f'{len(checks)} graph checks in {steps} steps'
        # the first step checks at once, then at most one check per period of wall time
        assert checks[0] - start < GRAPH_CHECK_PERIOD
        gaps = [b - a for a, b in zip(checks, checks[1:])]
        # the vehicle reads the clock a few microseconds before the check records it
        assert all(g >= GRAPH_CHECK_PERIOD - 1e-3 for g in gaps), gaps
        assert steps > 3 * len(checks)          # many steps between two checks
        # a fresh, finite command drives the fins, unless a foreign publisher is there
        for foreign in (False, True):
            cmd = FinCommand()
            cmd.header.stamp.sec, cmd.header.stamp.nanosec = ns_to_stamp(vehicle.stamp_ns())
            cmd.freq_left, cmd.freq_right, cmd.amplitude, cmd.phase = 1.2, 1.0, 0.5, 0.7
            vehicle._on_fin_command(cmd)
            vehicle.fin_guard.foreign_present = foreign
            vehicle.advance()
            assert vehicle.fins_safe is foreign
    finally:
        vehicle.destroy_node()
