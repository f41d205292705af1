"""``ros2 run robcutt_control fin_allocation``: the fuzzy control allocation as a node.

Joins the three efforts (``surge/effort``, ``heading/effort``, ``depth/effort``) by the
stamp of the pose they came from, allocates them to the fin wave parameters
(Sec. III-B) and publishes ``fin_command`` (robcutt_msgs/FinCommand) with that stamp,
plus the combined demand ``wrench`` (geometry_msgs/WrenchStamped).

The step (freshness, safe command, rate limits) is
:class:`robcutt_control.allocation.step.AllocationStep`, the one the in-process loop
calls. Safety: a non-finite value never reaches ``fin_command``. Efforts older than
``node.stale_timeout`` give the safe command (zero frequency, neutral deflection,
``MODE_SAFE``), and so does a watchdog when no fresh efforts arrived for that long.
Older at "now" of ``node.time_source`` (:mod:`robcutt_ros.time_source`): the node clock
(default; the watchdog is then a timer of half the timeout), or with ``stamps`` the
newest effort stamp received. In stamps mode the watchdog runs whenever that stamp moves
forward: the safe command, stamped with it, once the efforts of newer poses go on
arriving (e.g. from two controllers) while no stamp has been complete for longer than
the timeout. If every effort stops, time stops with them; in lockstep the vehicle then
does not step on before its ``node.lockstep_timeout``, and its fin driver's own watchdog
(``command_timeout``) makes the fins safe, as in the in-process loop.
Every other command changes at most at the fins' rate limits (``freq_rate_max``,
``deflection_rate_max``; ``allocation/rate_limit.py``), so after the safe command, or a
controller restart, the fins ramp back instead of stepping. While ``mission/active``
(std_msgs/Bool, latched, from the path generator) is false (a cancelled FollowHelix
goal), every joined stamp gets the safe command; before any message the mission counts
as active.
"""
from __future__ import annotations

from geometry_msgs.msg import WrenchStamped
from robcutt_common import topics
from robcutt_common.conversions import ns_to_stamp
from robcutt_common.fin import FinSetpoint
from robcutt_common.stamp_join import StampJoin
from robcutt_control.allocation.allocator import AllocationParams
from robcutt_control.allocation.step import AllocationStep, FinOutput, STALE
from robcutt_control.defaults import allocation_defaults
from robcutt_control.nodes.settings import StaleInputSettings
from robcutt_msgs.msg import FinCommand
from robcutt_ros import qos
from robcutt_ros.lifecycle import ManagedNode
from robcutt_ros.node_main import run_node
from robcutt_ros.ros_params import log_summary
from std_msgs.msg import Bool


def fin_command_message(setpoint: FinSetpoint, stamp_ns: int, mode: int) -> FinCommand:
    msg = FinCommand()
    msg.header.stamp.sec, msg.header.stamp.nanosec = ns_to_stamp(stamp_ns)
    msg.header.frame_id = topics.BODY_FRAME
    (msg.freq_left, msg.freq_right, msg.amplitude, msg.phase,
     msg.deflection) = setpoint.as_tuple()
    msg.mode = mode
    return msg


