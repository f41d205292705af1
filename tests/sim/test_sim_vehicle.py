"""The assembled simulated vehicle: config, open-loop checks of the notes, determinism."""
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from robcutt_common.fin import FinSetpoint
from robcutt_common.param_files import node_parameters
from robcutt_common.spec import algorithm_parameters, flatten, is_required, to_mapping
from robcutt_sim.defaults import vehicle_defaults
from robcutt_sim.vehicle import SimulatedVehicle, VehicleParams
from scipy.optimize import brentq

DEG = math.pi / 180.0
A30, PHI40 = 30 * DEG, 40 * DEG       # the paper's amplitude; n = 1 wave, lambda = 0.6 m
CONFIG_PATH = Path(__file__).resolve().parents[2] / 'robcutt_sim' / 'config' / 'vehicle.yaml'
CONFIG = VehicleParams.from_file(CONFIG_PATH)
# Open water: the open-loop checks run for minutes, far beyond the 5 x 4 m pool.
CALM = dataclasses.replace(CONFIG, initial_pose=(0.0, 0.0, 0.5, 0.0),
                           disturbances=dataclasses.replace(CONFIG.disturbances,
                                                            enabled=False),
                           work_volume=dataclasses.replace(CONFIG.work_volume, enabled=False))


def _open_loop(fl, fr, seconds, defl=0.0, params=CALM):
    veh = SimulatedVehicle(params, seed=0)
    sp = FinSetpoint(fl, fr, A30, PHI40, defl)
    for _ in range(round(seconds / params.period)):
        veh.step(sp)
    return veh


def test_the_config_file_is_the_only_source_of_the_defaults():
    """Every value of vehicle.yaml is a required field (no code default repeats it).

    Only the period and the command timeout, which no file holds, have code defaults.
    """
    leaves = flatten(to_mapping(CONFIG))
    defaulted = [f.name for f in dataclasses.fields(VehicleParams) if not is_required(f)]
    assert defaulted == ['period', 'command_timeout']
    assert set(leaves) - set(defaulted) == set(flatten(algorithm_parameters(
        node_parameters(CONFIG_PATH))))
    for name in ('plant', 'fins', 'disturbances', 'tracking', 'faults', 'work_volume'):
        assert all(is_required(f) for f in dataclasses.fields(getattr(CONFIG, name))), name
    assert vehicle_defaults() == CONFIG
    with pytest.raises(ValueError, match='VehicleParams.plant: must be given'):
        VehicleParams()


