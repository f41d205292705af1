"""``ros2 run robcutt_sim vehicle``: the simulated RobCutt-II and its tracking system.

A thin adapter over ``robcutt_sim.vehicle.SimulatedVehicle``. It publishes what the
real pool's global visual tracking system gives (``pose``, and ``odometry`` with the
velocities differentiated from the noisy positions), the ground truth on a separate
topic, and consumes ``fin_command``. A real vehicle replaces this node alone.

Clock modes (parameter ``node.clock_mode``):

* ``realtime``: a wall-clock timer steps the plant every period; stamps are wall time.
* ``lockstep``: the node publishes ``/clock`` (sim time k*h) and steps only when the
  ``FinCommand`` stamped with the current pose's stamp arrived, or after
  ``node.lockstep_timeout`` of wall time (logged). The first pose is re-sent until the
  graph answers, so start-up order does not matter.

  The run can end in the graph itself, deterministically: with ``node.stop_at_target``
  the vehicle also waits for the guidance setpoint of each delivered pose, and the step
  whose setpoint says ``target_reached`` is the last one; with ``node.time_limit`` the
  state at that sim time is the last one published. Either way the vehicle then waits
  for the answer to that last pose and holds: it steps no more and publishes nothing
  new until it is shut down (as the in-process run ends, ``closed_loop.run``).

In both modes the fin driver's watchdog (``robcutt_sim.watchdog``) replaces a command
older than ``command_timeout`` with the safe command.

Who may drive the fins: the fin driver takes ``fin_command`` only from the nodes named
in ``node.fin_command_publishers`` (the allocation node by default), by the publisher
GID of each message (:class:`robcutt_ros.message_source.PublisherGuard`). A command
from any other publisher is dropped, counted and logged; a second publisher on the
topic (known from its first dropped command, or from the graph, which the node checks
before each step once a period of wall time ``GRAPH_CHECK_PERIOD`` has passed, and by a
timer) is logged as an error, and while it is there ``node.on_foreign_publisher`` says
what the fins do: ``safe`` (default) applies the safe command, ``ignore`` goes on with
the allocation's commands.

``applied_wrench`` (the fin forces and moment of each step, simulation only) is for
diagnostics: it is published only while somebody subscribes (a recorder, ``ros2 topic
echo``), at every ``node.applied_wrench_decimation``-th step; nothing in the chain reads it.

Faults (``faults.*``, :mod:`robcutt_sim.faults`, off by default) act on what is published:
a dropped pose is not published; a frozen tracker in ``hold`` mode re-publishes its last pose
with its old stamp (lockstep then does not wait for an answer to it).

Work volume (``work_volume.*``): once the vehicle is more than the margin outside the pool,
the node logs the reason as an error, steps one period with the safe command (zero
frequency, neutral deflection) and publishes that state, then exits with code
``EXIT_OUTSIDE_WORK_VOLUME`` (4); the launcher names the node, the code and the log line.
"""
from __future__ import annotations

import dataclasses
import math
import signal
import threading
import time

from geometry_msgs.msg import PoseStamped, WrenchStamped
from nav_msgs.msg import Odometry
import rclpy
from robcutt_common import topics
from robcutt_common.conversions import ns_to_stamp, seconds_to_ns, stamp_to_ns, yaw_to_quaternion
from robcutt_common.fin import FinSetpoint
from robcutt_common.param_files import package_defaults
from robcutt_common.spec import NODE_KEY, required, validate
from robcutt_msgs.msg import FinCommand, GuidanceSetpoint
from robcutt_ros import qos
from robcutt_ros.lifecycle import ManagedNode
from robcutt_ros.message_source import node_path, PublisherGuard, resolve_node
from robcutt_ros.node_main import arm_stop_deadline, run_node
from robcutt_ros.ros_params import log_summary, ParameterBinding
from robcutt_sim.defaults import vehicle_defaults
from robcutt_sim.vehicle import SimulatedVehicle, VehicleParams
from robcutt_sim.watchdog import select_command
from rosgraph_msgs.msg import Clock

REALTIME, LOCKSTEP = 'realtime', 'lockstep'
GRAPH_CHECK_PERIOD = 0.2       # [s] wall time between checks of fin_command's publishers
EXIT_OUTSIDE_WORK_VOLUME = 4   # exit code: the vehicle left the work volume