class FinAllocationNode(ManagedNode):
    """The node's lifecycle transitions.

    Construction declares the parameters; configure validates them, builds the allocator and
    the rate limiter and makes the publishers; while inactive it sends nothing, so the fin
    driver's own watchdog applies the safe command; after activation the first command ramps up
    at the rate limits, as at start-up.
    """

    TIME_FROM_STAMPS = True

    def __init__(self, **kwargs):
        super().__init__('fin_allocation', **kwargs)
        self._param_binding = self.declare_parameter_set(AllocationParams,
                                                         defaults=allocation_defaults())
        self._settings_binding = self.declare_parameter_set(StaleInputSettings, 'node.')

    def activate(self) -> None:
        self.join = StampJoin(('surge', 'heading', 'depth'), self._compute, self._repeat)
        if self.last_command is not None:   # re-activated: ramp up from rest, as at start-up
            self.step.reset()
            self.last_command = None

    def configure(self) -> None:
        self.params = self._param_binding.start(on_change=self._on_params)
        self.settings = self._settings_binding.start()
        log_summary(self, 'fin allocation parameters', self.params)
        self.step = AllocationStep(self.params, self.settings.stale_timeout)
        self.join = StampJoin(('surge', 'heading', 'depth'), self._compute, self._repeat)
        self.last_command: FinCommand | None = None
        self.mission_active = True
        self.newest_input = None          # stamp of the newest effort [ns]
        self.pub_cmd = self.create_publisher(FinCommand, topics.FIN_COMMAND, qos.CONTROL)
        self.pub_wrench = self.create_publisher(WrenchStamped, topics.WRENCH, qos.CONTROL)
        for name, topic in (('surge', topics.SURGE_EFFORT), ('heading', topics.HEADING_EFFORT),
                            ('depth', topics.DEPTH_EFFORT)):
            self.create_subscription(WrenchStamped, topic,
                                     lambda m, n=name: self._input(n, m), qos.CONTROL)
        self.create_subscription(Bool, topics.MISSION_ACTIVE, self._on_mission_active,
                                 qos.LATCHED, while_inactive=True)
        self.create_stale_watchdog(self.settings.stale_timeout / 2.0, self._watchdog)

    def _on_mission_active(self, msg: Bool) -> None:
        if msg.data != self.mission_active:
            self.get_logger().info('mission active: tracking' if msg.data else
                                   'mission inactive: safe fin command until the next goal')
        self.mission_active = bool(msg.data)

    def _on_params(self, params: AllocationParams) -> None:
        self.params = params
        self.step.set_params(params)     # new rates; the ramp goes on from the last command

    def _input(self, name: str, msg: WrenchStamped) -> None:
        self.join.add(name, self.note_input(msg), msg)

    TASK = 'fuzzy fin allocation'

    def health(self, h) -> None:
        h.input_age = self.input_age()
        h.stale_timeout = self.settings.stale_timeout
        c = self.last_command
        h.safe = c is not None and c.mode == FinCommand.MODE_SAFE
        h.safe_reason = 'safe fin command (stale or missing efforts)'
        h.hold = not self.mission_active
        h.dropped = self.step.dropped
        if c is not None:
            h.values.update({'freq_left [Hz]': c.freq_left, 'freq_right [Hz]': c.freq_right,
                             'deflection [rad]': c.deflection})
        h.values['mission active'] = self.mission_active

    def _repeat(self, stamp: int) -> None:
        if self.last_command is not None:
            self.pub_cmd.publish(self.last_command)

    def _compute(self, stamp: int, inputs: dict) -> None:
        tau_u = inputs['surge'].wrench.force.x
        tau_r = inputs['heading'].wrench.torque.z
        tau_w = inputs['depth'].wrench.force.z
        previous = self.step.last
        out = self.step.update(stamp, tau_u, tau_r, tau_w, self.now_ns(), self.mission_active)
        if out is None:
            self.get_logger().warning('non-finite effort dropped', throttle_duration_sec=1.0)
            return
        if out.reason == STALE:
            self.get_logger().warning(f'efforts {self.step.age:.3f} s old: safe fin command',
                                      throttle_duration_sec=1.0)
        if not out.safe:
            if previous is None:
                self.get_logger().info('first fin command: the fins ramp up at the rate '
                                       'limits')
            elif previous.safe:
                self.get_logger().info('fresh efforts after the safe command: the fins '
                                       'ramp back at the rate limits')
            wrench = WrenchStamped()
            wrench.header = inputs['surge'].header
            (wrench.wrench.force.x, wrench.wrench.torque.z,
             wrench.wrench.force.z) = tau_u, tau_r, tau_w
            self.pub_wrench.publish(wrench)
        self._publish(out)

    def _publish(self, out: FinOutput) -> None:
        mode = FinCommand.MODE_SAFE if out.safe else FinCommand.MODE_TRACKING
        self.last_command = fin_command_message(out.setpoint, out.stamp_ns, mode)
        self.pub_cmd.publish(self.last_command)

    def _watchdog(self) -> None:
        """No fresh efforts for stale_timeout: command the safe fins once."""
        out = self.step.watchdog(self.now_ns())
        if out is not None:
            self.get_logger().warning('no fresh efforts: safe fin command')
            self._publish(out)


def main(args=None) -> int:
    return run_node('fin_allocation', FinAllocationNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
