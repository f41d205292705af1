"""A live parameter change on the guidance node acts from the current position."""
import math

from geometry_msgs.msg import PoseStamped
from graph_tools import call_service, start_node, stop, unique_namespace
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from robcutt_common import topics
from robcutt_common.conversions import ns_to_stamp, stamp_to_ns
from robcutt_guidance.helix import generate_helix, LEFT_HANDED
from robcutt_guidance.helix_msg import helix_to_msg
from robcutt_msgs.msg import GuidanceSetpoint, HelicalPath
from robcutt_ros import qos
from std_msgs.msg import Header

pytestmark = pytest.mark.graph

AXIS, R, TARGET, START = (2.3, 2.0), 1.1, (2.3, 0.9, 0.6), (0.498, 0.592, 0.348)


def _set(probe, proc, node, name, value):
    param = Parameter(name=name, value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                      double_value=value))
    return call_service(probe, proc, SetParameters, f'{node}/set_parameters',
                        SetParameters.Request(parameters=[param])).results[0]


def _pose_answerer(probe, ns, proc, result):
    """Give the guidance node in ``ns`` the helix of ``result``; return ``pose_answered(s)``.

    ``pose_answered(s)`` publishes the helix point at progress s, each call with the next stamp
    (50 ms on), until its setpoint comes back, and returns that setpoint.
    """
    helix = result.helix
    node = probe.node
    got = {}
    node.create_subscription(
        GuidanceSetpoint, f'/{ns}/{topics.SETPOINT}',
        lambda m: got.__setitem__(stamp_to_ns(m.header.stamp.sec, m.header.stamp.nanosec), m),
        qos.CONTROL)
    path_pub = node.create_publisher(HelicalPath, f'/{ns}/{topics.HELICAL_PATH}', qos.LATCHED)
    pose_pub = node.create_publisher(PoseStamped, f'/{ns}/{topics.POSE}', qos.CONTROL)
    header = Header(frame_id='world')
    path_pub.publish(helix_to_msg(result, header))
    stamp = [1_000_000_000]

    def pose_answered(s):
        """Publish the helix point at progress s until its setpoint comes back."""
        stamp[0] += 50_000_000
        msg = PoseStamped()
        msg.header.frame_id = 'world'
        msg.header.stamp.sec, msg.header.stamp.nanosec = ns_to_stamp(stamp[0])
        msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = helix.point(s)
        msg.pose.orientation.w = 1.0

        def answered():
            if stamp[0] not in got:
                pose_pub.publish(msg)     # re-sent until the node has the path and answers
            return stamp[0] in got
        assert probe.spin_until(answered, 20, [proc])
        return got[stamp[0]]

    return pose_answered


def test_set_lookahead_on_the_running_guidance_keeps_the_progress(probe, tmp_path):
    ns = unique_namespace('live_gamma')
    proc = start_node('robcutt_guidance', 'guidance', ns, {'lookahead': 0.3}, tmp_path)
    result = generate_helix(START, TARGET, AXIS, R, 2, LEFT_HANDED)
    helix = result.helix
    pose_answered = _pose_answerer(probe, ns, proc, result)
    try:
        s = 0.0
        while s < 0.6 * helix.total_angle:           # drive 60 % along the helix
            out = pose_answered(s)
            s += 0.1
        s -= 0.1
        assert out.progress == pytest.approx(s / helix.total_angle, abs=1e-6)
        gap = math.dist((out.lookahead.x, out.lookahead.y), helix.point(s)[:2])
        assert gap == pytest.approx(0.3, abs=1e-6)
        res = _set(probe, proc, f'/{ns}/guidance', 'lookahead', 0.35)
        assert res.successful, res.reason
        out = pose_answered(s + 0.05)
        # Progress continues from the current position (it used to reset to 0 %).
        assert out.alpha_total == pytest.approx(s + 0.05, abs=1e-6)
        assert out.progress == pytest.approx((s + 0.05) / helix.total_angle, abs=1e-6)
        assert out.progress > 0.55
        assert out.path_error == pytest.approx(0.0, abs=1e-6)
        gap = math.dist((out.lookahead.x, out.lookahead.y), helix.point(s + 0.05)[:2])
        assert gap == pytest.approx(0.35, abs=1e-6)             # the new gamma is used
        # A lookahead that does not fit this helix is rejected, naming the reason.
        res = _set(probe, proc, f'/{ns}/guidance', 'lookahead', 2.5)
        assert not res.successful
        assert 'lookahead (gamma) = 2.5 m must be < 2*R_h = 2.2 m' in res.reason
        out = pose_answered(s + 0.1)
        gap = math.dist((out.lookahead.x, out.lookahead.y), helix.point(s + 0.1)[:2])
        assert gap == pytest.approx(0.35, abs=1e-6)
        assert out.progress == pytest.approx((s + 0.1) / helix.total_angle, abs=1e-6)
    finally:
        assert stop(proc) == 0
