"""The per-channel step objects (robcutt_control.channel, robcutt_control.allocation.step).

Freshness, bridging of lost samples, restart after stale input, rate limits, and no non-finite
value on the output.
"""
import math

import pytest
from robcutt_bringup import closed_loop
from robcutt_bringup.scenario import load_scenario
from robcutt_control.adrc.controllers import DepthADRC, HeadingADRC, SurgeADRC
from robcutt_control.allocation.allocator import FinAllocator
from robcutt_control.allocation.step import AllocationStep, INACTIVE, STALE, TRACKING, WATCHDOG
from robcutt_control.channel import ChannelController, ControllerStep, max_gap_periods, Outcome
from robcutt_control.pid.controllers import DepthPID, HeadingPID, SurgePID

ALL_PID = [f'{n}_controller.algorithm=pid' for n in ('surge', 'heading', 'depth')]


def _stack(overrides=()):
    sc = load_scenario('paper_n1', list(overrides))
    return sc, closed_loop.ControlStack.from_scenario(sc, closed_loop.make_helix(sc, None).helix)


# The parameters of the package's config files, as the scenario loads them (Table I).
_, STACK = _stack()
SURGE_P, HEADING_P, DEPTH_P = [step.controller.params
                               for step in (STACK.surge, STACK.heading, STACK.depth)]
PERIOD_NS = 50_000_000                  # 0.05 s
TIMEOUT = 0.25                          # stale timeout [s]: 5 periods
T0 = 1_000_000_000                      # first stamp [ns]


def _warmed(step_or_ctrl, reference=0.6, rise=0.01):
    """Run 20 periods of an approach.

    ``reference`` asked, the output rising ``rise`` per period (depth: 0.6 m and 1 cm).
    """
    for k in range(20):
        if isinstance(step_or_ctrl, ControllerStep):
            step_or_ctrl.update(T0 + k * PERIOD_NS, reference, rise * k, T0 + k * PERIOD_NS)
        else:
            step_or_ctrl.update(reference, rise * k)
    return step_or_ctrl


def test_every_control_law_is_a_channel_controller_and_the_stack_calls_the_steps():
    _, pid = _stack(ALL_PID)
    laws = [getattr(stack, name).controller for stack in (STACK, pid)
            for name in ('surge', 'heading', 'depth')]
    assert [type(law) for law in laws] == [SurgeADRC, HeadingADRC, DepthADRC,
                                           SurgePID, HeadingPID, DepthPID]
    for law in laws:
        assert isinstance(law, ChannelController)
    assert not isinstance(object(), ChannelController)
    sc, stack = _stack()
    for name in ('surge', 'heading', 'depth'):
        step = getattr(stack, name)
        assert isinstance(step, ControllerStep)
        assert step.stale_timeout == sc.node_settings(f'{name}_controller')['stale_timeout']
    assert isinstance(stack.allocation, AllocationStep)
    assert stack.allocation.stale_timeout == sc.node_settings('fin_allocation')['stale_timeout']


def test_heading_and_depth_share_a_base_but_neither_is_the_other():
    assert not issubclass(HeadingADRC, DepthADRC)
    assert HeadingADRC.__mro__[1] is DepthADRC.__mro__[1]
    assert HeadingADRC.__mro__[1].__name__ == 'SecondOrderADRC'
    # without a wrap, heading is the depth law on the same numbers (gains of heading)
    h, d = HeadingADRC(HEADING_P), DepthADRC(HEADING_P)
    for k in range(30):
        assert h.update(0.5, 0.02 * k) == pytest.approx(d.update(0.5, 0.02 * k), abs=1e-9)


def test_max_gap_is_the_stale_timeout_in_periods():
    assert max_gap_periods(0.25, 0.05) == 5
    assert max_gap_periods(0.01, 0.05) == 1
    assert max_gap_periods(0.27, 0.05) == 5
    with pytest.raises(ValueError, match='stale_timeout'):
        ControllerStep(DepthADRC(DEPTH_P), 0.0)


def test_an_input_older_than_the_timeout_gives_no_effort_and_leaves_the_law_alone():
    step = _warmed(ControllerStep(DepthADRC(DEPTH_P), TIMEOUT))
    before = step.controller.state
    stamp = T0 + 20 * PERIOD_NS
    late = step.update(stamp, 0.6, 0.2, stamp + 250_000_001)
    assert late is None
    assert (step.outcome, step.safe) == (Outcome.STALE, True)
    assert step.age == pytest.approx(0.250000001, abs=1e-12)
    assert step.controller.state == before
    assert step.last_stamp == T0 + 19 * PERIOD_NS
    # exactly the timeout is still fresh
    fresh = _warmed(ControllerStep(DepthADRC(DEPTH_P), TIMEOUT))
    effort = fresh.update(stamp, 0.6, 0.2, stamp + 250_000_000)
    assert effort == _warmed(DepthADRC(DEPTH_P)).update(0.6, 0.2)
    assert (fresh.outcome, fresh.safe) == (Outcome.EFFORT, False)