@dataclasses.dataclass(frozen=True)
class VehicleNodeSettings:
    """Adapter settings of the vehicle node (parameters ``node.*``)."""

    seed: int = required('seed of the disturbance and tracking-noise streams', min=0, kind=int)
    clock_mode: str = required('realtime: wall-clock 20 Hz; lockstep: publish /clock '
                               'and step when the fin command arrives',
                               choices=(REALTIME, LOCKSTEP), kind=str)
    lockstep_timeout: float = required('lockstep: wall time to wait for the fin command of a '
                                       'step before stepping anyway', 's', min=0.0,
                                       min_exclusive=True)
    startup_timeout: float = required('lockstep: wall time to wait for the graph to answer '
                                      'the first pose', 's', min=0.0, min_exclusive=True)
    resend_period: float = required('lockstep: wall period of re-sending the first pose',
                                    's', min=0.0, min_exclusive=True)
    max_steps: int = required('stop after this many steps (0: run until shut down)', min=0,
                              kind=int)
    stop_at_target: bool = required('lockstep: wait for the guidance setpoint of each '
                                    'pose too; after the step whose setpoint says target_reached '
                                    'hold (no more steps) until shut down', kind=bool)
    time_limit: float = required('lockstep: the state at this sim time is the last one; '
                                 'hold after its answer (0: no limit)', 's', min=0.0)
    fin_command_publishers: str = required('comma-separated names of the '
                                           'nodes whose fin_command the driver applies (in this '
                                           "node's namespace, or /ns/name); '' = any publisher",
                                           kind=str)
    on_foreign_publisher: str = required('while another node publishes fin_command: '
                                         'safe = apply the safe command, ignore = drop its '
                                         'commands and go on', choices=('safe', 'ignore'),
                                         kind=str)
    wait_for_subscribers: str = required('comma-separated names of nodes (e.g. a recorder) '
                                         'that must subscribe to every vehicle output before '
                                         'the first step, so they miss nothing; NAME:OUTPUT'
                                         '[+OUTPUT...] waits only for those outputs (pose, '
                                         "odometry, ground_truth, applied_wrench) ('' = none)",
                                         kind=str)
    applied_wrench_decimation: int = required('publish applied_wrench (diagnostics only) at '
                                              'every n-th step, and only while somebody '
                                              'subscribes (1 = every step)', 'steps', min=1,
                                              kind=int)

    def __post_init__(self):
        validate(self)
        waited_subscribers(self.wait_for_subscribers, OUTPUTS)


def node_settings_defaults(**changes) -> VehicleNodeSettings:
    """Return the ``node.*`` settings of ``config/vehicle.yaml``, with ``changes``."""
    settings = package_defaults(VehicleNodeSettings, 'robcutt_sim', 'vehicle', NODE_KEY)
    return dataclasses.replace(settings, **changes)


# the output topics, by the names node.wait_for_subscribers knows them
OUTPUTS = (topics.POSE, topics.ODOMETRY, topics.GROUND_TRUTH, topics.APPLIED_WRENCH)


