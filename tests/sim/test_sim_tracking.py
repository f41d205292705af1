"""Simulated visual tracking: noise, latency, dropouts, velocities (robcutt_sim.tracking)."""
import dataclasses
import math

import numpy as np
import pytest

from robcutt_sim.defaults import vehicle_section
from robcutt_sim.tracking import TrackingSystem

# The tracking mechanics on fixed numbers (7 mm, 3 mm, 1.5 deg, 75 ms, 0.3 s velocity filter),
# not the calibrated defaults of config/vehicle.yaml.
TP = vehicle_section('tracking', sigma_xy=0.007, sigma_z=0.003, sigma_psi=math.radians(1.5),
                     latency=0.075, velocity_filter_time_constant=0.3)
H = 0.05                          # control period [s]
EXACT = dataclasses.replace(TP, sigma_xy=0.0, sigma_z=0.0, sigma_psi=0.0,
                            dropout_probability=0.0, velocity_filter_time_constant=0.0)


def _truth(t, u=0.07, psi0=0.4, r=0.0, w=0.01):
    """[x, y, z, psi, u, v, w, r] of a vehicle moving at u along heading psi0 + r t.

    With r = 0 it moves straight; otherwise only the heading is used.
    """
    psi = psi0 + r * t
    return np.array([1.0 + u * math.cos(psi0) * t, 2.0 + u * math.sin(psi0) * t,
                     0.3 + w * t, psi, u, 0.0, w, r])


def _run(params, n, seed=0, substeps=10, **truth):
    trk = TrackingSystem(params, np.random.default_rng(seed))
    trk.record(0.0, _truth(0.0, **truth))
    out = []
    for k in range(1, n + 1):
        for j in range(1, substeps + 1):
            t = (k - 1 + j / substeps) * H
            trk.record(t, _truth(t, **truth))
        out.append((k * H, trk.measure(k * H)))
    return trk, out


def test_noise_std_within_ten_percent():
    params = dataclasses.replace(TP, dropout_probability=0.0)
    _, out = _run(params, 10000, seed=1)
    err = np.array([[m.x, m.y, m.z, m.psi] - _truth(t - TP.latency)[:4] for t, m in out])
    err[:, 3] = (err[:, 3] + math.pi) % (2 * math.pi) - math.pi
    std = err.std(axis=0)
    np.testing.assert_allclose(std, [0.007, 0.007, 0.003, 1.5 * math.pi / 180], rtol=0.1)
    np.testing.assert_allclose(err.mean(axis=0), 0.0, atol=3e-4)


def test_latency_shows_the_delayed_state():
    _, out = _run(EXACT, 100)
    # before t = latency the oldest stored state (t = 0) is shown
    np.testing.assert_allclose(out[0][1].x, _truth(0.0)[0])
    for t, m in out[2:]:
        np.testing.assert_allclose([m.x, m.y, m.z, m.psi], _truth(t - 0.075)[:4], atol=1e-12)
        assert m.stamp == t and m.latency == 0.075
    # the delay is visible: at 0.07 m/s, 0.075 s is 5 mm behind the present position
    t, m = out[-1]
    assert math.hypot(m.x - _truth(t)[0], m.y - _truth(t)[1]) == pytest.approx(0.07 * 0.075)


def test_latency_interpolates_between_substeps():
    trk = TrackingSystem(dataclasses.replace(EXACT, latency=0.0123),
                         np.random.default_rng(0))
    for k in range(11):
        trk.record(k * 0.005, _truth(k * 0.005))
    m = trk.measure(0.05)
    assert m.x == pytest.approx(_truth(0.05 - 0.0123)[0], abs=1e-12)


def test_dropout_rate():
    trk, out = _run(TP, 20000, seed=2, substeps=1)
    lost = sum(m is None for _, m in out)
    # binomial(20000, 0.01): mean 200, std 14
    assert 150 <= lost <= 250
    assert trk.dropouts == lost and trk.samples == 20000


def test_dropout_bursts_when_enabled():
    params = dataclasses.replace(TP, dropout_probability=0.0, burst_probability=0.01,
                                 burst_duration=0.5)
    _, out = _run(params, 4000, seed=3, substeps=1)
    lost = np.array([m is None for _, m in out])
    runs = np.diff(np.flatnonzero(np.diff(np.r_[0, lost.astype(int), 0])))[::2]
    assert len(runs) > 10 and np.all(runs >= 9)            # 0.5 s = 10 samples


def test_velocity_from_differences_is_noisy_like_the_paper():
    params = dataclasses.replace(TP, dropout_probability=0.0, velocity_filter_time_constant=0.0)
    _, out = _run(params, 10000, seed=4)
    ms = [m for _, m in out if m.velocity_valid]
    u = np.array([m.u for m in ms])
    w = np.array([m.w for m in ms])
    r = np.array([m.r for m in ms])
    assert u.std() == pytest.approx(math.sqrt(2) * 0.007 / H, rel=0.1)     # 0.198 m/s
    assert w.std() == pytest.approx(math.sqrt(2) * 0.003 / H, rel=0.1)
    assert r.std() == pytest.approx(math.sqrt(2) * 1.5 * math.pi / 180 / H, rel=0.1)
    assert u.mean() == pytest.approx(0.07, abs=0.01)
    assert w.mean() == pytest.approx(0.01, abs=0.003)
    assert not out[0][1].velocity_valid


def test_low_pass_reduces_velocity_noise_as_predicted():
    params = dataclasses.replace(TP, dropout_probability=0.0)   # tau = 0.3 s
    _, out = _run(params, 20000, seed=5)
    u = np.array([m.u for _, m in out[100:]])
    alpha = 1 - math.exp(-H / 0.3)
    # first-order filter on the difference of white noise: std = alpha (s/h) sqrt(2/(2-alpha))
    assert u.std() == pytest.approx(alpha * 0.007 / H * math.sqrt(2 / (2 - alpha)), rel=0.1)
    assert u.mean() == pytest.approx(0.07, abs=0.005)


def test_differentiation_uses_the_real_gap_after_dropouts():
    params = dataclasses.replace(EXACT, dropout_probability=0.5)
    _, out = _run(params, 400, seed=6)
    ms = [m for t, m in out if m is not None and t > 0.2]   # past the start-up clamp
    assert len(ms) < 300
    for m in ms[1:]:
        if m.velocity_valid:
            assert m.u == pytest.approx(0.07, abs=1e-9)
            assert m.v == pytest.approx(0.0, abs=1e-9)


def test_heading_rate_across_the_wrap():
    _, out = _run(EXACT, 400, psi0=6.0, r=0.3, u=0.0)
    ms = [m for _, m in out[2:]]                           # past the start-up clamp
    assert all(0.0 <= m.psi < 2 * math.pi for m in ms)
    assert any(m.psi < 0.5 for m in ms) and any(m.psi > 6.0 for m in ms)
    np.testing.assert_allclose([m.r for m in ms[1:]], 0.3, atol=1e-9)


def test_same_time_gives_same_sample_and_order_is_enforced():
    trk, out = _run(TP, 10, seed=7)
    assert trk.measure(10 * H) is out[-1][1]
    with pytest.raises(ValueError, match='before'):
        trk.measure(0.1)
    with pytest.raises(ValueError, match='history_length'):
        vehicle_section('tracking', latency=3.0)
