"""Visualization geometry of the helical path following, without ROS.

Builds the shapes that ``markers_node`` turns into ``visualization_msgs/MarkerArray``:

* static, per helix (published latched): the helix of eq. (5) as a line strip, the
  projection circle (radius R_h about the axis O^H) at the start depth z_s and at the
  target depth, the target (the helix end) and the sphere of radius gamma_g around it
  (the target counts as reached inside it);
* per pose (published at the control rate): the vehicle as an arrow along its heading
  psi, the desired heading psi_d of eq. (10) as a second arrow, the virtual
  (look-ahead) circle of radius gamma centred on the vehicle (eqs. 6-7) and the
  foresight point P_los on it.

Coordinates are the earth frame of the messages (x, y horizontal, z = depth down),
lengths in m, angles in rad from +x towards +y. Every shape is a plain frozen
dataclass; nothing here imports rclpy or a message package.
"""
from __future__ import annotations

import dataclasses
import math

from robcutt_common.spec import param, required, validate
from robcutt_guidance.helix import Helix, PathGeneratorParams
from robcutt_guidance.los import LosParams

LINE_STRIP, SPHERE, ARROW = 'line_strip', 'sphere', 'arrow'
CIRCLE_SEGMENTS = 72            # chords of a drawn circle [-]

# RGBA colours [0, 1]
HELIX_COLOUR = (0.10, 0.45, 0.95, 1.0)
CIRCLE_COLOUR = (0.55, 0.55, 0.55, 0.8)
TARGET_COLOUR = (0.90, 0.15, 0.15, 1.0)
GOAL_SPHERE_COLOUR = (0.90, 0.15, 0.15, 0.25)
VEHICLE_COLOUR = (1.00, 0.65, 0.00, 1.0)
DESIRED_COLOUR = (0.15, 0.80, 0.25, 1.0)
LOOKAHEAD_COLOUR = (0.15, 0.80, 0.25, 0.8)


def _same_as(cls, name: str):
    """Return a required field declared as ``cls.name`` (same description, unit, range)."""
    f = next(f for f in dataclasses.fields(cls) if f.name == name)
    meta = f.metadata
    return required(meta['description'], meta['unit'], min=meta['min'], max=meta['max'],
                    min_exclusive=meta['min_exclusive'])


@dataclasses.dataclass(frozen=True)
class MarkerParams:
    """What the markers show of the guidance and path generator parameters.

    The same names and meanings as ``LosParams`` and ``PathGeneratorParams``, and no
    default of their own: a node takes them from the same parameter files
    (guidance.yaml, path_generator.yaml; ``robcutt_guidance.defaults``), so the drawn
    circles are the ones the guidance uses. The drawing sizes are the markers' own.
    """

    lookahead: float = _same_as(LosParams, 'lookahead')
    goal_tolerance: float = _same_as(LosParams, 'goal_tolerance')
    sample_spacing: float = _same_as(PathGeneratorParams, 'sample_spacing')
    arrow_length: float = param(0.25, 'length of the vehicle and desired-heading arrows',
                                'm', min=0.0, min_exclusive=True)
    line_width: float = param(0.01, 'width of drawn lines and arrow shafts', 'm',
                              min=0.0, min_exclusive=True)

    def __post_init__(self):
        validate(self)


@dataclasses.dataclass(frozen=True)
class Shape:
    """One marker of a shape.

    ``kind`` LINE_STRIP (``points``), SPHERE (``points[0]`` the centre, ``size`` the diameter) or
    ARROW (``points`` = tail, head; ``size`` the shaft diameter).
    """

    name: str                   # marker namespace, unique per shape
    kind: str
    points: tuple               # ((x, y, z), ...) [m]
    size: float                 # [m], see the class docstring
    colour: tuple               # (r, g, b, a) in [0, 1]


def circle(centre, radius: float, z: float, segments: int = CIRCLE_SEGMENTS) -> tuple:
    """Return a closed horizontal circle at depth ``z`` as ``segments + 1`` points [m]."""
    cx, cy = centre[0], centre[1]
    return tuple((cx + radius * math.cos(2 * math.pi * k / segments),
                  cy + radius * math.sin(2 * math.pi * k / segments), float(z))
                 for k in range(segments + 1))


def helix_points(helix: Helix, spacing: float) -> tuple:
    """Eq. (5) sampled with chords of at most ``spacing`` m, start to end."""
    return tuple(tuple(float(v) for v in p) for p in helix.sample(max_spacing=spacing))


def path_shapes(helix: Helix, params: MarkerParams) -> list:
    """Return the static shapes of one helix."""
    end = helix.end_point
    width = params.line_width
    return [
        Shape('helix', LINE_STRIP, helix_points(helix, params.sample_spacing), width,
              HELIX_COLOUR),
        Shape('projection_circle_start', LINE_STRIP,
              circle(helix.axis, helix.radius, helix.start[2]), width / 2, CIRCLE_COLOUR),
        Shape('projection_circle_end', LINE_STRIP,
              circle(helix.axis, helix.radius, end[2]), width / 2, CIRCLE_COLOUR),
        Shape('target', SPHERE, (end,), 4 * width, TARGET_COLOUR),
        Shape('goal_tolerance', SPHERE, (end,), 2 * params.goal_tolerance,
              GOAL_SPHERE_COLOUR),
    ]


def heading_arrow(position, psi: float, length: float) -> tuple:
    """Tail and head of an arrow of ``length`` m from ``position`` along heading psi."""
    x, y, z = (float(v) for v in position)
    return ((x, y, z), (x + length * math.cos(psi), y + length * math.sin(psi), z))


def state_shapes(position, psi: float, psi_d: float, lookahead_point,
                 params: MarkerParams) -> list:
    """Return the per-pose shapes.

    Vehicle and desired heading arrows, the look-ahead circle (centre the vehicle, radius gamma, at
    the vehicle's depth) and the foresight point.

    Raises ``ValueError`` on a non-finite input: nothing is drawn from it.
    """
    values = [*position, psi, psi_d, *lookahead_point]
    if not all(math.isfinite(float(v)) for v in values):
        raise ValueError(f'non-finite marker input {values}')
    width = params.line_width
    return [
        Shape('vehicle', ARROW, heading_arrow(position, psi, params.arrow_length), 2 * width,
              VEHICLE_COLOUR),
        Shape('desired_heading', ARROW, heading_arrow(position, psi_d, params.arrow_length),
              width, DESIRED_COLOUR),
        Shape('lookahead_circle', LINE_STRIP,
              circle(position, params.lookahead, position[2]), width / 2, LOOKAHEAD_COLOUR),
        Shape('lookahead_point', SPHERE, (tuple(float(v) for v in lookahead_point),),
              4 * width, LOOKAHEAD_COLOUR),
    ]
