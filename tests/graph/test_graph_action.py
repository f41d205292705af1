"""The FollowHelix action across processes.

The seven nodes in real time, an rclpy ActionClient in the test process.

Goal, feedback at the control rate, a result, a cancel (safe fins within one period)
and pre-emption, by another goal and by the ``goal`` topic.
"""
import math
import time

from action_msgs.msg import GoalStatus
from geometry_msgs.msg import PointStamped, PoseStamped
from graph_tools import Probe, start_realtime_graph, stop, unique_namespace
import numpy as np
import pytest
from rclpy.action import ActionClient
from robcutt_bringup.scenario import load_scenario
from robcutt_common import topics
from robcutt_common.conversions import quaternion_to_yaw, stamp_to_ns
from robcutt_guidance.mission import landing_stats
from robcutt_msgs.action import FollowHelix
from robcutt_msgs.msg import FinCommand, HelicalPath
from robcutt_ros import qos

pytestmark = pytest.mark.graph


class Graph:
    def __init__(self, tmp_path):
        self.ns = unique_namespace('action')
        scenario = load_scenario('paper_n1')
        self.period = scenario.parameters['vehicle'].get('period', 0.05)
        self.landing = scenario.metrics
        self.tmp = tmp_path
        self.procs = start_realtime_graph(self.ns, tmp_path)
        self.probe = Probe('action_probe', self.ns)
        node = self.probe.node
        self.client = ActionClient(node, FollowHelix, topics.FOLLOW_HELIX)
        self.commands = []
        self.pose = None
        self.poses = {}
        self.helix = None
        node.create_subscription(FinCommand, topics.FIN_COMMAND, self.commands.append,
                                 qos.CONTROL)
        node.create_subscription(PoseStamped, topics.POSE, self._on_pose, qos.CONTROL)
        node.create_subscription(HelicalPath, topics.HELICAL_PATH, self._on_helix, qos.LATCHED)
        self.pub_goal = node.create_publisher(PointStamped, topics.GOAL, qos.CONTROL)
        assert self.spin_until(lambda: self.client.server_is_ready() and
                               len(self.commands) > 20, 90.0), 'the graph did not start'

    def _on_pose(self, msg):
        self.pose = msg
        p = msg.pose.position
        self.poses[_stamp(msg)] = (p.x, p.y, p.z)

    def _on_helix(self, msg):
        self.helix = msg

    def spin_until(self, condition, timeout):
        return self.probe.spin_until(condition, timeout, self.procs.values())

    def send(self, goal, feedback):
        future = self.client.send_goal_async(goal, feedback_callback=feedback.append)
        assert self.spin_until(future.done, 20.0)
        handle = future.result()
        assert handle.accepted
        return handle, handle.get_result_async()

    def close(self):
        self.probe.close()
        return {name: stop(p) for name, p in self.procs.items()}


@pytest.fixture(scope='module')
def graph(tmp_path_factory):
    g = Graph(tmp_path_factory.mktemp('action'))
    yield g
    codes = g.close()
    assert all(c == 0 for c in codes.values()), codes


def _goal(x, y, z, **fields):
    goal = FollowHelix.Goal()
    goal.target.header.frame_id = topics.EARTH_FRAME
    goal.target.point.x, goal.target.point.y, goal.target.point.z = x, y, z
    for k, v in fields.items():
        setattr(goal, k, v)
    return goal


def _stamp(msg):
    return stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)


def test_feedback_comes_at_the_control_rate_and_a_cancel_gives_safe_fins_within_one_period(
        graph):
    feedback = []
    handle, result = graph.send(_goal(2.3, 0.9, 0.6), feedback)
    assert graph.spin_until(lambda: len(feedback) >= 5, 10.0)
    n0, t0 = len(feedback), time.monotonic()
    graph.spin_until(lambda: False, 3.0)
    rate = (len(feedback) - n0) / (time.monotonic() - t0)
    assert 16.0 <= rate <= 22.0, rate                  # 20 Hz, the pose rate
    stamps = np.array([_stamp(f.feedback) for f in feedback]) * 1e-9
    assert np.median(np.diff(stamps)) == pytest.approx(graph.period, abs=1e-3)
    for f in feedback:
        fb = f.feedback
        assert all(math.isfinite(v) for v in (fb.path_error, fb.distance_to_target,
                                              fb.alpha_total))
        assert 0.0 <= fb.progress <= 1.0
    before = [c for c in graph.commands if c.mode == FinCommand.MODE_TRACKING]
    assert before, 'the fins were never tracking'

    cancel = handle.cancel_goal_async()
    assert graph.spin_until(cancel.done, 10.0)
    t_cancel = time.time_ns()          # real time: the stamps are wall time
    assert len(cancel.result().goals_canceling) == 1
    assert graph.spin_until(result.done, 10.0)
    response = result.result()
    assert response.status == GoalStatus.STATUS_CANCELED
    assert response.result.reason == FollowHelix.Result.REASON_CANCELED
    assert not response.result.reached

    def late():
        return [c for c in graph.commands if _stamp(c) >= t_cancel + graph.period * 1e9]
    assert graph.spin_until(lambda: len(late()) >= 10, 10.0)
    late = late()
    assert all(c.mode == FinCommand.MODE_SAFE and c.freq_left == 0.0 == c.freq_right
               for c in late)
    log = (graph.tmp / 'path_generator.log').read_text()
    assert 'cancel requested; fins to the safe command' in log


