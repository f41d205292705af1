"""Choosing ADRC or PID per channel: make_controller, the in-process ControlStack, runs."""
import numpy as np
import pytest
from robcutt_bringup import closed_loop
from robcutt_bringup.scenario import load_scenario
from robcutt_control.adrc import DepthADRC, HeadingADRC, SurgeADRC
from robcutt_control.defaults import controller_defaults
from robcutt_control.pid import ControllerParams, DepthPID, HeadingPID, make_controller, SurgePID

HEADING = controller_defaults('heading')
ALL_PID = [f'{n}.algorithm=pid' for n in ('surge_controller', 'heading_controller',
                                          'depth_controller')]


def test_make_controller_picks_the_law_and_shares_the_limits():
    adrc = make_controller('heading', HEADING)
    assert type(adrc) is HeadingADRC
    assert adrc.params == HEADING.adrc_params()
    params = ControllerParams.combine(HEADING.adrc_params(),
                                      HEADING.pid, 'pid')
    pid = make_controller('heading', params)
    assert type(pid) is HeadingPID
    assert (pid.params.period, pid.params.effort_min, pid.params.effort_max) == (
        params.period, params.effort_min, params.effort_max)
    with pytest.raises(ValueError, match='channel'):
        make_controller('roll', params)


def _laws(stack) -> tuple:
    return tuple(type(step.controller) for step in (stack.surge, stack.heading, stack.depth))


def test_control_stack_follows_the_algorithm_parameter():
    sc = load_scenario('paper_n1')
    result = closed_loop.make_helix(sc, None)
    default = closed_loop.ControlStack.from_scenario(sc, result.helix)
    assert _laws(default) == (
        SurgeADRC, HeadingADRC, DepthADRC)
    pid = closed_loop.ControlStack.from_scenario(load_scenario('paper_n1', ALL_PID),
                                                 result.helix)
    assert _laws(pid) == (
        SurgePID, HeadingPID, DepthPID)
    # the PID gains are the tuning file's, the limits the channel's
    tuned = sc.parameters['heading_controller']
    assert pid.heading.controller.params.kp == tuned['pid']['kp']
    assert pid.heading.controller.params.effort_max == tuned['effort_max']
    mixed = closed_loop.ControlStack.from_scenario(
        load_scenario('paper_n1', ['heading_controller.algorithm=pid']), result.helix)
    assert _laws(mixed) == (
        SurgeADRC, HeadingPID, DepthADRC)


def test_default_is_adrc_and_the_pid_block_is_inert():
    sc = load_scenario('paper_n1', time_limit=40.0)
    now = closed_loop.run(sc, 3)
    assert type(closed_loop.ControlStack.from_scenario(sc, now.helix_result.helix).surge
                .controller).__name__ == 'SurgeADRC'
    # the PID block is inert while algorithm is adrc
    inert = closed_loop.run(load_scenario('paper_n1', ['heading_controller.pid.kp=99.0',
                                                       'depth_controller.algorithm=adrc'],
                                          time_limit=40.0), 3)
    assert len(now.log) == 801
    np.testing.assert_array_equal(now.log, inert.log)


@pytest.mark.slow
def test_pid_run_differs_from_adrc_and_reaches_the_target():
    # the PID gains and their effort limits are the optional tuned set's
    tuned = 'simulated_vehicle_gains'
    adrc = closed_loop.run(load_scenario('paper_n1', tuning=tuned), 1)
    pid = closed_loop.run(load_scenario('paper_n1', ALL_PID, tuning=tuned), 1)
    cols = [closed_loop.COL[c] for c in ('tau_u', 'tau_r', 'tau_w')]
    n = min(len(adrc.log), len(pid.log))
    assert not np.allclose(adrc.log[:n, cols], pid.log[:n, cols])
    # the same seed: the same initial state and first noisy pose
    np.testing.assert_array_equal(adrc.log[0, :closed_loop.COL['r_meas'] + 1],
                                  pid.log[0, :closed_loop.COL['r_meas'] + 1])
    m = pid.metrics
    assert m['reached'] and m['landed']
    assert m['max_error_after_landing_m'] <= 0.10        # the paper's N = 1 pool figure
    # PID efforts stay within the same saturation limits
    assert np.nanmax(np.abs(pid.column('tau_r'))) <= 0.35
    assert np.nanmax(np.abs(pid.column('tau_w'))) <= 0.3


def test_check_parameters_rejects_an_unknown_algorithm():
    with pytest.raises(ValueError, match='heading_controller.*algorithm'):
        closed_loop.check_parameters(load_scenario('paper_n1',
                                                   ['heading_controller.algorithm=lqr']))
