"""Drift-compensating LOS guidance: ``guidance.mode: integral`` (beyond the paper).

The paper's Algorithm 2 (:mod:`robcutt_guidance.los`, ``guidance.mode: paper``, the
default) steers the vehicle at the foresight point and has no state that removes a
steady cross-track error: a water current or the vehicle's sideslip in the turn
leaves an offset from the helix. This mode composes Algorithm 2 with an adaptive
drift estimate, in the manner of adaptive LOS (ALOS: T. I. Fossen, K. Y. Pettersen,
R. Galeazzi, "Line-of-sight path following for Dubins paths with adaptive sideslip
compensation of drift forces", IEEE TCST 23(2), 2015) and integral LOS (ILOS: E.
Børhaug, A. Pavlov, K. Y. Pettersen, "Integral LOS control for path following of
underactuated marine surface vessels in the presence of constant ocean currents",
IEEE CDC 2008). For a straight path those laws read

    ALOS:  psi_d = pi_p - beta_hat - atan(y_e / Delta),
           d/dt beta_hat = gamma_a * Delta * y_e / sqrt(Delta^2 + y_e^2)
    ILOS:  psi_d = pi_p - atan((y_e + sigma * y_int) / Delta),
           d/dt y_int = Delta * y_e / ((y_e + kappa * y_int)^2 + Delta^2)

with pi_p the path's azimuth, y_e the cross-track error and Delta the look-ahead
distance. On the helix the path's tangent turns once per turn, so a constant current
gives a crab angle that turns with it, which one constant beta_hat cannot hold. We
therefore keep the ALOS adaptation law but give it three parameters in velocity units,
theta = (b, c_x, c_y):

* b   [m/s]: the drift to the right of the course that turns with the vehicle (its
  sideslip in a steady turn, eq. 1's sway velocity), the counterpart of ALOS' beta;
* c_x, c_y [m/s]: a current constant in the earth frame.

Per pose, with the projection circle's centre (x0, y0), radius R^H, the helix' sense s
(+1 / -1, ``Helix.sign``), d the vehicle's distance from the axis, phi_v its polar
angle and psi its measured heading:

    y_e   = -s * (d - R^H)                  cross-track error, + right of the path [m]
    chi_p = phi_v + s*pi/2                  the path's tangent direction [rad]
    chi_d = psi_d of Algorithm 2 (eq. 10)   the desired course [rad]
    phi(chi) = (1, -sin chi, cos chi)       the regressor: theta . phi(chi) is the drift
                                            across the direction chi, + to the right
    d/dt theta_hat = k * phi(chi_p) * Delta * y_e / sqrt(Delta^2 + y_e^2),  Delta = gamma
    (b_m, c_m)                              the measured drift (below) [m/s]
    (b, c) = theta_hat + (b_m, c_m)         the drift the correction uses [m/s]
    c_n = c . (-sin chi_d, cos chi_d)       the current across the course [m/s]
    c_h = sat(c . (cos chi_d, sin chi_d), a_h * u_d)   along it, a_h = along_current_max
    x:  u_d tan x = b + c_n cos x + c_h sin x          the crab angle [rad]
    psi_d' = chi_d - sat(x, crab_max)                  the corrected heading [rad]

The crab relation. The surge loop holds the ground speed along the heading at u_d (it
measures differentiated positions), so a vehicle on the course chi_d with heading
psi = chi_d - x moves over ground at u_d / cos x along chi_d, and its ground velocity
across its heading is u_d tan x. Kinematically that velocity is the sway b plus the
current across the heading, c . n(psi) = c_n cos x + c_h sin x (with n(a) =
(-sin a, cos a) and t(a) = (cos a, sin a): n(chi_d - x) = n(chi_d) cos x + t(chi_d)
sin x). Hence the equation for x. It is our derivation: the kinematics of the crab
angle (Fossen, Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed. 2021,
Ch. 12) written for a surge loop that holds the ground speed along the heading. A
current along the course (c_h) changes the crab needed (a head current lets a smaller
crab hold the course, a following one needs a larger one); for small angles
x = (b + c_n) / (u_d - c_h). It is solved by
Newton's method (``CRAB_NEWTON_STEPS`` steps, from that small-angle value). c_h is
bounded at ``along_current_max`` * u_d: near c_h = u_d the crab needed grows without
bound and an error in the estimate of c_h would swing the heading across the course.

The measured drift (our addition, not in the cited laws). The ground velocity of the
vehicle is v_g = u t(psi) + v n(psi), u and v its body-frame ground velocities, and the
current enters the sway as v = v_r + c . n(psi) (the relative velocity nu_r = nu - nu_c
of Fossen 2021, Ch. 8). The sway through the water v_r follows the sway row of eq. (1)
at a steady surge u_r: m22 v_r' + d22 v_r = -(m11 u_r + d24) r (the coupling m24
neglected), that is v_r = -K r_s with r_s the yaw rate through the lag 1/(1 + tau_s s),
tau_s = m22/d22 and K = (m11 u_r + d24)/d22 [m]. With the surge's ground speed u = u_m
(the surge loop holds it near constant) the model is linear in theta_m = (u_m, K, c):

    v_g = u_m t(psi) - K r_s n(psi) + n(psi) n(psi)^T c  =  Phi(psi, r_s) theta_m
    r_s' = (r - r_s) / tau_s,  r = d(psi)/dt from the pose's heading

Both sides go through the same filter F = w^2/(s + w)^2, w = 1/tau_v: F[v_g] is the
derivative of the filtered positions (no differentiated noise), and each regressor is
integrated and filtered the same way, so a heading that swings within the filter's
window does not leak the surge into the drift. theta_m is estimated by the gradient
method with projection (P. A. Ioannou, J. Sun, Robust Adaptive Control, Prentice Hall
1996, Ch. 4, the gradient method and its projection):

    d/dt theta_m = Lambda F[Phi]^T (F[v_g] - F[Phi] theta_m),
    Lambda = diag(lambda_u [1/s], lambda_K [s], lambda_c [1/s], lambda_c [1/s])

projected onto 0 <= u_m <= 2 u_d, 0 <= K <= sway_coefficient_max, |c_x|, |c_y| <=
drift_max. For a constant theta_m, V = e^T Lambda^-1 e / 2 (e the estimate's error)
has dV/dt = -|F[Phi] e|^2 <= 0 (the gradient method's Lyapunov function): the estimate never
diverges and converges where F[Phi] is persistently exciting. The heading loop's
oscillation excites K; the turn of the helix sweeps n(psi) for c; on a straight
approach only the current across the heading is observable and the gradient leaves
the other component where it is. It is a measurement, not an integral of the path
error, so it runs from the first pose on, while the vehicle is under way (|F[v_g]| >=
under_way * u_d); it enters the correction only once the vehicle is engaged (below),
so by then it holds the current seen on the approach. c_m = (c_x, c_y) of theta_m.
The sway in the crab relation is the model's sway on the path:

    b_m = -K r_p,   r_p' = (s u_g / R^H - r_p) / tau_p  from the engagement on (0 before)
    u_g = max(u_m, under_way * u_d)   (u_d before the first measurement)

s u_g / R^H is the path's yaw rate at the measured ground speed. The vehicle starts
that turn at the join; its yaw rate lags the path's (the heading loop) and its sway
lags its yaw rate (tau_s), so tau_p stands for both lags in series.

Engagement and anti-windup. (1) The estimates (theta_hat, c_m and the depth integral
below) start only once the vehicle has come within ``engage_band`` of the projection
circle, |d - R^H| < engage_band, latched until a new path (``reset``); from then on they
integrate only while |d - R^H| <= gamma. This is conditional integration (K. J. Åström,
T. Hägglund, Advanced PID Control, ISA 2006, Sec. 3.5: integrate only while the error
is small). Without it the estimates would integrate the approach, where y_e is not a
drift but the distance still to go: with the ``tangent`` approach Algorithm 2 never
falls back to eqs. 8-9 off the axis, so rule (4) alone would let a vehicle starting a
metre off the circle feed Delta*y_e/sqrt(Delta^2+y_e^2) ~ gamma into theta_hat, at the
full rate k*gamma, for the whole approach. (2) Each component of theta_hat is kept in
[-drift_max, drift_max] (projection). (3) While the crab angle is at crab_max, a step
of theta_hat that would increase |b + c_n| is not taken (conditional integration).
(4) Nothing is integrated while Algorithm 2 uses its fallback (eqs. 8-9), on the axis,
before the helix' start or past its end, or once the target is reached. ``reset`` (a
new path) zeroes every estimate (the measured drift among them) and the engagement.

Stability and the gain (for theta_hat; the measured drift is bounded by its projection
and enters as a bounded input). Linearised about the path (y_e << Delta,
the foresight point about Delta = gamma ahead), Algorithm 2 gives d/dt y_e =
-(u_d / Delta) y_e + theta_tilde . phi(chi_p), theta_tilde = theta - theta_hat. With
V = y_e^2/2 + |theta_tilde|^2 / (2k) the law above gives dV/dt = -(u_d/Delta) y_e^2 <= 0
for every k > 0 (the ALOS argument of Fossen et al. 2015, Theorem 1): y_e -> 0, and
theta_hat -> theta when phi(chi_p) is persistently exciting, which a helix of one turn
or more is (chi_p sweeps 2*pi). Frozen at one chi, the pair (y_e, theta_tilde) is the
second-order system  y_e'' + (u_d/Delta) y_e' + 2k y_e = 0  (|phi|^2 = 2): damping
ratio zeta = (u_d/Delta) / (2 sqrt(2k)), so k = (u_d/Delta)^2 / (8 zeta^2); zeta = 1
gives k = 0.0089 1/s^2 at u_d = 0.08 m/s, gamma = 0.3 m. The heading and sway
dynamics add lag that this kinematic argument ignores (on the package's vehicle the
heading moment is at its limit most of the time, a limit cycle of the heading loop), so
a smaller k is used: ``bench_guidance_modes --sweep`` measures where it stops helping.

Depth. Algorithm 2 (line 9) sets z_d to the depth of the foresight point, which lies
about 2*asin(gamma/(2 R^H)) ahead along the helix: on a sloped helix the vehicle then
holds that much slope ahead of (below, for a descending helix) its own point of the
helix. The mode integrates the depth error against the helix at the vehicle's
progress (the integral of ILOS, as a plain integrator: the depth channel is actuated
directly, so no look-ahead geometry is needed), under the same engagement:

    e_z = z - (z^H + clamp(alpha_total, 0, alpha + 2 pi N) * h^H / (alpha + 2 pi N))
    d/dt c_z = -k_z * e_z,   |c_z| <= depth_correction_max,   z_d' = z_d + c_z

``surge_speed``, the foresight point, the progress angles, the path error and the
target test are Algorithm 2's, unchanged.
"""
from __future__ import annotations