class VehicleNode(ManagedNode):
    """The node's lifecycle transitions.

    Configure declares the parameters, builds the simulated vehicle and makes the publishers; the
    plant steps only while active. Deactivate drops the last fin command, so the fin driver applies
    the safe command (zero frequency, neutral deflection) from then on: fins move only on a command
    received while active. The simulated plant is paused while inactive (sim time stands still).
    """

    def __init__(self, **kwargs):
        super().__init__('vehicle', **kwargs)
        self.fins_safe = True       # the fin driver applies the safe command

    TASK = 'simulated vehicle and fin driver'

    def health(self, h) -> None:
        h.safe, h.safe_reason = self.fins_safe, 'the fins hold the safe command'
        h.stale_timeout = self._params.command_timeout
        if self._command_stamp_ns is not None and (self.lockstep or self._wall_t0 is not None):
            h.input_age = (self.stamp_ns() - self._command_stamp_ns) * 1e-9
        h.dropped = self.dropped
        h.values.update({'sim time [s]': self.vehicle.time, 'steps': self._steps,
                         'clock mode': self.settings.clock_mode,
                         'outside work volume': self.outside_work_volume or 'no'})

    def deactivate(self) -> None:
        self._command, self._command_stamp_ns = None, None
        self.fins_safe = True
        self.get_logger().info('inactive: the fins hold the safe command')

    def configure(self) -> None:
        self._params = ParameterBinding(self, VehicleParams, defaults=vehicle_defaults()).value
        self.settings = ParameterBinding(self, VehicleNodeSettings, prefix='node.',
                                         defaults=node_settings_defaults()).value
        log_summary(self, 'vehicle parameters', self._params)
        log_summary(self, 'vehicle node settings', self.settings)
        self.vehicle = SimulatedVehicle(self._params, self.settings.seed)
        self._safe = FinSetpoint.safe(self._params.fins.amplitude_min,
                                      self._params.fins.phase_initial)
        self._command: FinSetpoint | None = None
        self._command_stamp_ns: int | None = None
        self._steps = 0
        self.dropped = 0
        self.lockstep = self.settings.clock_mode == LOCKSTEP
        self.pub_pose = self.create_publisher(PoseStamped, topics.POSE, qos.CONTROL)
        self.pub_odom = self.create_publisher(Odometry, topics.ODOMETRY, qos.CONTROL)
        self.pub_truth = self.create_publisher(Odometry, topics.GROUND_TRUTH, qos.CONTROL)
        self.pub_wrench = self.create_publisher(WrenchStamped, topics.APPLIED_WRENCH, qos.CONTROL)
        self.pub_clock = (self.create_publisher(Clock, '/clock', qos.CLOCK)
                          if self.lockstep else None)
        allowed = [n.strip() for n in self.settings.fin_command_publishers.split(',')
                   if n.strip()]
        # a waitable, not a create_subscription: gated and destroyed here
        self.fin_guard = PublisherGuard(self, FinCommand, topics.FIN_COMMAND, qos.CONTROL,
                                        allowed, self._on_fin_command_if_active)
        self.track(self._destroy_fin_guard)
        # checked before every step (advance), and by a timer while no step is made
        self._graph_checked = -math.inf     # [s] monotonic time of the last check
        self.create_timer(GRAPH_CHECK_PERIOD, lambda: self.check_fin_publishers(False))
        # stamp [ns] -> target_reached of the newest guidance setpoints (stop_at_target)
        self._reached: dict = {}
        if self.lockstep and self.settings.stop_at_target:
            self.create_subscription(GuidanceSetpoint, topics.SETPOINT, self._on_setpoint,
                                     qos.CONTROL)
        self._last_step = (round(self.settings.time_limit / self._params.period)
                           if self.settings.time_limit > 0.0 else None)
        self._wall_t0 = None
        self.started = False    # realtime: the timer steps once spin() has started it
        if not self.lockstep:
            self.create_timer(self._params.period, self._realtime_tick)

    def _on_fin_command_if_active(self, msg: FinCommand) -> None:
        if self.active:       # fins move only on a command received while active
            self._on_fin_command(msg)

    def check_fin_publishers(self, due_only: bool = True) -> None:
        """Check who publishes ``fin_command`` (the graph).

        :meth:`advance` calls it before each step, in both clock modes (``due_only``: only
        once GRAPH_CHECK_PERIOD of wall time has passed since the last check), so while the
        plant steps the check runs at the first step of each period, however an executor
        schedules its timers; the timer calls it every period (``due_only`` false), so a
        second publisher is also logged while the vehicle does not step.
        """
        now = time.monotonic()
        if self.fin_guard is None or (due_only and
                                      now - self._graph_checked < GRAPH_CHECK_PERIOD):
            return
        self._graph_checked = now
        self.fin_guard.check_graph()

    def _destroy_fin_guard(self) -> None:
        guard, self.fin_guard = getattr(self, 'fin_guard', None), None
        if guard is not None:
            guard.subscription.destroy()

    def destroy_node(self):
        self._destroy_fin_guard()
        return super().destroy_node()

    def start_realtime(self) -> None:
        self.started = True

    # -- inputs ---------------------------------------------------------------------
    def _on_fin_command(self, msg: FinCommand) -> None:
        stamp = stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)
        if self._command_stamp_ns is not None and stamp <= self._command_stamp_ns:
            return  # duplicate or out of order
        setpoint = FinSetpoint(msg.freq_left, msg.freq_right, msg.amplitude, msg.phase,
                               msg.deflection)
        if not setpoint.is_finite():
            self.get_logger().warning('non-finite fin command dropped',
                                      throttle_duration_sec=1.0)
            self.dropped += 1
            return
        self._command, self._command_stamp_ns = setpoint, stamp

    def _on_setpoint(self, msg: GuidanceSetpoint) -> None:
        stamp = stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)
        self._reached.setdefault(stamp, bool(msg.target_reached))
        while len(self._reached) > 8:       # only the current step's is ever asked for
            del self._reached[min(self._reached)]

    # -- one control period ---------------------------------------------------------
    def stamp_ns(self, t: float | None = None) -> int:
        """Stamp of sim time t (default: the current step).

        Sim time in lockstep, wall time in real time.
        """
        t = self.vehicle.time if t is None else t
        if self.lockstep:
            return seconds_to_ns(t)
        return self._wall_t0 + seconds_to_ns(t)

    def publish_step(self, resend: bool = False) -> bool:
        """Publish clock, ground truth and (unless dropped) the tracking sample.

        ``resend`` publishes the current step again without a new measurement.
        """
        stamp = self.stamp_ns()
        if self.pub_clock is not None:
            clock = Clock()
            clock.clock.sec, clock.clock.nanosec = ns_to_stamp(stamp)
            self.pub_clock.publish(clock)
        self.pub_truth.publish(self._truth_message(stamp))
        if not resend:
            self.measurement = self.vehicle.measure()
        if self.measurement is None:
            return False
        self.publish_measurement(self.stamp_ns(self.measurement.stamp))
        return self.measurement.stamp == self.vehicle.time   # a fresh sample, not a held one

    def publish_measurement(self, stamp: int) -> None:
        m = self.measurement
        pose = PoseStamped()
        pose.header.stamp.sec, pose.header.stamp.nanosec = ns_to_stamp(stamp)
        pose.header.frame_id = topics.EARTH_FRAME
        _fill_pose(pose.pose, m.x, m.y, m.z, m.psi)
        odom = Odometry()
        odom.header = pose.header
        odom.child_frame_id = topics.BODY_FRAME
        odom.pose.pose = pose.pose
        _fill_twist(odom.twist.twist, m.u, m.v, m.w, m.r)
        self.pub_odom.publish(odom)
        self.pub_pose.publish(pose)

    def advance(self) -> None:
        """Step the plant one period with the watchdog-checked newest command."""
        now = self.stamp_ns()
        stamp_s = None if self._command_stamp_ns is None else self._command_stamp_ns * 1e-9
        setpoint, safe = select_command(self._command, stamp_s, now * 1e-9,
                                        self._params.command_timeout, self._safe)
        if safe and self._command is not None:
            self.get_logger().warning('fin command stale: applying the safe command',
                                      throttle_duration_sec=1.0)
        self.check_fin_publishers()
        if self.fin_guard.foreign_present and self.settings.on_foreign_publisher == 'safe':
            setpoint = self._safe
            self.get_logger().warning('a foreign publisher on fin_command: applying the safe '
                                      'command (node.on_foreign_publisher = safe)',
                                      throttle_duration_sec=1.0)
            safe = True
        self.fins_safe = safe
        self.vehicle.step(setpoint)
        self._steps += 1
        self._publish_wrench()

    def _publish_wrench(self) -> None:
        """Publish the applied fin forces of the step just made (diagnostics only).

        Only while somebody subscribes, and only at every ``applied_wrench_decimation``-th
        step (the stamp k * h with k a multiple of it): nothing on the control path reads
        it.
        """
        if (self._steps % self.settings.applied_wrench_decimation
                or self.pub_wrench.get_subscription_count() == 0):
            return
        wrench = WrenchStamped()
        wrench.header.stamp.sec, wrench.header.stamp.nanosec = ns_to_stamp(self.stamp_ns())
        wrench.header.frame_id = topics.BODY_FRAME
        x_f, z_f, n_f = self.vehicle.last_tau
        wrench.wrench.force.x, wrench.wrench.force.z, wrench.wrench.torque.z = x_f, z_f, n_f
        self.pub_wrench.publish(wrench)

    def outputs(self) -> dict:
        """Return the output publishers by their names in :data:`OUTPUTS`."""
        return dict(zip(OUTPUTS, (self.pub_pose, self.pub_odom, self.pub_truth,
                                  self.pub_wrench)))

    def outputs_subscribed_by(self, name: str, outputs=None) -> bool:
        """Return True once node ``name`` (relative: in this namespace) subscribes to each output.

        ``outputs`` are names of :meth:`outputs` (None = every output topic of this node);
        and each of those publishers must be matched with every subscription the graph
        shows (a subscription seen in the graph may not be matched yet: what is published
        before that is lost to it).
        """
        by_name = self.outputs()
        wanted = resolve_node(name, self.get_namespace())
        for pub in (by_name.values() if outputs is None else (by_name[o] for o in outputs)):
            infos = self.get_subscriptions_info_by_topic(pub.topic_name)
            if not any(node_path((i.node_namespace, i.node_name)) == wanted for i in infos):
                return False
            if pub.get_subscription_count() < len(infos):
                return False
        return True

    def finished(self) -> bool:
        return (0 < self.settings.max_steps <= self._steps
                or self.outside_work_volume is not None)

    @property
    def outside_work_volume(self) -> str | None:
        return self.vehicle.outside_work_volume

    def stop_outside_work_volume(self) -> int:
        """Log why, step once with the safe command, publish that state; the exit code."""
        self.get_logger().error(f'{self.vehicle.outside_work_volume}: safe command '
                                f'(zero frequency, neutral deflection), stopping the run')
        self.vehicle.step(self._safe)   # the vehicle applies its safe command anyway
        self._steps += 1
        self._publish_wrench()
        self.pub_truth.publish(self._truth_message(self.stamp_ns()))
        return EXIT_OUTSIDE_WORK_VOLUME

    def _truth_message(self, stamp: int) -> Odometry:
        x, y, z, psi, u, v, w, r = self.vehicle.true_state
        odom = Odometry()
        odom.header.stamp.sec, odom.header.stamp.nanosec = ns_to_stamp(stamp)
        odom.header.frame_id = topics.EARTH_FRAME
        odom.child_frame_id = topics.BODY_FRAME
        _fill_pose(odom.pose.pose, x, y, z, psi)
        _fill_twist(odom.twist.twist, u, v, w, r)
        return odom

    # -- real time ------------------------------------------------------------------
    def _realtime_tick(self) -> None:
        """One period of plant per timer tick.

        The current step is stamped with the wall time of the tick (a late or skipped tick
        re-anchors the mapping from sim time to wall time, so a stamp is never older than the tick
        that published it).
        """
        if not self.started:
            return
        now = self.get_clock().now().nanoseconds
        if self._wall_t0 is not None:
            self._wall_t0 = now - seconds_to_ns(self.vehicle.time + self._params.period)
            self.advance()
        self._wall_t0 = now - seconds_to_ns(self.vehicle.time)
        self.publish_step()

    # -- lockstep -------------------------------------------------------------------
    def answered(self) -> bool:
        """Return True if the graph answered the current pose.

        Its fin command (and, with ``stop_at_target``, its guidance setpoint) arrived.
        """
        stamp = self.stamp_ns()
        return self._command_stamp_ns == stamp and (
            not self.settings.stop_at_target or stamp in self._reached)

    def last_step_reason(self) -> str | None:
        """Why the current step is the run's last one (lockstep), or None."""
        if self.settings.stop_at_target and self._reached.get(self.stamp_ns()):
            return 'target reached'
        if self._last_step is not None and self._steps >= self._last_step:
            return 'time limit'
        return None


