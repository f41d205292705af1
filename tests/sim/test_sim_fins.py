"""Fin thrust model and fin driver: limits, lag, sign conventions (robcutt_sim.fins)."""
import dataclasses
import math

import numpy as np
import pytest
from robcutt_common.fin import FinSetpoint
from robcutt_sim.defaults import vehicle_section
from robcutt_sim.fins import body_forces, fin_thrust, FinDriver

DEG = math.pi / 180.0
# The driver's mechanics on fixed, round actuator numbers (0.5 s lag, 2 Hz/s, 60 deg/s), not
# the calibrated defaults of config/vehicle.yaml.
FP = vehicle_section('fins', thrust_lag=0.5, freq_rate_max=2.0, deflection_rate_max=60 * DEG)
A30, PHI40 = 30 * DEG, 40 * DEG       # n = 9 * 40/360 = 1 wave, lambda = 0.6 m


def test_wave_geometry():
    assert FP.waves(PHI40) == pytest.approx(1.0)
    assert FP.wavelength(PHI40) == pytest.approx(0.6)
    assert FP.waves(30 * DEG) == pytest.approx(0.75)


def test_thrust_formula_and_vectorisation():
    # T = K_T F|F| s|s|, s = 1 - u/(F lambda)
    f, u = 0.7, 0.05
    s = 1 - u / (f * 0.6)
    assert fin_thrust(f, A30, PHI40, u, FP) == pytest.approx(0.28 * f * f * s * s)
    # amplitude scaling (A/A_ref)^2 (assumption)
    assert fin_thrust(f, 2 * A30, PHI40, u, FP) == pytest.approx(4 * 0.28 * f * f * s * s)
    freqs = np.array([-1.0, 0.0, 0.5, 1.0])
    out = fin_thrust(freqs, A30, PHI40, 0.0, FP)
    np.testing.assert_allclose(out, 0.28 * freqs * np.abs(freqs))
    # reverse wave with forward speed: s > 1, a larger backward thrust
    assert fin_thrust(-1.0, A30, PHI40, 0.06, FP) == pytest.approx(-0.28 * 1.1 ** 2)


def test_still_fin_gives_zero_not_nan():
    out = fin_thrust(np.zeros(3), A30, PHI40, np.array([0.0, 0.05, -0.05]), FP)
    np.testing.assert_array_equal(out, 0.0)
    # slip beyond the wave speed: the fin brakes (s < 0)
    assert fin_thrust(0.1, A30, PHI40, 0.1, FP) < 0.0


def test_body_force_signs():
    x, z, n = body_forces(0.2, 0.1, 10 * DEG, FP)
    assert x == pytest.approx(0.3 * math.cos(10 * DEG))
    assert z == pytest.approx(0.7 * 0.3 * math.sin(10 * DEG)) and z > 0   # +z = deeper
    assert n == pytest.approx(0.17 * 0.1) and n > 0                        # left stronger: +psi


def _run(driver, sp, steps, dt=0.05, u=0.0):
    out = [driver.step(sp, u, dt) for _ in range(steps)]
    return np.array(out)


def test_frequency_rate_limit_and_clip():
    d = FinDriver(FP)
    d.step(FinSetpoint(5.0, -5.0, A30, PHI40, 0.0), 0.0, 0.05)
    assert d.applied.freq_left == pytest.approx(0.1)    # 2 Hz/s * 0.05 s
    assert d.applied.freq_right == pytest.approx(-0.1)
    freqs = [0.1]
    for _ in range(60):
        d.step(FinSetpoint(5.0, -5.0, A30, PHI40, 0.0), 0.0, 0.05)
        freqs.append(d.applied.freq_left)
    assert max(np.diff(freqs)) <= 0.1 + 1e-12
    assert d.applied.freq_left == 2.5 and d.applied.freq_right == -2.5


