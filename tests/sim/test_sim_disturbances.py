"""Gauss-Markov forces, reflected waves and the current (robcutt_sim.disturbances)."""
import dataclasses
import math

import numpy as np
import pytest

from robcutt_sim.defaults import vehicle_section
from robcutt_sim.disturbances import Disturbances, gauss_markov_step

DP = vehicle_section('disturbances')


def test_gauss_markov_stationary_sigma_and_correlation():
    rng = np.random.default_rng(3)
    sigma, tc, dt, chains = 0.02, 20.0, 0.05, 20000
    x = sigma * rng.standard_normal(chains)
    x0 = x.copy()
    lag_steps = 200                       # 10 s = T_c / 2
    for _ in range(lag_steps):
        x = gauss_markov_step(x, sigma, tc, dt, rng.standard_normal(chains))
    # std of a std estimate from n samples ~ sigma / sqrt(2 n) = 0.5 %: 3 % is > 5 sigma
    assert x.std() == pytest.approx(sigma, rel=0.03)
    rho = np.corrcoef(x0, x)[0, 1]
    assert rho == pytest.approx(math.exp(-lag_steps * dt / tc), abs=0.03)   # 0.607


def test_gauss_markov_step_is_exact_for_any_dt():
    """One step of 10 s has the same statistics as 200 steps of 0.05 s."""
    rng = np.random.default_rng(4)
    x0 = np.full(20000, 0.05)
    x = gauss_markov_step(x0, 0.02, 20.0, 10.0, rng.standard_normal(x0.size))
    a = math.exp(-0.5)
    assert x.mean() == pytest.approx(a * 0.05, abs=0.001)
    assert x.std() == pytest.approx(0.02 * math.sqrt(1 - a * a), rel=0.03)


def test_bias_and_noise_of_the_generator():
    quiet = dataclasses.replace(DP, wave_amplitude0=(0.0,) * 4, wave_growth=(0.0,) * 4)
    samples = np.array([Disturbances(quiet, np.random.default_rng(s)).step(0.0, 0.05)[0]
                        for s in range(3000)])
    np.testing.assert_allclose(samples.mean(axis=0), DP.bias, atol=0.002)
    np.testing.assert_allclose(samples.std(axis=0), DP.gm_sigma, rtol=0.06)


def test_one_run_keeps_its_correlation_time():
    quiet = dataclasses.replace(DP, bias=(0.0,) * 4, wave_amplitude0=(0.0,) * 4,
                                wave_growth=(0.0,) * 4, gm_corr_time=(10.0,) * 4)
    dist = Disturbances(quiet, np.random.default_rng(5))
    x = np.array([dist.step(k * 0.05, 0.05)[0][0] for k in range(80000)])   # 4000 s
    lag = 200                                                             # 10 s
    rho = np.corrcoef(x[:-lag], x[lag:])[0, 1]
    assert rho == pytest.approx(math.exp(-1.0), abs=0.1)
    assert x.std() == pytest.approx(0.02, rel=0.2)


def test_reflected_wave_amplitude_grows_and_is_capped():
    only_waves = dataclasses.replace(DP, bias=(0.0,) * 4, gm_sigma=(0.0,) * 4)
    dist = Disturbances(only_waves, np.random.default_rng(6))
    np.testing.assert_allclose(dist.wave_amplitude(0.0), DP.wave_amplitude0)
    np.testing.assert_allclose(dist.wave_amplitude(100.0),
                               np.array(DP.wave_amplitude0) + 100 * np.array(DP.wave_growth))
    np.testing.assert_allclose(dist.wave_amplitude(1e5), DP.wave_amplitude_max)
    dt, period = 0.05, DP.wave_period

    def peak(t0):
        return np.max(np.abs([dist.force(t0 + k * dt)[0] for k in range(int(period / dt))]))
    first_lap, second_lap = peak(60.0), peak(200.0)   # laps of a two-lap run
    assert first_lap == pytest.approx(0.005 + 60 * 5e-5, rel=0.02)
    assert second_lap == pytest.approx(0.005 + 200 * 5e-5, rel=0.02)
    assert second_lap > 1.5 * first_lap


def test_current_speed_direction_and_slow_variation():
    dist = Disturbances(DP, np.random.default_rng(7))
    currents = np.array([dist.step(k * 0.05, 0.05)[1] for k in range(2400)])   # 120 s
    np.testing.assert_allclose(np.hypot(*currents.T), DP.current_speed, rtol=1e-12)
    heading = np.unwrap(np.arctan2(currents[:, 1], currents[:, 0]))
    assert np.max(np.abs(np.diff(heading))) < 0.05          # slow: rad per 0.05 s step
    fixed = dataclasses.replace(DP, current_direction=1.0, current_direction_sigma=0.0)
    c = Disturbances(fixed, np.random.default_rng(8)).step(0.0, 0.05)[1]
    np.testing.assert_allclose(c, 0.005 * np.array([math.cos(1.0), math.sin(1.0)]))


def test_master_switch_and_scale():
    off = Disturbances(dataclasses.replace(DP, enabled=False), np.random.default_rng(9))
    tau, cur = off.step(0.0, 0.05)
    np.testing.assert_array_equal(tau, 0.0)
    np.testing.assert_array_equal(cur, 0.0)
    one = Disturbances(DP, np.random.default_rng(10)).step(3.0, 0.05)
    half = Disturbances(dataclasses.replace(DP, scale=0.5),
                        np.random.default_rng(10)).step(3.0, 0.05)
    np.testing.assert_allclose(half[0], 0.5 * one[0])
    np.testing.assert_allclose(half[1], 0.5 * one[1])


def test_invalid_parameters_raise():
    with pytest.raises(ValueError, match='gm_sigma'):
        vehicle_section('disturbances', gm_sigma=(0.1, -0.1, 0.0, 0.0))
    with pytest.raises(ValueError, match='bias'):
        vehicle_section('disturbances', bias=(0.1, 0.0))