def _fill_pose(pose, x, y, z, psi) -> None:
    pose.position.x, pose.position.y, pose.position.z = float(x), float(y), float(z)
    q = pose.orientation
    q.x, q.y, q.z, q.w = yaw_to_quaternion(float(psi))


def _fill_twist(twist, u, v, w, r) -> None:
    twist.linear.x, twist.linear.y, twist.linear.z = float(u), float(v), float(w)
    twist.angular.z = float(r)


def run_lockstep(node: VehicleNode, executor) -> None:
    """Step the plant each time the graph answered the current pose."""
    log = node.get_logger()
    first = True
    while running() and node.active and not node.finished():
        delivered = node.publish_step()
        if delivered:
            timeout = node.settings.startup_timeout if first else node.settings.lockstep_timeout
            deadline = time.monotonic() + timeout
            resend = time.monotonic() + node.settings.resend_period
            while running() and node.active and not node.answered():
                now = time.monotonic()
                if now >= deadline:
                    log.warning(f'lockstep: no fin command for t = {node.vehicle.time:.2f} s '
                                f'within {timeout:.1f} s; stepping without it')
                    break
                if first and now >= resend:
                    node.publish_step(resend=True)   # re-send until the graph answers
                    resend = now + node.settings.resend_period
                executor.spin_once(timeout_sec=0.01)
            first = False
        else:
            executor.spin_once(timeout_sec=0.0)
        if not running() or not node.active:
            return       # stopped, or deactivated while waiting: the step waits for activation
        reason = node.last_step_reason()
        if reason is not None:
            log.info(f'{reason} at t = {node.vehicle.time:.2f} s: last step, holding')
            while running():                    # nothing new until shut down
                executor.spin_once(timeout_sec=0.1)
            return
        node.advance()


