"""The fin-command slew limiter: steps become ramps at the fins' own rates."""
import math

import pytest

from robcutt_common.fin import FinSetpoint
from robcutt_control.allocation.rate_limit import FinRateLimiter, RateLimitParams

A, PHI = math.radians(30), math.radians(40)


def test_a_step_becomes_a_ramp_at_the_fin_rates():
    lim = FinRateLimiter(RateLimitParams(), FinSetpoint.safe(A, PHI))
    outs = [lim.limit(FinSetpoint(2.0, -1.0, A, PHI, 0.5)) for _ in range(30)]
    assert outs[0].freq_left == pytest.approx(0.1)          # 2 Hz/s * 0.05 s
    assert outs[0].freq_right == pytest.approx(-0.1)
    assert outs[0].deflection == pytest.approx(math.radians(3.0))   # 60 deg/s * 0.05 s
    assert outs[9].freq_right == pytest.approx(-1.0)         # reached after 10 steps
    assert outs[14].freq_left == pytest.approx(1.5)          # still ramping at 2 Hz/s
    assert outs[-1].freq_left == pytest.approx(2.0)
    assert outs[-1].deflection == pytest.approx(0.5)
    for a, b in zip(outs, outs[1:]):
        assert abs(b.freq_left - a.freq_left) <= 0.1 + 1e-12
        assert abs(b.deflection - a.deflection) <= math.radians(3.0) + 1e-12


def test_amplitude_and_phase_pass_through_and_small_changes_are_exact():
    lim = FinRateLimiter(RateLimitParams(), FinSetpoint(1.0, 1.0, A, PHI, 0.1))
    out = lim.limit(FinSetpoint(1.03, 0.95, math.radians(25), math.radians(50), 0.12))
    assert out == FinSetpoint(1.03, 0.95, math.radians(25), math.radians(50), 0.12)


def test_invalid_rates_are_rejected():
    with pytest.raises(ValueError, match='freq_rate_max'):
        RateLimitParams(freq_rate_max=0.0)
