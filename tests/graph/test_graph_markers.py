"""The markers node in a running graph.

The path markers against the HelicalPath, the state markers against a pose and its setpoint.
"""
import math

from geometry_msgs.msg import PoseStamped
from graph_tools import start_node, stop, unique_namespace
import numpy as np
import pytest
from robcutt_common import topics
from robcutt_common.conversions import yaw_to_quaternion
from robcutt_guidance.defaults import path_generator_defaults
from robcutt_guidance.helix_msg import helix_from_msg
from robcutt_msgs.msg import GuidanceSetpoint, HelicalPath
from robcutt_ros import qos
from visualization_msgs.msg import Marker, MarkerArray

pytestmark = pytest.mark.graph

SPACING, LOOKAHEAD, GOAL_TOLERANCE = 0.04, 0.35, 0.12


def _assert_the_path_markers(helix_msg, array):
    helix = helix_from_msg(helix_msg)
    assert array.markers[0].action == Marker.DELETEALL
    marks = {m.ns: m for m in array.markers[1:]}
    assert set(marks) == {'helix', 'projection_circle_start', 'projection_circle_end',
                          'target', 'goal_tolerance'}
    line = marks['helix']
    assert line.type == Marker.LINE_STRIP and line.header.frame_id == topics.EARTH_FRAME
    pts = np.array([(p.x, p.y, p.z) for p in line.points])
    np.testing.assert_allclose(pts, helix.sample(max_spacing=SPACING), atol=1e-12)
    np.testing.assert_allclose(np.hypot(pts[:, 0] - helix.axis[0],
                                        pts[:, 1] - helix.axis[1]), helix.radius,
                               atol=1e-12)
    end = helix_msg.end
    np.testing.assert_allclose(pts[-1], (end.x, end.y, end.z), atol=1e-12)
    assert path_generator_defaults().target == pytest.approx((end.x, end.y, end.z))
    sphere = marks['goal_tolerance']
    assert sphere.type == Marker.SPHERE and sphere.scale.x == pytest.approx(
        2 * GOAL_TOLERANCE)
    assert (sphere.pose.position.x, sphere.pose.position.y, sphere.pose.position.z) == \
        pytest.approx((end.x, end.y, end.z))


def _publish_a_pose_and_its_setpoint(probe, ns, procs):
    """Publish one pose (stamp 7 s, heading 40 deg) and the setpoint of its stamp.

    Returns (the pose's heading psi, the setpoint).
    """
    n = probe.node
    pose_pub = n.create_publisher(PoseStamped, f'/{ns}/{topics.POSE}', qos.CONTROL)
    sp_pub = n.create_publisher(GuidanceSetpoint, f'/{ns}/{topics.SETPOINT}',
                                qos.CONTROL)
    assert probe.spin_until(lambda: pose_pub.get_subscription_count() >= 2 and
                            sp_pub.get_subscription_count() >= 1, 20, procs)
    pose = PoseStamped()
    pose.header.frame_id = topics.EARTH_FRAME
    pose.header.stamp.sec = 7
    pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = 1.0, 1.2, 0.4
    psi = math.radians(40.0)
    q = yaw_to_quaternion(psi)
    (pose.pose.orientation.x, pose.pose.orientation.y, pose.pose.orientation.z,
     pose.pose.orientation.w) = q
    sp = GuidanceSetpoint()
    sp.header = pose.header
    sp.heading = math.radians(75.0)
    sp.lookahead.x, sp.lookahead.y, sp.lookahead.z = 1.1, 1.5, 0.41
    pose_pub.publish(pose)
    sp_pub.publish(sp)
    return psi, sp


def _assert_the_state_markers(array, psi, sp):
    state = {m.ns: m for m in array.markers}
    assert state['vehicle'].header.stamp.sec == 7
    tail, head = state['vehicle'].points
    assert (tail.x, tail.y, tail.z) == (1.0, 1.2, 0.4)
    assert math.atan2(head.y - tail.y, head.x - tail.x) == pytest.approx(psi)
    tail, head = state['desired_heading'].points
    assert math.atan2(head.y - tail.y, head.x - tail.x) == pytest.approx(sp.heading)
    circle = np.array([(p.x, p.y) for p in state['lookahead_circle'].points])
    np.testing.assert_allclose(np.hypot(circle[:, 0] - 1.0, circle[:, 1] - 1.2),
                               LOOKAHEAD, atol=1e-12)
    point = state['lookahead_point'].pose.position
    assert (point.x, point.y, point.z) == (1.1, 1.5, 0.41)


def test_markers_follow_the_helical_path_and_the_setpoint(probe, tmp_path):
    ns = unique_namespace('markers')
    generator = start_node('robcutt_guidance', 'path_generator', ns,
                           {'use_first_pose': False, 'sample_spacing': SPACING}, tmp_path)
    node = start_node('robcutt_guidance', 'markers', ns,
                      {'lookahead': LOOKAHEAD, 'goal_tolerance': GOAL_TOLERANCE,
                       'sample_spacing': SPACING}, tmp_path)
    procs = [generator, node]
    try:
        got = {'path': [], 'helix': [], 'state': []}
        n = probe.node
        n.create_subscription(HelicalPath, f'/{ns}/{topics.HELICAL_PATH}',
                              got['helix'].append, qos.LATCHED)
        n.create_subscription(MarkerArray, f'/{ns}/{topics.MARKERS_PATH}',
                              got['path'].append, qos.LATCHED)
        n.create_subscription(MarkerArray, f'/{ns}/{topics.MARKERS_STATE}',
                              got['state'].append, qos.CONTROL)
        assert probe.spin_until(lambda: got['path'] and got['helix'], 30, procs)
        (array,) = got['path'][-1:]
        _assert_the_path_markers(got['helix'][-1], array)

        # one pose and the setpoint of its stamp: one state array, stamped with it
        psi, sp = _publish_a_pose_and_its_setpoint(probe, ns, procs)
        assert probe.spin_until(lambda: got['state'], 20, procs)
        _assert_the_state_markers(got['state'][-1], psi, sp)
    finally:
        for p in procs:
            assert stop(p) == 0
