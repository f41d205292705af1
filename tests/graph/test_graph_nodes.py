"""Each node in isolation: feed its input topics, its outputs equal the pure module's."""
import math

from geometry_msgs.msg import PointStamped, PoseStamped, WrenchStamped
from graph_tools import first_per_stamp, guidance_io, start_node, stop, unique_namespace
from nav_msgs.msg import Odometry, Path
import numpy as np
import pytest
from robcutt_common import topics
from robcutt_common.conversions import (ns_to_stamp, quaternion_to_yaw, stamp_to_ns,
                                        yaw_to_quaternion)
from robcutt_common.fin import FinSetpoint
from robcutt_control.adrc.controllers import HeadingADRC
from robcutt_control.allocation.allocator import FinAllocator
from robcutt_control.allocation.rate_limit import FinRateLimiter
from robcutt_control.defaults import adrc_defaults, allocation_defaults
from robcutt_guidance.defaults import los_defaults
from robcutt_guidance.helix import generate_helix
from robcutt_guidance.los import LosGuidance
from robcutt_msgs.msg import ControllerState, FinCommand, GuidanceSetpoint, HelicalPath
from robcutt_ros import qos
from robcutt_sim.defaults import vehicle_defaults
from robcutt_sim.vehicle import SimulatedVehicle
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String

pytestmark = pytest.mark.graph

HELIX = generate_helix((0.498, 0.592, 0.348), (2.3, 0.9, 0.6), (2.3, 2.0), 1.1, 1, 'left')


def _stamp(msg, ns):
    msg.header.stamp.sec, msg.header.stamp.nanosec = ns_to_stamp(ns)


def test_guidance_node_equals_los_guidance(probe, tmp_path):
    ns = unique_namespace('guidance')
    proc = start_node('robcutt_guidance', 'guidance', ns, {}, tmp_path)
    try:
        got, pose_pub = guidance_io(probe, ns, HELIX)
        # a vehicle on a spiral towards the helix
        rng = np.random.default_rng(3)
        poses = [(0.6 + 0.01 * k + rng.normal(0, 0.005), 0.7 + 0.008 * k, 0.35) for k in
                 range(60)]
        # wait until the node follows the helix: re-send the first pose until answered
        first = PoseStamped()
        _stamp(first, 10)
        first.pose.position.x, first.pose.position.y, first.pose.position.z = poses[0]
        assert probe.spin_until(lambda: (pose_pub.publish(first), bool(got))[1], 20, [proc])
        for k, (x, y, z) in enumerate(poses[1:], start=1):      # paced like the 20 Hz beat
            msg = PoseStamped()
            _stamp(msg, 10 + k * 50_000_000)
            msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = x, y, z
            pose_pub.publish(msg)
            assert probe.spin_until(lambda: got[-1].header.stamp == msg.header.stamp, 5,
                                    [proc])
        stale = PoseStamped()                 # out of order: ignored
        _stamp(stale, 5)
        pose_pub.publish(stale)
        bad = PoseStamped()                   # non-finite: dropped
        _stamp(bad, 10 + 60 * 50_000_000)
        bad.pose.position.x = math.nan
        pose_pub.publish(bad)
        assert probe.spin_until(lambda: len({stamp_to_ns(m.header.stamp.sec,
                                                         m.header.stamp.nanosec)
                                             for m in got}) >= 60, 10, [proc])
        probe.spin_until(lambda: False, 0.5)
    finally:
        assert stop(proc) == 0
    by_stamp = first_per_stamp(got)
    assert sorted(by_stamp) == [10 + k * 50_000_000 for k in range(60)]
    los = LosGuidance(HELIX.helix, los_defaults())
    for k, (x, y, z) in enumerate(poses):
        expected = los.update(x, y, z)
        m = by_stamp[10 + k * 50_000_000]
        assert m.heading == expected.psi_d and m.depth == expected.z_d
        assert m.surge_speed == expected.surge_speed
        assert m.path_error == expected.path_error and m.fallback == expected.fallback
        assert m.alpha_total == expected.alpha_total