def test_config_errors_name_the_problem(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('/**:\n  ros__parameters:\n    plant:\n      m11: -1.0\n')
    with pytest.raises(ValueError, match='m11'):
        VehicleParams.from_file(bad)
    bad.write_text('/**:\n  ros__parameters:\n    fins:\n      thrust_coef: 0.3\n')
    with pytest.raises(ValueError, match='unknown'):
        VehicleParams.from_file(bad)


@pytest.mark.parametrize('freq, notes_u', [(0.70, 0.066), (0.75, 0.074)], ids=['0.70Hz', '0.75Hz'])
def test_steady_surge_speed_matches_notes(freq, notes_u):
    veh = _open_loop(freq, freq, 120.0)
    u = veh.true_state[4]
    # equilibrium with slip: 2 K_T (F - u/lambda)^2 = d11 u
    u_eq = brentq(lambda x: 2 * 0.28 * (freq - x / 0.6) ** 2 - 3.0 * x, 0.0, freq * 0.6)
    assert u == pytest.approx(u_eq, rel=1e-4)
    assert u == pytest.approx(notes_u, rel=0.15)
    assert u == pytest.approx({0.70: 0.0653, 0.75: 0.0735}[freq], abs=5e-4)
    np.testing.assert_allclose(veh.true_state[[5, 6, 7]], 0.0, atol=1e-12)


def test_differential_frequency_turn_rate():
    """F_L = 1 Hz, F_R = 0.5 Hz.

    The notes say ~3 deg/s; eq. (1) gives 4.06 deg/s because the sway-yaw coupling (Munk moment
    (m22 - m11) u v, m24 u r) adds to N/d44 = 2.5 deg/s.
    """
    veh = _open_loop(1.0, 0.5, 120.0)
    r = veh.true_state[7] / DEG
    assert r > 0                                  # left fin stronger: toward +psi
    assert r == pytest.approx(4.06, abs=0.1)
    assert veh.true_state[4] == pytest.approx(0.072, abs=0.002)


def test_counter_running_fins_spin_in_place():
    veh = _open_loop(1.0, -1.0, 60.0)
    s = veh.true_state
    assert s[7] / DEG == pytest.approx(8.0, rel=0.15)
    assert s[7] / DEG == pytest.approx(7.88, abs=0.05)
    assert abs(s[4]) < 0.005 and abs(s[5]) < 0.005   # hardly any translation


def test_positive_deflection_dives():
    veh = _open_loop(0.7, 0.7, 20.0, defl=20 * DEG)
    assert veh.true_state[6] > 0.003                 # w > 0: z grows, deeper
    assert veh.true_state[2] > 0.5 + 0.02
    assert veh.last_tau[1] > 0
    up = _open_loop(0.7, 0.7, 20.0, defl=-20 * DEG)
    assert up.true_state[2] < 0.5 - 0.02


def test_step_bookkeeping():
    veh = SimulatedVehicle(CONFIG, seed=1)
    np.testing.assert_allclose(veh.true_state[:4], (0.498, 0.592, 0.348, 6.172))
    for _ in range(20):
        veh.step(FinSetpoint(2.0, 2.0, A30, PHI40, 0.6))
    assert veh.time == pytest.approx(1.0)
    assert veh.fin_state.freq_left == pytest.approx(2.0)      # 2 Hz/s for 1 s
    assert veh.fin_state.deflection == pytest.approx(30 * DEG)
    assert veh.last_tau.shape == (3,) and veh.last_disturbance.shape == (4,)
    assert np.any(veh.last_disturbance != 0)
    assert 0.0 <= veh.true_state[3] < 2 * math.pi
    veh.step(FinSetpoint(float('nan'), 0.0, A30, PHI40, 0.0))
    assert veh.nonfinite_commands == 1
    assert np.all(np.isfinite(veh.true_state))


def _trajectory(seed, steps=400):
    veh = SimulatedVehicle(CONFIG, seed=seed)
    states, meas = [], []
    for k in range(steps):
        sp = FinSetpoint(0.8 + 0.3 * math.sin(0.05 * k), 0.7, A30, PHI40, 0.1)
        veh.step(sp)
        states.append(veh.true_state)
        m = veh.measure()
        meas.append(None if m is None else dataclasses.astuple(m))
    return np.array(states), meas


def test_same_seed_same_run_different_seed_different_run():
    s1, m1 = _trajectory(42)
    s2, m2 = _trajectory(42)
    np.testing.assert_array_equal(s1, s2)
    assert m1 == m2
    s3, m3 = _trajectory(43)
    assert np.max(np.abs(s1[:, :2] - s3[:, :2])) > 1e-4
    assert m1 != m3


def test_current_moves_the_idle_vehicle():
    params = dataclasses.replace(
        CONFIG, disturbances=dataclasses.replace(
            CONFIG.disturbances, bias=(0.0,) * 4, gm_sigma=(0.0,) * 4,
            wave_amplitude0=(0.0,) * 4, wave_growth=(0.0,) * 4,
            current_speed=0.01, current_direction=math.pi / 2, current_direction_sigma=0.0))
    veh = SimulatedVehicle(params, seed=0, initial_pose=(1.0, 1.0, 0.5, 0.0))
    for _ in range(round(120 / params.period)):
        veh.step(FinSetpoint(0.0, 0.0, A30, PHI40, 0.0))
    np.testing.assert_allclose(veh.last_current, (0.0, 0.01), atol=1e-15)
    assert veh.true_state[1] - 1.0 == pytest.approx(0.01 * 120, rel=0.15)   # drifts with it
    assert veh.true_state[5] == pytest.approx(0.01, rel=1e-2)
