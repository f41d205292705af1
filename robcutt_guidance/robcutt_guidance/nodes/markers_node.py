"""``ros2 run robcutt_guidance markers``: RViz / Foxglove markers of the path following.

Subscribes ``helical_path`` (transient local), ``pose`` and ``guidance/setpoint``;
publishes ``visualization_msgs/MarkerArray``:

* ``markers/path`` (transient local, once per helix): the helix, the projection circle
  at the start and end depths, the target and the gamma_g sphere;
* ``markers/state`` (one per setpoint, so at the control rate): the vehicle arrow, the
  desired-heading arrow, the look-ahead circle and the foresight point. The pose and the
  setpoint are joined by stamp (the setpoint carries the stamp of its pose).

The geometry is ``robcutt_guidance.markers``; this node only fills the messages. Frame:
the messages' own ``header.frame_id`` (``world_ned``). Parameters: ``lookahead`` and
``goal_tolerance`` (as the guidance's, read from guidance.yaml) and ``sample_spacing``
(as the path generator's), and ``node.time_source`` (:mod:`robcutt_ros.time_source`):
the stamp of its ``/diagnostics`` from the node clock (``clock``, default) or the newest
pose or setpoint stamp (``stamps``, no ``/clock`` needed in lockstep).
"""
from __future__ import annotations

import dataclasses

from builtin_interfaces.msg import Duration as DurationMsg
from geometry_msgs.msg import Point, PoseStamped
from robcutt_common import topics
from robcutt_common.conversions import quaternion_to_yaw
from robcutt_common.spec import field_doc
from robcutt_common.stamp_join import StampJoin
from robcutt_guidance import markers
from robcutt_guidance.defaults import marker_defaults
from robcutt_guidance.helix_msg import read_helix
from robcutt_msgs.msg import GuidanceSetpoint, HelicalPath
from robcutt_ros import qos, time_source
from robcutt_ros.lifecycle import ManagedNode
from robcutt_ros.node_main import command_line, run_node
from robcutt_ros.ros_params import log_summary, ParameterBinding
from visualization_msgs.msg import Marker, MarkerArray

_KINDS = {markers.LINE_STRIP: Marker.LINE_STRIP, markers.SPHERE: Marker.SPHERE,
          markers.ARROW: Marker.ARROW}


def to_marker(shape: markers.Shape, header) -> Marker:
    """One :class:`markers.Shape` as a ``visualization_msgs/Marker`` (action ADD)."""
    m = Marker()
    m.header = header
    m.ns, m.id = shape.name, 0
    m.type, m.action = _KINDS[shape.kind], Marker.ADD
    m.pose.orientation.w = 1.0
    m.color.r, m.color.g, m.color.b, m.color.a = (float(c) for c in shape.colour)
    m.lifetime = DurationMsg()          # 0: until replaced
    m.frame_locked = False
    if shape.kind == markers.SPHERE:
        (centre,) = shape.points
        m.pose.position.x, m.pose.position.y, m.pose.position.z = centre
        m.scale.x = m.scale.y = m.scale.z = float(shape.size)
        return m
    m.points = [Point(x=float(p[0]), y=float(p[1]), z=float(p[2])) for p in shape.points]
    if shape.kind == markers.ARROW:
        # points = tail, head: scale.x shaft diameter, y head diameter, z head length
        m.scale.x, m.scale.y, m.scale.z = shape.size, 2.0 * shape.size, 3.0 * shape.size
    else:
        m.scale.x = float(shape.size)   # line width
    return m


def marker_array(shapes, header, clear_first: bool = False) -> MarkerArray:
    out = MarkerArray()
    if clear_first:
        clear = Marker()
        clear.header = header
        clear.action = Marker.DELETEALL
        out.markers.append(clear)
    out.markers.extend(to_marker(s, header) for s in shapes)
    return out


class MarkersNode(ManagedNode):
    """The node's lifecycle transitions.

    Configure declares the parameters and makes the publishers; the helix is kept in every
    configured state and drawn while active.
    """

    TASK = 'RViz markers'
    TIME_FROM_STAMPS = True

    def __init__(self, **kwargs):
        super().__init__('markers', **kwargs)
        self.helix_msg: HelicalPath | None = None

    def configure(self) -> None:
        self.params = ParameterBinding(self, markers.MarkerParams, on_change=self._on_params,
                                       defaults=marker_defaults()).value
        log_summary(self, 'marker parameters', self.params)
        self.pub_path = self.create_publisher(MarkerArray, topics.MARKERS_PATH, qos.LATCHED)
        self.pub_state = self.create_publisher(MarkerArray, topics.MARKERS_STATE, qos.CONTROL)
        self.join = StampJoin(('pose', 'setpoint'), self._on_joined)
        self.create_subscription(HelicalPath, topics.HELICAL_PATH, self._on_path, qos.LATCHED,
                                 while_inactive=True)
        self.create_subscription(PoseStamped, topics.POSE, self._on_pose, qos.CONTROL)
        self.create_subscription(GuidanceSetpoint, topics.SETPOINT, self._on_setpoint,
                                 qos.CONTROL)

    def activate(self) -> None:
        if self.helix_msg is not None:
            self._on_path(self.helix_msg)

    def cleanup(self) -> None:
        self.helix_msg = None
        self.newest_input = None

    def _on_params(self, params: markers.MarkerParams) -> None:
        self.params = params
        if self.helix_msg is not None:
            self._on_path(self.helix_msg)

    def _on_path(self, msg: HelicalPath) -> None:
        helix = read_helix(msg, self.get_logger(), 'helical path not drawn')
        if helix is None:
            return
        self.helix_msg = msg
        if not self.active:
            return            # drawn on activation
        self.join.reset()
        self.pub_path.publish(marker_array(markers.path_shapes(helix, self.params),
                                           msg.header, clear_first=True))

    def _on_pose(self, msg: PoseStamped) -> None:
        self.join.add('pose', self.note_input(msg), msg)

    def _on_setpoint(self, msg: GuidanceSetpoint) -> None:
        self.join.add('setpoint', self.note_input(msg), msg)

    def _on_joined(self, stamp: int, inputs: dict) -> None:
        pose, setpoint = inputs['pose'], inputs['setpoint']
        p, q = pose.pose.position, pose.pose.orientation
        try:
            psi = quaternion_to_yaw(q.x, q.y, q.z, q.w)
            la = setpoint.lookahead
            shapes = markers.state_shapes((p.x, p.y, p.z), psi, setpoint.heading,
                                          (la.x, la.y, la.z), self.params)
        except ValueError as exc:
            self.get_logger().warning(f'markers not drawn: {exc}', throttle_duration_sec=1.0)
            return
        self.pub_state.publish(marker_array(shapes, setpoint.header))


def parameters_help() -> str:
    """Return the parameter list of ``markers --help``: defaults, descriptions, units, ranges."""
    defaults = marker_defaults()
    lines = [f'  {f.name} = {getattr(defaults, f.name)}: {field_doc(f)}'
             for f in dataclasses.fields(markers.MarkerParams)]
    lines.append(f'  {time_source.PARAMETER} = {time_source.CLOCK}: {time_source.DESCRIPTION}')
    return ('parameters (ROS 2; lookahead and goal_tolerance as in guidance.yaml,\n'
            'sample_spacing as in path_generator.yaml; set with --ros-args -p NAME:=VALUE\n'
            'or --params-file FILE):\n' + '\n'.join(lines))


def main(args=None) -> int:
    code = command_line('markers', __doc__, args, parameters=parameters_help())
    if code is not None:
        return code
    return run_node('markers', MarkersNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