def test_heading_controller_node_equals_heading_adrc(probe, tmp_path):
    ns = unique_namespace('heading')
    proc = start_node('robcutt_control', 'heading_controller', ns,
                      {'node': {'stale_timeout': 1e10}}, tmp_path)
    try:
        node = probe.node
        efforts, states = [], []
        node.create_subscription(WrenchStamped, f'/{ns}/{topics.HEADING_EFFORT}',
                                 efforts.append, qos.CONTROL)
        node.create_subscription(ControllerState, f'/{ns}/{topics.HEADING_STATE}',
                                 states.append, qos.CONTROL)
        sp_pub = node.create_publisher(GuidanceSetpoint, f'/{ns}/{topics.SETPOINT}',
                                       qos.CONTROL)
        od_pub = node.create_publisher(Odometry, f'/{ns}/{topics.ODOMETRY}', qos.CONTROL)
        # psi crosses 0/2pi while psi_d steps across it too
        psi = [(6.1 + 0.01 * k) % (2 * math.pi) for k in range(80)]
        psi_d = [0.2 if k > 10 else 6.2 for k in range(80)]

        def send(k):
            sp, od = GuidanceSetpoint(), Odometry()
            _stamp(sp, (k + 1) * 50_000_000)
            _stamp(od, (k + 1) * 50_000_000)
            sp.heading = psi_d[k]
            q = od.pose.pose.orientation
            q.x, q.y, q.z, q.w = yaw_to_quaternion(psi[k])
            od_pub.publish(od)
            sp_pub.publish(sp)
        assert probe.spin_until(lambda: (send(0), bool(efforts))[1], 20, [proc])
        for k in range(1, 80):
            send(k)
            assert probe.spin_until(
                lambda: efforts[-1].header.stamp.nanosec == ns_to_stamp((k + 1) * 50_000_000)[1]
                and len(states) >= len(efforts), 5, [proc])
    finally:
        assert stop(proc) == 0
    ctrl = HeadingADRC(adrc_defaults('heading'))   # the node without a params file: Table I
    expected = []
    for k in range(80):
        q = yaw_to_quaternion(psi[k])
        expected.append(ctrl.update(psi_d[k], quaternion_to_yaw(*q)))
    first = first_per_stamp(efforts)
    got = [first[(k + 1) * 50_000_000].wrench.torque.z for k in range(80)]
    np.testing.assert_array_equal(got, expected)
    assert all(e == 0.0 for m in efforts for e in (m.wrench.force.x, m.wrench.force.z))
    s = states[-1]
    assert s.channel == ControllerState.HEADING and not s.safe
    assert s.applied_effort == expected[-1]
    assert abs(s.applied_effort) <= adrc_defaults('heading').effort_max


def test_fin_allocation_node_equals_fin_allocator(probe, tmp_path):
    ns = unique_namespace('alloc')
    proc = start_node('robcutt_control', 'fin_allocation', ns,
                      {'node': {'stale_timeout': 1e10}}, tmp_path)
    try:
        node = probe.node
        got = []
        node.create_subscription(FinCommand, f'/{ns}/{topics.FIN_COMMAND}', got.append,
                                 qos.CONTROL)
        pubs = {name: node.create_publisher(WrenchStamped, f'/{ns}/{topic}', qos.CONTROL)
                for name, topic in (('surge', topics.SURGE_EFFORT),
                                    ('heading', topics.HEADING_EFFORT),
                                    ('depth', topics.DEPTH_EFFORT))}
        rng = np.random.default_rng(5)
        demands = rng.uniform(-1.2, 1.2, (40, 3)) * (1.0, 0.3, 0.6)
        demands[7] = (math.nan, 0.0, 0.0)        # never reaches the fins

        def send(k):
            for name, value in zip(('surge', 'heading', 'depth'), demands[k]):
                w = WrenchStamped()
                _stamp(w, (k + 1) * 50_000_000)
                if name == 'surge':
                    w.wrench.force.x = value
                elif name == 'heading':
                    w.wrench.torque.z = value
                else:
                    w.wrench.force.z = value
                pubs[name].publish(w)
        assert probe.spin_until(lambda: (send(0), bool(got))[1], 20, [proc])
        for k in range(1, 40):
            send(k)
            if k != 7:
                assert probe.spin_until(
                    lambda: stamp_to_ns(got[-1].header.stamp.sec, got[-1].header.stamp.nanosec)
                    == (k + 1) * 50_000_000, 5, [proc])
        probe.spin_until(lambda: False, 0.3)
    finally:
        assert stop(proc) == 0
    alloc = FinAllocator(allocation_defaults())    # the node without a params file
    limiter = FinRateLimiter(allocation_defaults())      # the fins start at rest: a ramp
    by_stamp = first_per_stamp(got)
    assert (8 * 50_000_000) not in by_stamp             # the NaN demand gave no command
    for k in range(40):
        if k == 7:
            continue
        m = by_stamp[(k + 1) * 50_000_000]
        exp = limiter.limit(alloc.allocate(*demands[k]), (k + 1) * 50_000_000)
        assert (m.freq_left, m.freq_right, m.amplitude, m.phase, m.deflection) == \
            exp.as_tuple()
        assert m.mode == FinCommand.MODE_TRACKING


