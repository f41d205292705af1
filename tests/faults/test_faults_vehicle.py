"""Fault injection and the work volume of the simulated vehicle, without ROS (issue 5)."""
import dataclasses
import math

import numpy as np
import pytest
from robcutt_common.fin import FinSetpoint
from robcutt_sim.defaults import vehicle_defaults, vehicle_section
from robcutt_sim.faults import any_active, FaultInjector
from robcutt_sim.vehicle import SimulatedVehicle, VehicleParams
from robcutt_sim.work_volume import violation

DEG = math.pi / 180.0
CRUISE = FinSetpoint(0.7, 0.65, 30 * DEG, 40 * DEG, 0.05)   # a slow left turn, slight dive


def _params(**faults) -> VehicleParams:
    return dataclasses.replace(vehicle_defaults(), faults=vehicle_section('faults', **faults))


def _run(params, seed=5, steps=400):
    """Return (true states, measurements as tuples or None) of an open-loop cruise."""
    veh = SimulatedVehicle(params, seed)
    states, meas = [], []
    for _ in range(steps):
        m = veh.measure()
        meas.append(None if m is None else dataclasses.astuple(m))
        states.append(veh.true_state)
        veh.step(CRUISE)
    return np.array(states), meas, veh


def test_every_fault_is_off_by_default_and_the_config_file_agrees():
    assert not any_active(vehicle_defaults().faults)
    assert vehicle_defaults().work_volume == vehicle_section('work_volume')
    assert SimulatedVehicle(vehicle_defaults(), 1).fault_injector is None


@pytest.mark.parametrize('change, match', [
    ({'dropout_fraction': 1.5}, 'dropout_fraction'),
    ({'extra_latency': -0.1}, 'extra_latency'),
    ({'freeze_output': 'frozen'}, 'freeze_output'),
    ({'current_step': (0.1,)}, 'current_step'),
], ids=['fraction>1', 'negative-latency', 'bad-mode', 'current-not-2d'])
def test_invalid_fault_parameters_are_rejected(change, match):
    with pytest.raises(ValueError, match=match):
        vehicle_section('faults', **change)


def test_extra_latency_must_fit_the_history():
    with pytest.raises(ValueError, match='history_length'):
        _params(extra_latency=2.0)


def test_work_volume_parameters_are_checked():
    with pytest.raises(ValueError, match='min x'):
        vehicle_section('work_volume', min=(5.0, 0.0, 0.0))
    with pytest.raises(ValueError, match='margin'):
        vehicle_section('work_volume', margin=-0.1)


def test_an_injector_that_injects_nothing_leaves_the_run_bit_identical():
    """A freeze after the end of the run switches the injector on but changes nothing.

    Its own stream is drawn, but the disturbance and tracking streams are not perturbed.
    """
    s0, m0, v0 = _run(vehicle_defaults())
    s1, m1, v1 = _run(_params(freeze_start=1000.0, freeze_duration=1.0))
    assert v0.fault_injector is None and v1.fault_injector is not None
    np.testing.assert_array_equal(s0, s1)
    assert m0 == m1


@pytest.mark.slow
def test_dropouts_drop_the_fraction_and_leave_the_rest_untouched():
    s0, m0, _ = _run(vehicle_defaults(), steps=2000)
    s1, m1, veh = _run(_params(dropout_fraction=0.1), steps=2000)
    np.testing.assert_array_equal(s0, s1)             # open loop: the truth is the same
    lost = np.array([m is None for m in m1])
    assert 0.08 < lost.mean() < 0.13                  # 10 % + the tracker's own ~1 %
    assert veh.fault_injector.dropped == pytest.approx(0.1 * 2000, rel=0.2)
    # A delivered pose is the same sample as without faults (velocities may differ: a
    # dropout widens the differencing gap).
    for a, b in zip(m0, m1):
        if a is not None and b is not None:
            assert a[:5] == b[:5]


def test_same_seed_same_faults_other_seed_other_faults():
    p = _params(dropout_fraction=0.2, noise_burst_probability=0.05)
    _, a, _ = _run(p, seed=3)
    _, b, _ = _run(p, seed=3)
    _, c, _ = _run(p, seed=4)
    assert a == b and a != c


def test_extra_latency_delivers_an_older_pose():
    quiet = dataclasses.replace(vehicle_defaults().tracking, sigma_xy=0.0, sigma_z=0.0,
                                sigma_psi=0.0, dropout_probability=0.0)
    base = dataclasses.replace(vehicle_defaults(), tracking=quiet)
    slow = dataclasses.replace(base, faults=vehicle_section('faults', extra_latency=0.2))
    veh_a, veh_b = SimulatedVehicle(base, 2), SimulatedVehicle(slow, 2)
    history = []
    for _ in range(200):
        history.append(veh_a.true_state)
        veh_a.step(CRUISE)
        veh_b.step(CRUISE)
    m = veh_b.measure()
    latency = base.tracking.latency + 0.2
    assert m.stamp == pytest.approx(10.0) and m.latency == pytest.approx(latency)
    # the pose of t = 10 s minus the total latency, interpolated in the true history
    # (period 0.05 s; the default latencies put it on a sample or between two)
    x_then = np.interp(10.0 - latency, 0.05 * np.arange(len(history)),
                       [state[0] for state in history])
    assert m.x == pytest.approx(x_then, abs=1e-6)
    assert veh_a.measure().x != pytest.approx(m.x, abs=1e-4)


