"""Eq. (1) dynamics: C(nu) of ERRATA.md, energy, steady speed, current (robcutt_sim.dynamics)."""
import dataclasses

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
from robcutt_sim.defaults import vehicle_section
from robcutt_sim.dynamics import (body_current, coriolis_matrix, damping_matrix, kinetic_energy,
                                  mass_matrix, rk4_step, state_derivative)

P = vehicle_section('plant')
NO_DAMPING = dataclasses.replace(P, d11=0.0, d22=0.0, d24=0.0, d42=0.0, d33=0.0, d44=0.0)
ZERO4 = np.zeros(4)

speeds = st.floats(-1.0, 1.0, allow_nan=False)


@settings(max_examples=50, deadline=None)
@given(u=speeds, v=speeds, w=speeds, r=speeds)
def test_coriolis_is_skew_symmetric(u, v, w, r):
    c = coriolis_matrix(P, (u, v, w, r))
    np.testing.assert_allclose(c, -c.T, atol=0.0)
    nu = np.array([u, v, w, r])
    assert abs(nu @ c @ nu) <= 1e-12


def test_coriolis_entries_match_errata():
    u, v, w, r = 0.07, -0.01, 0.02, 0.05
    c = coriolis_matrix(P, (u, v, w, r))
    assert c[0, 3] == pytest.approx(-P.m22 * v - P.m24 * r)
    assert c[1, 3] == pytest.approx(P.m11 * u)
    assert c[3, 0] == pytest.approx(P.m22 * v + P.m24 * r)
    assert c[3, 1] == pytest.approx(-P.m11 * u)
    assert np.count_nonzero(c) == 4


def test_matrices_follow_eq1_and_defaults():
    m = mass_matrix(P)
    np.testing.assert_array_equal(m, m.T)
    assert np.all(np.linalg.eigvalsh(m) > 0)
    d = damping_matrix(P)
    assert np.all(np.linalg.eigvalsh(0.5 * (d + d.T)) > 0)
    assert (m[0, 0], m[1, 3], m[2, 2], m[3, 3]) == (25.0, 0.6, 50.0, 2.2)
    assert (d[0, 0], d[1, 1], d[1, 3], d[3, 1], d[2, 2], d[3, 3]) == (3.0, 10, 0.3, 0.3, 10, 0.7)


def test_energy_conserved_without_damping():
    state = np.array([0.0, 0.0, 0.5, 0.3, 0.1, 0.05, 0.02, 0.2])
    e0 = kinetic_energy(NO_DAMPING, state[4:])
    for _ in range(2000):   # 10 s
        state = rk4_step(state, ZERO4, ZERO4, NO_DAMPING, 0.005)
    assert abs(kinetic_energy(NO_DAMPING, state[4:]) - e0) <= 1e-9 * e0
    # the motion really is exchanged between axes (the test is not trivial)
    assert abs(state[4] - 0.1) > 1e-3


def test_energy_decreases_with_damping():
    state = np.array([0.0, 0.0, 0.5, 0.3, 0.1, 0.05, 0.02, 0.2])
    energies = []
    for _ in range(400):
        state = rk4_step(state, ZERO4, ZERO4, P, 0.005)
        energies.append(kinetic_energy(P, state[4:]))
    assert np.all(np.diff(energies) < 0)
    assert energies[-1] < 0.9 * kinetic_energy(P, [0.1, 0.05, 0.02, 0.2])


def test_steady_surge_speed_is_x_over_d11():
    x_force = 0.2
    state = np.zeros(8)
    for _ in range(2000):   # 100 s = 12 time constants m11/d11
        state = rk4_step(state, np.array([x_force, 0, 0, 0]), ZERO4, P, 0.05)
    assert state[4] == pytest.approx(x_force / P.d11, rel=1e-4)
    np.testing.assert_allclose(state[[1, 5, 6, 7]], 0.0, atol=1e-15)


def test_kinematics_eq1():
    state = np.array([1.0, 2.0, 0.3, np.pi / 2, 0.1, 0.02, -0.01, 0.05])
    d = state_derivative(state, ZERO4, ZERO4, P)
    np.testing.assert_allclose(d[:4], [-0.02, 0.1, -0.01, 0.05], atol=1e-15)


def test_vehicle_drifts_with_the_current():
    """Zero thrust: damping acts on nu - nu_c, so the ground velocity tends to the current."""
    current = (0.01, -0.004)
    state = np.array([0.0, 0.0, 0.5, 0.7, 0.0, 0.0, 0.0, 0.0])
    for _ in range(400):   # 200 s
        state = rk4_step(state, ZERO4, ZERO4, P, 0.5, current)
    eta_dot = state_derivative(state, ZERO4, ZERO4, P, current)[:2]
    np.testing.assert_allclose(eta_dot, current, atol=1e-6)
    np.testing.assert_allclose(state[4:], body_current(state[3], current), atol=1e-6)


def test_invalid_parameters_raise():
    with pytest.raises(ValueError, match='m11'):
        vehicle_section('plant', m11=0.0)
    with pytest.raises(ValueError, match='positive definite'):
        vehicle_section('plant', m24=20.0)
    with pytest.raises(ValueError, match='dt'):
        rk4_step(np.zeros(8), ZERO4, ZERO4, P, 0.0)