def test_vehicle_node_lockstep_equals_simulated_vehicle(probe, tmp_path):
    ns = unique_namespace('vehicle')
    proc = start_node('robcutt_sim', 'vehicle', ns,
                      {'node': {'clock_mode': 'lockstep', 'seed': 9, 'max_steps': 60,
                                'fin_command_publishers': '/test_probe'}}, tmp_path)
    node = probe.node
    poses, clocks = {}, []
    cmd_pub = node.create_publisher(FinCommand, f'/{ns}/{topics.FIN_COMMAND}', qos.CONTROL)
    commands = [FinSetpoint(0.8 + 0.01 * k, 0.6, 0.5236, 0.6981, 0.1) for k in range(61)]

    def on_pose(msg):
        stamp = stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)
        if stamp in poses:
            return
        k = round(stamp / 50_000_000)
        poses[stamp] = msg
        cmd = FinCommand()
        cmd.header.stamp = msg.header.stamp
        (cmd.freq_left, cmd.freq_right, cmd.amplitude, cmd.phase,
         cmd.deflection) = commands[k].as_tuple()
        cmd_pub.publish(cmd)
    node.create_subscription(PoseStamped, f'/{ns}/{topics.POSE}', on_pose, qos.CONTROL)
    node.create_subscription(Clock, '/clock', clocks.append, qos.CLOCK)
    try:
        assert probe.spin_until(lambda: proc.poll() is not None, 60)
    finally:
        code = stop(proc)
    assert code == 0
    vehicle = SimulatedVehicle(vehicle_defaults(), 9)
    expected = {}
    held = None
    for k in range(60):                     # max_steps = 60: poses of steps 0..59
        m = vehicle.measure()
        if m is not None:
            expected[k * 50_000_000] = m
            held = commands[k]
        assert held is not None
        vehicle.step(held)
    assert sorted(poses) == sorted(expected)
    for stamp, m in expected.items():
        p = poses[stamp].pose
        assert (p.position.x, p.position.y, p.position.z) == (m.x, m.y, m.z)
        q = p.orientation
        assert quaternion_to_yaw(q.x, q.y, q.z, q.w) == pytest.approx(m.psi, abs=1e-12)
    assert clocks and clocks[0].clock.sec == 0


def test_path_generator_publishes_regenerates_and_rejects(probe, tmp_path):
    ns = unique_namespace('pathgen')
    proc = start_node('robcutt_guidance', 'path_generator', ns,
                      {'use_first_pose': False, 'start': [0.806, 1.138, 0.140], 'turns': 2},
                      tmp_path)
    try:
        node = probe.node
        helices, paths, status = [], [], []
        node.create_subscription(HelicalPath, f'/{ns}/{topics.HELICAL_PATH}', helices.append,
                                 qos.LATCHED)
        node.create_subscription(Path, f'/{ns}/{topics.PATH}', paths.append, qos.LATCHED)
        node.create_subscription(String, f'/{ns}/{topics.PATH_STATUS}', status.append,
                                 qos.LATCHED)
        assert probe.spin_until(lambda: helices and paths, 20, [proc])
        h = helices[-1]
        assert h.total_angle == pytest.approx(13.613, abs=1e-3)          # eq. 22
        assert h.height / h.total_angle == pytest.approx(0.034, abs=5e-4)
        assert (h.start.x - 2.3, h.start.y - 2.0) == pytest.approx((-0.953, -0.550), abs=1e-3)
        assert h.handedness == HelicalPath.LEFT_HANDED
        assert len(paths[-1].poses) > 100
        goal_pub = node.create_publisher(PointStamped, f'/{ns}/{topics.GOAL}', qos.CONTROL)
        on_axis = PointStamped()
        on_axis.point.x, on_axis.point.y, on_axis.point.z = 2.3, 2.0, 0.5
        assert probe.spin_until(
            lambda: (goal_pub.publish(on_axis),
                     any(s.data.startswith('rejected') for s in status))[1], 10, [proc])
        assert 'axis' in [s.data for s in status if s.data.startswith('rejected')][-1]
        count = len(helices)
        goal = PointStamped()
        goal.point.x, goal.point.y, goal.point.z = 3.4, 2.0, 0.8
        assert probe.spin_until(lambda: (goal_pub.publish(goal), len(helices) > count)[1],
                                10, [proc])
        assert helices[-1].end.x == pytest.approx(3.4) and helices[-1].end.z == 0.8
        assert proc.poll() is None                       # a rejected goal does not stop it
    finally:
        assert stop(proc) == 0
