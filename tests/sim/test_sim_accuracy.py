"""Accuracy of the fast plant: scalar eq. (1), the RK4 sub-step count, the tracking latency.

The vehicle integrates eq. (1) with ``substeps`` fixed RK4 steps per control period
(config/vehicle.yaml). These tests bound the default against a fine-step reference:
the trajectory must stay within 1e-6 m of it, open loop and in the closed loop.
"""
import dataclasses
import math
import os

from ament_index_python.packages import get_package_share_directory
from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
from robcutt_bringup import closed_loop
from robcutt_bringup.scenario import load_scenario
from robcutt_common.fin import FinSetpoint
from robcutt_sim.defaults import vehicle_section
from robcutt_sim.dynamics import coriolis_matrix, damping_matrix, mass_matrix, state_derivative
from robcutt_sim.tracking import TrackingSystem
from robcutt_sim.vehicle import SimulatedVehicle, VehicleParams

DEG = math.pi / 180.0
TOLERANCE = 1e-6          # [m] trajectory error against the fine reference
FINE = 50                 # sub-steps per period of the reference (dt = 1 ms)

values = st.floats(-2.0, 2.0, allow_nan=False)


@settings(max_examples=100, deadline=None)
@given(st.lists(values, min_size=8, max_size=8), st.lists(values, min_size=4, max_size=4),
       st.lists(values, min_size=4, max_size=4), st.tuples(values, values))
def test_scalar_derivative_is_the_matrix_form_of_eq1(state, tau, tau_d, current):
    """The scalar right-hand side equals M^-1 (tau + tau_d - C(nu_r) nu_r - D nu_r) + nu_c'."""
    p = vehicle_section('plant')
    psi, nu = state[3], np.array(state[4:])
    c, s = math.cos(psi), math.sin(psi)
    nu_c = np.array([c * current[0] + s * current[1], -s * current[0] + c * current[1], 0, 0])
    nu_r = nu - nu_c
    rhs = np.add(tau, tau_d) - coriolis_matrix(p, nu_r) @ nu_r - damping_matrix(p) @ nu_r
    expected_nu_dot = (np.linalg.solve(mass_matrix(p), rhs)
                       + np.array([nu[3] * nu_c[1], -nu[3] * nu_c[0], 0.0, 0.0]))
    expected_eta_dot = [nu[0] * c - nu[1] * s, nu[0] * s + nu[1] * c, nu[2], nu[3]]
    got = state_derivative(state, tau, tau_d, p, current)
    np.testing.assert_allclose(got[:4], expected_eta_dot, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(got[4:], expected_nu_dot, rtol=1e-10, atol=1e-12)


def _manoeuvre(params: VehicleParams, seed: int, periods: int) -> np.ndarray:
    """Return the true (x, y, z) over a hard open-loop manoeuvre.

    Full thrust, a full turn one way and the other, a dive and a climb, with the default
    disturbances and current.
    """
    vehicle = SimulatedVehicle(params, seed)
    out = [vehicle.true_state[:3]]
    for k in range(periods):
        phase = (k // 200) % 4
        left, right = [(2.5, 2.5), (2.5, -1.0), (-1.0, 2.5), (1.5, 1.5)][phase]
        deflection = [0.0, 30 * DEG, -30 * DEG, 20 * DEG][phase]
        vehicle.step(FinSetpoint(left, right, 30 * DEG, 40 * DEG, deflection))
        out.append(vehicle.true_state[:3])
    return np.array(out)


def test_default_substeps_within_1e6_m_of_fine_reference_open_loop():
    params = VehicleParams.from_file(os.path.join(
        get_package_share_directory('robcutt_sim'), 'config', 'vehicle.yaml'))
    params = dataclasses.replace(   # the manoeuvre may leave the pool; keep integrating
        params, work_volume=dataclasses.replace(params.work_volume, enabled=False))
    fine = dataclasses.replace(params, substeps=FINE)
    periods = 1200                                   # 60 s
    got = _manoeuvre(params, 7, periods)
    ref = _manoeuvre(fine, 7, periods)
    assert params.substeps < FINE
    # the manoeuvre really moves and turns the vehicle (the bound is not trivial)
    assert np.ptp(ref[:, 0]) > 0.5 and np.ptp(ref[:, 1]) > 0.5 and np.ptp(ref[:, 2]) > 0.05
    err = np.linalg.norm(got - ref, axis=1).max()
    assert err <= TOLERANCE, f'{params.substeps} sub-steps: {err:.2e} m from the reference'


@pytest.mark.slow
def test_default_substeps_within_1e6_m_of_fine_reference_closed_loop_paper_n2():
    """The whole in-process paper_n2 run: the default sub-steps against a 50-sub-step reference.

    The run has tracking latency and noise, controllers, the fuzzy allocation.

    Run with the optional low-bandwidth gain set: Table I's efforts switch between their
    limits (doc/calibration.md), so its closed loop amplifies any 1e-9 m
    difference into a different switching sequence and says nothing about the integrator.
    """
    tuned = 'simulated_vehicle_gains'
    got = closed_loop.run(load_scenario('paper_n2', tuning=tuned))
    ref = closed_loop.run(load_scenario('paper_n2', [f'vehicle.substeps={FINE}'],
                                        tuning=tuned))
    assert got.scenario.algorithm_parameters('vehicle')['substeps'] < FINE
    assert len(got.log) == len(ref.log) and got.end_reason == ref.end_reason
    cols = [closed_loop.COL[c] for c in ('x', 'y', 'z')]
    err = np.linalg.norm(got.log[:, cols] - ref.log[:, cols], axis=1).max()
    assert err <= TOLERANCE, f'closed loop: {err:.2e} m from the reference'


def test_latency_interpolation_between_substeps_is_fourth_order():
    """A fast circle's cubic Hermite pose between sub-steps is within 1e-8 m.

    The circle (0.3 m/s on r = 0.3 m) is sampled every 25 ms and read at a latency between
    sub-steps (a straight line between samples would be 2e-5 m off).
    """
    speed, radius, dt = 0.3, 0.3, 0.025
    omega = speed / radius
    params = vehicle_section('tracking', latency=0.0123, sigma_xy=0.0, sigma_z=0.0,
                             sigma_psi=0.0, dropout_probability=0.0)
    trk = TrackingSystem(params, np.random.default_rng(0))

    def truth(t):
        psi = omega * t + math.pi / 2
        return (radius * math.cos(omega * t), radius * math.sin(omega * t), 0.3 + 0.01 * t,
                psi, speed, 0.0, 0.01, omega)

    worst = 0.0
    for k in range(400):
        trk.record(k * dt, truth(k * dt))
        if k * dt > 0.1:
            t = k * dt - 0.0123
            pose = trk.true_pose_at(t)
            worst = max(worst, math.dist(pose[:3], truth(t)[:3]), abs(pose[3] - truth(t)[3]))
    assert worst <= 1e-8
