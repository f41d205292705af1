"""``ros2 run robcutt_guidance guidance``: Algorithm 2 (LOS guidance) as a node.

The ``mode`` parameter selects Algorithm 2 as printed (``paper``, the default) or
Algorithm 2 with drift compensation (``integral``, robcutt_guidance.integral_los); the
integral mode integrates with the pose stamps and uses the pose's heading (none when
the orientation is not finite).

For every pose on ``pose`` it publishes one ``robcutt_msgs/GuidanceSetpoint`` on
``guidance/setpoint``, stamped with the pose's stamp. The helix comes from
``helical_path`` (transient local); a new helix restarts the guidance, with the path's
``surge_speed`` as u_d when it is not 0 (a FollowHelix goal's). A parameter
change (``ros2 param set``) takes effect from the current position, keeping the
progress; a lookahead that does not fit the current helix is rejected. A pose with a
non-finite value is dropped; an out-of-order stamp is ignored; a repeat of the last
stamp re-sends the last setpoint. The pose age on ``/diagnostics`` is taken at "now" of
``node.time_source`` (:mod:`robcutt_ros.time_source`): the node clock (default) or the
newest pose stamp (``stamps``).
"""
from __future__ import annotations

import dataclasses
import math

from geometry_msgs.msg import PoseStamped
from robcutt_common import topics
from robcutt_common.conversions import ns_to_seconds, quaternion_to_yaw, stamp_to_ns
from robcutt_guidance.defaults import guidance_defaults
from robcutt_guidance.helix_msg import read_helix
from robcutt_guidance.integral_los import compensation_of, GuidanceParams, make_guidance
from robcutt_guidance.los import GuidanceOutput
from robcutt_guidance.nodes.settings import PoseInputSettings
from robcutt_msgs.msg import GuidanceSetpoint, HelicalPath
from robcutt_ros import qos
from robcutt_ros.lifecycle import ManagedNode
from robcutt_ros.node_main import run_node
from robcutt_ros.ros_params import log_summary, ParameterBinding


class GuidanceNodeSettings(PoseInputSettings):
    """Adapter settings of the guidance node (parameters ``node.*``)."""


