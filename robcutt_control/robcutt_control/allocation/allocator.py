"""Fuzzy control allocation: (tau_u, tau_r, tau_w) -> fin wave parameters (Sec. III-B).

Mamdani max-min inference and weighted-average defuzzification (``fuzzy.py``) over the
rule base generated from the paper's four principles (``rules.py``, where the term tables
and the design model are documented).  The frequencies are inferred as common and
differential parts, F_L = F_c + F_d and F_R = F_c - F_d; the deflection follows from the
inferred heave thrust H and the common thrust S of those frequencies, sin theta_B = H / S
(P1), so the heave force has the demanded sign.  Every output is clipped to its limits; where no
rule fires (a NaN input) the neutral command is returned: fins at rest, zero deflection,
nominal amplitude and phase.  Inputs beyond the effort limits saturate on the end
shoulders of the input terms.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from robcutt_common.control_rate import CONTROL_PERIOD
from robcutt_common.fin import FinSetpoint
from robcutt_common.spec import param, require_ordered, required, validate

from robcutt_control.allocation.rules import build_rule_base, fin_thrust, wavelength

DEG = math.pi / 180.0


@dataclasses.dataclass(frozen=True)
class AllocationParams:
    """Input scales, output limits and the thrust design model of the fuzzy allocation."""

    # Derived, not configured (robcutt_control.defaults; the scenario loader derives them
    # the same way): each input scale is its controller's effort_max, and the two rate
    # limits are the fin driver's (vehicle.fins).  Every other value: fin_allocation.yaml.
    surge_force_max: float = required('surge force mapped to input +1 (derived: '
                                      'surge_controller effort_max)', 'N', min=0.0,
                                      min_exclusive=True)
    yaw_moment_max: float = required('yaw moment mapped to input +1 (derived: '
                                     'heading_controller effort_max)', 'N m', min=0.0,
                                     min_exclusive=True)
    heave_force_max: float = required('heave force mapped to input +1 (derived: '
                                      'depth_controller effort_max)', 'N', min=0.0,
                                      min_exclusive=True)
    freq_max: float = required('fin frequency limit |F|', 'Hz', min=0.0, min_exclusive=True)
    amplitude_min: float = required('smallest wave amplitude (P4, small demands)',
                                    'rad', min=0.0, max=math.pi / 2)
    amplitude_max: float = required('largest wave amplitude', 'rad', min=0.0,
                                    max=math.pi / 2)
    amplitude_nominal: float = required('nominal wave amplitude (paper: 30 deg)',
                                        'rad', min=0.0, max=math.pi / 2)
    phase_min: float = required('smallest ray phase difference (n = 0.75 waves)',
                                'rad', min=0.0, min_exclusive=True, max=math.pi)
    phase_max: float = required('largest ray phase difference (n = 1.5 waves)',
                                'rad', min=0.0, min_exclusive=True, max=math.pi)
    phase_nominal: float = required('nominal ray phase difference (n = 1 wave)',
                                    'rad', min=0.0, min_exclusive=True, max=math.pi)
    deflection_max: float = required('fin deflection limit |theta_B|', 'rad',
                                     min=0.0, max=math.pi / 2, min_exclusive=True)
    thrust_coefficient: float = required('design model K_T per fin (n = 1, A = 30 deg)',
                                         'N/Hz^2', min=0.0, min_exclusive=True)
    fin_length: float = required('design model fin length L_f', 'm', min=0.0,
                                 min_exclusive=True)
    n_rays: int = required('design model number of fin rays N_r', '', min=2, kind=int)
    thrust_arm: float = required('design model thrust line offset y_f', 'm', min=0.0,
                                 min_exclusive=True)
    heave_efficiency: float = required('design model heave factor kappa_z', '', min=0.0,
                                       max=1.0, min_exclusive=True)
    cruise_frequency: float = required('cruise fin frequency (first frequency term)', 'Hz',
                                       min=0.0, min_exclusive=True)
    cruise_speed: float = required('cruise surge speed at cruise_frequency (design '
                                   'speed of the thrust inversion)', 'm/s', min=0.0)
    freq_rate_max: float = required('rate limit of each fin frequency command (derived: '
                                    "the fin driver's, vehicle.fins.freq_rate_max)",
                                    'Hz/s', min=0.0, min_exclusive=True)
    deflection_rate_max: float = required('rate limit of the deflection command (derived: '
                                          "the fin driver's, "
                                          'vehicle.fins.deflection_rate_max)', 'rad/s',
                                          min=0.0, min_exclusive=True)
    period: float = param(CONTROL_PERIOD, 'control period: one command moves at most one '
                          "period of the rate limits (the scenario's, fixed at start)", 's',
                          min=0.0, min_exclusive=True, read_only=True)
    wave_reversal: bool = required('a negative surge demand reverses the common wave '
                                   '(braking thrust); false: the common wave only slows down '
                                   'to rest and the drag brakes', '', kind=bool)
    deflection_fade_thrust: float = required('common thrust |S| below which the '
                                             'deflection fades to zero, sin theta_B = '
                                             'H S / (S^2 + this^2)', 'N', min=0.0)
    surge_priority: float = required('fraction of the surge demand given up when the yaw '
                                     'or heave demand is full (principle 3)', '', min=0.0,
                                     max=1.0)

    def __post_init__(self):
        validate(self)
        require_ordered(self, 'amplitude_min', 'amplitude_nominal')
        require_ordered(self, 'amplitude_nominal', 'amplitude_max')
        require_ordered(self, 'phase_min', 'phase_nominal')
        require_ordered(self, 'phase_nominal', 'phase_max')
        if not self.cruise_frequency < self.freq_max:
            raise ValueError(f'AllocationParams: cruise_frequency = {self.cruise_frequency} '
                             f'Hz must be < freq_max = {self.freq_max} Hz')

    def neutral(self) -> FinSetpoint:
        """Return the command where no rule fires: fins at rest, nominal amplitude and phase."""
        return FinSetpoint.safe(self.amplitude_nominal, self.phase_nominal)


class FinAllocator:
    """``allocate(tau_u [N], tau_r [N m], tau_w [N]) -> FinSetpoint``."""

    def __init__(self, params: AllocationParams):
        self.params = params
        self.engine = build_rule_base(params)
        self._scale = np.array([params.surge_force_max, params.yaw_moment_max,
                                params.heave_force_max])
        p = params
        self._lo = np.array([-p.freq_max, -p.freq_max, p.amplitude_min, p.phase_min,
                             -p.deflection_max])
        self._hi = np.array([p.freq_max, p.freq_max, p.amplitude_max, p.phase_max,
                             p.deflection_max])
        self._sin_max = math.sin(p.deflection_max)
        self._neutral = np.array(p.neutral().as_tuple(), dtype=float)
        self._scale_floats = tuple(float(v) for v in self._scale)
        self._lo_floats = tuple(float(v) for v in self._lo)
        self._hi_floats = tuple(float(v) for v in self._hi)
        self._neutral_floats = tuple(float(v) for v in self._neutral)

    def allocate_batch(self, tau_u, tau_r, tau_w) -> np.ndarray:
        """Vectorised allocation; returns shape (n, 5).

        F_L, F_R [Hz], A, phi, theta_B [rad] (the field order of :class:`FinSetpoint`).
        """
        tau = np.stack(np.broadcast_arrays(*(np.asarray(t, dtype=float).ravel()
                                             for t in (tau_u, tau_r, tau_w))), axis=1)
        y, fired = self.engine.evaluate_batch(tau / self._scale)
        f_c, f_d = y[:, 0].copy(), y[:, 1].copy()
        y[:, 0], y[:, 1] = f_c + f_d, f_c - f_d          # F_L, F_R from common/differential
        ok = fired & np.all(np.isfinite(y), axis=1)
        y = np.where(ok[:, None], y, self._neutral)
        y[:, :4] = np.clip(y[:, :4], self._lo[:4], self._hi[:4])
        y[:, 4] = np.where(ok, self._deflection(y), 0.0)
        return y

    def _deflection(self, y: np.ndarray) -> np.ndarray:
        """Return theta_B [rad] from the inferred heave thrust H and the common thrust S.

        H is column 4; S = T_L + T_R is the fins' common thrust of the design model at the
        cruise speed (P1).

        sin theta_B = H S / (S^2 + S_0^2) with S_0 = deflection_fade_thrust, limited to
        +/- sin(deflection_max): then Z = kappa_z S sin theta_B = kappa_z H S^2 / (S^2 +
        S_0^2) (= kappa_z H for |S| >> S_0), or kappa_z |S| sin(deflection_max) with the
        sign of H where the deflection saturates.  The sign of theta_B is sign(H) sign(S),
        so the heave keeps the demanded sign for either sign of S; theta_B passes through
        0 where S changes sign (no +/- deflection_max jump) and S = 0 gives theta_B = 0.
        """
        p = self.params
        s = (fin_thrust(p, y[:, 0], p.cruise_speed, y[:, 3])
             + fin_thrust(p, y[:, 1], p.cruise_speed, y[:, 3]))
        den = s * s + p.deflection_fade_thrust ** 2
        ratio = np.divide(y[:, 4] * s, den, out=np.zeros(len(s)), where=den > 0.0)
        return np.arcsin(np.clip(ratio, -self._sin_max, self._sin_max))

    def allocate(self, tau_u: float, tau_r: float, tau_w: float) -> FinSetpoint:
        """One allocation (never raises for a number, never returns NaN).

        The steps of :meth:`allocate_batch` on floats (:meth:`MamdaniEngine.evaluate`).
        """
        su, sr, sw = self._scale_floats
        y, fired = self.engine.evaluate((tau_u / su, tau_r / sr, tau_w / sw))
        f_c, f_d = y[0], y[1]
        y = (f_c + f_d, f_c - f_d) + tuple(y[2:])        # F_L, F_R from common/differential
        if not (fired and all(math.isfinite(v) for v in y)):
            return FinSetpoint(*self._neutral_floats)
        f_l, f_r, amp, phase = (min(max(v, lo), hi) for v, lo, hi in zip(
            y[:4], self._lo_floats, self._hi_floats))
        return FinSetpoint(f_l, f_r, amp, phase, self._deflection_float(f_l, f_r, phase, y[4]))

    def _deflection_float(self, f_l: float, f_r: float, phase: float, heave: float) -> float:
        """:meth:`_deflection` for one sample on floats."""
        p = self.params
        lam = wavelength(p, phase)
        s = 0.0
        for f in (f_l, f_r):
            if f != 0.0:
                q = f - p.cruise_speed / lam
                s += p.thrust_coefficient * q * abs(q)
        den = s * s + p.deflection_fade_thrust ** 2
        if den == 0.0:
            return 0.0
        return math.asin(min(max(heave * s / den, -self._sin_max), self._sin_max))
