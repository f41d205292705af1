"""Ribbon-fin thrust and the fin driver of the simulated RobCutt-II (Sec. III-B inputs).

The paper maps (F_L, F_R, A, phi, theta_B) to forces by fuzzy inference (Sec. III-B) and gives
no plant model of the fins.  The simulator uses a quasi-steady blade-element model
(doc/calibration.md gives each parameter's range and source), per fin
i = L, R::

    n   = (N_r - 1) phi / (2 pi)            waves on the fin
    lam = L_f / n                           wavelength [m]
    V_i = F_i lam                           wave speed [m/s]
    s_i = 1 - u / V_i                       slip
    T_i = K_T (A / A_ref)^2 F_i|F_i| s_i|s_i|

Since F_i s_i = F_i - u/lam, T_i is evaluated as K_T (A/A_ref)^2 q|q| with q = F_i - u/lam,
which has no division by V_i; a fin at rest (F_i = 0 exactly) gives T_i = 0.  (The limit of the
formula for F_i -> 0 is a small braking force K_T (u/lam)^2, 0.004-0.009 N at 0.07 m/s; the
drag of a still fin is taken as part of d11 instead.)

Forces on the body (shared convention, z positive down)::

    X = (T_L + T_R) cos(theta_B)
    Z = +kappa_z (T_L + T_R) sin(theta_B)
    N = y_f (T_L - T_R)

The sign of Z is the paper's (Sec. VI: "when the deflection angle was greater than zero, a
positive heave force was produced"), with +z = deeper.  The notes write Z = -kappa_z(...)sin
theta_B in a z-up convention; both describe the same physics.  N > 0 (left fin stronger) turns
the vehicle toward +psi.

Assumptions (documented in config/vehicle.yaml too):

* K_T is given at n = 1 and A = 30 deg; the amplitude dependence K_T (A/A_ref)^2 with
  A_ref = 30 deg is an assumption (thrust ~ lateral fin velocity squared), and n enters only
  through the wavelength (slip).
* Thrust lag: first order on each fin's thrust, time constant ``thrust_lag`` (~ one fin
  cycle), discretised exactly for a command held over the step.
* Optional ripple at 2F on each fin's lagged thrust, ``T (1 + a cos(2 theta_i))`` with the
  fin's wave phase theta_i; sampled once per driver step (default amplitude 0).
* The driver enforces the actuator limits: |F| <= freq_max with rate limit freq_rate_max,
  A clipped to [amplitude_min, amplitude_max], phi to [phase_min, phase_max], |theta_B| <=
  deflection_max with slew limit deflection_rate_max.  A non-finite command is replaced by the
  safe command (zero frequency, neutral deflection, present A and phi) and counted; the rate
  limits still apply to it (the actuators cannot stop instantly).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from robcutt_common.fin import FinSetpoint
from robcutt_common.spec import require_ordered, required, validate

_DEG = math.pi / 180.0
_TWO_PI = 2.0 * math.pi


@dataclasses.dataclass(frozen=True)
class FinParams:
    """Fin geometry, thrust model and actuator limits (notes: simulator-parameters.md)."""

    thrust_coefficient: float = required('K_T per fin at n = 1, A = A_ref (Lighthill '
                                         'elongated-body order; plausible 0.15-0.4)',
                                         'N/Hz^2', min=0.0)
    amplitude_ref: float = required('A_ref of the (A/A_ref)^2 thrust scaling '
                                    '(assumption)', 'rad', min=0.0, min_exclusive=True)
    fin_length: float = required('L_f, undulating length of one fin (0.5-0.7 on a '
                                 '0.8 m body)', 'm',
                                 min=0.0, min_exclusive=True)
    n_rays: int = required('N_r, fin rays per fin (8-12)', '', min=2, kind=int)
    thrust_arm: float = required('y_f, lateral offset of each thrust line (0.14-0.2, '
                                 'half the body width)', 'm', min=0.0)
    heave_efficiency: float = required('kappa_z, share of deflected thrust producing heave '
                                       '(0.5-0.9)',
                                       '', min=0.0, max=1.0)
    thrust_lag: float = required('first-order lag of each fin thrust (servo-driven rays, '
                                 'wake build-up; plausible 0.02-0.3, calibrated); 0 disables',
                                 's', min=0.0)
    ripple_amplitude: float = required('relative thrust ripple at 2F', '', min=0.0, max=1.0)
    freq_max: float = required('limit on |F_L|, |F_R| (ray servos, 2-3)', 'Hz', min=0.0)
    freq_rate_max: float = required('rate limit of each fin frequency (2-20, calibrated)',
                                    'Hz/s',
                                    min=0.0, min_exclusive=True)
    amplitude_min: float = required('lower clip of the wave amplitude A', 'rad',
                                    min=0.0)
    amplitude_max: float = required('upper clip of the wave amplitude A', 'rad',
                                    min=0.0)
    phase_min: float = required('lower clip of phi (n >= 0.75 waves)', 'rad',
                                min=0.0, min_exclusive=True)
    phase_max: float = required('upper clip of phi', 'rad', min=0.0,
                                min_exclusive=True)
    deflection_max: float = required('limit on |theta_B| (Sec. VI: +-30 deg)', 'rad',
                                     min=0.0)
    deflection_rate_max: float = required('slew limit of theta_B (fin-base servo '
                                          'under load, 1-6 rad/s, calibrated)', 'rad/s',
                                          min=0.0, min_exclusive=True)
    phase_initial: float = required('phi at reset (n = 1 wave at N_r = 10)', 'rad',
                                    min=0.0, min_exclusive=True)

    def __post_init__(self):
        validate(self)
        require_ordered(self, 'amplitude_min', 'amplitude_max')
        require_ordered(self, 'phase_min', 'phase_max')

    def waves(self, phase):
        """Waves on one fin, n = (N_r - 1) phi / (2 pi)."""
        return (self.n_rays - 1) * np.asarray(phase, dtype=float) / (2.0 * math.pi)

    def wavelength(self, phase):
        """Wavelength lambda = L_f / n [m]."""
        return self.fin_length / self.waves(phase)


def _thrust(freq: float, amplitude: float, phase: float, u: float, p: FinParams) -> float:
    """T_i of one fin on floats (the one implementation of the thrust formula)."""
    if freq == 0.0:
        return 0.0
    q = freq - u * (p.n_rays - 1) * phase / (2.0 * math.pi * p.fin_length)  # F - u/lambda [Hz]
    a = amplitude / p.amplitude_ref
    return p.thrust_coefficient * a * a * q * abs(q)


_thrust_array = np.vectorize(_thrust, otypes=[float], excluded={4})


def fin_thrust(freq, amplitude, phase, u, params: FinParams):
    """Quasi-steady thrust T_i [N] of one fin (broadcasts over array arguments).

    ``freq`` [Hz] (sign = wave direction, > 0 head to tail), ``amplitude`` A [rad],
    ``phase`` phi [rad] (> 0), ``u`` surge speed through the water [m/s].
    """
    if all(np.ndim(a) == 0 for a in (freq, amplitude, phase, u)):
        return _thrust(float(freq), float(amplitude), float(phase), float(u), params)
    return _thrust_array(freq, amplitude, phase, u, params)


def body_forces(thrust_left, thrust_right, deflection, params: FinParams) -> tuple:
    """(X, Z, N) [N, N, N*m] from the two fin thrusts and theta_B [rad]."""
    total = thrust_left + thrust_right
    return (total * math.cos(deflection),
            params.heave_efficiency * total * math.sin(deflection),
            params.thrust_arm * (thrust_left - thrust_right))


class FinDriver:
    """The fins as actuators: limits, rate limits and thrust lag.

    ``step(setpoint, u, dt)`` moves the applied fin state toward the (clipped) setpoint, then
    advances the lagged per-fin thrust and returns the body forces (X, Z, N).
    """

    def __init__(self, params: FinParams):
        self.params = params
        self.nonfinite_count = 0
        self.reset()

    def reset(self) -> None:
        p = self.params
        amp = min(max(p.amplitude_ref, p.amplitude_min), p.amplitude_max)
        phase = min(max(p.phase_initial, p.phase_min), p.phase_max)
        self._applied = FinSetpoint(0.0, 0.0, amp, phase, 0.0)
        self._thrust = (0.0, 0.0)        # lagged (T_L, T_R) [N]
        self._wave_phase = (0.0, 0.0)    # theta_L, theta_R [rad], for the ripple (if on)
        self.nonfinite_count = 0

    @property
    def applied(self) -> FinSetpoint:
        """Fin parameters actually on the fins."""
        return self._applied

    @property
    def thrust(self) -> np.ndarray:
        """Lagged thrust of each fin, (T_L, T_R) [N], without ripple."""
        return np.array(self._thrust)

    def _limit(self, sp: FinSetpoint, dt: float) -> FinSetpoint:
        p = self.params
        fmax, dmax = p.freq_max, p.deflection_max
        clipped = FinSetpoint(min(max(sp.freq_left, -fmax), fmax),
                              min(max(sp.freq_right, -fmax), fmax),
                              min(max(sp.amplitude, p.amplitude_min), p.amplitude_max),
                              min(max(sp.phase, p.phase_min), p.phase_max),
                              min(max(sp.deflection, -dmax), dmax))
        return self._applied.slewed_toward(clipped, p.freq_rate_max * dt,
                                           p.deflection_rate_max * dt)

    def step(self, setpoint: FinSetpoint, u: float, dt: float) -> np.ndarray:
        """Advance ``dt`` [s] holding ``setpoint``.

        ``u`` [m/s] is the surge speed through the water.  Returns (X, Z, N) [N, N, N*m] to hold
        over the step.
        """
        if not dt > 0.0:
            raise ValueError(f'FinDriver.step: dt = {dt} s must be > 0')
        p = self.params
        if not setpoint.is_finite():
            self.nonfinite_count += 1
            setpoint = FinSetpoint.safe(self._applied.amplitude, self._applied.phase)
        self._applied = a = self._limit(setpoint, dt)
        target_l = _thrust(a.freq_left, a.amplitude, a.phase, u, p)
        target_r = _thrust(a.freq_right, a.amplitude, a.phase, u, p)
        t_l, t_r = self._thrust
        if p.thrust_lag > 0.0:
            gain = 1.0 - math.exp(-dt / p.thrust_lag)
            t_l += gain * (target_l - t_l)
            t_r += gain * (target_r - t_r)
        else:
            t_l, t_r = target_l, target_r
        self._thrust = (t_l, t_r)
        if p.ripple_amplitude > 0.0:
            th_l, th_r = self._wave_phase
            self._wave_phase = ((th_l + _TWO_PI * a.freq_left * dt) % _TWO_PI,
                                (th_r + _TWO_PI * a.freq_right * dt) % _TWO_PI)
            t_l *= 1.0 + p.ripple_amplitude * math.cos(2.0 * self._wave_phase[0])
            t_r *= 1.0 + p.ripple_amplitude * math.cos(2.0 * self._wave_phase[1])
        return body_forces(t_l, t_r, a.deflection, p)