class GuidanceNode(ManagedNode):
    """The node's lifecycle transitions.

    Configure declares the parameters and makes the publisher; the helix is taken in every
    configured state, poses only while active; cleanup forgets the helix and the progress.
    """

    TASK = 'LOS guidance'
    TIME_FROM_STAMPS = True

    def __init__(self, **kwargs):
        super().__init__('guidance', **kwargs)
        self.cleanup()

    def cleanup(self) -> None:
        self.guidance = None      # PaperGuidance or IntegralLosGuidance
        self.helix = None
        self.path_surge_speed = 0.0    # u_d of the current path [m/s]; 0 = the parameter
        self.last_stamp: int | None = None
        self.last_setpoint: GuidanceSetpoint | None = None
        self.newest_input = None     # stamp of the newest finite pose [ns]
        self.dropped = 0

    def health(self, h) -> None:
        h.input_age = self.input_age()
        h.stale_timeout, h.acts_on_input = self.settings.stale_timeout, False
        h.dropped = self.dropped
        h.values['helix'] = self.helix is not None
        h.values['mode'] = self.params.mode
        sp = self.last_setpoint
        if sp is not None:
            h.values.update({'path error [m]': sp.path_error, 'progress': sp.progress,
                             'distance to target [m]': sp.distance_to_target,
                             'target reached': sp.target_reached, 'fallback': sp.fallback})

    def configure(self) -> None:
        self.params = ParameterBinding(self, GuidanceParams, on_change=self._on_params,
                                       check=self._check_params,
                                       defaults=guidance_defaults()).value
        self.settings = ParameterBinding(self, GuidanceNodeSettings, prefix='node.').value
        log_summary(self, 'guidance parameters', self.params)
        self.pub = self.create_publisher(GuidanceSetpoint, topics.SETPOINT, qos.CONTROL)
        self.create_subscription(HelicalPath, topics.HELICAL_PATH, self._on_path, qos.LATCHED,
                                 while_inactive=True)
        self.create_subscription(PoseStamped, topics.POSE, self._on_pose, qos.CONTROL)

    def _check_params(self, params: GuidanceParams) -> None:
        """Reject a live change that does not fit the helix being followed."""
        if self.helix is not None:
            params.check_radius(self.helix.radius)

    def _on_params(self, params: GuidanceParams) -> None:
        """Apply a parameter change from the current position.

        The progress along the helix (and the integral mode's estimates) are kept. Only a new helix
        restarts them. ``mode`` is read-only (set at start-up).
        """
        self.params = params
        if self.guidance is not None:
            self.guidance.set_params(self._path_params())

    def _path_params(self) -> GuidanceParams:
        """Return the parameters, with the current path's u_d when it asks for one."""
        if self.path_surge_speed > 0.0:
            return dataclasses.replace(self.params, surge_speed=self.path_surge_speed)
        return self.params

    def _on_path(self, msg: HelicalPath) -> None:
        helix = read_helix(msg, self.get_logger(), 'helical path rejected')
        if helix is None:
            return
        self.path_surge_speed = msg.surge_speed
        self._start(helix)

    def _start(self, helix) -> None:
        try:
            guidance = make_guidance(helix, self._path_params())
        except ValueError as exc:
            self.get_logger().error(f'guidance cannot follow this helix: {exc}')
            return
        self.helix, self.guidance = helix, guidance
        self.get_logger().info(f'following helix ({self.params.mode} mode): total angle '
                               f'{helix.total_angle:.4f} rad, end '
                               f'{tuple(round(v, 4) for v in helix.end_point)}, u_d '
                               f'{self._path_params().surge_speed} m/s')

    def _on_pose(self, msg: PoseStamped) -> None:
        stamp = stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)
        p = msg.pose.position
        if not all(math.isfinite(v) for v in (p.x, p.y, p.z)):
            self.get_logger().warning('non-finite pose dropped', throttle_duration_sec=1.0)
            self.dropped += 1
            return
        self.note_stamp(stamp)
        if self.guidance is None:
            self.get_logger().warning('no helical path yet: pose ignored',
                                      throttle_duration_sec=2.0)
            return
        if self.last_stamp is not None and stamp <= self.last_stamp:
            if stamp == self.last_stamp and self.last_setpoint is not None:
                self.pub.publish(self.last_setpoint)
            return
        out = self.guidance.update(p.x, p.y, p.z, ns_to_seconds(stamp),
                                   pose_heading(msg.pose))
        self.last_stamp = stamp
        self.last_setpoint = setpoint_message(out, msg.header)
        self.pub.publish(self.last_setpoint)


def pose_heading(pose) -> float | None:
    """Return the pose's heading [rad], or None when its orientation is not a finite rotation."""
    q = pose.orientation
    values = (q.x, q.y, q.z, q.w)
    if not all(math.isfinite(v) for v in values) or sum(v * v for v in values) < 1e-12:
        return None
    return quaternion_to_yaw(*values)


def setpoint_message(out: GuidanceOutput, header) -> GuidanceSetpoint:
    msg = GuidanceSetpoint()
    msg.header = header
    msg.heading = out.psi_d
    msg.depth = out.z_d
    msg.surge_speed = out.surge_speed
    msg.lookahead.x, msg.lookahead.y, msg.lookahead.z = (float(v) for v in out.lookahead)
    msg.alpha_total = out.alpha_total
    msg.alpha_for = out.alpha_for
    msg.fallback = bool(out.fallback)
    msg.path_error = out.path_error
    msg.distance_to_target = out.distance_to_target
    msg.progress = out.progress
    msg.target_reached = bool(out.reached)
    comp = compensation_of(out)
    msg.drift_lateral = comp.drift_lateral
    msg.current.x, msg.current.y, msg.current.z = comp.current[0], comp.current[1], 0.0
    msg.crab_angle = comp.crab
    msg.depth_correction = comp.depth_correction
    msg.heading_compensation_saturated = bool(comp.heading_saturated)
    msg.depth_compensation_saturated = bool(comp.depth_saturated)
    msg.surge_measured = comp.surge_measured
    msg.sway_coefficient = comp.sway_coefficient
    msg.compensation_engaged = bool(comp.engaged)
    return msg


def main(args=None) -> int:
    return run_node('guidance', GuidanceNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
