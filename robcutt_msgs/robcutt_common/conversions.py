"""Conversions shared by the nodes: time stamps and planar headings. ROS-free.

Stamps travel as integer nanoseconds; a simulation time k*h [s] maps to
``round(k*h*1e9)`` ns, so a stamp identifies a control step exactly.
"""
from __future__ import annotations

import math

TWO_PI = 2.0 * math.pi


def seconds_to_ns(t: float) -> int:
    return int(round(t * 1e9))


def stamp_to_ns(sec: int, nanosec: int) -> int:
    return int(sec) * 1_000_000_000 + int(nanosec)


def ns_to_stamp(ns: int) -> tuple:
    return divmod(int(ns), 1_000_000_000)


def yaw_to_quaternion(psi: float) -> tuple:
    """(x, y, z, w) of a rotation by ``psi`` about +z [rad]."""
    return 0.0, 0.0, math.sin(0.5 * psi), math.cos(0.5 * psi)


def quaternion_to_yaw(x: float, y: float, z: float, w: float) -> float:
    """Heading in [0, 2 pi) of a quaternion (roll and pitch ignored)."""
    psi = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return psi % TWO_PI