import dataclasses
import math

from robcutt_common.angles import wrap_to_pi
from robcutt_common.spec import nested, required, validate
from robcutt_guidance.angles import wrap_to_2pi
from robcutt_guidance.helix import AXIS_TOLERANCE, Helix
from robcutt_guidance.los import GuidanceOutput, LosGuidance, LosParams

PAPER, INTEGRAL = 'paper', 'integral'
MODES = (PAPER, INTEGRAL)
CRAB_NEWTON_STEPS = 4     # Newton steps of the crab relation (from the small-angle value)
CRAB_SOLVE_BOUND = 1.5    # |x| the crab relation is solved within [rad] (< pi/2)


@dataclasses.dataclass(frozen=True)
class IntegralParams:
    """Parameters of ``guidance.mode: integral`` (the ``integral.*`` block of guidance.yaml)."""

    gain: float = required('adaptation gain k of the drift estimate (b, c_x, c_y)',
                           '1/s^2', min=0.0)
    crab_max: float = required('largest heading correction |psi_d - chi_d|', 'rad',
                               min=0.0, max=1.5)
    drift_max: float = required('bound on each drift component |b|, |c_x|, |c_y| '
                                '(projection)', 'm/s', min=0.0)
    along_current_max: float = required('bound on the current along the course in the '
                                        'crab relation, as a fraction of u_d', '1', min=0.0,
                                        max=0.9)
    engage_band: float = required('the estimates start once the vehicle comes this close '
                                  'to the projection circle, |d - R^H| (latched until a new '
                                  'path)', 'm', min=0.0, min_exclusive=True)
    depth_gain: float = required('integral gain k_z of the depth correction', '1/s',
                                 min=0.0)
    depth_correction_max: float = required('bound on the depth correction |c_z|', 'm',
                                           min=0.0)
    max_step: float = required('longest pose interval integrated at once', 's',
                               min=0.0, min_exclusive=True)
    velocity_filter: float = required('time constant tau_v of the filter w^2/(s+w)^2, '
                                      'w = 1/tau_v, of the ground velocity and its regressors',
                                      's', min=0.0, min_exclusive=True)
    current_gain: float = required('gain lambda_c of the measured current (c_x, c_y); '
                                   '0 disables the whole drift measurement', '1/s', min=0.0)
    surge_gain: float = required('gain lambda_u of the measured ground speed along the '
                                 'heading', '1/s', min=0.0)
    sway_gain: float = required('gain lambda_K of the measured sway coefficient K',
                                's', min=0.0)
    sway_time_constant: float = required('time constant tau_s of the sway lag behind the '
                                         "yaw rate (the vehicle's m22/d22, eq. 1)", 's',
                                         min=0.0, min_exclusive=True)
    turn_time_constant: float = required("time constant tau_p of the path's yaw rate in "
                                         'the sway model from the engagement on (the heading '
                                         "loop's lag and the sway lag in series)", 's',
                                         min=0.0, min_exclusive=True)
    sway_coefficient_max: float = required('bound on the sway coefficient, 0 <= K <= this '
                                           '(projection)', 'm', min=0.0)
    under_way: float = required('the drift is measured while the filtered ground speed '
                                'exceeds this fraction of u_d', '1', min=0.0)

    def __post_init__(self):
        validate(self)


