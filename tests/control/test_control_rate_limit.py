"""The fin command's rate limits (robcutt_control.allocation.rate_limit)."""
import dataclasses
import math

import pytest

from robcutt_common.fin import FinSetpoint
from robcutt_control.allocation.rate_limit import FinRateLimiter
from robcutt_control.defaults import allocation_defaults

# the rates these tests were written on (the package's are the fin driver's: 2.5, 120)
P = allocation_defaults(freq_rate_max=2.0, deflection_rate_max=math.radians(60.0))
A, PHI = P.amplitude_nominal, P.phase_nominal
SAFE = P.neutral()
PERIOD_NS = 50_000_000
DF = 2.0 * 0.05                    # 2 Hz/s over one 0.05 s period [Hz]
DD = math.radians(60.0) * 0.05     # 60 deg/s over one period [rad] = 3 deg


def _run(limiter, targets, start_k=1):
    return [limiter.limit(t, (start_k + i) * PERIOD_NS) for i, t in enumerate(targets)]


def test_from_rest_a_step_becomes_a_ramp_at_the_fin_rates():
    lim = FinRateLimiter(P)
    demand = FinSetpoint(2.0, -1.0, math.radians(25), math.radians(50), 0.5)
    outs = _run(lim, [demand] * 30)
    assert outs[0] == FinSetpoint(DF, -DF, math.radians(25), math.radians(50), DD)
    assert outs[9].freq_right == pytest.approx(-1.0)        # 1 Hz at 2 Hz/s: 10 periods
    assert outs[14].freq_left == pytest.approx(1.5)         # still ramping
    assert outs[-1] == demand
    _assert_within_the_rates([SAFE] + outs)


def test_a_demand_within_reach_passes_and_a_chattering_one_is_limited():
    lim = FinRateLimiter(P)
    _run(lim, [FinSetpoint(1.0, 1.0, A, PHI, 0.2)] * 40)
    near = FinSetpoint(1.03, 0.95, math.radians(25), math.radians(50), 0.21)
    assert lim.limit(near, 41 * PERIOD_NS) == near
    chatter = [FinSetpoint(1.0 + (-1) ** k, 1.0 - (-1) ** k, A, PHI, 0.2 * (-1) ** k)
               for k in range(20)]
    outs = _run(lim, chatter, start_k=42)
    _assert_within_the_rates([near] + outs)
    assert max(abs(o.freq_left - 1.0) for o in outs) <= DF + 0.03 + 1e-12


def test_after_the_safe_command_the_fins_ramp_back_however_long_the_pause():
    lim = FinRateLimiter(P)
    _run(lim, [FinSetpoint(1.0, 1.0, A, PHI, 0.2)] * 40)
    lim.hold(SAFE, 41 * PERIOD_NS)                          # the safe command was sent
    resumed = FinSetpoint(1.2, 0.8, A, PHI, -0.1)
    outs = _run(lim, [resumed] * 20, start_k=41 + 40)       # 2 s later
    assert outs[0] == FinSetpoint(DF, DF, A, PHI, -DD)      # one period, not 2 s, of ramp
    assert outs[3].deflection == pytest.approx(-0.1)        # 0.1 rad at 3 deg a period
    assert outs[7].freq_right == pytest.approx(0.8)
    assert outs[11] == resumed
    _assert_within_the_rates([SAFE] + outs)


def test_the_step_follows_the_stamps_and_a_repeated_or_older_stamp_holds():
    lim = FinRateLimiter(P)
    demand = FinSetpoint(2.0, 2.0, A, PHI, 0.0)
    first = lim.limit(demand, PERIOD_NS)
    half = lim.limit(demand, PERIOD_NS + PERIOD_NS // 2)
    assert half.freq_left - first.freq_left == pytest.approx(DF / 2)
    assert lim.limit(demand, PERIOD_NS + PERIOD_NS // 2) == half       # same stamp: hold
    assert lim.limit(demand, PERIOD_NS) == half                        # older stamp: hold
    after_gap = lim.limit(demand, 4 * PERIOD_NS)       # a lost sample: 2.5 periods later
    assert after_gap.freq_left - half.freq_left == pytest.approx(2.5 * DF)


def _assert_within_the_rates(outs):
    for a, b in zip(outs, outs[1:]):
        assert abs(b.freq_left - a.freq_left) <= DF + 1e-12
        assert abs(b.freq_right - a.freq_right) <= DF + 1e-12
        assert abs(b.deflection - a.deflection) <= DD + 1e-12


def test_new_rates_take_effect_on_the_running_ramp():
    lim = FinRateLimiter(P)
    demand = FinSetpoint(2.0, 2.0, A, PHI, 0.0)
    lim.limit(demand, PERIOD_NS)
    lim.params = dataclasses.replace(P, freq_rate_max=4.0)
    assert lim.limit(demand, 2 * PERIOD_NS).freq_left == pytest.approx(DF + 0.2)


@pytest.mark.parametrize('field', ['freq_rate_max', 'deflection_rate_max', 'period'])
def test_a_rate_or_period_that_is_not_positive_is_rejected(field):
    with pytest.raises(ValueError, match=field):
        dataclasses.replace(P, **{field: 0.0})
