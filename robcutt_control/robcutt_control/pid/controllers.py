"""PID baseline for the three channels of the path-following controller.

The paper chooses ADRC because, citing its ref. [8], ADRC "yields better transient
performance ... than the commonly used PID controller" on undulatory-fin vehicles
(Sec. II), and its Sec. VI says the ADRC parameters "have a wider adaptive range" than
PID's. These are the PID controllers to test that against: drop-in replacements of the
ADRC classes of :mod:`robcutt_control.adrc.controllers` (same ``reset`` / ``update`` /
``state`` API, same units, same saturation limits):

* :class:`SurgePID`: PI on the surge speed, ``update(u_d, u)`` [m/s] -> tau_u [N]
  (``kd`` = 0 by default; the D path is there if wanted).
* :class:`HeadingPID`: PID on the wrapped heading error ``wrap_to_pi(psi_d - psi)``,
  ``update(psi_d, psi)`` [rad, any branch] -> tau_r [N m].
* :class:`DepthPID`: PID on z, ``update(z_d, z)`` [m] -> tau_w [N], positive down.

Discrete law, period h, at update k (error e = r - y, heading wrapped)::

    v1 = (T_f v1 + dy) / (T_f + h)        filtered derivative of the MEASUREMENT,
                                          dy = y_k - y_{k-1} (heading: wrapped);
                                          backward Euler of s / (T_f s + 1)
    y_f' = v1                             derivative_filter_order 1, or
    y_f' = (T_f y_f' + h v1) / (T_f + h)  order 2: s / (T_f s + 1)^2, a steeper
                                          roll-off of the noise for less phase lag
    P = kp e,  D = -kd y_f'               derivative on measurement: no kick when r steps
    v = P + I + D,   u = sat(v)           raw and applied effort
    I <- I + h (ki e + (u - v) / T_t)     integral with back-calculation anti-windup

Anti-windup: back-calculation (Astrom and Hagglund, "Advanced PID Control", 2006,
Sec. 3.5). While the effort is saturated, the integral is driven towards the value
that puts v back at the limit, with time constant T_t (``tracking_time``); outside
saturation u = v and the term vanishes. In saturation with a constant error the
integral settles at ``u_lim - P - D + T_t ki e``, bounded, instead of growing with
time. Stability of this discrete tracking loop needs T_t > h/2; it is required to be
at least h.

Reset: ``reset(measurement)`` zeroes the integral and the filtered rate and takes the
measurement as the previous sample (so the first D term is 0). Unlike the ADRC, whose
TD starts at the measurement, the P term acts on the full error at once.

State (``robcutt_control.adrc.ControllerStateData``, the fields of ControllerState):
``td_position`` = reference as given, ``td_rate`` = filtered measured rate y_f'
[x/s], ``zeta1`` / ``zeta2`` / ``zeta3`` = the P / I / D terms of this update
[effort units], ``raw_effort`` = v, ``applied_effort`` = u.
"""
from __future__ import annotations

import dataclasses
import math

from robcutt_common.angles import wrap_to_pi
from robcutt_common.control_rate import CONTROL_PERIOD
from robcutt_common.spec import required, validate

from robcutt_control.adrc.controllers import ChannelLimits, ControllerStateData


@dataclasses.dataclass(frozen=True)
class PidGains:
    """The gains of one PID channel: the ``pid.*`` parameters of a controller node.

    Units depend on the channel (x = u [m/s], psi [rad] or z [m]; effort [N] or [N m]).
    """

    kp: float = required('proportional gain', 'effort/x', min=0.0)
    ki: float = required('integral gain', 'effort/(x s)', min=0.0)
    kd: float = required('derivative gain, on the measurement', 'effort s/x', min=0.0)
    derivative_filter: float = required('time constant T_f of the filter of the measured '
                                        'rate; 0: plain backward difference', 's', min=0.0)
    derivative_filter_order: int = required('order of the rate filter, 1 / (T_f s + 1)^n',
                                            '', min=1, max=2, kind=int)
    tracking_time: float = required('back-calculation anti-windup time constant T_t '
                                    '(>= period)', 's', min=0.0, min_exclusive=True)

    def __post_init__(self):
        validate(self)


@dataclasses.dataclass(frozen=True)
class PidParams(ChannelLimits, PidGains):
    """One PID channel: its gains plus the channel's period and effort limits."""

    def __post_init__(self):
        super().__post_init__()          # ChannelLimits: every field, and min <= max
        if not self.tracking_time >= self.period:
            raise ValueError(f'PidParams: tracking_time = {self.tracking_time} s must be >= '
                             f'period = {self.period} s (back-calculation stability)')

    @classmethod
    def from_gains(cls, gains: PidGains, period: float, effort_min: float,
                   effort_max: float) -> 'PidParams':
        values = {f.name: getattr(gains, f.name) for f in dataclasses.fields(PidGains)}
        return cls(period=period, effort_min=effort_min, effort_max=effort_max, **values)


