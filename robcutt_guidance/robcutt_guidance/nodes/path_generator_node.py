"""``ros2 run robcutt_guidance path_generator``: Algorithm 1 as a node, and the mission.

Publishes the helix as ``robcutt_msgs/HelicalPath`` and a sampled ``nav_msgs/Path``,
both transient-local so late subscribers get them. The start is the parameter
``start`` or, with ``use_first_pose``, the vehicle's first pose.

Goals. The action ``follow_helix`` (``robcutt_msgs/action/FollowHelix``) regenerates
the helix from the vehicle's latest pose to the goal's target, with the goal's axis,
radius, turns, handedness and surge speed where given (0 / empty: the parameters).
Every guidance setpoint of that helix becomes one feedback (path error, progress,
distance to the target, alpha_total, landed); the goal succeeds when the guidance
reports the target reached, with the landing time and the maximum and RMS error after
landing (``robcutt_guidance.mission``). A ``geometry_msgs/PointStamped`` on ``goal``
is the same goal without feedback (the same code). A new goal, on either, pre-empts the
running one (aborted, reason PREEMPTED), as nav2 does; a change of the helix
parameters does too.

Cancel: the node publishes ``mission/active`` false (latched); the allocation then
sends the safe fin command (zero frequency, neutral deflection) from the next pose on,
and keeps it until a new goal sets ``mission/active`` true again.

An unreachable goal is rejected with a logged reason and a status on
``path_generator/status``; the node keeps the old path and keeps running.
"""
from __future__ import annotations

import collections
import dataclasses
import math

from geometry_msgs.msg import PointStamped, PoseStamped
from nav_msgs.msg import Path
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from robcutt_common import topics
from robcutt_common.conversions import stamp_to_ns
from robcutt_guidance.defaults import path_generator_defaults
from robcutt_guidance.helix import PathGeneratorParams
from robcutt_guidance.helix_msg import handedness_from_msg, helix_to_msg, helix_to_path
from robcutt_guidance.mission import (CANCELED, check_surge_speed, goal_parameters, LandingRule,
                                      MissionRecord, PREEMPTED, REACHED, REASONS, SHUTDOWN)
from robcutt_guidance.nodes.settings import PoseInputSettings
from robcutt_msgs.action import FollowHelix
from robcutt_msgs.msg import GuidanceSetpoint, HelicalPath
from robcutt_ros import qos
from robcutt_ros.lifecycle import ManagedNode
from robcutt_ros.node_main import run_node
from robcutt_ros.ros_params import log_summary, ParameterBinding
from std_msgs.msg import Bool, String

_REASON_CODE = {REACHED: FollowHelix.Result.REASON_REACHED,
                CANCELED: FollowHelix.Result.REASON_CANCELED,
                PREEMPTED: FollowHelix.Result.REASON_PREEMPTED,
                SHUTDOWN: FollowHelix.Result.REASON_SHUTDOWN}
assert set(_REASON_CODE) == set(REASONS)
POSE_MEMORY = 100    # recent poses kept to tell the new helix' setpoints from the old's


@dataclasses.dataclass
class _Mission:
    """One goal in progress: its action handle (None for a ``goal`` topic goal)."""

    handle: object
    record: MissionRecord
    end: tuple                  # end point of its helix [m]
    after_stamp: int | None     # latest pose stamp when its helix was made [ns]
    label: str
    outcome: object = None      # the MissionResult once it ended


class PathGeneratorNodeSettings(PoseInputSettings):
    """Adapter settings of the path generator (parameters ``node.*``)."""