@dataclasses.dataclass(frozen=True)
class GuidanceParams(LosParams):
    """The guidance node's parameters: Algorithm 2's, the mode, the integral mode's."""

    mode: str = required("guidance law: 'paper' (Algorithm 2) or 'integral' "
                         '(Algorithm 2 with drift compensation); set at start-up',
                         choices=MODES, read_only=True, kind=str)
    integral: IntegralParams = nested(IntegralParams)

    def los_params(self) -> LosParams:
        return LosParams(**{f.name: getattr(self, f.name)
                            for f in dataclasses.fields(LosParams)})


@dataclasses.dataclass(frozen=True)
class Compensation:
    """State of the drift compensation after one step (all zero in mode paper)."""

    drift_lateral: float = 0.0     # b_hat: drift to the right of the course [m/s]
    current: tuple = (0.0, 0.0)    # c_hat + c_m: the earth-frame drift the crab uses [m/s]
    crab: float = 0.0              # heading correction, psi_d = chi_d - crab [rad]
    current_measured: tuple = (0.0, 0.0)  # c_m, its measured part [m/s]
    sway_coefficient: float = 0.0  # K, the measured sway v = -K r_s [m]
    surge_measured: float = 0.0    # u_m, the measured ground speed along the heading [m/s]
    depth_correction: float = 0.0  # c_z, z_d = z_d(line 9) + c_z [m]
    heading_saturated: bool = False  # crab at crab_max, or an estimate at drift_max
    depth_saturated: bool = False    # |c_z| at depth_correction_max
    active: bool = False           # the estimates were integrated on this step
    engaged: bool = False          # the vehicle has come within engage_band (latched)