def waited_subscribers(spec: str, outputs) -> list:
    """``node.wait_for_subscribers`` as ``[(node name, outputs or None = all)]``.

    Raises ValueError naming an unknown output (``outputs``: the known names).
    """
    waited = []
    for entry in (e.strip() for e in spec.split(',')):
        if not entry:
            continue
        name, _, wanted = entry.partition(':')
        chosen = [o.strip() for o in wanted.split('+') if o.strip()] if wanted else None
        for o in chosen or ():
            if o not in outputs:
                raise ValueError(f'node.wait_for_subscribers: {entry!r}: unknown output '
                                 f'{o!r} (one of {", ".join(sorted(outputs))})')
        waited.append((name.strip(), chosen))
    return waited


def wait_for_subscribers(node: VehicleNode, executor) -> None:
    waited = waited_subscribers(node.settings.wait_for_subscribers, node.outputs())
    if not waited:
        return
    names = [name for name, _ in waited]
    deadline = time.monotonic() + node.settings.startup_timeout
    while running() and not all(node.outputs_subscribed_by(n, o) for n, o in waited):
        if time.monotonic() > deadline:
            node.get_logger().warning(f'{names} did not subscribe to their outputs within '
                                      f'{node.settings.startup_timeout} s; starting anyway')
            return
        executor.spin_once(timeout_sec=0.05)
    if not running():
        return
    node.get_logger().info(f'{", ".join(names)} subscribe to their outputs: starting')