def test_fresh_input_after_stale_input_restarts_from_the_measurement():
    step = _warmed(ControllerStep(DepthADRC(DEPTH_P), TIMEOUT))
    stamp = T0 + 20 * PERIOD_NS
    assert step.update(stamp, 0.6, 0.2, stamp + 400_000_000) is None
    back = step.update(stamp + PERIOD_NS, 0.6, 0.21, stamp + PERIOD_NS)
    restarted = DepthADRC(DEPTH_P)        # a controller that starts at z = 0.21 m
    assert back == restarted.update(0.6, 0.21)
    assert step.controller.state == restarted.state
    assert step.controller.state.zeta1 == 0.21 and step.controller.state.zeta3 == 0.0
    assert (step.restarts, step.safe, step.outcome) == (1, False, Outcome.EFFORT)
    # had it gone on from its history, the effort would differ
    assert back != _warmed(DepthADRC(DEPTH_P)).update(0.6, 0.21)


def test_one_lost_sample_is_bridged_by_two_periods_of_the_law():
    def warmed(law):      # surge: 0.08 m/s asked, u rising 0.1 mm/s per period
        return _warmed(law, 0.08, 0.0001)

    step = warmed(ControllerStep(SurgeADRC(SURGE_P), TIMEOUT))
    stamp = T0 + 21 * PERIOD_NS                  # the sample of period 20 was lost
    bridged = step.update(stamp, 0.08, 0.0021, stamp)
    law = warmed(SurgeADRC(SURGE_P))
    assert bridged == law.update(0.08, 0.0021, periods=2)
    assert step.controller.state == law.state
    assert abs(bridged) < SURGE_P.effort_max     # not saturated: the law shows
    assert bridged != warmed(SurgeADRC(SURGE_P)).update(0.08, 0.0021, periods=1)
    assert step.restarts == 0 and step.last_stamp == stamp


def test_a_gap_of_the_timeout_is_bridged_and_a_longer_one_restarts():
    five = _warmed(ControllerStep(DepthADRC(DEPTH_P), TIMEOUT))
    stamp = T0 + 24 * PERIOD_NS                  # 5 periods after the last update
    assert five.update(stamp, 0.6, 0.2, stamp) == _warmed(DepthADRC(DEPTH_P)).update(
        0.6, 0.2, periods=5)
    six = _warmed(ControllerStep(DepthADRC(DEPTH_P), TIMEOUT))
    stamp = T0 + 25 * PERIOD_NS                  # 6 periods: the fins went safe meanwhile
    assert six.update(stamp, 0.6, 0.2, stamp) == DepthADRC(DEPTH_P).update(0.6, 0.2)
    assert six.restarts == 0                     # a restart by the gap, not by stale input


def test_an_asked_restart_takes_the_next_update():
    step = _warmed(ControllerStep(HeadingADRC(HEADING_P), TIMEOUT))
    step.restart()
    stamp = T0 + 20 * PERIOD_NS
    assert step.update(stamp, 1.0, 3.0, stamp) == HeadingADRC(HEADING_P).update(1.0, 3.0)
    assert step.restarts == 1 and not step.restart_pending


@pytest.mark.parametrize('reference, measurement', [(math.nan, 0.2), (0.6, math.inf),
                                                    (-math.inf, math.nan)])
def test_a_non_finite_input_never_reaches_the_law_or_the_output(reference, measurement):
    step = _warmed(ControllerStep(DepthADRC(DEPTH_P), TIMEOUT))
    before = step.controller.state
    stamp = T0 + 20 * PERIOD_NS
    assert step.update(stamp, reference, measurement, stamp) is None
    assert (step.outcome, step.dropped, step.safe) == (Outcome.DROPPED, 1, False)
    assert step.controller.state == before and step.last_stamp == T0 + 19 * PERIOD_NS
    # the next sample is two periods after the last update: bridged, not restarted
    nxt = step.update(stamp + PERIOD_NS, 0.6, 0.21, stamp + PERIOD_NS)
    assert nxt == _warmed(DepthADRC(DEPTH_P)).update(0.6, 0.21, periods=2)
    assert math.isfinite(nxt)


# --- the allocation channel -------------------------------------------------------------

