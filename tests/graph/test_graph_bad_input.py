"""Bad input at the node level: invalid parameters, stale and non-finite inputs."""
import math
import subprocess

from geometry_msgs.msg import WrenchStamped
from graph_tools import call_service, start_node, stop, unique_namespace
from nav_msgs.msg import Odometry
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from robcutt_bringup.launch.processes import executable_path
from robcutt_common import topics
from robcutt_common.conversions import ns_to_stamp, stamp_to_ns
from robcutt_control.adrc.controllers import DepthADRC
from robcutt_control.defaults import adrc_defaults
from robcutt_msgs.msg import ControllerState, FinCommand, GuidanceSetpoint
from robcutt_ros import qos

pytestmark = pytest.mark.graph


def _double(name, value):
    return Parameter(name=name, value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                     double_value=value))


# Outside a descriptor's range rclpy refuses first, with its own reason (naming the
# parameter, the range and the value); on the edge of an open bound (0 for "> 0") and for
# cross-parameter rules the dataclass refuses, in its words.
@pytest.mark.parametrize('package, executable, name, value, reason', [
    ('robcutt_guidance', 'path_generator', 'radius', -1.0,
     'Parameter radius out of range Min: 0.0, Max: 1.7976931348623157e+308, value: -1.0'),
    ('robcutt_guidance', 'guidance', 'lookahead', 0.0, 'lookahead = 0.0 m: must be > 0.0'),
    ('robcutt_control', 'heading_controller', 'omega_o', -4.0,
     'Parameter omega_o out of range Min: 0.0, Max: 1.7976931348623157e+308, value: -4.0'),
    ('robcutt_control', 'depth_controller', 'effort_min', 5.0,
     'effort_min = 5.0 must not exceed effort_max'),
], ids=['R<=0', 'gamma<=0', 'negative-bandwidth', 'min>max'])
def test_an_invalid_parameter_is_rejected_with_a_reason_and_the_old_value_stays(
        probe, tmp_path, package, executable, name, value, reason):
    ns = unique_namespace(executable)
    proc = start_node(package, executable, ns, {}, tmp_path)
    try:
        node = f'/{ns}/{executable}'
        before = call_service(probe, proc, GetParameters, f'{node}/get_parameters',
                              GetParameters.Request(names=[name])).values[0].double_value
        result = call_service(probe, proc, SetParameters, f'{node}/set_parameters',
                              SetParameters.Request(parameters=[_double(name, value)])).results[0]
        assert not result.successful
        assert reason in result.reason
        after = call_service(probe, proc, GetParameters, f'{node}/get_parameters',
                             GetParameters.Request(names=[name])).values[0].double_value
        assert after == before != value
        assert proc.poll() is None                    # the node keeps running
    finally:
        assert stop(proc) == 0


@pytest.mark.parametrize('executable, override, reason', [
    ('guidance', ['-p', 'lookahead:=-0.3'], 'lookahead = -0.3 m: must be > 0.0 m'),
    ('path_generator', ['-p', 'turns:=-1'], 'turns'),
])
def test_an_invalid_parameter_at_start_up_stops_the_node_with_the_reason(executable, override,
                                                                         reason):
    out = subprocess.run([executable_path('robcutt_guidance', executable), '--ros-args',
                          *override], capture_output=True, text=True, timeout=60)
    assert out.returncode == 2
    assert reason in out.stderr + out.stdout