@dataclasses.dataclass(frozen=True)
class IntegralOutput(GuidanceOutput):
    """One step of the integral mode: Algorithm 2's output, corrected, and the state."""

    chi_d: float = 0.0             # the uncorrected psi_d of eq. (10) [rad]
    compensation: Compensation = Compensation()


def compensation_of(out: GuidanceOutput) -> Compensation:
    """Return the compensation state of a step; zeros for plain Algorithm 2."""
    return getattr(out, 'compensation', None) or Compensation()


class PaperGuidance(LosGuidance):
    """Algorithm 2 exactly (``guidance.mode: paper``), with the stamp argument ignored."""

    def set_params(self, params: LosParams) -> None:
        super().set_params(params.los_params() if isinstance(params, GuidanceParams)
                           else params)

    def update(self, x: float, y: float, z: float, t: float | None = None,
               psi: float | None = None) -> GuidanceOutput:
        return super().update(x, y, z)


def _clamp(value: float, limit: float) -> float:
    return min(max(value, -limit), limit)


def crab_angle(b: float, c_n: float, c_h: float, u_d: float) -> float:
    """Return the crab angle x [rad] solving  u_d tan x = b + c_n cos x + c_h sin x.

    b [m/s]: the drift across the heading that turns with it (sway); c_n, c_h [m/s]: the
    current across (+ right, as theta . phi) and along the course chi_d; u_d > 0 [m/s]:
    the ground speed along the heading that the surge loop holds (module docstring).
    Newton's method on f(x) = u_d sin x - b cos x - c_n cos^2 x - c_h sin x cos x
    (f = cos x times the relation), ``CRAB_NEWTON_STEPS`` steps from the small-angle
    solution atan((b + c_n) / (u_d - c_h)); |c_h| < u_d is the caller's bound.
    """
    x = _clamp(math.atan2(b + c_n, u_d - c_h), CRAB_SOLVE_BOUND)
    for _ in range(CRAB_NEWTON_STEPS):
        s, c = math.sin(x), math.cos(x)
        f = u_d * s - b * c - c_n * c * c - c_h * s * c
        df = u_d * c + b * s + 2.0 * c_n * c * s - c_h * (c * c - s * s)
        if df <= 1e-12:           # no slope to follow: keep the last value
            break
        x = _clamp(x - f / df, CRAB_SOLVE_BOUND)
    return x


