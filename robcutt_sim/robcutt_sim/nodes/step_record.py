"""The vehicle's per-step record (``step_record``, robcutt_msgs/StepRecord): one per step.

The vehicle holds what a run's summary, progress and trajectory need: the true state,
the tracking sample and the fin command it applied at each step. With the guidance
setpoint and the allocation's combined demand of each pose (two subscriptions, kept by
stamp, a few steps deep) one compact record per step carries the whole row of the
in-process log (``robcutt_bringup.run.run_log.LOG_COLUMNS``), so the launcher takes one
message per step instead of every topic of the graph. The deadline figures
(:mod:`robcutt_sim.deadlines`) are counted here, where the fins are driven.

One message instance is reused for every record (rclpy copies it into the middleware
at ``publish``).
"""
from __future__ import annotations

import math

from geometry_msgs.msg import WrenchStamped
from robcutt_common import topics
from robcutt_common.conversions import ns_to_stamp, stamp_to_ns, yaw_through_quaternion
from robcutt_msgs.msg import FinCommand, GuidanceSetpoint, StepRecord
from robcutt_ros import qos
from robcutt_sim.deadlines import DeadlineCount

DEPTH = 16          # stamps of setpoints and demands kept (only the current one is asked)
NAN4 = (math.nan,) * 4


def _stamp(msg) -> int:
    return stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)


def _keep(table: dict, stamp: int, value) -> None:
    table.setdefault(stamp, value)
    while len(table) > DEPTH:
        del table[min(table)]


class StepRecorder:
    """Builds and publishes the vehicle's step records; counts the deadlines.

    ``on_setpoint`` is also called with every guidance setpoint (the vehicle's own
    ``stop_at_target`` needs them), so the topic has one subscription.
    """

    def __init__(self, node, on_setpoint=None):
        self.node, self._on_setpoint = node, on_setpoint
        self.publisher = node.create_publisher(StepRecord, topics.STEP_RECORD, qos.CONTROL)
        self.setpoints: dict = {}         # stamp [ns] -> (psi_d, z_d, u_d, error, progress,
        self.efforts: dict = {}           # distance, reached); stamp -> (tau_u, tau_r, tau_w)
        self.setpoint_sub = node.create_subscription(GuidanceSetpoint, topics.SETPOINT,
                                                     self._setpoint, qos.CONTROL)
        self.wrench_sub = node.create_subscription(WrenchStamped, topics.WRENCH, self._wrench,
                                                   qos.CONTROL)
        self.count = DeadlineCount()
        self._setpoint_row = NAN4 + (math.nan, math.nan)
        self._effort_row = (0.0, 0.0, 0.0)
        self.reached = False
        self._msg = StepRecord()
        self._msg.header.frame_id = topics.EARTH_FRAME

    def _setpoint(self, msg: GuidanceSetpoint) -> None:
        _keep(self.setpoints, _stamp(msg), (msg.heading, msg.depth, msg.surge_speed,
                                            msg.path_error, msg.progress,
                                            msg.distance_to_target, bool(msg.target_reached)))
        if self._on_setpoint is not None:
            self._on_setpoint(msg)

    def _wrench(self, msg: WrenchStamped) -> None:
        w = msg.wrench
        _keep(self.efforts, _stamp(msg), (w.force.x, w.torque.z, w.force.z))

    def inputs_for(self, stamp: int, mode: int) -> bool:
        """Return True once the setpoint and (tracking) the demand of ``stamp`` arrived.

        Lockstep waits for them too, so every record has its own.
        """
        return stamp in self.setpoints and (mode == FinCommand.MODE_SAFE
                                            or stamp in self.efforts)

    def matched(self) -> bool:
        """Both inputs are matched with every publisher the graph shows, and with one."""
        for sub in (self.setpoint_sub, self.wrench_sub):
            n = self.node.count_publishers(sub.topic_name)
            if n == 0 or sub.get_publisher_count() < n:
                return False
        return True

    def record(self, stamp: int, truth, measurement, fins, applied: int,
               pose_stamp: int | None, command_stamp: int | None, dropped: dict) -> None:
        """Count the step and publish its record, a robcutt_msgs/StepRecord."""
        late = self.count.step(pose_stamp, command_stamp, applied)
        sp = self.setpoints.get(stamp)
        if sp is not None:
            self._setpoint_row = sp
            self.reached = self.reached or sp[6]
        self._effort_row = self.efforts.get(stamp, self._effort_row)
        m = self._msg
        m.header.stamp.sec, m.header.stamp.nanosec = ns_to_stamp(stamp)
        m.step = self.count.steps - 1
        x, y, z, psi, u, v, w, r = truth
        m.truth = (x, y, z, yaw_through_quaternion(psi), u, v, w, r)
        if measurement is None:
            m.measured = NAN4 + NAN4
        else:
            s = measurement
            m.measured = (s.x, s.y, s.z, yaw_through_quaternion(s.psi), s.u, s.v, s.w, s.r)
        m.setpoint = self._setpoint_row[:4]
        m.effort = self._effort_row
        m.fins = fins.as_tuple()
        m.progress, m.distance_to_target = self._setpoint_row[4], self._setpoint_row[5]
        m.target_reached = self.reached
        m.applied, m.late = applied, late
        m.command_age = (math.nan if command_stamp is None else (stamp - command_stamp) * 1e-9)
        m.steps, m.late_steps = self.count.steps, self.count.late_steps
        m.stale_safe_steps = self.count.stale_safe_steps
        m.dropped_from = sorted(dropped)
        m.dropped_counts = [dropped[k] for k in m.dropped_from]
        self.publisher.publish(m)
