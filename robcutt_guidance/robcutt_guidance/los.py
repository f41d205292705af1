"""LOS guidance for the helical path: Algorithm 2 and eqs. (6)-(10) (Sec. V-A).

Per control period:

* alpha_total += alpha_cur (line 5), tracked by :class:`HelixProgress`;
* the foresight point on the projection plane: the intersection of the virtual
  circle (centre the vehicle, radius gamma) with the projection circle (eqs. 6-7);
  of two intersections the one further forward along the helix; with none, the
  circle point on the line from the axis through the vehicle that is closest to the
  virtual circle (eqs. 8-9);
* alpha_for, unwrapped by ``while alpha_for < alpha_total - pi/4: alpha_for += 2*pi``
  (line 6, ERRATA.md) and clamped to ``[0, alpha + 2*pi*N]``: near the end the
  foresight point is the helix end, which leads the vehicle onto the target;
* z_d = z^H + alpha_for * h^H / (alpha + 2*pi*N) (line 9);
* psi_d from eq. (10): the bearing from the vehicle to the foresight point.

``update`` is plain scalar math (no numpy): it is deterministic and cheap.
"""
from __future__ import annotations

import dataclasses
import math

from robcutt_common.spec import required, validate
from robcutt_guidance.angles import angle_eq4, TWO_PI, wrap_to_2pi
from robcutt_guidance.helix import AXIS_TOLERANCE, Helix
from robcutt_guidance.path_error import HelixProgress, path_following_error


@dataclasses.dataclass(frozen=True)
class LosParams:
    """LOS guidance parameters; their values: config/guidance.yaml (experiment 1, Sec. VI)."""

    lookahead: float = required('radius gamma of the virtual circle', 'm',
                                min=0.0, min_exclusive=True)
    goal_tolerance: float = required('distance gamma_g under which the target is reached',
                                     'm', min=0.0, min_exclusive=True)
    surge_speed: float = required('desired surge speed u_d', 'm/s', min=0.0)
    reach_samples: int = required('consecutive poses closer than gamma_g before the target '
                                  'counts as reached (one noisy pose must not end the run)',
                                  kind=int, min=1)
    approach: str = required('foresight point away from the projection circle: '
                             "'paper' = Algorithm 2 (eqs. 8-9: the circle point on the line "
                             "from the axis, a head-on approach); 'tangent' = the virtual "
                             'circle grows to the tangent length (approach_lookahead)',
                             kind=str, choices=('paper', 'tangent'))

    def __post_init__(self):
        validate(self)

    def check_radius(self, radius: float) -> None:
        """Cross-parameter check against the helix radius R_h [m]: gamma < 2*R_h.

        With gamma >= 2*R_h the virtual circle of a vehicle on the path holds the whole
        projection circle and eqs. (6)-(7) never have a solution.  Shared by the
        start-up validation (``simulate``, ``bringup``), :class:`LosGuidance` and a live
        parameter change on the guidance node.
        """
        if not self.lookahead < 2.0 * radius:
            raise ValueError(f'lookahead (gamma) = {self.lookahead} m must be < 2*R_h = '
                             f'{2.0 * radius} m (path_generator.radius = {radius} m): '
                             'otherwise the virtual circle of a vehicle on the path never '
                             'meets the projection circle')


@dataclasses.dataclass(frozen=True)
class GuidanceOutput:
    """One step of Algorithm 2."""

    psi_d: float               # target heading, eq. (10), in [0, 2*pi) [rad]
    z_d: float                 # target depth, line 9 [m]
    surge_speed: float         # u_d, 0 once the target is reached [m/s]
    lookahead: tuple           # foresight point P_los (x_d, y_d, z_d) [m]
    alpha_total: float         # vehicle's unwrapped progress around the axis [rad]
    alpha_for: float           # progress of the foresight point, in [0, total] [rad]
    fallback: bool             # no intersection: eqs. (8)-(9) were used
    path_error: float          # 3-step path-following error of Sec. VI [m]
    distance_to_target: float  # 3-D distance to the helix end point [m]
    # reached: distance_to_target < gamma_g for reach_samples poses on the last half turn
    # (latched)
    reached: bool
    progress: float            # alpha_total / total angle, clamped to [0, 1] [-]