def test_a_new_goal_preempts_the_running_one_and_so_does_the_goal_topic(graph):
    fb_a, fb_b = [], []
    handle_a, result_a = graph.send(_goal(2.3, 0.9, 0.6), fb_a)
    assert graph.spin_until(lambda: len(fb_a) >= 3, 10.0)
    t_resume = time.time_ns()
    # the fins come back from the safe command of the cancelled goal
    assert graph.spin_until(lambda: any(c.mode == FinCommand.MODE_TRACKING and
                                        _stamp(c) > t_resume for c in graph.commands), 10.0)
    handle_b, result_b = graph.send(_goal(1.2, 2.0, 0.5, radius=0.9, turns=[0]), fb_b)
    assert graph.spin_until(result_a.done, 10.0)
    a = result_a.result()
    assert a.status == GoalStatus.STATUS_ABORTED
    assert a.result.reason == FollowHelix.Result.REASON_PREEMPTED
    assert 'pre-empted by FollowHelix goal (1.2, 2.0, 0.5)' in a.result.message
    assert graph.spin_until(lambda: len(fb_b) >= 5, 10.0)
    # B's feedback is about B's helix: the target is off the circle, so the helix ends on
    # the circle in the target's direction, (1.4, 2.0, 0.5); the distances are to there
    end = graph.helix.end
    assert (end.x, end.y, end.z) == pytest.approx((1.4, 2.0, 0.5), abs=1e-9)
    checked = 0
    for f in fb_b:
        pose = graph.poses.get(_stamp(f.feedback))
        if pose is not None:
            assert f.feedback.distance_to_target == pytest.approx(
                math.dist(pose, (1.4, 2.0, 0.5)), abs=1e-9)
            checked += 1
    assert checked >= 3
    msg = PointStamped()
    msg.header.frame_id = topics.EARTH_FRAME
    msg.point.x, msg.point.y, msg.point.z = 2.3, 0.9, 0.6
    graph.pub_goal.publish(msg)
    assert graph.spin_until(result_b.done, 10.0)
    b = result_b.result()
    assert b.status == GoalStatus.STATUS_ABORTED
    assert b.result.reason == FollowHelix.Result.REASON_PREEMPTED
    assert '(topic)' in b.result.message


def test_a_short_goal_ends_with_a_result_that_matches_its_feedback(graph):
    # A quarter-ish arc that starts tangent to the vehicle's heading (left-handed: the
    # angle grows, so the axis lies to port of the heading).
    assert graph.spin_until(lambda: graph.pose is not None, 5.0)
    p, q = graph.pose.pose.position, graph.pose.pose.orientation
    psi = quaternion_to_yaw(q.x, q.y, q.z, q.w)
    radius, sweep = 0.6, 1.6                      # [m], [rad]
    phi = psi - math.pi / 2
    ax, ay = p.x - radius * math.cos(phi), p.y - radius * math.sin(phi)
    target = (ax + radius * math.cos(phi + sweep), ay + radius * math.sin(phi + sweep),
              min(max(p.z, 0.3), 0.8))
    feedback = []
    _, result = graph.send(_goal(*target, axis=[ax, ay], radius=radius, turns=[0],
                                 handedness=FollowHelix.Goal.LEFT_HANDED), feedback)
    assert graph.spin_until(result.done, 90.0), 'the short goal did not end in 90 s'
    response = result.result()
    r = response.result
    assert response.status == GoalStatus.STATUS_SUCCEEDED, r.message
    assert r.reached and r.reason == FollowHelix.Result.REASON_REACHED
    assert feedback[-1].feedback.distance_to_target < 0.1          # gamma_g
    stamps = np.array([_stamp(f.feedback) for f in feedback]) * 1e-9
    errors = np.array([f.feedback.path_error for f in feedback])
    # the result is the landing rule on the path errors the feedback carried; the goal
    # was reached, so a dwell window that runs up to the end counts (mission.landing_index)
    i, max_after, rms_after = landing_stats(stamps, errors, graph.landing.landing_threshold,
                                            graph.landing.landing_dwell, ends_at_target=True)
    assert r.duration == pytest.approx(stamps[-1] - stamps[0], abs=0.2)
    assert r.landed == (i is not None)
    if i is not None:
        assert r.landing_time == pytest.approx(stamps[i] - stamps[0], abs=0.2)
        assert r.max_error_after_landing == pytest.approx(max_after, abs=1e-3)
        assert r.rms_error_after_landing == pytest.approx(rms_after, abs=1e-3)
    else:
        assert math.isnan(r.landing_time) and math.isnan(r.max_error_after_landing)
