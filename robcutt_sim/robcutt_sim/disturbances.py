"""Environmental disturbances of the simulated pool: tau_d of eq. (1) and a slow current.

The paper (Sec. VI) tested in a 5 x 4 x 1.1 m indoor pool and blames reflected waves for the
larger error on its second lap.  Models, per axis (surge, sway, heave, yaw):

* bias + first-order Gauss-Markov noise b' = -b/T_c + w, stationary std sigma, correlation time
  T_c.  Discretised exactly: b_{k+1} = e^{-dt/T_c} b_k + sigma sqrt(1 - e^{-2 dt/T_c}) n_k,
  n_k ~ N(0, 1); the process starts from its stationary distribution.
* reflected-wave force a(t) sin(2 pi t / T_w + phi_axis), amplitude a(t) = min(a0 + g t, a_max)
  growing with run time, random phase phi_axis per axis;
* a slow horizontal current of constant speed whose direction (earth frame, from +x toward +y,
  the direction it flows toward) is a Gauss-Markov process about its mean.

Defaults (config/vehicle.yaml): biases and sigmas of small vehicles in a pool, T_c 10-30 s,
a current up to 0.01 m/s; the wave numbers are estimates.  A positive heave bias
means +z, i.e. the vehicle is slightly heavy and sinks.
``enabled`` switches everything off (zero force, zero current); ``scale`` multiplies all forces
and the current speed.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from robcutt_common.spec import required, validate

_AXES = '(surge, sway, heave, yaw)'
_UNITS = 'N, N, N, N*m'


@dataclasses.dataclass(frozen=True)
class DisturbanceParams:
    """Disturbance models; 4-element tuples are ordered (surge, sway, heave, yaw)."""

    enabled: bool = required('master switch of all disturbances and the current', kind=bool)
    scale: float = required('factor on all disturbance forces and the current speed', '',
                            min=0.0)
    bias: tuple = required(f'constant force bias {_AXES}', _UNITS, kind=tuple, length=4)
    gm_sigma: tuple = required(f'Gauss-Markov stationary std {_AXES}', _UNITS, min=0.0,
                               kind=tuple, length=4)
    gm_corr_time: tuple = required(f'Gauss-Markov correlation time {_AXES}', 's',
                                   min=0.0, min_exclusive=True, kind=tuple, length=4)
    wave_period: float = required('period of the reflected-wave force', 's',
                                  min=0.0, min_exclusive=True)
    wave_amplitude0: tuple = required(f'reflected-wave amplitude at t = 0 {_AXES}', _UNITS,
                                      min=0.0, kind=tuple, length=4)
    wave_growth: tuple = required(f'growth of the reflected-wave amplitude {_AXES}',
                                  'N/s, N/s, N/s, N*m/s', min=0.0, kind=tuple, length=4)
    wave_amplitude_max: tuple = required(f'cap of the reflected-wave amplitude {_AXES}', _UNITS,
                                         min=0.0, kind=tuple, length=4)
    current_speed: float = required('speed of the slow current', 'm/s', min=0.0, max=0.05)
    current_direction: float = required('mean direction the current flows toward, from +x '
                                        'toward +y', 'rad')
    current_direction_sigma: float = required('Gauss-Markov std of the current direction; '
                                              '0 keeps it constant', 'rad', min=0.0)
    current_direction_corr_time: float = required('correlation time of the current '
                                                  'direction', 's', min=0.0, min_exclusive=True)

    def __post_init__(self):
        validate(self)
        for name in ('bias', 'gm_sigma', 'gm_corr_time', 'wave_amplitude0', 'wave_growth',
                     'wave_amplitude_max'):
            if len(getattr(self, name)) != 4:
                raise ValueError(f'DisturbanceParams.{name}: needs 4 values {_AXES}')


def gauss_markov_step(x, sigma, corr_time, dt, noise):
    """Exact discretisation of x' = -x/T + w (stationary std sigma) over ``dt``.

    ``noise`` is a standard-normal draw of the shape of ``x``.
    """
    a = np.exp(-dt / np.asarray(corr_time, dtype=float))
    return a * x + np.asarray(sigma, dtype=float) * np.sqrt(1.0 - a * a) * noise


class Disturbances:
    """Disturbance generator; ``rng`` is a ``numpy.random.Generator`` owned by this object.

    The state is kept in floats (4 axes); the random draws are those of
    :func:`gauss_markov_step` per period, in the same order.
    """

    def __init__(self, params: DisturbanceParams, rng: np.random.Generator):
        self.params = params
        self._rng = rng
        p = params
        self._gm = [float(v) for v in np.asarray(p.gm_sigma) * rng.standard_normal(4)]
        self._wave_phase = tuple(float(v) for v in rng.uniform(0.0, 2.0 * math.pi, 4))
        self._dir_dev = p.current_direction_sigma * rng.standard_normal()
        self._bias = tuple(float(v) for v in p.bias)
        self._wave = tuple(zip(*(tuple(float(v) for v in getattr(p, name)) for name in (
            'wave_amplitude0', 'wave_growth', 'wave_amplitude_max'))))
        self._dt = None            # period of the cached discretisation below
        self._gm_coeff = None      # per axis (e^{-dt/T}, sigma sqrt(1 - e^{-2dt/T}))
        self._dir_coeff = None

    def wave_amplitude(self, t: float) -> np.ndarray:
        """Reflected-wave amplitude a(t) = min(a0 + g t, a_max) per axis (unscaled)."""
        return np.array(self._wave_amplitude(t))

    def _wave_amplitude(self, t: float) -> list:
        return [min(a0 + g * t, a_max) for a0, g, a_max in self._wave]

    def wave_force(self, t: float) -> np.ndarray:
        """Reflected-wave force at time t (unscaled) (4,)."""
        return np.array(self._wave_force(t))

    def _wave_force(self, t: float) -> list:
        omega_t = 2.0 * math.pi * t / self.params.wave_period
        return [a * math.sin(omega_t + ph)
                for a, ph in zip(self._wave_amplitude(t), self._wave_phase)]

    @property
    def current_xy(self) -> np.ndarray:
        """Present earth-frame current (V_x, V_y) [m/s]."""
        return np.array(self._current_xy())

    def _current_xy(self) -> tuple:
        p = self.params
        if not p.enabled:
            return (0.0, 0.0)
        direction = p.current_direction + self._dir_dev
        speed = p.scale * p.current_speed
        return (speed * math.cos(direction), speed * math.sin(direction))

    def force(self, t: float) -> np.ndarray:
        """tau_d (X, Y, Z, N) at time t from the present Gauss-Markov state."""
        return np.array(self._force(t))

    def _force(self, t: float) -> tuple:
        p = self.params
        if not p.enabled:
            return (0.0, 0.0, 0.0, 0.0)
        k = p.scale
        return tuple(k * (b + g + w) for b, g, w in zip(self._bias, self._gm,
                                                        self._wave_force(t)))

    def step(self, t: float, dt: float):
        """Return the disturbance to hold over [t, t + dt]; then advance the random processes.

        Returns ``(tau_d (4,), current_xy (2,))``.  The random streams advance identically
        whether or not the disturbances are enabled.
        """
        tau_d, current = self.step_floats(t, dt)
        return np.array(tau_d), np.array(current)

    def step_floats(self, t: float, dt: float) -> tuple:
        """:meth:`step` with tuples of floats: ``((X, Y, Z, N), (V_x, V_y))``."""
        if not dt > 0.0:
            raise ValueError(f'Disturbances.step: dt = {dt} s must be > 0')
        tau_d, current = self._force(t), self._current_xy()
        if dt != self._dt:
            p = self.params
            self._gm_coeff = tuple(_gm_coefficients(sigma, tc, dt)
                                   for sigma, tc in zip(p.gm_sigma, p.gm_corr_time))
            self._dir_coeff = _gm_coefficients(p.current_direction_sigma,
                                               p.current_direction_corr_time, dt)
            self._dt = dt
        noise = self._rng.standard_normal(4).tolist()
        self._gm = [a * x + b * n for (a, b), x, n in zip(self._gm_coeff, self._gm, noise)]
        a, b = self._dir_coeff
        self._dir_dev = a * self._dir_dev + b * float(self._rng.standard_normal())
        return tau_d, current


def _gm_coefficients(sigma: float, corr_time: float, dt: float) -> tuple:
    """Return (a, b) of :func:`gauss_markov_step`: x_{k+1} = a x_k + b n_k."""
    a = math.exp(-dt / corr_time)
    return a, sigma * math.sqrt(1.0 - a * a)