def approach_lookahead(d: float, radius: float, gamma: float) -> float:
    """Radius of the virtual circle for the ``tangent`` approach [m].

    gamma' = max(gamma, sqrt(|d^2 - R_h^2|)), with d the vehicle's distance from the axis
    on the projection plane.  Put into eqs. (6)-(7) in place of gamma it gives
    cos(beta) = (d^2 + R_h^2 - gamma'^2) / (2 d R_h):

    * outside the circle, d > R_h, with gamma' = sqrt(d^2 - R_h^2) (the tangent length):
      cos(beta) = R_h / d, the foresight point is the tangent point of the circle seen
      from the vehicle, on the side of the helix's sense: the vehicle joins the circle
      along its tangent, moving the path's way;
    * inside, d < R_h, with gamma' = sqrt(R_h^2 - d^2): cos(beta) = d / R_h, the vehicle
      heads perpendicular to its radius (along the concentric circle through it), so it
      spirals out onto the circle instead of crossing it head-on;
    * near the circle, |d^2 - R_h^2| <= gamma^2, gamma' = gamma: Algorithm 2 unchanged.

    gamma' is continuous in d and always gives an intersection (|R_h - gamma'| <= d <=
    R_h + gamma' for d > 0), so eqs. (8)-(9) are needed only on the axis.  This departs
    from Algorithm 2, which falls back to eqs. (8)-(9) outside the band
    |R_h - gamma| <= d <= R_h + gamma and so meets the circle at a right angle.
    """
    return max(gamma, math.sqrt(abs(d * d - radius * radius)))


def unwrap_foresight(alpha_for: float, alpha_total: float) -> float:
    """Lines 6-8 of Algorithm 2 in closed form [rad].

    Adds the multiple of 2*pi that the loop ``while alpha_for < alpha_total - pi/4:
    alpha_for += 2*pi`` adds; the result lies in
    ``[alpha_total - pi/4, alpha_total - pi/4 + 2*pi)``.  Unlike the loop it also
    subtracts turns when ``alpha_for`` is too large (vehicle behind the start).
    """
    k = math.ceil((alpha_total - math.pi / 4.0 - alpha_for) / TWO_PI)
    out = alpha_for + TWO_PI * k
    if out >= alpha_total - math.pi / 4.0 + TWO_PI:   # rounding at the boundary
        out -= TWO_PI
    return out


