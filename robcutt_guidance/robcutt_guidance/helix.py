"""3-D helical path generation: Algorithm 1 and eqs. (2)-(5) (Sec. IV of the paper).

The helix is described by its *progress angle* ``s = |theta|`` in ``[0, alpha + 2*pi*N]``
(eq. 5).  ``theta = +s`` for a left-handed helix (the angle grows from +x toward +y,
counter-clockwise seen from above) and ``theta = -s`` for a right-handed one.
ERRATA.md: experiment 2 (eq. 22) is the left-handed branch with alpha = pi/3.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Sequence

import numpy as np

from robcutt_common.spec import required, validate
from robcutt_guidance.angles import angle_eq4, TWO_PI

LEFT_HANDED = 'left'
RIGHT_HANDED = 'right'
HANDEDNESS = (LEFT_HANDED, RIGHT_HANDED)

AXIS_TOLERANCE = 1e-6   # a projection closer than this to the axis has no direction [m]


def _finite_vector(name: str, value, length: int) -> tuple:
    try:
        vec = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f'{name} = {value!r}: must be a sequence of {length} numbers') from None
    if len(vec) != length:
        raise ValueError(f'{name} = {value!r}: must have {length} elements')
    if not all(math.isfinite(v) for v in vec):
        raise ValueError(f'{name} = {value!r}: must be finite')
    return vec


def _check_turns(name: str, turns) -> int:
    if isinstance(turns, bool) or not isinstance(turns, (int, np.integer)):
        raise ValueError(f'{name} = {turns!r}: the number of turns N must be an integer')
    if turns < 0:
        raise ValueError(f'{name} = {turns}: the number of turns N must be >= 0')
    return int(turns)


def _check_handedness(name: str, handedness) -> str:
    if handedness not in HANDEDNESS:
        raise ValueError(f'{name} = {handedness!r}: must be one of {list(HANDEDNESS)}')
    return handedness


@dataclasses.dataclass(frozen=True)
class Helix:
    """The helical path of eq. (5).

    All methods are vectorised over the progress angle ``s`` [rad]; values outside
    ``[0, total_angle]`` extrapolate the helix.
    """

    axis: tuple          # O^H = (x0^H, y0^H) [m]
    radius: float        # R_h [m]
    start: tuple         # S^H = (x^H, y^H, z^H), z^H = z_s [m]
    q0: tuple            # unit vector (q0x^H, q0y^H) from the axis to S^H [-]
    alpha: float         # rotation angle from O^H S^H to O^H P_g, in [0, 2*pi) [rad]
    turns: int           # N, number of full turns [-]
    handedness: str      # LEFT_HANDED (theta > 0) or RIGHT_HANDED (theta <= 0)
    height: float        # h^H = z_g - z_s [m]

    def __post_init__(self):
        object.__setattr__(self, 'axis', _finite_vector('Helix.axis', self.axis, 2))
        object.__setattr__(self, 'start', _finite_vector('Helix.start', self.start, 3))
        object.__setattr__(self, 'q0', _finite_vector('Helix.q0', self.q0, 2))
        for name in ('radius', 'alpha', 'height'):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f'Helix.{name} = {v!r}: must be a finite number')
        if not self.radius > 0.0:
            raise ValueError(f'Helix.radius = {self.radius} m: must be > 0 m')
        if abs(math.hypot(*self.q0) - 1.0) > 1e-9:
            raise ValueError(f'Helix.q0 = {self.q0}: must be a unit vector')
        if not 0.0 <= self.alpha < TWO_PI:
            raise ValueError(f'Helix.alpha = {self.alpha} rad: must be in [0, 2*pi)')
        _check_turns('Helix.turns', self.turns)
        _check_handedness('Helix.handedness', self.handedness)
        if not self.total_angle > 0.0:
            raise ValueError('Helix: alpha + 2*pi*N must be > 0 (target in the start '
                             'direction needs N >= 1)')
        expected = (self.axis[0] + self.radius * self.q0[0],
                    self.axis[1] + self.radius * self.q0[1])
        if math.hypot(self.start[0] - expected[0], self.start[1] - expected[1]) > 1e-6 * max(
                1.0, self.radius):
            raise ValueError(f'Helix.start = {self.start}: must be axis + radius*q0 = {expected}')

    # --- scalar properties ------------------------------------------------------------
    @property
    def total_angle(self) -> float:
        """Span of |theta| (eq. 5), alpha + 2*pi*N [rad]."""
        return self.alpha + TWO_PI * self.turns

    @property
    def slope(self) -> float:
        """h^H / (alpha + 2*pi*N), depth per radian of progress (eq. 5) [m/rad]."""
        return self.height / self.total_angle

    @property
    def sign(self) -> float:
        """+1 for a left-handed helix (theta > 0), -1 for a right-handed one."""
        return 1.0 if self.handedness == LEFT_HANDED else -1.0

    @property
    def start_angle(self) -> float:
        """Polar angle of q0 about the axis, atan2(q0y, q0x) [rad]."""
        return math.atan2(self.q0[1], self.q0[0])

    @property
    def end_point(self) -> tuple:
        """Helix point at s = total_angle, (x, y, z) [m]."""
        return tuple(float(v) for v in self.point(self.total_angle))

    # --- vectorised geometry ----------------------------------------------------------
    def theta(self, s):
        """Return theta of eq. (5) for progress ``s`` (theta = sign * s) [rad]."""
        return self.sign * np.asarray(s, dtype=float)

    def point(self, s) -> np.ndarray:
        """Return the helix points of eq. (5) for progress ``s``, shape ``(..., 3)`` [m]."""
        s = np.asarray(s, dtype=float)
        th = self.sign * s
        c, sn = np.cos(th), np.sin(th)
        qx, qy = self.q0
        x = self.axis[0] + self.radius * (c * qx - sn * qy)
        y = self.axis[1] + self.radius * (sn * qx + c * qy)
        z = self.start[2] + self.slope * s
        return np.stack([x, y, z], axis=-1)

    def tangent(self, s) -> np.ndarray:
        """Return the unit tangent d(point)/ds / |.| in the direction of progress, ``(..., 3)``."""
        s = np.asarray(s, dtype=float)
        th = self.sign * s
        c, sn = np.cos(th), np.sin(th)
        qx, qy = self.q0
        k = self.sign * self.radius
        dx = k * (-sn * qx - c * qy)
        dy = k * (c * qx - sn * qy)
        dz = np.full_like(dx, self.slope)
        return np.stack([dx, dy, dz], axis=-1) / math.hypot(self.radius, self.slope)

    def arc_length(self, s):
        """Arc length from the start to progress ``s``: sqrt(R_h^2 + slope^2) * s [m]."""
        return math.hypot(self.radius, self.slope) * np.asarray(s, dtype=float)

    def sample(self, n: int | None = None, max_spacing: float | None = None) -> np.ndarray:
        """Points for display: ``n`` points, or enough that chords are <= ``max_spacing`` m."""
        if (n is None) == (max_spacing is None):
            raise ValueError('Helix.sample: give exactly one of n and max_spacing')
        if max_spacing is not None:
            if not (math.isfinite(max_spacing) and max_spacing > 0.0):
                raise ValueError(f'max_spacing = {max_spacing}: must be > 0 m')
            n = int(math.ceil(float(self.arc_length(self.total_angle)) / max_spacing)) + 1
        if isinstance(n, bool) or int(n) != n or n < 2:
            raise ValueError(f'n = {n!r}: must be an integer >= 2')
        return self.point(np.linspace(0.0, self.total_angle, int(n)))


@dataclasses.dataclass(frozen=True)
class HelixResult:
    """Output of :func:`generate_helix`."""

    helix: Helix
    target_on_circle: bool   # the target's projection is on the projection circle
    end_point: tuple         # where the helix ends, (x, y, z) [m]
    message: str             # explains any adjustment of the target


def start_direction(axis: Sequence[float], start: Sequence[float]) -> tuple:
    """q0 of eq. (3): the unit vector from the axis O^H to S^H in the xy plane [-].

    Raises ValueError when S^H lies on the axis. The path generator and every receiver of
    a HelicalPath message compute q0 with this one function, so they hold the same q0.
    """
    dx, dy = start[0] - axis[0], start[1] - axis[1]
    norm = math.hypot(dx, dy)
    if not norm > 0.0:
        raise ValueError(f'start = {tuple(start)}: lies on the helix axis {tuple(axis)}')
    return dx / norm, dy / norm


def _checked_inputs(start, target, axis, radius, turns, handedness,
                    on_circle_tolerance) -> tuple:
    """Check the inputs of :func:`generate_helix`.

    Returns (start, target, axis, turns, handedness); ValueError naming the bad one.
    """
    start = _finite_vector('start', start, 3)
    target = _finite_vector('target', target, 3)
    axis = _finite_vector('axis', axis, 2)
    if isinstance(radius, bool) or not isinstance(radius, (int, float)) \
            or not math.isfinite(radius):
        raise ValueError(f'radius = {radius!r}: must be a finite number')
    if not radius > 0.0:
        raise ValueError(f'radius = {radius} m: the helix radius R_h must be > 0 m')
    turns = _check_turns('turns', turns)
    handedness = _check_handedness('handedness', handedness)
    if not (math.isfinite(on_circle_tolerance) and on_circle_tolerance >= 0.0):
        raise ValueError(f'on_circle_tolerance = {on_circle_tolerance!r}: must be >= 0 m')
    return start, target, axis, turns, handedness


def _angular_span(alpha_s: float, alpha_g: float, handedness: str) -> float:
    """Return alpha [rad] of Algorithm 1, lines 4-8.

    The angle from S^H to the target direction, turning the helix's way; a full turn
    (2*pi) is taken as 0.
    """
    alpha_temp = alpha_g - alpha_s                                   # line 4
    if handedness == RIGHT_HANDED:                                   # line 6
        alpha = TWO_PI - alpha_temp if alpha_temp >= 0.0 else -alpha_temp
    else:                                                            # line 8
        alpha = alpha_temp if alpha_temp >= 0.0 else alpha_temp + TWO_PI
    if alpha >= TWO_PI:
        alpha = 0.0
    return alpha


def _end_message(target, radius: float, offset: float, end, on_circle: bool) -> str:
    """Return where the helix ends, against the target (``offset``: radial, [m])."""
    if on_circle:
        return (f'target {target} lies on the projection circle (radial offset '
                f'{offset:+.4f} m); the helix ends at the target')
    return (f'target {target} is not on the projection circle of radius {radius} m '
            f'(radial offset {offset:+.4f} m); the helix ends at the circle point '
            f'({end[0]:.4f}, {end[1]:.4f}) in the target direction at the target '
            f'depth {target[2]:.4f} m')


def generate_helix(start: Sequence[float], target: Sequence[float], axis: Sequence[float],
                   radius: float, turns: int, handedness: str,
                   on_circle_tolerance: float = 1e-3) -> HelixResult:
    """Algorithm 1: the helix from the initial position P_s to the target P_g.

    * S^H solves eqs. (2)-(3): the point of the projection circle on the ray from
      the axis through the projection of P_s; z^H = z_s.
    * alpha_s, alpha_g from eq. (4); alpha_temp = alpha_g - alpha_s (line 4);
      right-handed (line 6): alpha = 2*pi - alpha_temp if alpha_temp >= 0 else -alpha_temp;
      left-handed (line 8): alpha = alpha_temp if alpha_temp >= 0 else alpha_temp + 2*pi.
      alpha = 2*pi (right-handed, target in the start direction) is taken as 0.
    * A target off the projection circle: the helix ends at the circle point in the
      target's direction at the target's depth.
    """
    start, target, axis, turns, handedness = _checked_inputs(
        start, target, axis, radius, turns, handedness, on_circle_tolerance)
    x0, y0 = axis
    xs_e, ys_e = start[0] - x0, start[1] - y0
    rho_s = math.hypot(xs_e, ys_e)
    if rho_s < AXIS_TOLERANCE:
        raise ValueError(f'start = {start}: its projection lies on the helix axis {axis}, '
                         'so the start direction of the helix is undefined')
    xg_e, yg_e = target[0] - x0, target[1] - y0
    rho_g = math.hypot(xg_e, yg_e)
    if rho_g < AXIS_TOLERANCE:
        raise ValueError(f'target = {target}: its projection lies on the helix axis {axis}, '
                         'so the end direction of the helix is undefined')

    # Eqs. (2)-(3): S^H on the ray O^H -> P_s at distance R_h.
    q0 = (xs_e / rho_s, ys_e / rho_s)
    s_h = (x0 + radius * q0[0], y0 + radius * q0[1], start[2])   # z^H = z_s
    # Eq. (4), with x_se = x^H - x0^H (same direction as P_s - O^H).
    alpha_s = angle_eq4(radius * q0[0], radius * q0[1])
    alpha_g = angle_eq4(xg_e, yg_e)
    alpha = _angular_span(alpha_s, alpha_g, handedness)              # lines 4-8
    if alpha + TWO_PI * turns <= 0.0:
        raise ValueError(f'target = {target}: lies in the start direction and turns = 0, '
                         'so the helix would have no angular span; use turns >= 1')
    # q0 as a receiver of S^H and O^H rebuilds it (start_direction), so the helix of the
    # HelicalPath message and this one are the same floats.
    helix = Helix(axis=axis, radius=float(radius), start=s_h, q0=start_direction(axis, s_h),
                  alpha=alpha, turns=turns, handedness=handedness,
                  height=target[2] - start[2])
    end = helix.end_point
    offset = rho_g - radius
    on_circle = abs(offset) <= on_circle_tolerance
    return HelixResult(helix=helix, target_on_circle=on_circle, end_point=end,
                       message=_end_message(target, radius, offset, end, on_circle))


@dataclasses.dataclass(frozen=True)
class PathGeneratorParams:
    """Parameters of the path generator; their values: config/path_generator.yaml (exp. 1)."""

    axis: tuple = required('helix axis O^H (x0, y0)', 'm', kind=tuple, length=2)
    radius: float = required('helix radius R_h', 'm', min=0.0, min_exclusive=True)
    turns: int = required('minimum number of turns N', min=0, kind=int)
    handedness: str = required('helix handedness', choices=HANDEDNESS, kind=str)
    target: tuple = required('target position P_g (x, y, z)', 'm', kind=tuple, length=3)
    start: tuple = required('initial position P_s, used when use_first_pose is false', 'm',
                            kind=tuple, length=3)
    use_first_pose: bool = required("start from the vehicle's first pose instead of start",
                                    kind=bool)
    on_circle_tolerance: float = required('radial distance under which the target counts '
                                          'as on the projection circle', 'm', min=0.0)
    sample_spacing: float = required('maximum spacing of the displayed path points', 'm',
                                     min=0.0, min_exclusive=True)

    def __post_init__(self):
        validate(self)
        _check_turns('PathGeneratorParams.turns', self.turns)
        for name, n in (('axis', 2), ('target', 3), ('start', 3)):
            if len(getattr(self, name)) != n:
                raise ValueError(f'PathGeneratorParams.{name}: must have {n} elements')

    def generate(self, first_pose: Sequence[float] | None = None) -> HelixResult:
        """Return the helix from ``first_pose`` (if ``use_first_pose``) or from ``start``."""
        if self.use_first_pose and first_pose is None:
            raise ValueError('PathGeneratorParams.generate: use_first_pose is true but no '
                             'first pose was given')
        start = first_pose if self.use_first_pose else self.start
        return generate_helix(start, self.target, self.axis, self.radius, self.turns,
                              self.handedness, self.on_circle_tolerance)