@pytest.mark.slow
def test_noise_bursts_add_the_extra_sigma_only_during_bursts():
    s0, m0, _ = _run(vehicle_defaults(), steps=3000)
    _, m1, veh = _run(_params(noise_burst_probability=0.01, noise_burst_duration=1.0,
                              noise_burst_sigma_xy=0.05), steps=3000)
    diff = np.array([b[1] - a[1] for a, b in zip(m0, m1) if a is not None and b is not None])
    noisy = diff[diff != 0.0]
    # ~1 burst per 100 samples of 20 samples each: about 1/6 of the samples are noisy
    assert 0.08 < noisy.size / diff.size < 0.3
    assert np.std(noisy) == pytest.approx(0.05, rel=0.15)
    # the injector also counts burst samples the tracker itself dropped (~1 %)
    assert noisy.size <= veh.fault_injector.burst_samples <= 1.05 * noisy.size


@pytest.mark.parametrize('mode', ['hold', 'silent'])
def test_a_frozen_tracker_holds_its_last_sample_or_goes_silent(mode):
    veh = SimulatedVehicle(_params(freeze_start=1.0, freeze_duration=0.5, freeze_output=mode,
                                   ), 11)
    got = []
    for _ in range(40):
        got.append((veh.time, veh.measure()))
        veh.step(CRUISE)
    before = [m for t, m in got if t < 1.0 - 1e-9 and m is not None][-1]
    during = [m for t, m in got if 1.0 - 1e-9 < t < 1.5 - 1e-9]
    after = [m for t, m in got if t > 1.5 - 1e-9]
    assert len(during) == 10
    if mode == 'hold':
        assert all(m is before for m in during)      # same pose, same old stamp
        assert before.stamp < 1.0
    else:
        assert all(m is None for m in during)
    fresh = [m for m in after if m is not None]
    assert fresh and fresh[0].stamp == pytest.approx(1.5, abs=0.06)
    assert all(m.x != before.x for m in fresh)
    assert veh.fault_injector.frozen == 10


def test_current_step_adds_to_the_earth_frame_current():
    p = _params(current_step_time=2.0, current_step=(0.0, -0.05))
    veh, ref = SimulatedVehicle(p, 4), SimulatedVehicle(vehicle_defaults(), 4)
    for k in range(80):
        veh.step(CRUISE)
        ref.step(CRUISE)
        if k == 38:    # the period starting at t = 1.95 s: no step yet
            np.testing.assert_array_equal(veh.last_current, ref.last_current)
    np.testing.assert_allclose(veh.last_current - ref.last_current, (0.0, -0.05), atol=1e-15)
    # pushed toward -y: 0.05 (T - tau (1 - exp(-T/tau))) = 0.020 m after T = 2 s with the
    # sway time constant tau = m22/d22 = 4.2 s
    assert ref.true_state[1] - veh.true_state[1] == pytest.approx(0.020, abs=0.003)


def test_violation_names_the_axis_and_the_bound():
    wv = vehicle_section('work_volume')
    assert violation(wv, (2.5, 2.0, 0.5)) is None
    assert violation(wv, (5.09, -0.09, 1.19)) is None          # within the margin
    assert violation(wv, (5.2, 2.0, 0.5)) == 'x = 5.200 m > max 5.000 m + margin 0.100 m'
    assert violation(wv, (2.0, 2.0, -0.15)) == 'z = -0.150 m < min 0.000 m - margin 0.100 m'
    assert violation(dataclasses.replace(wv, enabled=False), (9.0, 9.0, 9.0)) is None


def test_leaving_the_work_volume_forces_the_safe_command():
    p = _params(current_step=(0.0, -0.3))           # a 0.3 m/s current toward the wall y = 0
    veh = SimulatedVehicle(p, 1)
    steps = 0
    while veh.outside_work_volume is None:
        veh.step(CRUISE)
        steps += 1
        assert steps < 200
    assert veh.outside_work_volume.startswith('left the work volume: y = ')
    assert '< min 0.000 m - margin 0.100 m' in veh.outside_work_volume
    assert veh.true_state[1] < -0.1
    for _ in range(40):                             # 2 s: the fins ramp down at 2 Hz/s
        veh.step(CRUISE)
    fins = veh.fin_state
    assert (fins.freq_left, fins.freq_right, fins.deflection) == (0.0, 0.0, 0.0)
    assert veh.safe_setpoint == FinSetpoint.safe(p.fins.amplitude_min, p.fins.phase_initial)


def test_a_start_outside_the_work_volume_is_rejected():
    with pytest.raises(ValueError, match='outside the work volume: x = 6.000 m'):
        SimulatedVehicle(vehicle_defaults(), 1, initial_pose=(6.0, 1.0, 0.5, 0.0))


def test_the_injector_draws_a_fixed_count_per_sample():
    """The fault stream does not depend on the outcomes: two settings, same draws."""
    a = FaultInjector(vehicle_section('faults', dropout_fraction=0.5), np.random.default_rng(1))
    b = FaultInjector(vehicle_section('faults', noise_burst_probability=0.5),
                      np.random.default_rng(1))
    for k in range(50):
        a.sample(k * 0.05)
        b.sample(k * 0.05)
    assert a._rng.uniform() == b._rng.uniform()
