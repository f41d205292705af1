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

import numpy as np

from robcutt_common.spec import param, validate

#: Indices into the state vector [x, y, z, psi, u, v, w, r].
X, Y, Z, PSI, U, V, W, R = range(8)


@dataclasses.dataclass(frozen=True)
class PlantParams:
    """Inertia and linear damping of eq. (1).

    Defaults: shared/notes/simulator-parameters.md (scaled from REMUS 100, BlueROV2 and VideoRay
    identifications; the paper's ref. [27] is not available).
    """

    m11: float = param(25.0, 'surge inertia incl. added mass (22 kg + ~3 kg, Lamb k1 ~ 0.1)',
                       'kg', min=0.0, min_exclusive=True)
    m22: float = param(42.0, 'sway inertia incl. added mass (~0.85 x displaced mass added)',
                       'kg', min=0.0, min_exclusive=True)
    m24: float = param(0.6, 'sway-yaw inertia coupling m*x_g (x_g ~ 0.03 m)', 'kg*m')
    m33: float = param(50.0, 'heave inertia incl. added mass (flat body, horizontal fins)',
                       'kg', min=0.0, min_exclusive=True)
    m44: float = param(2.2, 'yaw inertia incl. added inertia (I_zz ~ 1.55 + N_rdot ~ 0.5)',
                       'kg*m^2', min=0.0, min_exclusive=True)
    d11: float = param(3.0, 'linear surge damping (~0.12 N drag at 0.07 m/s + skin friction)',
                       'kg/s', min=0.0)
    d22: float = param(10.0, 'linear sway damping (sway/surge ratio 3-6 in small-ROV data)',
                       'kg/s', min=0.0)
    d24: float = param(0.3, 'sway damping from yaw rate (small fore-aft asymmetry)', 'kg*m/s')
    d42: float = param(0.3, 'yaw damping from sway velocity (small fore-aft asymmetry)',
                       'kg*m/s')
    d33: float = param(10.0, 'linear heave damping (~0.3 m^2 plan area)', 'kg/s', min=0.0)
    d44: float = param(0.7, 'linear yaw damping (yaw time constant ~ 3 s)', 'N*m*s', min=0.0)

    def __post_init__(self):
        validate(self)
        if self.m22 * self.m44 - self.m24 ** 2 <= 0.0:
            raise ValueError(f'PlantParams: M must be positive definite, but '
                             f'm22*m44 - m24^2 = {self.m22 * self.m44 - self.m24 ** 2} <= 0')


def mass_matrix(p: PlantParams) -> np.ndarray:
    """M of eq. (1) (rigid body plus added inertia), 4x4."""
    return np.array([[p.m11, 0.0, 0.0, 0.0],
                     [0.0, p.m22, 0.0, p.m24],
                     [0.0, 0.0, p.m33, 0.0],
                     [0.0, p.m24, 0.0, p.m44]])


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
    return np.array([[p.d11, 0.0, 0.0, 0.0],
                     [0.0, p.d22, 0.0, p.d24],
                     [0.0, 0.0, p.d33, 0.0],
                     [0.0, p.d42, 0.0, p.d44]])


@functools.lru_cache(maxsize=16)
def _constant_matrices(p: PlantParams):
    """(M^-1, D) for a (frozen, hashable) parameter set, computed once."""
    m_inv = np.linalg.inv(mass_matrix(p))
    d = damping_matrix(p)
    m_inv.flags.writeable = False
    d.flags.writeable = False
    return m_inv, d


def body_current(psi: float, current_xy) -> np.ndarray:
    """nu_c = R(psi)^T (V_x, V_y): the earth-frame horizontal current in the body frame (4,)."""
    vx, vy = current_xy
    c, s = np.cos(psi), np.sin(psi)
    return np.array([c * vx + s * vy, -s * vx + c * vy, 0.0, 0.0])


def state_derivative(state, tau, tau_d, p: PlantParams, current_xy=(0.0, 0.0)) -> np.ndarray:
    """d/dt of ``state = [x, y, z, psi, u, v, w, r]`` by eq. (1).

    ``tau`` and ``tau_d`` are (X, Y, Z, N) [N, N, N, N*m]; the fins give Y = 0.
    ``current_xy`` is the earth-frame current (V_x, V_y) [m/s], treated as constant here.
    """
    state = np.asarray(state, dtype=float)
    psi = state[PSI]
    nu = state[U:]
    nu_c = body_current(psi, current_xy)
    nu_r = nu - nu_c
    m_inv, d = _constant_matrices(p)
    rhs = (np.asarray(tau, dtype=float) + np.asarray(tau_d, dtype=float)
           - coriolis_matrix(p, nu_r) @ nu_r - d @ nu_r)
    nu_r_dot = m_inv @ rhs
    r = nu[3]
    nu_c_dot = np.array([r * nu_c[1], -r * nu_c[0], 0.0, 0.0])
    u, v, w = nu[0], nu[1], nu[2]
    c, s = np.cos(psi), np.sin(psi)
    eta_dot = np.array([u * c - v * s, u * s + v * c, w, r])
    return np.concatenate([eta_dot, nu_r_dot + nu_c_dot])


def rk4_step(state, tau, tau_d, p: PlantParams, dt: float,
             current_xy=(0.0, 0.0)) -> np.ndarray:
    """One classical Runge-Kutta step of length ``dt`` [s], inputs held constant."""
    if not dt > 0.0:
        raise ValueError(f'rk4_step: dt = {dt} s must be > 0')
    s0 = np.asarray(state, dtype=float)
    k1 = state_derivative(s0, tau, tau_d, p, current_xy)
    k2 = state_derivative(s0 + 0.5 * dt * k1, tau, tau_d, p, current_xy)
    k3 = state_derivative(s0 + 0.5 * dt * k2, tau, tau_d, p, current_xy)
    k4 = state_derivative(s0 + dt * k3, tau, tau_d, p, current_xy)
    return s0 + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def kinetic_energy(p: PlantParams, nu) -> float:
    """0.5 nu^T M nu [J]."""
    nu = np.asarray(nu, dtype=float)
    return 0.5 * float(nu @ mass_matrix(p) @ nu)
