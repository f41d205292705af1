"""``ros2 run robcutt_guidance path_generator``: Algorithm 1 as a node.

Publishes the helix as ``robcutt_msgs/HelicalPath`` and a sampled ``nav_msgs/Path``,
both transient-local so late subscribers get them. The start is the parameter
``start`` or, with ``use_first_pose``, the vehicle's first pose. A new goal, a
``geometry_msgs/PointStamped`` on ``goal`` (or a change of the ``target``
parameter), regenerates the helix from the vehicle's latest pose. An unreachable goal
is rejected with a logged reason and a status on ``path_generator/status``; the node
keeps the old path and keeps running.
"""
from __future__ import annotations

import dataclasses

from geometry_msgs.msg import PointStamped, PoseStamped
from nav_msgs.msg import Path
from rclpy.node import Node
from std_msgs.msg import String

from robcutt_common import qos, topics
from robcutt_common.node_main import run_node
from robcutt_common.ros_params import ParameterBinding, log_summary
from robcutt_guidance.helix import PathGeneratorParams
from robcutt_guidance.nodes.helix_msg import helix_to_msg, helix_to_path
from robcutt_msgs.msg import HelicalPath


class PathGeneratorNode(Node):
    def __init__(self):
        super().__init__('path_generator')
        self._binding = ParameterBinding(self, PathGeneratorParams,
                                         on_change=self._on_params)
        self.params = self._binding.value
        log_summary(self, 'path generator parameters', self.params)
        self.pub_helix = self.create_publisher(HelicalPath, topics.HELICAL_PATH, qos.LATCHED)
        self.pub_path = self.create_publisher(Path, topics.PATH, qos.LATCHED)
        self.pub_status = self.create_publisher(String, topics.PATH_STATUS, qos.LATCHED)
        self.create_subscription(PoseStamped, topics.POSE, self._on_pose, qos.CONTROL)
        self.create_subscription(PointStamped, topics.GOAL, self._on_goal, qos.CONTROL)
        self.latest_pose = None
        self.result = None
        if not self.params.use_first_pose:
            self.generate(None)

    def _on_pose(self, msg: PoseStamped) -> None:
        p = msg.pose.position
        if not all(map(_finite, (p.x, p.y, p.z))):
            return
        first = self.latest_pose is None
        self.latest_pose = (p.x, p.y, p.z)
        if first and self.params.use_first_pose and self.result is None:
            self.generate(self.latest_pose)

    def _on_goal(self, msg: PointStamped) -> None:
        target = (msg.point.x, msg.point.y, msg.point.z)
        try:
            params = dataclasses.replace(self.params, target=target)
        except ValueError as exc:
            self.reject(f'goal {target}: {exc}')
            return
        self.generate(self.latest_pose, params, regenerate=True)

    def _on_params(self, params: PathGeneratorParams) -> None:
        self.generate(self.latest_pose, params, regenerate=True)

    def generate(self, pose, params: PathGeneratorParams | None = None,
                 regenerate: bool = False) -> None:
        params = params or self.params
        if regenerate and pose is not None:
            params = dataclasses.replace(params, use_first_pose=True)
        try:
            result = params.generate(pose if params.use_first_pose else None)
        except ValueError as exc:
            self.reject(str(exc))
            return
        self.params, self.result = params, result
        header = self._header()
        self.pub_helix.publish(helix_to_msg(result, header))
        self.pub_path.publish(helix_to_path(result.helix, header, params.sample_spacing))
        h = result.helix
        text = (f'accepted: helix axis {h.axis}, R {h.radius} m, N {h.turns}, '
                f'{h.handedness}-handed, alpha {h.alpha:.4f} rad, total '
                f'{h.total_angle:.4f} rad, slope {h.slope:.5f} m/rad; {result.message}')
        self.pub_status.publish(String(data=text))
        self.get_logger().info(text)

    def reject(self, reason: str) -> None:
        text = f'rejected: {reason}'
        self.get_logger().error(text)
        self.pub_status.publish(String(data=text))

    def _header(self):
        header = HelicalPath().header
        header.stamp = self.get_clock().now().to_msg()
        header.frame_id = topics.EARTH_FRAME
        return header


def _finite(v: float) -> bool:
    return v == v and abs(v) != float('inf')


def main(args=None) -> int:
    return run_node('path_generator', PathGeneratorNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
