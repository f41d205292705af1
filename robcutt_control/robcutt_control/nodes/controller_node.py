"""One control channel as a node: the adapter shared by the three controller executables.

The control law is the parameter ``algorithm``: ``adrc`` (default, the ADRC of
``robcutt_control.adrc``) or ``pid`` (the PID baseline of ``robcutt_control.pid``, gains
under ``pid.*``). Both sets are declared (``robcutt_control.pid.selection``); a change
of either, or of the choice, builds a new controller that starts from the next input.

Inputs: ``guidance/setpoint`` (robcutt_msgs/GuidanceSetpoint) and ``odometry``
(nav_msgs/Odometry), joined by the stamp of the pose both came from. For every joined
stamp the node runs one update of its pure controller and publishes

* the effort, a ``geometry_msgs/WrenchStamped`` with only its channel's component set
  (surge: force.x [N], heading: torque.z [N m], depth: force.z [N]);
* the controller's internal state, ``robcutt_msgs/ControllerState``, for diagnostics
  only: published while somebody subscribes to it (a lockstep run without a recorder
  saves three messages per step).

The step around the control law is :class:`robcutt_control.channel.ControllerStep`, the
one the in-process loop calls. Freshness: an input older than ``node.stale_timeout``
gives no effort but a ControllerState with ``safe`` set. Older at "now" of
``node.time_source`` (:mod:`robcutt_ros.time_source`): the node clock (default), or with
``stamps`` the newest stamp of the setpoints and odometry received (a setpoint whose
stamp lags the newest odometry by more than the timeout is stale). When fresh input
returns, the controller restarts from the current measurement (ADRC: the ESO and TD, so
the effort does not jump; PID: the integral and the rate filter are zeroed). A lost
sample is bridged (the controller advances through the gap). Non-finite inputs are
dropped with a throttled warning. While ``mission/active`` is false (the fins hold the
safe command) the controller keeps computing, and it restarts from the measurement when
the mission is active again, since its observer saw efforts the fins did not apply.
"""
from __future__ import annotations

import dataclasses
from typing import Callable

from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from robcutt_common import topics
from robcutt_common.conversions import quaternion_to_yaw
from robcutt_common.diagnostics import SaturationWindow
from robcutt_common.stamp_join import StampJoin
from robcutt_control.channel import ControllerStep, Outcome
from robcutt_control.defaults import controller_defaults
from robcutt_control.nodes.settings import StaleInputSettings
from robcutt_control.pid.selection import ControllerParams, make_controller
from robcutt_msgs.msg import ControllerState, GuidanceSetpoint
from robcutt_ros import qos
from robcutt_ros.lifecycle import ManagedNode
from robcutt_ros.node_main import run_node
from robcutt_ros.ros_params import log_summary
from std_msgs.msg import Bool


@dataclasses.dataclass(frozen=True)
class Channel:
    """What distinguishes the surge, heading and depth nodes."""

    node_name: str
    controller: str                 # channel of make_controller: surge, heading, depth
    defaults: ControllerParams      # its config file: Table I row, limits, PID gains
    msg_channel: int
    effort_topic: str
    state_topic: str
    reference: Callable[[GuidanceSetpoint], float]
    measurement: Callable[[Odometry], float]
    fill_effort: Callable[[WrenchStamped, float], None]


def _set_force_x(w, v): w.wrench.force.x = v            # noqa: E704
def _set_torque_z(w, v): w.wrench.torque.z = v          # noqa: E704
def _set_force_z(w, v): w.wrench.force.z = v            # noqa: E704


def _yaw(odom: Odometry) -> float:
    q = odom.pose.pose.orientation
    return quaternion_to_yaw(q.x, q.y, q.z, q.w)


SURGE = Channel('surge_controller', 'surge', controller_defaults('surge'), ControllerState.SURGE,
                topics.SURGE_EFFORT, topics.SURGE_STATE, lambda s: s.surge_speed,
                lambda o: o.twist.twist.linear.x, _set_force_x)
HEADING = Channel('heading_controller', 'heading', controller_defaults('heading'),
                  ControllerState.HEADING, topics.HEADING_EFFORT, topics.HEADING_STATE,
                  lambda s: s.heading, _yaw, _set_torque_z)
DEPTH = Channel('depth_controller', 'depth', controller_defaults('depth'), ControllerState.DEPTH,
                topics.DEPTH_EFFORT, topics.DEPTH_STATE, lambda s: s.depth,
                lambda o: o.pose.pose.position.z, _set_force_z)


