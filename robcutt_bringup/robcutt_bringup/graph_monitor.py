"""The launcher's view of a running graph: everything needed for progress and summary.

Subscribes (in the run's namespace) to the ground truth, the tracking pose and
odometry, the helical path, the guidance setpoints, the combined effort and the fin
commands, keyed by stamp. ``log()`` turns them into the same per-step table as the
in-process simulation (``closed_loop.LOG_COLUMNS``), so the same metric code and the
same CSV writer serve both.
"""
from __future__ import annotations

import math

import numpy as np
from geometry_msgs.msg import PoseStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node

from robcutt_bringup.closed_loop import COL, LOG_COLUMNS
from robcutt_common import qos, topics
from robcutt_common.conversions import quaternion_to_yaw, stamp_to_ns
from robcutt_common.fin import FinSetpoint
from robcutt_guidance.nodes.helix_msg import helix_from_msg
from robcutt_msgs.msg import FinCommand, GuidanceSetpoint, HelicalPath
from robcutt_sim.watchdog import select_command


def _stamp(msg) -> int:
    return stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)


def _odom_row(msg: Odometry) -> tuple:
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
    return (p.x, p.y, p.z, quaternion_to_yaw(q.x, q.y, q.z, q.w), lin.x, lin.y, lin.z, ang.z)


class GraphMonitor(Node):
    def __init__(self):
        super().__init__('bringup_monitor')
        self.truth: dict = {}
        self.measured: dict = {}
        self.setpoints: dict = {}
        self.efforts: dict = {}
        self.commands: dict = {}
        self.helix_msg: HelicalPath | None = None
        self.reached_stamp: int | None = None
        self.latest_setpoint: GuidanceSetpoint | None = None
        self.create_subscription(Odometry, topics.GROUND_TRUTH,
                                 lambda m: self.truth.setdefault(_stamp(m), _odom_row(m)),
                                 qos.CONTROL)
        self.create_subscription(Odometry, topics.ODOMETRY,
                                 lambda m: self.measured.setdefault(_stamp(m), _odom_row(m)),
                                 qos.CONTROL)
        self.create_subscription(GuidanceSetpoint, topics.SETPOINT, self._on_setpoint,
                                 qos.CONTROL)
        self.create_subscription(WrenchStamped, topics.WRENCH, self._on_wrench, qos.CONTROL)
        self.create_subscription(FinCommand, topics.FIN_COMMAND, self._on_command, qos.CONTROL)
        self.create_subscription(HelicalPath, topics.HELICAL_PATH, self._on_helix, qos.LATCHED)
        # Subscribed so that the vehicle's wait for this monitor covers all its outputs.
        self.create_subscription(PoseStamped, topics.POSE, lambda m: None, qos.CONTROL)
        self.create_subscription(WrenchStamped, topics.APPLIED_WRENCH, lambda m: None,
                                 qos.CONTROL)

    def _on_helix(self, msg: HelicalPath) -> None:
        self.helix_msg = msg

    def _on_setpoint(self, msg: GuidanceSetpoint) -> None:
        stamp = _stamp(msg)
        self.setpoints.setdefault(stamp, (msg.heading, msg.depth, msg.surge_speed,
                                          msg.path_error))
        self.latest_setpoint = msg
        if msg.target_reached and self.reached_stamp is None:
            self.reached_stamp = stamp

    def _on_wrench(self, msg: WrenchStamped) -> None:
        w = msg.wrench
        self.efforts.setdefault(_stamp(msg), (w.force.x, w.torque.z, w.force.z))

    def _on_command(self, msg: FinCommand) -> None:
        self.commands.setdefault(_stamp(msg), (
            FinSetpoint(msg.freq_left, msg.freq_right, msg.amplitude, msg.phase,
                        msg.deflection), msg.mode))

    @property
    def helix(self):
        return None if self.helix_msg is None else helix_from_msg(self.helix_msg)

    def sim_time(self) -> float:
        """Seconds of ground truth received so far."""
        if len(self.truth) < 2:
            return 0.0
        return (max(self.truth) - min(self.truth)) * 1e-9

    def log(self, command_timeout: float, safe: FinSetpoint, until_stamp: int | None = None):
        """The per-step table (``closed_loop.LOG_COLUMNS``) up to ``until_stamp``."""
        stamps = sorted(s for s in self.truth if until_stamp is None or s <= until_stamp)
        table = np.full((len(stamps), len(LOG_COLUMNS)), np.nan)
        if not stamps:
            return table
        t0 = stamps[0]
        efforts = (0.0, 0.0, 0.0)
        command, command_stamp = None, None
        setpoint = None
        for row, stamp in zip(table, stamps):
            row[COL['t']] = (stamp - t0) * 1e-9
            row[COL['x']:COL['r'] + 1] = self.truth[stamp]
            if stamp in self.measured:
                row[COL['x_meas']:COL['r_meas'] + 1] = self.measured[stamp]
            setpoint = self.setpoints.get(stamp, setpoint)
            if setpoint is not None:
                row[COL['psi_d']:COL['guidance_error'] + 1] = setpoint
            efforts = self.efforts.get(stamp, efforts)
            row[COL['tau_u']:COL['tau_w'] + 1] = efforts
            if stamp in self.commands:
                command, command_stamp = self.commands[stamp][0], (stamp - t0) * 1e-9
            applied, _ = select_command(command, command_stamp, row[COL['t']],
                                        command_timeout, safe)
            row[COL['fin_left_hz']:COL['deflection'] + 1] = applied.as_tuple()
        return table

    def current_error(self) -> float:
        sp = self.latest_setpoint
        return math.nan if sp is None else sp.path_error