def test_deflection_slew_and_clip():
    d = FinDriver(FP)
    d.step(FinSetpoint(0.0, 0.0, A30, PHI40, 1.0), 0.0, 0.05)
    assert d.applied.deflection == pytest.approx(3 * DEG)   # 60 deg/s * 0.05 s
    for _ in range(20):
        d.step(FinSetpoint(0.0, 0.0, A30, PHI40, 1.0), 0.0, 0.05)
    assert d.applied.deflection == pytest.approx(30 * DEG)
    d.step(FinSetpoint(0.0, 0.0, A30, PHI40, -1.0), 0.0, 0.05)
    assert d.applied.deflection == pytest.approx(27 * DEG)


@pytest.mark.parametrize('amp, phase, want_amp, want_phase', [
    (45 * DEG, 10 * DEG, 30 * DEG, 30 * DEG),
    (0.0, 90 * DEG, 30 * DEG, 60 * DEG),
    (30 * DEG, 45 * DEG, 30 * DEG, 45 * DEG),
], ids=['high-amp-low-phase', 'zero-amp-high-phase', 'inside'])
def test_amplitude_and_phase_clip(amp, phase, want_amp, want_phase):
    d = FinDriver(FP)
    d.step(FinSetpoint(0.5, 0.5, amp, phase, 0.0), 0.0, 0.05)
    assert d.applied.amplitude == pytest.approx(want_amp)
    assert d.applied.phase == pytest.approx(want_phase)


def test_amplitude_range_when_configured():
    p = dataclasses.replace(FP, amplitude_min=25 * DEG, amplitude_max=35 * DEG)
    d = FinDriver(p)
    d.step(FinSetpoint(0.5, 0.5, 33 * DEG, PHI40, 0.0), 0.0, 0.05)
    assert d.applied.amplitude == pytest.approx(33 * DEG)
    with pytest.raises(ValueError, match='amplitude_min'):
        dataclasses.replace(FP, amplitude_min=40 * DEG)


def test_nonfinite_command_becomes_safe_and_is_counted():
    d = FinDriver(FP)
    _run(d, FinSetpoint(1.0, 1.0, A30, PHI40, 0.3), 40)
    assert d.applied.freq_left == pytest.approx(1.0)
    bad = FinSetpoint(float('nan'), 1.0, A30, PHI40, float('inf'))
    out = d.step(bad, 0.0, 0.05)
    assert np.all(np.isfinite(out))
    assert d.nonfinite_count == 1
    assert d.applied.freq_left == pytest.approx(0.9)     # ramps to 0 within the rate limit
    assert d.applied.deflection == pytest.approx(0.3 - 3 * DEG)
    _run(d, bad, 40)
    assert d.nonfinite_count == 41
    assert (d.applied.freq_left, d.applied.freq_right, d.applied.deflection) == (0.0, 0.0, 0.0)
    d.reset()
    assert d.nonfinite_count == 0 and d.applied.freq_left == 0.0


def test_thrust_lag_time_constant():
    p = dataclasses.replace(FP, freq_rate_max=1e6)
    d = FinDriver(p)
    dt = 0.01
    x = _run(d, FinSetpoint(1.0, 1.0, A30, PHI40, 0.0), 300, dt=dt)[:, 0]
    final = 2 * 0.28
    assert x[-1] == pytest.approx(final, rel=1e-2)
    t = dt * np.arange(1, len(x) + 1)
    t63 = t[np.argmax(x >= (1 - math.exp(-1)) * final)]
    assert t63 == pytest.approx(0.5, abs=dt)
    # log-linear fit of the remaining error
    mask = t < 1.5
    tau = -1.0 / np.polyfit(t[mask], np.log(1 - x[mask] / final), 1)[0]
    assert tau == pytest.approx(0.5, rel=0.02)


def test_ripple_at_twice_the_frequency():
    p = dataclasses.replace(FP, freq_rate_max=1e6, thrust_lag=0.0, ripple_amplitude=0.2)
    d = FinDriver(p)
    dt = 0.005
    x = _run(d, FinSetpoint(1.0, 1.0, A30, PHI40, 0.0), 400, dt=dt)[:, 0]
    spectrum = np.abs(np.fft.rfft(x - x.mean()))
    freqs = np.fft.rfftfreq(len(x), dt)
    assert freqs[np.argmax(spectrum)] == pytest.approx(2.0, abs=0.1)
    assert x.max() == pytest.approx(0.56 * 1.2, rel=1e-3)
