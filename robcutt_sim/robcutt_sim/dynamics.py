"""4-DOF kinetic model of RobCutt-II: Sec. III-A, eq. (1), with the repaired C(nu).

Frames (shared convention): earth frame x, y horizontal, z = depth positive down; psi measured
from +x toward +y.  Body velocities nu = (u, v, w, r) [m/s, m/s, m/s, rad/s];
generalised forces tau = (X, Y, Z, N) [N, N, N, N*m].

Eq. (1)::

    x' = u cos(psi) - v sin(psi)        y' = u sin(psi) + v cos(psi)
    z' = w                              psi' = r
    M nu' = -C(nu) nu - D nu + tau + tau_d

C(nu) is the skew-symmetric Coriolis/centripetal matrix of ERRATA.md (the printed one is
garbled).  With a water current, the hydrodynamic terms act on the velocity relative to the
water, nu_r = nu - nu_c (Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*,
2011, Ch. 8: relative-velocity equations of motion for an irrotational current), while the
kinematics use the ground velocity nu::

    M nu_r' + C(nu_r) nu_r + D nu_r = tau + tau_d,     nu' = nu_r' + nu_c'

nu_c = R(psi)^T V_c is the earth-frame current V_c = (V_x, V_y) seen in the body frame; for a
current constant over one integration step its body-frame rate is nu_c' = (r v_c, -r u_c, 0, 0).

The state vector is ``[x, y, z, psi, u, v, w, r]``; psi is integrated continuously (not wrapped).
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from robcutt_common.spec import required, validate

#: Indices into the state vector [x, y, z, psi, u, v, w, r].
X, Y, Z, PSI, U, V, W, R = range(8)


@dataclasses.dataclass(frozen=True)
class PlantParams:
    """Inertia and linear damping of eq. (1).

    Defaults: scaled from the REMUS 100, BlueROV2 and VideoRay identifications (the paper's
    ref. [27] is not available); each field's description gives its reasoning.
    """

    m11: float = required('surge inertia incl. added mass (22 kg + ~3 kg, Lamb k1 ~ 0.1)',
                          'kg', min=0.0, min_exclusive=True)
    m22: float = required('sway inertia incl. added mass (~0.85 x displaced mass added)',
                          'kg', min=0.0, min_exclusive=True)
    m24: float = required('sway-yaw inertia coupling m*x_g (x_g ~ 0.03 m)', 'kg*m')
    m33: float = required('heave inertia incl. added mass (flat body, horizontal fins)',
                          'kg', min=0.0, min_exclusive=True)
    m44: float = required('yaw inertia incl. added inertia (I_zz ~ 1.55 + N_rdot ~ 0.5)',
                          'kg*m^2', min=0.0, min_exclusive=True)
    d11: float = required('linear surge damping (~0.12 N drag at 0.07 m/s + skin friction)',
                          'kg/s', min=0.0)
    d22: float = required('linear sway damping (sway/surge ratio 3-6 in small-ROV data)',
                          'kg/s', min=0.0)
    d24: float = required('sway damping from yaw rate (small fore-aft asymmetry)', 'kg*m/s')
    d42: float = required('yaw damping from sway velocity (small fore-aft asymmetry)',
                          'kg*m/s')
    d33: float = required('linear heave damping (~0.3 m^2 plan area)', 'kg/s', min=0.0)
    d44: float = required('linear yaw damping (yaw time constant ~ 3 s)', 'N*m*s', min=0.0)

    def __post_init__(self):
        validate(self)
        if self.m22 * self.m44 - self.m24 ** 2 <= 0.0:
            raise ValueError(f'PlantParams: M must be positive definite, but '
                             f'm22*m44 - m24^2 = {self.m22 * self.m44 - self.m24 ** 2} <= 0')


def _sway_yaw_coupled(k11, k22, k24, k33, k42, k44) -> np.ndarray:
    """Return the 4x4 pattern of M and D in eq. (1), order (u, v, w, r).

    A diagonal, and the sway-yaw coupling terms k24 (row v, column r) and k42 (row r,
    column v).
    """
    return np.array([[k11, 0.0, 0.0, 0.0],
                     [0.0, k22, 0.0, k24],
                     [0.0, 0.0, k33, 0.0],
                     [0.0, k42, 0.0, k44]])


def mass_matrix(p: PlantParams) -> np.ndarray:
    """M of eq. (1) (rigid body plus added inertia), 4x4, symmetric."""
    return _sway_yaw_coupled(p.m11, p.m22, p.m24, p.m33, p.m24, p.m44)


def coriolis_matrix(p: PlantParams, nu) -> np.ndarray:
    """C(nu) of eq. (1) as repaired in ERRATA.md: skew-symmetric, so nu^T C(nu) nu = 0."""
    u, v, _w, r = np.asarray(nu, dtype=float)
    c14 = -p.m22 * v - p.m24 * r
    c24 = p.m11 * u
    return np.array([[0.0, 0.0, 0.0, c14],
                     [0.0, 0.0, 0.0, c24],
                     [0.0, 0.0, 0.0, 0.0],
                     [-c14, -c24, 0.0, 0.0]])


def damping_matrix(p: PlantParams) -> np.ndarray:
    """D of eq. (1) (linear damping only, as the paper assumes at low speed), 4x4."""
    return _sway_yaw_coupled(p.d11, p.d22, p.d24, p.d33, p.d42, p.d44)


def body_current(psi: float, current_xy) -> np.ndarray:
    """nu_c = R(psi)^T (V_x, V_y): the earth-frame horizontal current in the body frame (4,)."""
    vx, vy = current_xy
    c, s = math.cos(psi), math.sin(psi)
    return np.array([c * vx + s * vy, -s * vx + c * vy, 0.0, 0.0])


class ScalarPlant:
    """Eq. (1) on Python floats: the one implementation of the model's right-hand side.

    M^-1 and D are expanded into scalar coefficients once, from the sparsity of eq. (1) (M
    couples only sway and yaw, through m24), so a derivative is about forty float operations
    instead of a dozen small numpy arrays.  :func:`state_derivative` and :func:`rk4_step`
    (array interfaces) and :class:`robcutt_sim.vehicle.SimulatedVehicle` all go through it.
    """

    __slots__ = ('params', '_rates')

    def __init__(self, p: PlantParams):
        self.params = p
        det = p.m22 * p.m44 - p.m24 ** 2          # of the sway-yaw block of M
        i11, i33 = 1.0 / p.m11, 1.0 / p.m33
        a22, a24, a44 = p.m44 / det, -p.m24 / det, p.m22 / det
        m11, m22, m24 = p.m11, p.m22, p.m24
        d11, d22, d24, d42, d33, d44 = p.d11, p.d22, p.d24, p.d42, p.d33, p.d44
        cos, sin = math.cos, math.sin

        def rates(psi, u, v, w, r, fx, fy, fz, fn, vx, vy):
            """(x', y', z', psi', u', v', w', r') at one state.

            F = tau + tau_d [N, N, N, N*m], (vx, vy) the earth-frame current [m/s].
            """
            c, s = cos(psi), sin(psi)
            uc = c * vx + s * vy                  # nu_c = R(psi)^T V_c
            vc = c * vy - s * vx
            ur, vr = u - uc, v - vc               # nu_r = nu - nu_c (current has no w, r)
            c14 = -m22 * vr - m24 * r             # C(nu_r) of ERRATA.md
            c24 = m11 * ur
            r1 = fx - c14 * r - d11 * ur          # tau + tau_d - C(nu_r) nu_r - D nu_r
            r2 = fy - c24 * r - d22 * vr - d24 * r
            r4 = fn + c14 * ur + c24 * vr - d42 * vr - d44 * r
            return (u * c - v * s, u * s + v * c, w, r,
                    i11 * r1 + r * vc,            # M^-1 rhs + nu_c' (r v_c, -r u_c)
                    a22 * r2 + a24 * r4 - r * uc,
                    i33 * (fz - d33 * w),
                    a24 * r2 + a44 * r4)

        self._rates = rates

    def derivative(self, state, force, current_xy=(0.0, 0.0)) -> tuple:
        """d/dt of ``state`` (8 floats) for ``force`` = tau + tau_d (4 floats)."""
        _x, _y, _z, psi, u, v, w, r = state
        fx, fy, fz, fn = force
        vx, vy = current_xy
        return self._rates(psi, u, v, w, r, fx, fy, fz, fn, vx, vy)

    def integrate(self, state, force, current_xy, dt: float, steps: int = 1,
                  record=None) -> tuple:
        """Take ``steps`` classical RK4 steps of length ``dt`` [s].

        They hold ``force`` (tau + tau_d, 4 floats) and ``current_xy`` [m/s]; returns the
        final state as a tuple of 8 floats.

        ``record(k, x, y, z, psi, u, v, w, r)``, if given, is called after step k = 1..steps.
        """
        if not dt > 0.0:
            raise ValueError(f'rk4_step: dt = {dt} s must be > 0')
        rates = self._rates
        fx, fy, fz, fn = force
        vx, vy = current_xy
        x, y, z, psi, u, v, w, r = state
        h2, h6 = 0.5 * dt, dt / 6.0
        for k in range(1, steps + 1):
            a = rates(psi, u, v, w, r, fx, fy, fz, fn, vx, vy)
            b = rates(psi + h2 * a[3], u + h2 * a[4], v + h2 * a[5], w + h2 * a[6],
                      r + h2 * a[7], fx, fy, fz, fn, vx, vy)
            c = rates(psi + h2 * b[3], u + h2 * b[4], v + h2 * b[5], w + h2 * b[6],
                      r + h2 * b[7], fx, fy, fz, fn, vx, vy)
            d = rates(psi + dt * c[3], u + dt * c[4], v + dt * c[5], w + dt * c[6],
                      r + dt * c[7], fx, fy, fz, fn, vx, vy)
            x += h6 * (a[0] + 2.0 * (b[0] + c[0]) + d[0])
            y += h6 * (a[1] + 2.0 * (b[1] + c[1]) + d[1])
            z += h6 * (a[2] + 2.0 * (b[2] + c[2]) + d[2])
            psi += h6 * (a[3] + 2.0 * (b[3] + c[3]) + d[3])
            u += h6 * (a[4] + 2.0 * (b[4] + c[4]) + d[4])
            v += h6 * (a[5] + 2.0 * (b[5] + c[5]) + d[5])
            w += h6 * (a[6] + 2.0 * (b[6] + c[6]) + d[6])
            r += h6 * (a[7] + 2.0 * (b[7] + c[7]) + d[7])
            if record is not None:
                record(k, x, y, z, psi, u, v, w, r)
        return (x, y, z, psi, u, v, w, r)


@functools.lru_cache(maxsize=16)
def scalar_plant(p: PlantParams) -> ScalarPlant:
    """Return the :class:`ScalarPlant` of a (frozen, hashable) parameter set, built once."""
    return ScalarPlant(p)


def _force(tau, tau_d) -> tuple:
    return tuple(float(a) + float(b) for a, b in zip(tau, tau_d))


def state_derivative(state, tau, tau_d, p: PlantParams, current_xy=(0.0, 0.0)) -> np.ndarray:
    """d/dt of ``state = [x, y, z, psi, u, v, w, r]`` by eq. (1).

    ``tau`` and ``tau_d`` are (X, Y, Z, N) [N, N, N, N*m]; the fins give Y = 0.
    ``current_xy`` is the earth-frame current (V_x, V_y) [m/s], treated as constant here.
    """
    vx, vy = current_xy
    return np.array(scalar_plant(p).derivative([float(s) for s in state], _force(tau, tau_d),
                                               (float(vx), float(vy))))


def rk4_step(state, tau, tau_d, p: PlantParams, dt: float,
             current_xy=(0.0, 0.0)) -> np.ndarray:
    """One classical Runge-Kutta step of length ``dt`` [s], inputs held constant."""
    vx, vy = current_xy
    return np.array(scalar_plant(p).integrate([float(s) for s in state], _force(tau, tau_d),
                                              (float(vx), float(vy)), dt))


def kinetic_energy(p: PlantParams, nu) -> float:
    """0.5 nu^T M nu [J]."""
    nu = np.asarray(nu, dtype=float)
    return 0.5 * float(nu @ mass_matrix(p) @ nu)
