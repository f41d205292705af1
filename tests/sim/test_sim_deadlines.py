"""Deadlines where the fins are driven (robcutt_sim.deadlines, the vehicle's step record).

A late step is a step made before the fin command of its pose arrived; a safe output
from stale input is a step whose fins got a safe command because an input was stale.
The record of each step carries both counts, the row of the run's log (the setpoint and
the demand of its pose, else the last ones) and the commands dropped from intruders.
"""
import math

import pytest

from robcutt_common.fin import FinSetpoint
from robcutt_sim import deadlines as d

MS = 1_000_000      # [ns]


def test_a_synthetic_late_command_is_counted_once():
    """Poses every 50 ms; the command of the second arrives after the vehicle stepped."""
    count = d.DeadlineCount()
    # step 0: pose 0 answered in time
    assert count.step(0, 0, d.APPLIED_COMMAND) is False
    # step 1: pose 50 ms; its command is late: the newest is still pose 0's
    assert count.step(50 * MS, 0, d.APPLIED_COMMAND) is True
    # step 2: pose 100 ms answered (the late one came in between, and is superseded)
    assert count.step(100 * MS, 100 * MS, d.APPLIED_COMMAND) is False
    # step 3: a dropped tracking sample asks for no answer: never late
    assert count.step(None, 100 * MS, d.APPLIED_COMMAND) is False
    # step 4: no command at all yet for a pose is late too
    assert count.step(200 * MS, None, d.WATCHDOG_NO_COMMAND) is True
    assert (count.steps, count.late_steps, count.stale_safe_steps) == (5, 2, 0)
    assert count.late_fraction() == pytest.approx(0.4)
    assert d.DeadlineCount().late_fraction() == 0.0


def test_safe_outputs_from_stale_input_are_the_watchdog_and_the_allocation():
    r = d.applied_reason
    assert r(True, False, False) == d.APPLIED_COMMAND
    assert r(True, False, True) == d.APPLIED_SAFE_COMMAND       # stale or missing efforts
    assert r(True, True, False) == d.WATCHDOG_STALE              # the command too old
    assert r(False, True, False) == d.WATCHDOG_NO_COMMAND        # start-up: not stale
    assert r(True, False, False, foreign=True) == d.FOREIGN_PUBLISHER
    assert r(True, True, True, foreign=True, outside=True) == d.OUTSIDE_WORK_VOLUME
    count = d.DeadlineCount()
    for applied in (d.APPLIED_COMMAND, d.APPLIED_SAFE_COMMAND, d.WATCHDOG_STALE,
                    d.WATCHDOG_NO_COMMAND, d.FOREIGN_PUBLISHER, d.OUTSIDE_WORK_VOLUME):
        count.step(None, None, applied)
    assert count.stale_safe_steps == 2
    summary = d.deadline_summary(400, 3, 2, 0.05)
    assert summary == {'steps': 400, 'late_steps': 3, 'late_fraction': 0.0075,
                       'stale_safe_outputs': 2, 'late_after_s': 0.05}
    assert d.deadline_summary(0, 0, 0, 0.05)['late_fraction'] == 0.0


class _Publisher:
    def __init__(self):
        self.sent = []

    def publish(self, msg):
        import copy
        self.sent.append(copy.deepcopy(msg))


class _Node:
    """What StepRecorder asks of its node."""

    def __init__(self):
        self.subscriptions = {}

    def create_publisher(self, msg_type, topic, qos):
        self.publisher = _Publisher()
        return self.publisher

    def create_subscription(self, msg_type, topic, callback, qos):
        self.subscriptions[topic] = callback
        return object()


def _setpoint(stamp, error, reached=False):
    from robcutt_msgs.msg import GuidanceSetpoint
    msg = GuidanceSetpoint()
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp, 10 ** 9)
    msg.heading, msg.depth, msg.surge_speed, msg.path_error = 1.0, 0.5, 0.2, error
    msg.progress, msg.distance_to_target, msg.target_reached = 0.25, 3.0, reached
    return msg


def _wrench(stamp, tau_u):
    from geometry_msgs.msg import WrenchStamped
    msg = WrenchStamped()
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp, 10 ** 9)
    msg.wrench.force.x, msg.wrench.torque.z, msg.wrench.force.z = tau_u, 0.1, 0.2
    return msg


def test_the_step_record_holds_the_last_inputs_and_carries_the_counts():
    from robcutt_common import topics
    from robcutt_msgs.msg import FinCommand, StepRecord
    from robcutt_sim.nodes.step_record import StepRecorder
    node, seen = _Node(), []
    rec = StepRecorder(node, seen.append)
    setpoint, wrench = node.subscriptions[topics.SETPOINT], node.subscriptions[topics.WRENCH]
    truth = (1.0, 2.0, 3.0, 0.5, 0.1, 0.0, 0.0, 0.01)
    fins = FinSetpoint(1.0, 0.9, 0.5, 0.7, 0.05)
    assert not rec.inputs_for(0, FinCommand.MODE_TRACKING)
    setpoint(_setpoint(0, 0.4))
    assert not rec.inputs_for(0, FinCommand.MODE_TRACKING)      # the demand too
    assert rec.inputs_for(0, FinCommand.MODE_SAFE)              # a safe command has none
    wrench(_wrench(0, 5.0))
    assert rec.inputs_for(0, FinCommand.MODE_TRACKING) and len(seen) == 1
    rec.record(0, truth, None, fins, d.APPLIED_COMMAND, 0, 0, {})
    # step 1: nothing new arrived (a late command): the last setpoint and demand held
    rec.record(50 * MS, truth, None, fins, d.WATCHDOG_STALE, 50 * MS, 0,
               {'/robcutt/intruder': 7})
    setpoint(_setpoint(100 * MS, 0.3, reached=True))
    rec.record(100 * MS, truth, None, fins, d.APPLIED_COMMAND, None, 0, {})
    first, late, last = node.publisher.sent
    assert first.step == 0 and not first.late and first.command_age == 0.0
    assert list(first.setpoint) == [1.0, 0.5, 0.2, 0.4]
    assert list(first.effort) == [5.0, 0.1, 0.2]
    assert math.isnan(first.measured[0]) and list(first.fins) == list(fins.as_tuple())
    assert first.truth[3] == pytest.approx(0.5, abs=1e-15)   # psi through the quaternion
    assert late.late and late.applied == StepRecord.WATCHDOG_STALE
    assert list(late.setpoint) == list(first.setpoint) and list(late.effort) == \
        list(first.effort)
    assert late.command_age == pytest.approx(0.05)
    assert list(late.dropped_from) == ['/robcutt/intruder'] and list(late.dropped_counts) == [7]
    assert (late.steps, late.late_steps, late.stale_safe_steps) == (2, 1, 1)
    assert last.target_reached and last.setpoint[3] == 0.3 and list(last.effort)[0] == 5.0
    assert (last.step, last.steps, last.late_steps) == (2, 3, 1)
    assert last.header.stamp.nanosec == 100 * MS