class PathGeneratorNode(ManagedNode):
    """The node's lifecycle transitions.

    Configure declares the parameters and makes the publishers and the action server; activate
    publishes the helix from the parameters (unless it waits for the first pose) and accepts goals;
    deactivate ends the running goal (reason SHUTDOWN) and publishes ``mission/active`` false, so
    the fins go to the safe command.
    """

    def __init__(self, **kwargs):
        super().__init__('path_generator', **kwargs)
        self._reset()

    def _reset(self) -> None:
        self.latest_pose = None
        self.latest_pose_stamp: int | None = None
        self._poses = collections.OrderedDict()    # stamp [ns] -> (x, y, z), recent only
        self.result = None
        self.surge_speed = 0.0                     # u_d of the current helix (0: guidance's)
        self.mission: _Mission | None = None
        self._outcomes: dict = {}                  # goal id -> MissionResult, until sent
        self.mission_is_active = True
        self.goals_accepted = self.goals_rejected = 0

    def configure(self) -> None:
        self._binding = ParameterBinding(self, PathGeneratorParams, on_change=self._on_params,
                                         defaults=path_generator_defaults())
        self.params = self._binding.value
        self.landing = ParameterBinding(self, LandingRule, prefix='mission.').value
        self.settings = ParameterBinding(self, PathGeneratorNodeSettings, prefix='node.').value
        log_summary(self, 'path generator parameters', self.params)
        self.pub_helix = self.create_publisher(HelicalPath, topics.HELICAL_PATH, qos.LATCHED)
        self.pub_path = self.create_publisher(Path, topics.PATH, qos.LATCHED)
        self.pub_status = self.create_publisher(String, topics.PATH_STATUS, qos.LATCHED)
        self.pub_active = self.create_publisher(Bool, topics.MISSION_ACTIVE, qos.LATCHED)
        self.create_subscription(PoseStamped, topics.POSE, self._on_pose, qos.CONTROL)
        self.create_subscription(PointStamped, topics.GOAL, self._on_goal_topic, qos.CONTROL)
        self.create_subscription(GuidanceSetpoint, topics.SETPOINT, self._on_setpoint,
                                 qos.CONTROL)
        self.action = ActionServer(self, FollowHelix, topics.FOLLOW_HELIX,
                                   execute_callback=self._execute,
                                   goal_callback=self._on_goal_request,
                                   handle_accepted_callback=self._on_goal_accepted,
                                   cancel_callback=self._on_cancel)
        self.track(self.action.destroy)

    def activate(self) -> None:
        self.set_active(True)
        if not self.params.use_first_pose and self.result is None:
            self.generate(None)
        elif self.result is not None:    # re-activated: the same helix again
            self.generate(self.latest_pose, self.params, surge_speed=self.surge_speed)

    def deactivate(self) -> None:
        self.end_mission(SHUTDOWN, 'the path generator was deactivated')
        self.set_active(False)

    def cleanup(self) -> None:
        self._reset()

    TASK = 'helical path and FollowHelix mission'

    def health(self, h) -> None:
        h.hold = not self.mission_is_active
        h.stale_timeout, h.acts_on_input = self.settings.stale_timeout, False
        if self.latest_pose_stamp is not None:
            h.input_age = (self.get_clock().now().nanoseconds - self.latest_pose_stamp) * 1e-9
        h.values.update({'helix': self.result is not None,
                         'goal': self.mission.label if self.mission else 'none',
                         'goals accepted': self.goals_accepted,
                         'goals rejected': self.goals_rejected,
                         'mission active': self.mission_is_active})

    # -- inputs -----------------------------------------------------------------------
    def _on_pose(self, msg: PoseStamped) -> None:
        p = msg.pose.position
        if not all(map(math.isfinite, (p.x, p.y, p.z))):
            return
        first = self.latest_pose is None
        stamp = stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)
        self.latest_pose, self.latest_pose_stamp = (p.x, p.y, p.z), stamp
        self._poses[stamp] = self.latest_pose
        while len(self._poses) > POSE_MEMORY:
            self._poses.popitem(last=False)
        if first and self.params.use_first_pose and self.result is None:
            self.generate(self.latest_pose)

    def _on_goal_topic(self, msg: PointStamped) -> None:
        """Return the ``goal`` topic: the action's goal with only a target, without feedback."""
        goal = FollowHelix.Goal()
        goal.target = msg
        try:
            params, surge = self.goal_request(goal)
        except ValueError as exc:
            self.reject(f'goal {_xyz(msg.point)}: {exc}')
            return
        self.start_mission(None, params, surge, f'goal {_xyz(msg.point)} (topic)')

    def _on_params(self, params: PathGeneratorParams) -> None:
        self.end_mission(PREEMPTED, 'the path parameters changed')
        self.generate(self.latest_pose, params, regenerate=True)

    # -- the action -------------------------------------------------------------------
    def goal_request(self, goal) -> tuple:
        """Return a goal's path parameters and u_d; ValueError (with the reason) if it is bad.

        A field left at 0 / empty takes the declared parameter (not a previous goal's).
        The helix is generated here once to check that it exists from the current pose.
        """
        frame = goal.target.header.frame_id
        if frame not in ('', topics.EARTH_FRAME):
            raise ValueError(f"target frame '{frame}': must be '{topics.EARTH_FRAME}' (or "
                             'empty)')
        handedness = '' if goal.handedness == FollowHelix.Goal.HANDEDNESS_PARAMETER else \
            handedness_from_msg(goal.handedness, 'handedness')     # HelicalPath's values
        params = goal_parameters(self._binding.value, _xyz(goal.target.point), tuple(goal.axis),
                                 goal.radius, tuple(goal.turns), handedness)
        surge = check_surge_speed(goal.surge_speed)
        self._params_for(self.latest_pose, params, True).generate(self.latest_pose)
        return params, surge

    def _on_goal_request(self, goal) -> GoalResponse:
        if not self.active:
            self.get_logger().error('FollowHelix goal rejected: the path generator is not '
                                    'active')
            return GoalResponse.REJECT
        try:
            self.goal_request(goal)
        except ValueError as exc:
            self.reject(f'FollowHelix goal {_xyz(goal.target.point)}: {exc}')
            return GoalResponse.REJECT
        return GoalResponse.ACCEPT

    def _on_goal_accepted(self, handle) -> None:
        goal = handle.request
        try:
            params, surge = self.goal_request(goal)
        except ValueError as exc:   # the pose moved since the check: end it at once
            self.reject(f'FollowHelix goal {_xyz(goal.target.point)}: {exc}')
            self._execute_now(handle)
            return
        # EXECUTING now; the execute callback runs when the mission ends (see
        # _execute_now), so no coroutine waits on the executor meanwhile.
        handle._update_state(_rclpy.GoalEvent.EXECUTE)
        self.start_mission(handle, params, surge,
                           f'FollowHelix goal {_xyz(goal.target.point)}')

    def _on_cancel(self, handle) -> CancelResponse:
        mission = self.mission
        if mission is not None and mission.handle is handle:
            self.set_active(False)     # the allocation sends the safe command from now on
            self.get_logger().warning(f'{mission.label}: cancel requested; fins to the safe '
                                      'command (zero frequency, neutral deflection) until '
                                      'the next goal')
            self.end_mission(CANCELED, 'cancelled by the client; the fins are in the safe '
                             'command')
        return CancelResponse.ACCEPT

    def _execute(self, handle):
        """Run once the mission of ``handle`` has ended: its terminal state and result."""
        outcome = self._outcomes.pop(bytes(handle.goal_id.uuid), None)
        result = FollowHelix.Result()
        if outcome is None:                  # rejected after acceptance
            handle.abort()
            result.reason = FollowHelix.Result.REASON_PREEMPTED
            result.message = 'the goal could not be generated from the latest pose'
            result.landing_time = result.max_error_after_landing = math.nan
            result.rms_error_after_landing = math.nan
            return result
        result.reached, result.landed = outcome.reached, outcome.landed
        result.reason, result.message = _REASON_CODE[outcome.reason], outcome.message
        result.landing_time = outcome.landing_time
        result.max_error_after_landing = outcome.max_error_after_landing
        result.rms_error_after_landing = outcome.rms_error_after_landing
        result.duration = outcome.duration
        if outcome.reason == REACHED:
            handle.succeed()
        elif handle.is_cancel_requested:
            handle.canceled()
        else:
            handle.abort()
        return result

    # -- missions ---------------------------------------------------------------------
    def start_mission(self, handle, params: PathGeneratorParams, surge: float,
                      label: str) -> bool:
        """Pre-empt the running mission, make the new helix, start recording."""
        self.end_mission(PREEMPTED, f'pre-empted by {label}')
        if not self.generate(self.latest_pose, params, regenerate=True, surge_speed=surge):
            if handle is not None:
                self._execute_now(handle)
            return False
        self.mission = _Mission(handle, MissionRecord(self.landing), self.result.end_point,
                                self.latest_pose_stamp, label)
        self.goals_accepted += 1
        self.set_active(True)
        self.get_logger().info(f'{label}: started')
        return True

    def end_mission(self, reason: str, message: str) -> None:
        mission, self.mission = self.mission, None
        if mission is None:
            return
        mission.outcome = mission.record.result(reason, message)
        o = mission.outcome
        text = (f'{mission.label}: {reason} ({message}); landed {o.landed}, landing time '
                f'{o.landing_time:.2f} s, max error after landing '
                f'{o.max_error_after_landing:.4f} m, RMS {o.rms_error_after_landing:.4f} m')
        if reason == REACHED:
            self.get_logger().info(text)
        else:
            self.get_logger().warning(text)
        if self.context.ok():    # after a signal (destroy_node) the context is already shut
            self.pub_status.publish(String(data=text))
        if mission.handle is not None:
            self._outcomes[bytes(mission.handle.goal_id.uuid)] = o
            self._execute_now(mission.handle)

    def _on_setpoint(self, msg: GuidanceSetpoint) -> None:
        mission = self.mission
        if mission is None:
            return
        stamp = stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)
        if not self._of_current_helix(mission, stamp, msg):
            return
        landed = mission.record.add(stamp * 1e-9, msg.path_error, msg.target_reached)
        if mission.handle is not None:
            fb = FollowHelix.Feedback()
            fb.header = msg.header
            fb.path_error, fb.progress = msg.path_error, msg.progress
            fb.distance_to_target, fb.alpha_total = msg.distance_to_target, msg.alpha_total
            fb.landed = landed
            mission.handle.publish_feedback(fb)
        if msg.target_reached:
            self.end_mission(REACHED, 'the guidance reported the target within gamma_g')

    def _of_current_helix(self, mission: _Mission, stamp: int, msg) -> bool:
        """Return True if the setpoint was computed on the mission's helix.

        Later than the pose it was made from, and (when that pose is known) with its distance to
        the mission's end point.
        """
        if mission.after_stamp is not None and stamp <= mission.after_stamp:
            return False
        pose = self._poses.get(stamp)
        if pose is None:
            return True
        distance = math.dist(pose, mission.end)
        return abs(distance - msg.distance_to_target) <= 1e-6 * max(1.0, distance)

    def set_active(self, active: bool) -> None:
        self.mission_is_active = active
        self.pub_active.publish(Bool(data=active))

    # -- the helix --------------------------------------------------------------------
    @staticmethod
    def _params_for(pose, params: PathGeneratorParams, regenerate: bool):
        if regenerate and pose is not None:
            return dataclasses.replace(params, use_first_pose=True)
        return params

    def generate(self, pose, params: PathGeneratorParams | None = None,
                 regenerate: bool = False, surge_speed: float = 0.0) -> bool:
        params = self._params_for(pose, params or self.params, regenerate)
        try:
            result = params.generate(pose if params.use_first_pose else None)
        except ValueError as exc:
            self.reject(str(exc))
            return False
        self.params, self.result, self.surge_speed = params, result, surge_speed
        header = self._header()
        helix_msg = helix_to_msg(result, header)
        helix_msg.surge_speed = surge_speed
        self.pub_helix.publish(helix_msg)
        self.pub_path.publish(helix_to_path(result.helix, header, params.sample_spacing))
        h = result.helix
        text = (f'accepted: helix axis {h.axis}, R {h.radius} m, N {h.turns}, '
                f'{h.handedness}-handed, alpha {h.alpha:.4f} rad, total '
                f'{h.total_angle:.4f} rad, slope {h.slope:.5f} m/rad; {result.message}')
        self.pub_status.publish(String(data=text))
        self.get_logger().info(text)
        return True

    def reject(self, reason: str) -> None:
        self.goals_rejected += 1
        text = f'rejected: {reason}'
        self.get_logger().error(text)
        self.pub_status.publish(String(data=text))

    def _header(self):
        header = HelicalPath().header
        header.stamp = self.get_clock().now().to_msg()
        header.frame_id = topics.EARTH_FRAME
        return header

    def _execute_now(self, handle) -> None:
        """Run the execute callback of ``handle`` (it sets the terminal state, returns the result).

        rclpy runs a waiting coroutine on every executor loop, so the node keeps none
        waiting: the callback runs once the mission has ended.
        """
        self.action.notify_execute(handle, self._execute)

    def destroy_node(self):
        if self.mission is not None:
            self.end_mission(SHUTDOWN, 'the path generator stopped')
        return super().destroy_node()


def _xyz(point) -> tuple:
    return (point.x, point.y, point.z)


def main(args=None) -> int:
    return run_node('path_generator', PathGeneratorNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