class IntegralLosGuidance:
    """Algorithm 2 plus the adaptive drift estimate of the module docstring.

    Call :meth:`update` once per pose with the pose's time ``t`` [s].
    """

    def __init__(self, helix: Helix, params: LosParams, integral: IntegralParams):
        self.los = LosGuidance(helix, params)
        self.helix = helix
        self.params = params
        self.integral = integral
        self._x0, self._y0 = helix.axis
        self.reset()

    def set_params(self, params: GuidanceParams) -> None:
        """Take new parameters from the next update on; progress and estimates are kept."""
        self.los.set_params(params.los_params())
        self.params = params.los_params()
        self.integral = params.integral

    def reset(self) -> None:
        """Forget Algorithm 2's progress, every estimate and the engagement (a new path)."""
        self.los.reset()
        self.theta = [0.0, 0.0, 0.0]     # (b, c_x, c_y) [m/s]
        self.depth_correction = 0.0      # c_z [m]
        self._t = None                   # stamp of the last pose [s]
        self._gap = False                # the last interval was longer than max_step
        self.current_measured = [0.0, 0.0]   # c_m (x, y) [m/s]
        self.surge_measured = 0.0        # u_m, ground speed along the heading [m/s]
        self.sway_coefficient = 0.0      # K, sway v = -K r_s [m]
        self._psi = None                 # heading of the last pose [rad]
        self._rs = 0.0                   # r_s, the yaw rate through the sway lag [rad/s]
        self._rp = 0.0                   # r_p, the path's yaw rate through tau_p [rad/s]
        self._raw = None                 # (x, y, integrals of the regressors) [m, s, m]
        self._pf = None                  # their filter states w^2/(s+w)^2 ...
        self._vf = None                  # ... and its derivative
        self.engaged = False             # came within engage_band of the circle (latched)

    def _step(self, t: float | None) -> float:
        self._gap = False
        if t is None or self._t is None:
            dt = 0.0
        else:
            dt = max(t - self._t, 0.0)
            self._gap = dt > self.integral.max_step
            dt = min(dt, self.integral.max_step)
        if t is not None:
            self._t = t
        return dt

    def _measure_drift(self, x: float, y: float, psi: float | None, u_d: float,
                       dt: float, running: bool) -> None:
        """One step of the drift measurement (module docstring, "The measured drift")."""
        ip = self.integral
        if ip.current_gain <= 0.0 or psi is None:
            return
        if self._psi is None or self._gap or dt <= 0.0:
            if self._psi is None or self._gap:      # (re)start every filter together
                self._psi, self._rs = psi, 0.0
                self._raw = [x, y] + [0.0] * 7
                self._pf, self._vf = list(self._raw), [0.0] * 9
            return
        dpsi = wrap_to_pi(psi - self._psi)
        self._psi = psi
        self._rs += min(dt / ip.sway_time_constant, 1.0) * (dpsi / dt - self._rs)
        c, s = math.cos(psi), math.sin(psi)
        nx, ny = -s, c                                       # n(psi), to starboard
        raw = self._raw
        raw[0], raw[1] = x, y
        for i, q in enumerate((c, s, self._rs * nx, self._rs * ny,
                               nx * nx, nx * ny, ny * ny), start=2):
            raw[i] += q * dt                                 # integral of the regressor
        w = 1.0 / ip.velocity_filter
        pf, vf = self._pf, self._vf
        for i in range(9):                                   # semi-implicit Euler
            vf[i] += dt * (w * w * (raw[i] - pf[i]) - 2.0 * w * vf[i])
            pf[i] += dt * vf[i]
        speed = math.hypot(vf[0], vf[1])
        if not running or speed < ip.under_way * u_d:
            return
        cols = ((vf[2], vf[3]), (-vf[4], -vf[5]), (vf[6], vf[7]), (vf[7], vf[8]))
        est = [self.surge_measured, self.sway_coefficient, *self.current_measured]
        ex = vf[0] - sum(e * col[0] for e, col in zip(est, cols))
        ey = vf[1] - sum(e * col[1] for e, col in zip(est, cols))
        gains = (ip.surge_gain, ip.sway_gain, ip.current_gain, ip.current_gain)
        new = [e + g * (col[0] * ex + col[1] * ey) * dt
               for e, g, col in zip(est, gains, cols)]
        self.surge_measured = min(max(new[0], 0.0), 2.0 * u_d)
        self.sway_coefficient = min(max(new[1], 0.0), ip.sway_coefficient_max)
        self.current_measured = [_clamp(v, ip.drift_max) for v in new[2:]]

    def _ground_speed(self, u_d: float) -> float:
        """u_g [m/s]: the measured ground speed along the heading, u_d before a measurement."""
        if self.surge_measured <= 0.0:
            return u_d
        return max(self.surge_measured, self.integral.under_way * u_d)

    def _sway(self) -> float:
        """b_m = -K r_p [m/s]: the sway the model predicts for the path's yaw rate."""
        return -self.sway_coefficient * self._rp

    def _follow_turn(self, u_d: float, dt: float) -> None:
        """Advance r_p, the path's yaw rate s u_g / R^H [rad/s] through the lag tau_p.

        Called from the engagement on: the vehicle starts the turn there, and its sway
        builds up behind its yaw rate, which lags the path's.
        """
        r_path = self.helix.sign * self._ground_speed(u_d) / self.helix.radius
        self._rp += min(dt / self.integral.turn_time_constant, 1.0) * (r_path - self._rp)

    def _crab(self, chi_d: float, u_d: float, theta: list) -> tuple:
        """Return (crab [rad], at crab_max, b + c_n [m/s]) for the drift (theta + c_m)."""
        ip = self.integral
        if not self.engaged:
            return 0.0, False, 0.0
        b = theta[0] + self._sway()
        cx = theta[1] + self.current_measured[0]
        cy = theta[2] + self.current_measured[1]
        sin_c, cos_c = math.sin(chi_d), math.cos(chi_d)
        c_n = -cx * sin_c + cy * cos_c                  # across the course, + right [m/s]
        if u_d <= 0.0:
            return 0.0, False, b + c_n
        c_h = _clamp(cx * cos_c + cy * sin_c, ip.along_current_max * u_d)   # along [m/s]
        x = crab_angle(b, c_n, c_h, u_d)
        return _clamp(x, ip.crab_max), abs(x) >= ip.crab_max, b + c_n

    def update(self, x: float, y: float, z: float, t: float | None,
               psi: float | None = None) -> IntegralOutput:
        """One step for the position (x, y, z) [m] and heading psi [rad] measured at t [s].

        Without ``psi`` the measured drift stays 0 (the adaptive estimate alone).
        """
        out = self.los.update(x, y, z)
        dt = self._step(t)
        h, ip = self.helix, self.integral
        u_d = out.surge_speed
        dx, dy = x - self._x0, y - self._y0
        d = math.hypot(dx, dy)
        off = abs(d - h.radius)                         # distance from the circle [m]
        following = (not out.reached and not out.fallback and d >= AXIS_TOLERANCE
                     and u_d > 0.0 and 0.0 <= out.alpha_total <= h.total_angle)
        if following and off < ip.engage_band:
            self.engaged = True
        active = following and self.engaged and off <= self.params.lookahead
        chi_d = out.psi_d
        self._measure_drift(x, y, psi, u_d, dt, not out.reached and u_d > 0.0)
        if self.engaged and u_d > 0.0 and not out.reached:
            self._follow_turn(u_d, dt)
        crab, crab_saturated, v_perp = self._crab(chi_d, u_d, self.theta)
        psi_d = wrap_to_2pi(chi_d - crab)
        depth_saturated = abs(self.depth_correction) >= ip.depth_correction_max
        z_d = out.z_d + self.depth_correction
        if active and dt > 0.0:
            self._adapt(dx, dy, d, chi_d, v_perp, crab_saturated, dt)
            self._integrate_depth(z, out.alpha_total, dt)
        drift_saturated = any(abs(v) >= ip.drift_max for v in self.theta)
        comp = Compensation(
            drift_lateral=self.theta[0] + self._sway(),
            current=(self.theta[1] + self.current_measured[0],
                     self.theta[2] + self.current_measured[1]), crab=crab,
            current_measured=tuple(self.current_measured),
            sway_coefficient=self.sway_coefficient, surge_measured=self.surge_measured,
            depth_correction=self.depth_correction,
            heading_saturated=crab_saturated or drift_saturated,
            depth_saturated=depth_saturated, active=active and dt > 0.0,
            engaged=self.engaged)
        return IntegralOutput(**{f.name: getattr(out, f.name)
                                 for f in dataclasses.fields(GuidanceOutput)
                                 if f.name not in ('psi_d', 'z_d')},
                              psi_d=psi_d, z_d=z_d, chi_d=chi_d, compensation=comp)

    def _adapt(self, dx, dy, d, chi_d, v_perp, crab_saturated, dt) -> None:
        ip, s, r = self.integral, self.helix.sign, self.helix.radius
        delta = self.params.lookahead
        y_e = -s * (d - r)                                   # + right of the path [m]
        chi_p = math.atan2(dy, dx) + s * math.pi / 2.0        # path tangent [rad]
        e = delta * y_e / math.sqrt(delta * delta + y_e * y_e)
        gain = ip.gain * e * dt
        new = [self.theta[0] + gain,
               self.theta[1] - gain * math.sin(chi_p),
               self.theta[2] + gain * math.cos(chi_p)]
        new = [_clamp(v, ip.drift_max) for v in new]
        if crab_saturated:
            _, _, new_perp = self._crab(chi_d, self.params.surge_speed, new)
            if abs(new_perp) > abs(v_perp):
                return                                        # conditional integration
        self.theta = new

    def _integrate_depth(self, z: float, alpha_total: float, dt: float) -> None:
        h, ip = self.helix, self.integral
        z_path = h.start[2] + min(max(alpha_total, 0.0), h.total_angle) * h.slope
        self.depth_correction = _clamp(
            self.depth_correction - ip.depth_gain * (z - z_path) * dt,
            ip.depth_correction_max)


def make_guidance(helix: Helix, params: GuidanceParams):
    """Return the guidance ``params.mode`` selects; ``update(x, y, z, t)`` on either."""
    if params.mode == INTEGRAL:
        return IntegralLosGuidance(helix, params.los_params(), params.integral)
    return PaperGuidance(helix, params.los_params())