class LosGuidance:
    """Algorithm 2 for one helix.  Call :meth:`update` once per control period."""

    def __init__(self, helix: Helix, params: LosParams):
        params.check_radius(helix.radius)
        self.helix = helix
        self.params = params
        self._x0, self._y0 = helix.axis
        self._r = helix.radius
        self._sign = helix.sign
        self._phi_s = helix.start_angle
        self._total = helix.total_angle
        self._slope = helix.slope
        self._zh = helix.start[2]
        self._end = helix.end_point
        self._progress = HelixProgress(helix)
        self.reset()

    def set_params(self, params: LosParams) -> None:
        """Take new parameters from the next :meth:`update` on, from the current position.

        The progress (alpha_total), the last heading and the reached latch are kept: only
        a new helix (a new :class:`LosGuidance`) or :meth:`reset` restarts the progress.
        Raises ``ValueError`` (and keeps the old parameters) if ``params`` does not fit
        the helix.
        """
        params.check_radius(self.helix.radius)
        self.params = params

    def reset(self) -> None:
        """Forget the progress, the last heading and the reached latch."""
        self._progress.reset()
        self._psi_d = None
        self._reached = False
        self._inside = 0          # consecutive poses within gamma_g

    def _circle_point(self, alpha: float) -> tuple:
        phi = self._phi_s + self._sign * alpha
        return (self._x0 + self._r * math.cos(phi), self._y0 + self._r * math.sin(phi))

    def update(self, x: float, y: float, z: float) -> GuidanceOutput:
        """One step of Algorithm 2 for the vehicle position (x, y, z) [m]."""
        alpha_total = self._progress.update(x, y)             # line 5
        r, gamma, sign = self._r, self.params.lookahead, self._sign
        dx, dy = x - self._x0, y - self._y0
        d = math.hypot(dx, dy)
        fallback = True
        if d < AXIS_TOLERANCE:
            # On the axis eqs. (8)-(9) have no unique solution: use the current progress.
            alpha_for = min(max(alpha_total, 0.0), self._total)
        else:
            phi_v = math.atan2(dy, dx)
            # Eqs. (8)-(9): of the two circle points on the line from the axis through the
            # vehicle, the one closest to the virtual circle.  O + R*e (gap |d - R| off
            # gamma) unless the virtual circle holds the whole projection circle
            # (gamma > R and d < gamma - R): then every circle point is inside it and the
            # far point O - R*e, at R + d from the vehicle, is the closest.
            phi_for = phi_v + math.pi if d < gamma - r else phi_v
            if self.params.approach == 'tangent':
                gamma = approach_lookahead(d, r, gamma)
            if abs(r - gamma) <= d <= r + gamma:
                # Eqs. (6)-(7): the intersections lie at phi_v +/- beta about the axis;
                # the forward one (in the helix's sense) is phi_v + sign*beta.
                cos_beta = (d * d + r * r - gamma * gamma) / (2.0 * d * r)
                phi_for = phi_v + sign * math.acos(min(1.0, max(-1.0, cos_beta)))
                fallback = False
            alpha_for = unwrap_foresight(                        # lines 4, 6-8
                wrap_to_2pi(sign * (phi_for - self._phi_s)), alpha_total)
        if alpha_for >= self._total:
            alpha_for = self._total
            x_d, y_d = self._end[0], self._end[1]
        else:
            x_d, y_d = self._circle_point(alpha_for)
            alpha_for = max(alpha_for, 0.0)
        z_d = self._zh + alpha_for * self._slope                  # line 9
        # Eq. (10), with x_e = x - x_d, y_e = y - y_d: bearing vehicle -> foresight point.
        x_e, y_e = x - x_d, y - y_d
        if math.hypot(x_e, y_e) > 1e-9:
            self._psi_d = angle_eq4(x_e, y_e)
        elif self._psi_d is None:   # on the foresight point: the path's tangent heading
            self._psi_d = wrap_to_2pi(self._phi_s + sign * (alpha_for + math.pi / 2.0))
        ex, ey, ez = self._end
        dist = math.sqrt((x - ex) ** 2 + (y - ey) ** 2 + (z - ez) ** 2)
        # Line 11.  Also require the last half turn: when a turn climbs less than gamma_g
        # (2*pi*|slope| < gamma_g), the previous turn passes within gamma_g of the target.
        if dist < self.params.goal_tolerance and alpha_total > self._total - math.pi:
            self._inside += 1
            if self._inside >= self.params.reach_samples:
                self._reached = True
        else:
            self._inside = 0
        err, _ = path_following_error(self.helix, (x, y, z), alpha_total)
        return GuidanceOutput(
            psi_d=self._psi_d, z_d=z_d,
            surge_speed=0.0 if self._reached else self.params.surge_speed,
            lookahead=(x_d, y_d, z_d), alpha_total=alpha_total, alpha_for=alpha_for,
            fallback=fallback, path_error=err, distance_to_target=dist,
            reached=self._reached,
            progress=min(max(alpha_total / self._total, 0.0), 1.0))