def pole_placement(b: float, omega: float, d: float = 0.0, order: int = 2,
                   integral_ratio: float = 1.0, derivative_filter: float = 0.0,
                   derivative_filter_order: int = 2,
                   period: float = CONTROL_PERIOD) -> PidGains:
    """PI (``order`` 1) or PID (``order`` 2) gains by pole placement.

    Closed-loop poles: -omega (once for PI, twice for PID) and -rho omega for the
    integral, rho = ``integral_ratio`` (1: all poles at -omega). Design plants:

    * order 1, x' = -d x + b tau with PI: (s + omega)(s + rho omega)
      = s^2 + (d + b kp) s + b ki;
    * order 2, x'' = -d x' + b tau with PID: (s + omega)^2 (s + rho omega)
      = s^3 + (d + b kd) s^2 + b kp s + b ki.

    ``b`` [x-derivative per effort unit], ``omega`` [rad/s], ``d`` [1/s]. The tracking
    time is Astrom and Hagglund's rule, T_t = T_i for PI and sqrt(T_i T_d) for PID
    (T_i = kp/ki, T_d = kd/kp), at least one period.
    """
    rho = integral_ratio
    if not (b > 0.0 and omega > 0.0 and rho > 0.0):
        raise ValueError(f'pole_placement: b = {b}, omega = {omega} and integral_ratio = '
                         f'{rho} must be > 0')
    if order == 1:
        kp, ki, kd = ((1.0 + rho) * omega - d) / b, rho * omega ** 2 / b, 0.0
        tt = kp / ki
    elif order == 2:
        kd = ((2.0 + rho) * omega - d) / b
        kp, ki = (1.0 + 2.0 * rho) * omega ** 2 / b, rho * omega ** 3 / b
        tt = math.sqrt((kp / ki) * (kd / kp))
    else:
        raise ValueError(f'pole_placement: order = {order} must be 1 or 2')
    if kp < 0.0 or kd < 0.0:
        raise ValueError(f'pole_placement: omega = {omega} rad/s is too low for the '
                         f'open-loop damping d = {d} 1/s (negative gain)')
    return PidGains(kp=kp, ki=ki, kd=kd, derivative_filter=derivative_filter,
                    derivative_filter_order=derivative_filter_order,
                    tracking_time=max(tt, period))


def _check_finite(owner: str, **values: float) -> None:
    for name, v in values.items():
        if not math.isfinite(v):
            raise ValueError(f'{owner}.update: {name} = {v!r} must be finite')


class _PidBase:
    """PID on ``e = r - y`` with derivative on the measurement and back-calculation."""

    _wrap = False   # heading: wrap the error and the measurement increments

    def __init__(self, params: PidParams):
        self.params = params
        p = params
        self._a_d = p.derivative_filter / (p.derivative_filter + p.period)
        self._b_d = 1.0 / (p.derivative_filter + p.period)
        self._initialised = False
        self._y_prev = 0.0
        self._rate1 = 0.0      # first-order filtered measured rate v1 [x/s]
        self._rate = 0.0       # filtered measured rate y_f' [x/s]
        self._integral = 0.0   # I term [effort]
        self._terms = (0.0, 0.0, 0.0)
        self._raw = self._applied = 0.0
        self._reference = 0.0

    @property
    def initialised(self) -> bool:
        return self._initialised

    def reset(self, measurement: float) -> None:
        """Integral, filtered rate and effort 0; the measurement is the last sample."""
        self._y_prev = float(measurement)
        self._rate1 = self._rate = self._integral = 0.0
        self._terms = (0.0, 0.0, 0.0)
        self._raw = self._applied = 0.0
        self._reference = float(measurement)
        self._initialised = True

    def update(self, reference: float, measurement: float, periods: int = 1) -> float:
        """One update; ``periods`` > 1 when the samples in between were lost.

        The rate is the mean over the gap and the integral covers the whole gap.
        """
        _check_finite(type(self).__name__, reference=reference, measurement=measurement)
        if not self._initialised:
            self.reset(measurement)
        p = self.params
        if self._wrap:
            e = wrap_to_pi(reference - measurement)
            dy = wrap_to_pi(measurement - self._y_prev) / periods
        else:
            e = reference - measurement
            dy = (measurement - self._y_prev) / periods
        self._y_prev = float(measurement)
        self._reference = float(reference)
        self._rate1 = self._a_d * self._rate1 + self._b_d * dy
        if p.derivative_filter_order == 2:
            self._rate = self._a_d * self._rate + (1.0 - self._a_d) * self._rate1
        else:
            self._rate = self._rate1
        P, I, D = p.kp * e, self._integral, -p.kd * self._rate
        v = P + I + D
        u = min(max(v, p.effort_min), p.effort_max)
        self._integral += periods * p.period * (p.ki * e + (u - v) / p.tracking_time)
        self._terms = (P, I, D)
        self._raw, self._applied = v, u
        return u

    @property
    def state(self) -> ControllerStateData:
        P, I, D = self._terms
        return ControllerStateData(self._reference, self._reference, self._rate, P, I, D,
                                   self._raw, self._applied)


class SurgePID(_PidBase):
    """Surge speed PI (``kd`` = 0): ``update(u_d, u)`` [m/s] -> tau_u [N]."""


class DepthPID(_PidBase):
    """Depth PID: ``update(z_d, z)`` [m] -> tau_w [N], positive down."""


class HeadingPID(_PidBase):
    """Heading PID on ``wrap_to_pi(psi_d - psi)``: ``update(psi_d, psi)`` -> tau_r [N m].

    Both the error and the measured increment used by the derivative are wrapped to
    (-pi, pi], so psi or psi_d crossing 0/2pi moves nothing: the vehicle turns the
    short way and no state grows with the number of revolutions.
    """

    _wrap = True