_STOP = threading.Event()    # set by SIGINT / SIGTERM (see spin)


def running() -> bool:
    return rclpy.ok() and not _STOP.is_set()


def stop_requested() -> bool:
    """Return True once SIGINT/SIGTERM reached :func:`spin`.

    Its handler took the signal, so rclpy's context is still up: a process that composes
    the vehicle ends on this.
    """
    return _STOP.is_set()


def spin(node: VehicleNode, executor) -> None:
    """Run the plant while the node is active, wait (spinning) while it is not, until shut down.

    SIGINT/SIGTERM stop the stepping between two spins, never between the publications of one step
    (rclpy's own handler would shut the context down under a publish, so that a step's odometry
    went out and its pose did not); the node then exits 0.
    """
    def on_signal(signum, frame) -> None:
        _STOP.set()
        arm_stop_deadline()    # the stop starts now: bounded (robcutt_ros.node_main)

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        while running() and not (node.active and node.finished()):
            if not node.active:
                executor.spin_once(timeout_sec=0.05)
                continue
            wait_for_subscribers(node, executor)
            if node.lockstep:
                run_lockstep(node, executor)
            else:
                node.start_realtime()
                while running() and node.active and not node.finished():
                    executor.spin_once(timeout_sec=0.1)
        if node.active and node.outside_work_volume is not None and running():
            # run_node lets SystemExit through after destroying the node: the process
            # exits 4.
            raise SystemExit(node.stop_outside_work_volume())
    finally:
        guard = getattr(node, 'fin_guard', None)
        if guard is not None and guard.dropped:
            node.get_logger().error(f'dropped fin commands from foreign publishers: '
                                    f'{guard.dropped}')
        for s, h in previous.items():
            signal.signal(s, h)


def main(args=None) -> int:
    return run_node('vehicle', VehicleNode, args, spin, exit_codes={
        EXIT_OUTSIDE_WORK_VOLUME: 'the vehicle left the work volume (safe command applied)'})


if __name__ == '__main__':
    raise SystemExit(main())