P = STACK.allocation.params
DF = P.freq_rate_max * P.period            # [Hz] frequency step per period at the rate limit
DD = P.deflection_rate_max * P.period      # [rad] deflection step per period at the slew limit
# full surge, a third of the yaw and half the heave demand [N, N m, N]
DEMAND = (P.surge_force_max, P.yaw_moment_max / 3.0, P.heave_force_max / 2.0)


def _track(step, n, k0=0, efforts=DEMAND):
    return [step.update(T0 + (k0 + k) * PERIOD_NS, *efforts, T0 + (k0 + k) * PERIOD_NS)
            for k in range(n)]


def test_the_fins_ramp_from_rest_at_their_rates_to_the_allocation():
    target = FinAllocator(P).allocate(*DEMAND)
    assert target.freq_left > 5 * DF             # far more than one period's ramp
    step = AllocationStep(P, TIMEOUT)
    outs = _track(step, 60)
    assert all(o.reason == TRACKING and not o.safe for o in outs)
    assert outs[0].setpoint.freq_left == pytest.approx(DF, abs=1e-12)
    prev = P.neutral()
    for o in outs:
        s = o.setpoint
        assert abs(s.freq_left - prev.freq_left) <= DF + 1e-12
        assert abs(s.freq_right - prev.freq_right) <= DF + 1e-12
        assert abs(s.deflection - prev.deflection) <= DD + 1e-12
        prev = s
    assert outs[-1].setpoint == target           # reached within 60 periods (3 s)


def test_stale_efforts_give_the_safe_command_and_the_fins_ramp_back_from_it():
    step = AllocationStep(P, TIMEOUT)
    _track(step, 40)
    stamp = T0 + 40 * PERIOD_NS
    out = step.update(stamp, *DEMAND, stamp + 250_000_001)
    assert (out.safe, out.reason, out.setpoint, out.stamp_ns) == (True, STALE, P.neutral(),
                                                                  stamp)
    assert step.age == pytest.approx(0.250000001, abs=1e-12)
    back = step.update(stamp + PERIOD_NS, *DEMAND, stamp + PERIOD_NS)
    assert not back.safe and back.setpoint.freq_left == pytest.approx(DF, abs=1e-12)
    inactive = step.update(stamp + 2 * PERIOD_NS, *DEMAND, stamp + 2 * PERIOD_NS, active=False)
    assert (inactive.safe, inactive.reason, inactive.setpoint) == (True, INACTIVE, P.neutral())


def test_the_watchdog_sends_the_safe_command_once_after_the_timeout():
    step = AllocationStep(P, TIMEOUT)
    assert step.watchdog(T0) is None             # nothing sent yet: nothing to make safe
    last = _track(step, 10)[-1]
    assert step.watchdog(last.stamp_ns + 250_000_000) is None
    out = step.watchdog(last.stamp_ns + 250_000_001)
    assert (out.safe, out.reason, out.stamp_ns) == (True, WATCHDOG, last.stamp_ns + 250_000_001)
    assert step.watchdog(last.stamp_ns + 900_000_000) is None


@pytest.mark.parametrize('efforts', [(math.nan, 0.0, 0.0), (0.0, math.inf, 0.0),
                                     (0.0, 0.0, -math.inf)])
def test_non_finite_efforts_are_dropped_and_the_ramp_goes_on(efforts):
    step = AllocationStep(P, TIMEOUT)
    outs = _track(step, 5)
    stamp = T0 + 5 * PERIOD_NS
    assert step.update(stamp, *efforts, stamp) is None
    assert step.dropped == 1 and step.last == outs[-1]
    nxt = step.update(stamp + PERIOD_NS, *DEMAND, stamp + PERIOD_NS)
    # two periods after the last command: two periods of ramp
    assert nxt.setpoint.freq_left == pytest.approx(7 * DF, abs=1e-9)


def test_the_output_is_finite_for_any_number():
    step = AllocationStep(P, TIMEOUT)
    big = 1e308
    cases = [(big, big, big), (-big, -big, -big), (5e-324, -5e-324, 0.0), (big, -big, 0.0),
             (0.0, 0.0, 0.0), (-1.0, 0.3, -0.6)]
    for k, efforts in enumerate(cases * 5):
        out = step.update(T0 + k * PERIOD_NS, *efforts, T0 + k * PERIOD_NS)
        assert out.setpoint.is_finite(), efforts
        assert abs(out.setpoint.freq_left) <= P.freq_max
        assert abs(out.setpoint.deflection) <= P.deflection_max


def test_reset_forgets_the_command_and_ramps_from_rest():
    step = AllocationStep(P, TIMEOUT)
    _track(step, 40)
    step.reset()
    assert step.last is None
    again = _track(step, 1, k0=100)[0]
    assert again.setpoint.freq_left == pytest.approx(DF, abs=1e-12)