class ControllerNode(ManagedNode):
    """The node's lifecycle transitions.

    Construction declares the parameters; configure validates them, builds the controller and
    makes the publishers; activate restarts the controller from the next measurement (its
    observer did not see the time it was inactive); cleanup forgets the run.
    """

    TIME_FROM_STAMPS = True

    def __init__(self, channel: Channel, **kwargs):
        super().__init__(channel.node_name, **kwargs)
        self.channel = channel
        self._param_binding = self.declare_parameter_set(ControllerParams,
                                                         defaults=channel.defaults)
        self._settings_binding = self.declare_parameter_set(StaleInputSettings, 'node.')

    def activate(self) -> None:
        self.join = StampJoin(('setpoint', 'odometry'), self._compute, self._repeat)
        if self.step.last_stamp is not None:
            self.step.restart()          # restart from the measurement at the next update

    def configure(self) -> None:
        channel = self.channel
        self.params = self._param_binding.start(on_change=self._on_params)
        self.settings = self._settings_binding.start()
        log_summary(self, f'{channel.node_name} parameters', self.params)
        self.step = ControllerStep(make_controller(channel.controller, self.params),
                                   self.settings.stale_timeout)
        self.join = StampJoin(('setpoint', 'odometry'), self._compute, self._repeat)
        self.mission_active = True
        self.last_outputs = None
        self.newest_input = None          # stamp of the newest input [ns]
        self.saturation = SaturationWindow()
        self.pub_effort = self.create_publisher(WrenchStamped, channel.effort_topic, qos.CONTROL)
        self.pub_state = self.create_publisher(ControllerState, channel.state_topic, qos.CONTROL)
        self.create_subscription(GuidanceSetpoint, topics.SETPOINT,
                                 lambda m: self._input('setpoint', m), qos.CONTROL)
        self.create_subscription(Odometry, topics.ODOMETRY,
                                 lambda m: self._input('odometry', m), qos.CONTROL)
        self.create_subscription(Bool, topics.MISSION_ACTIVE, self._on_mission_active,
                                 qos.LATCHED, while_inactive=True)

    def _on_mission_active(self, msg: Bool) -> None:
        if msg.data and not self.mission_active:
            self.step.restart()     # restart from the measurement at the next update
        self.mission_active = bool(msg.data)

    def _on_params(self, value) -> None:
        # A new controller starts from the next input.
        self.params = value
        self.step.controller = make_controller(self.channel.controller, self.params)

    def _input(self, name: str, msg) -> None:
        self.join.add(name, self.note_input(msg), msg)

    TASK = 'ADRC/PID channel controller'

    def health(self, h) -> None:
        h.task = f'{self.channel.controller} {self.params.algorithm.upper()} controller'
        h.input_age = self.input_age()
        h.stale_timeout = self.settings.stale_timeout
        h.safe, h.safe_reason = self.step.safe, 'stale input: no effort'
        h.saturation = self.saturation.fraction()
        h.dropped, h.restarts = self.step.dropped, self.step.restarts
        s = self.step.controller.state
        h.values.update({'ESO z1 (estimate of the output)': s.zeta1,
                         'ESO z2': s.zeta2, 'ESO z3 (total disturbance estimate)': s.zeta3,
                         'applied effort': s.applied_effort,
                         'mission active': self.mission_active})

    def _repeat(self, stamp: int) -> None:
        if self.last_outputs is not None:
            wrench, state = self.last_outputs
            self.pub_effort.publish(wrench)
            self._publish_state(state)

    def _publish_state(self, state: ControllerState) -> None:
        """Publish ``state``: for diagnostics only (no node of the control path reads it).

        It is published only while somebody subscribes (the recorder, a plot, a test).
        """
        if self.pub_state.get_subscription_count() > 0:
            self.pub_state.publish(state)

    def _compute(self, stamp: int, inputs: dict) -> None:
        setpoint, odom = inputs['setpoint'], inputs['odometry']
        reference = self.channel.reference(setpoint)
        measurement = self.channel.measurement(odom)
        effort = self.step.update(stamp, reference, measurement, self.now_ns())
        if self.step.outcome is Outcome.DROPPED:
            self.get_logger().warning('non-finite input dropped', throttle_duration_sec=1.0)
            return
        state = ControllerState()
        state.header = odom.header
        state.channel = self.channel.msg_channel
        state.reference, state.measurement = reference, measurement
        if effort is None:                # stale input: the safe output, no effort
            state.safe = True
            self._publish_state(state)
            self.get_logger().warning(f'input {self.step.age:.3f} s old: safe output',
                                      throttle_duration_sec=1.0)
            return
        s = self.step.controller.state
        state.td_position, state.td_rate = s.td_position, s.td_rate
        state.zeta1, state.zeta2, state.zeta3 = s.zeta1, s.zeta2, s.zeta3
        state.raw_effort, state.applied_effort = s.raw_effort, s.applied_effort
        state.saturated = s.raw_effort != s.applied_effort
        self.saturation.add(stamp * 1e-9, state.saturated)
        wrench = WrenchStamped()
        wrench.header.stamp = odom.header.stamp
        wrench.header.frame_id = topics.BODY_FRAME
        self.channel.fill_effort(wrench, effort)
        self.last_outputs = (wrench, state)
        self.pub_effort.publish(wrench)
        self._publish_state(state)


def run(channel: Channel, args=None) -> int:
    return run_node(channel.node_name, lambda: ControllerNode(channel), args)