def test_stale_efforts_give_the_safe_fin_command_and_nan_never_reaches_the_fins(probe,
                                                                                tmp_path):
    ns = unique_namespace('alloc_stale')
    proc = start_node('robcutt_control', 'fin_allocation', ns, {}, tmp_path)
    got = []
    node = probe.node
    node.create_subscription(FinCommand, f'/{ns}/{topics.FIN_COMMAND}', got.append,
                             qos.CONTROL)
    pubs = {n: node.create_publisher(WrenchStamped, f'/{ns}/{t}', qos.CONTROL) for n, t in
            (('surge', topics.SURGE_EFFORT), ('heading', topics.HEADING_EFFORT),
             ('depth', topics.DEPTH_EFFORT))}

    def send(stamp_ns, tau):
        for (n, pub), value in zip(pubs.items(), tau):
            w = WrenchStamped()
            w.header.stamp.sec, w.header.stamp.nanosec = ns_to_stamp(stamp_ns)
            w.wrench.force.x, w.wrench.torque.z, w.wrench.force.z = (
                (value, 0.0, 0.0) if n == 'surge' else (0.0, value, 0.0) if n == 'heading'
                else (0.0, 0.0, value))
            pub.publish(w)
    try:
        now = node.get_clock().now().nanoseconds
        stale = now - 2_000_000_000                          # 2 s old: stale (> 0.25 s)
        assert probe.spin_until(lambda: (send(stale, (0.3, 0.1, 0.1)), bool(got))[1], 20,
                                [proc])
        msg = got[-1]
        assert msg.mode == FinCommand.MODE_SAFE
        assert (msg.freq_left, msg.freq_right, msg.deflection) == (0.0, 0.0, 0.0)
        n = len(got)
        fresh = node.get_clock().now().nanoseconds
        send(fresh, (math.nan, 0.1, 0.1))                    # non-finite: dropped
        probe.spin_until(lambda: len(got) > n, 1.0, [proc])
        assert all(math.isfinite(v) for m in got for v in
                   (m.freq_left, m.freq_right, m.amplitude, m.phase, m.deflection))
        assert not [m for m in got if stamp_to_ns(m.header.stamp.sec, m.header.stamp.nanosec)
                    == fresh]
        fresh = node.get_clock().now().nanoseconds
        send(fresh, (0.3, 0.1, 0.1))
        assert probe.spin_until(lambda: got[-1].mode == FinCommand.MODE_TRACKING, 5, [proc])
        assert got[-1].freq_left > 0.0
    finally:
        assert stop(proc) == 0


def test_a_controller_goes_safe_on_stale_input_and_restarts_its_eso_from_the_measurement(
        probe, tmp_path):
    ns = unique_namespace('depth_stale')
    proc = start_node('robcutt_control', 'depth_controller', ns, {}, tmp_path)
    node = probe.node
    states, efforts = [], []
    node.create_subscription(ControllerState, f'/{ns}/{topics.DEPTH_STATE}', states.append,
                             qos.CONTROL)
    node.create_subscription(WrenchStamped, f'/{ns}/{topics.DEPTH_EFFORT}', efforts.append,
                             qos.CONTROL)
    sp_pub = node.create_publisher(GuidanceSetpoint, f'/{ns}/{topics.SETPOINT}', qos.CONTROL)
    od_pub = node.create_publisher(Odometry, f'/{ns}/{topics.ODOMETRY}', qos.CONTROL)

    def send(stamp_ns, z_d, z):
        sp, od = GuidanceSetpoint(), Odometry()
        for m in (sp, od):
            m.header.stamp.sec, m.header.stamp.nanosec = ns_to_stamp(stamp_ns)
        sp.depth, od.pose.pose.position.z = z_d, z
        od_pub.publish(od)
        sp_pub.publish(sp)

    def stamp_of(m):
        return stamp_to_ns(m.header.stamp.sec, m.header.stamp.nanosec)
    try:
        clock = node.get_clock()
        assert probe.spin_until(
            lambda: (send(clock.now().nanoseconds, 0.5, 0.3), bool(efforts))[1], 20, [proc])
        for k in range(1, 40):                        # fresh input: the ESO winds up
            t = clock.now().nanoseconds
            send(t, 0.5, 0.3)
            assert probe.spin_until(lambda: efforts and stamp_of(efforts[-1]) == t, 5, [proc])
        wound = states[-1]
        assert wound.zeta3 != 0.0 and not wound.safe
        n_eff = len(efforts)
        probe.spin_until(lambda: False, 0.6)
        send(t + 50_000_000, 0.5, 0.3)          # the next pose, but 0.55 s old: stale
        assert probe.spin_until(lambda: states[-1].safe, 5, [proc])
        assert len(efforts) == n_eff                           # no effort from stale input
        t = clock.now().nanoseconds
        send(t, 0.5, 0.42)                                     # fresh again, new depth
        assert probe.spin_until(lambda: stamp_of(efforts[-1]) == t
                                and stamp_of(states[-1]) == t, 5, [proc])
    finally:
        assert stop(proc) == 0
    restarted = DepthADRC(adrc_defaults('depth'))
    restarted.reset(0.42)
    expected = restarted.update(0.5, 0.42)
    assert efforts[-1].wrench.force.z == expected             # as if started fresh
    s = states[-1]
    assert (s.zeta1, s.zeta2, s.zeta3) == (restarted.state.zeta1, restarted.state.zeta2,
                                           restarted.state.zeta3)
    assert abs(s.zeta3) < abs(wound.zeta3)                   # the disturbance estimate restarted
