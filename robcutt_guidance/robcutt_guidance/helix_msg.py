"""``robcutt_guidance.helix.Helix`` <-> ``robcutt_msgs/HelicalPath`` and ``nav_msgs/Path``.

The message side of the helix, shared by the path generator, the guidance and markers
nodes, the launcher's monitor and the bag report (the only robcutt_guidance module besides
``nodes/`` that imports ROS messages).
"""
from __future__ import annotations

import math

from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path

from robcutt_common import topics
from robcutt_common.conversions import yaw_to_quaternion
from robcutt_guidance.helix import Helix, HelixResult, LEFT_HANDED, RIGHT_HANDED, start_direction
from robcutt_msgs.msg import HelicalPath

# One convention in both interfaces: HelicalPath's and FollowHelix's LEFT_HANDED (1) and
# RIGHT_HANDED (2) are the same values (robcutt_msgs CHANGELOG 0.2.0).
_HANDEDNESS_TO_MSG = {LEFT_HANDED: HelicalPath.LEFT_HANDED, RIGHT_HANDED: HelicalPath.RIGHT_HANDED}
_HANDEDNESS_FROM_MSG = {v: k for k, v in _HANDEDNESS_TO_MSG.items()}


def handedness_from_msg(value: int, field: str = 'HelicalPath.handedness') -> str:
    """Return ``'left'`` / ``'right'`` of an interface's handedness; ValueError otherwise."""
    if value not in _HANDEDNESS_FROM_MSG:
        raise ValueError(f'{field} = {value}: must be LEFT_HANDED ({HelicalPath.LEFT_HANDED}) '
                         f'or RIGHT_HANDED ({HelicalPath.RIGHT_HANDED})')
    return _HANDEDNESS_FROM_MSG[value]


def helix_to_msg(result: HelixResult, header) -> HelicalPath:
    h = result.helix
    msg = HelicalPath()
    msg.header = header
    msg.axis.x, msg.axis.y = h.axis
    msg.radius = h.radius
    msg.start.x, msg.start.y, msg.start.z = h.start
    msg.alpha = h.alpha
    msg.turns = h.turns
    msg.handedness = _HANDEDNESS_TO_MSG[h.handedness]
    msg.height = h.height
    msg.total_angle = h.total_angle
    msg.end.x, msg.end.y, msg.end.z = result.end_point
    msg.target_on_circle = result.target_on_circle
    return msg


def helix_from_msg(msg: HelicalPath) -> Helix:
    """Return the helix of a message; raises ValueError for an inconsistent message."""
    handedness = handedness_from_msg(msg.handedness)
    axis, start = (msg.axis.x, msg.axis.y), (msg.start.x, msg.start.y, msg.start.z)
    try:
        q0 = start_direction(axis, start)
    except ValueError:
        raise ValueError('HelicalPath.start lies on the axis') from None
    return Helix(axis=axis, radius=msg.radius, start=start, q0=q0,
                 alpha=msg.alpha, turns=int(msg.turns),
                 handedness=handedness, height=msg.height)


def read_helix(msg: HelicalPath, logger, what: str) -> Helix | None:
    """Return the helix of ``msg``, or None after logging ``<what>: <reason>`` as an error."""
    try:
        return helix_from_msg(msg)
    except ValueError as exc:
        logger.error(f'{what}: {exc}')
        return None


def helix_to_path(helix: Helix, header, max_spacing: float) -> Path:
    """Return the sampled helix for RViz / Foxglove, oriented along its tangent."""
    path = Path()
    path.header = header
    points = helix.sample(max_spacing=max_spacing)
    n = len(points)
    s = [helix.total_angle * i / max(n - 1, 1) for i in range(n)]
    tangents = helix.tangent(s)
    for (x, y, z), t in zip(points, tangents):
        pose = PoseStamped()
        pose.header = header
        pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = (float(x), float(y),
                                                                            float(z))
        q = pose.pose.orientation
        q.x, q.y, q.z, q.w = yaw_to_quaternion(math.atan2(t[1], t[0]))
        path.poses.append(pose)
    if not header.frame_id:
        path.header.frame_id = topics.EARTH_FRAME
    return path
