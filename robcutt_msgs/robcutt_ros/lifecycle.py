"""The managed-node (``rclpy.lifecycle``) plumbing shared by every robcutt node.

A robcutt node subclasses :class:`ManagedNode`: it declares every parameter in ``__init__``
(:meth:`ManagedNode.declare_parameter_set`), validates them and makes its publishers,
subscriptions and timers in ``configure()``, computes only while active (``activate()``,
``deactivate()``) and forgets its run in ``cleanup()``. The parameter ``autostart`` makes a
node started by itself configure and activate at once. In every state the base publishes
the node's ``/diagnostics`` once a second; it gives an event-driven node its "now"
(:meth:`ManagedNode.now_ns`, :mod:`robcutt_ros.time_source`). No state is global.

Details: doc/actions.md#the-base-class-lifecycle
"""
from __future__ import annotations

from typing import Callable

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from lifecycle_msgs.srv import ChangeState, GetState
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import ParameterException
from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn

from robcutt_common import diagnostics, topics
from robcutt_common.conversions import ns_to_stamp, stamp_to_ns
from robcutt_ros import time_source
from robcutt_ros.message_source import PublisherGuard
from robcutt_ros.ros_params import declare_taking_override, ParameterBinding

AUTOSTART = 'autostart'
INPUT_PUBLISHERS = 'node.input_publishers'


def _node_path(info) -> str:
    """'/ns/name' of a publisher's node.

    Rmw names a node it has not discovered yet ``_NODE_NAME_UNKNOWN_`` (a participant seen before
    its node information).
    """
    if info.node_name == '_NODE_NAME_UNKNOWN_':
        return '(a node not yet discovered)'
    return f'{info.node_namespace.rstrip("/")}/{info.node_name}'


class ManagedNode(LifecycleNode):
    """A lifecycle node whose entities are made in ``configure()`` and gated by activity."""

    TASK = 'robcutt node'     # the "<task>" of the diagnostic status name
    TIME_FROM_STAMPS = False  # offers node.time_source (an event-driven node)

    def __init__(self, node_name: str, **kwargs):
        super().__init__(node_name, **kwargs)
        self.active = False
        self._recording: list | None = None     # destroyers of configure()'s entities
        self._teardown: list = []
        self.configure_error: str | None = None
        self.parameter_bindings: list = []      # every ParameterBinding, declared at construction
        self.declare_parameter(AUTOSTART, True, ParameterDescriptor(
            description='configure and activate at start-up (a standalone ros2 run); the '
            'launcher sets it false and drives the lifecycle transitions', read_only=True))
        self.time_source = time_source.CLOCK
        self.stamp_clock: time_source.StampClock | None = None   # the time in stamps mode
        self._on_time_advance: list = []        # stale watchdogs in stamps mode
        if self.TIME_FROM_STAMPS:
            self.time_source = self._declare_time_source()
            if self.time_source == time_source.STAMPS:
                self.stamp_clock = time_source.StampClock()
        # rclpy lets a transition that is invalid in the current state (a second
        # `configure`, a re-sent request) raise out of the service callback (its RCLError,
        # a RuntimeError) and end the process; answer it with success = false instead.
        self._get_state = self._lifecycle_service(GetState)
        service = self._lifecycle_service(ChangeState)
        if service is not None:
            self._on_change_state = service.callback
            service.callback = self._change_state_or_refuse
        self._single_source: set = set()        # resolved input topics of SINGLE_PUBLISHER
        self.input_guards: list = []             # PublisherGuard of each guarded input
        self.input_publishers = self._declare_input_publishers()
        self._extra_reported: dict = {}          # topic -> the publishers last logged
        self._diagnostics = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.create_timer(diagnostics.PERIOD, self.publish_diagnostics,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))

    def declare_parameter_set(self, cls, prefix: str = '', defaults=None) -> ParameterBinding:
        """Declare the parameters of dataclass ``cls`` now; ``start()`` them in configure.

        ``defaults``: the values of the node's package file (``ParameterBinding``).
        """
        binding = ParameterBinding(self, cls, prefix, defaults)
        self.parameter_bindings.append(binding)
        return binding

    def _declare_time_source(self) -> str:
        """Declare ``node.time_source``; ValueError naming it for a bad value (exit 2)."""
        param, refused = declare_taking_override(
            self, time_source.PARAMETER, time_source.CLOCK, ParameterDescriptor(
                description=time_source.DESCRIPTION,
                additional_constraints=f'one of {list(time_source.TIME_SOURCES)}',
                read_only=True))
        return time_source.check_time_source(param.value if refused is None else refused)

    def _lifecycle_service(self, srv_type):
        """Return the node's own lifecycle service of type ``srv_type``, or None."""
        return next((s for s in self.services if s.srv_type is srv_type), None)

    def _declare_input_publishers(self) -> dict:
        """Declare ``node.input_publishers``; topic -> allowed nodes (ValueError: exit 2)."""
        value = self.declare_parameter(INPUT_PUBLISHERS, '', ParameterDescriptor(
            description='TOPIC=NODE[+NODE...], comma-separated: the nodes whose messages '
            'a guarded input (' + ', '.join(topics.GUARDED) + ') takes, instead of the '
            "graph's (robcutt_common.topics.PUBLISHERS); NODE relative to this namespace or "
            "/ns/name, * = any publisher; TOPIC * = every guarded input; '' = the graph's",
            read_only=True)).value
        return topics.input_publishers(value)

    # -- time ------------------------------------------------------------------------------
    def now_ns(self) -> int:
        """Return "now" [ns] of the node's time source.

        The node clock, or in stamps mode the newest input stamp (0 before any, as a sim
        clock reads before the first ``/clock``).
        """
        if self.stamp_clock is None:
            return self.get_clock().now().nanoseconds
        now = self.stamp_clock.now_ns
        return 0 if now is None else now

    def now_msg(self) -> Time:
        """Return :meth:`now_ns` as a ``builtin_interfaces/Time``."""
        sec, nanosec = ns_to_stamp(self.now_ns())
        return Time(sec=sec, nanosec=nanosec)

    def create_stale_watchdog(self, period: float, callback: Callable[[], None]):
        """Run ``callback``, a check for inputs gone stale, while the node is active.

        On the node clock: a timer of ``period`` [s]. In stamps mode time moves only with
        the input stamps, so an input can only go stale when a newer stamp arrives: the
        check runs then, each time :meth:`note_input` moves the time forward, and
        ``period`` is not used.
        """
        if self.stamp_clock is None:
            return self.create_timer(period, callback)
        self._on_time_advance.append(callback)
        self.track(lambda: self._on_time_advance.remove(callback))
        return None

    def _change_state_or_refuse(self, request, response):
        try:
            return self._on_change_state(request, response)
        except RuntimeError as exc:     # rclpy's RCLError: not a transition of this state
            self.get_logger().warning(f'transition {request.transition.id} '
                                      f"'{request.transition.label}' refused in state "
                                      f'{self.lifecycle_state}: {str(exc).splitlines()[0]}')
            response.success = False
            return response

    # -- diagnostics ---------------------------------------------------------------------
    @property
    def lifecycle_state(self) -> str:
        """Return the label of the current state: the node's own ``get_state`` answer."""
        response = self._get_state.callback(GetState.Request(), GetState.Response())
        return response.current_state.label

    def note_input(self, msg) -> int:
        """Return the header stamp [ns] of input ``msg``, and note it (:meth:`note_stamp`)."""
        return self.note_stamp(stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec))

    def note_stamp(self, stamp: int) -> int:
        """Note the stamp [ns] of an input and return it.

        The newest so far is kept in ``newest_input``, for :meth:`input_age` (a node
        resets it to None in cleanup); in stamps mode it is the node's time, and a move
        forward runs the stale watchdogs.
        """
        newest = getattr(self, 'newest_input', None)
        self.newest_input = stamp if newest is None else max(stamp, newest)
        if self.stamp_clock is not None and self.stamp_clock.observe(stamp) and self.active:
            for check in list(self._on_time_advance):
                check()
        return stamp

    def input_age(self) -> float | None:
        """Return the age [s] of the newest input at :meth:`now_ns`; None before any.

        In stamps mode the newest input is "now", so its age is 0: staleness shows there
        in the node's safe output, which compares the stamps it joins with "now".
        """
        newest = getattr(self, 'newest_input', None)
        if newest is None:
            return None
        return (self.now_ns() - newest) * 1e-9

    def health(self, h: diagnostics.Health) -> None:
        """Fill in what the node knows (called in every state, once per report)."""

    def diagnostic_status(self) -> DiagnosticStatus:
        h = diagnostics.Health(node=self.get_name(), task=self.TASK,
                               state=self.lifecycle_state)
        if h.state in ('inactive', 'active'):
            self.health(h)
            h.extra_publishers = self.extra_publishers()
            for guard in self.input_guards:
                guard.check_graph()
                if guard.foreign():
                    h.foreign_publishers[guard.topic] = sorted(guard.foreign())
                if guard.dropped:
                    h.foreign_dropped[guard.topic] = dict(guard.dropped)
            if self.TIME_FROM_STAMPS:
                h.values['time source'] = self.time_source
        else:       # nothing made, nothing commanded
            h.safe, h.safe_reason = True, f'{h.state}: nothing is commanded'

        level, name, message, values = diagnostics.status(h)
        return DiagnosticStatus(level=bytes([level]), name=name, message=message,
                                hardware_id=diagnostics.HARDWARE_ID,
                                values=[KeyValue(key=k, value=v) for k, v in values])

    def extra_publishers(self) -> dict:
        """Return input topic -> publishing nodes, where one input has several publishers.

        For each ``topics.SINGLE_PUBLISHER`` input this node subscribes to that more than one
        node publishes; logged (ERROR) on change.
        """
        found = {}
        for topic in sorted(self._single_source):
            nodes = sorted({_node_path(i) for i in self.get_publishers_info_by_topic(topic)})
            if len(nodes) > 1:
                found[topic] = nodes
            before = self._extra_reported.get(topic, [])
            if len(nodes) > 1 and nodes != before:
                self.get_logger().error(f'{len(nodes)} nodes publish {topic}, which must '
                                        f'have one: {", ".join(nodes)}')
            elif len(before) > 1 and len(nodes) <= 1:
                self.get_logger().info(f'{topic}: one publisher again ({", ".join(nodes)})')
            self._extra_reported[topic] = nodes
        return found

    def publish_diagnostics(self) -> None:
        """Publish the node's status on /diagnostics, at its own period, if anyone listens."""
        if self._diagnostics.get_subscription_count() == 0:
            return                  # nobody reads it: no status built, nothing sent
        msg = DiagnosticArray()
        msg.header.stamp = self.now_msg()
        msg.status = [self.diagnostic_status()]
        self._diagnostics.publish(msg)

    # -- hooks ------------------------------------------------------------------------
    def configure(self) -> None:
        """Declare and validate the parameters; create publishers and subscriptions."""

    def activate(self) -> None:
        """Start computing (called after ``active`` became true)."""

    def deactivate(self) -> None:
        """Stop computing (called after ``active`` became false)."""

    def cleanup(self) -> None:
        """Forget the run's state (the entities are destroyed afterwards)."""

    # -- entity tracking ---------------------------------------------------------------
    def track(self, destroy: Callable[[], None]) -> None:
        """Register a destroyer of something ``configure()`` made (undone on cleanup)."""
        if getattr(self, '_recording', None) is not None:
            self._recording.append(destroy)

    # Only what configure() makes is gated and tracked: rclpy's own entities (the /clock
    # subscription of use_sim_time, the parameter services) are left alone.
    def create_publisher(self, *args, **kwargs):
        pub = super().create_publisher(*args, **kwargs)
        self.track(lambda: self.destroy_publisher(pub))
        return pub

    def create_subscription(self, msg_type, topic, callback, qos_profile, *,
                            while_inactive: bool = False, **kwargs):
        """Create a subscription; with ``while_inactive`` it also takes messages while inactive.

        For a latched input that only updates state, e.g. the helix, which arrives once.
        """
        if topic in topics.SINGLE_PUBLISHER and hasattr(self, '_single_source'):
            self._single_source.add(self.resolve_topic_name(topic))
        if topic in topics.GUARDED and hasattr(self, 'input_guards'):
            return self._guarded_subscription(msg_type, topic, callback, qos_profile,
                                              while_inactive, **kwargs)
        if getattr(self, '_recording', None) is None or while_inactive:
            sub = super().create_subscription(msg_type, topic, callback, qos_profile,
                                              **kwargs)
            self.track(lambda: self.destroy_subscription(sub))
            return sub

        def gated(msg):
            if self.active:
                callback(msg)
        sub = super().create_subscription(msg_type, topic, gated, qos_profile, **kwargs)
        self.track(lambda: self.destroy_subscription(sub))
        return sub

    def _guarded_subscription(self, msg_type, topic, callback, qos_profile,
                              while_inactive: bool, callback_group=None):
        """Subscribe ``topic`` through a :class:`PublisherGuard` of its allowed nodes."""
        gate = getattr(self, '_recording', None) is not None and not while_inactive

        def gated(msg):
            if self.active or not gate:
                callback(msg)
        guard = PublisherGuard(self, msg_type, topic, qos_profile,
                               self.input_publishers[topic], gated,
                               callback_group=callback_group)
        self.input_guards.append(guard)

        def destroy() -> None:
            if guard in self.input_guards:
                self.input_guards.remove(guard)
            guard.destroy()
        self.track(destroy)
        return guard

    def destroy_node(self):
        for guard in list(getattr(self, 'input_guards', ())):
            guard.destroy()
        return super().destroy_node()

    def create_timer(self, timer_period_sec, callback, *args, **kwargs):
        if getattr(self, '_recording', None) is None:
            return super().create_timer(timer_period_sec, callback, *args, **kwargs)

        def gated():
            if self.active:
                callback()
        timer = super().create_timer(timer_period_sec, gated, *args, **kwargs)
        self.track(lambda: self.destroy_timer(timer))
        return timer

    def _destroy_configured(self) -> None:
        while self._teardown:
            self._teardown.pop()()

    # -- transitions ---------------------------------------------------------------------
    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._recording = []
        try:
            self.configure()
        except (ValueError, ParameterException) as exc:
            self.configure_error = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            self.get_logger().error(f'configure failed: invalid parameters: {exc}')
            self._teardown.extend(self._recording)
            self._recording = None
            self._destroy_configured()
            return TransitionCallbackReturn.FAILURE
        self._teardown.extend(self._recording)
        self._recording = None
        self.get_logger().info('configured')
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.active = True
        self.activate()
        self.get_logger().info('active')
        return super().on_activate(state)

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.active = False
        self.deactivate()
        self.get_logger().info('inactive')
        return super().on_deactivate(state)

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.cleanup()
        self._destroy_configured()
        if self.stamp_clock is not None:    # the next run's stamps may start again at 0
            self.stamp_clock.reset()
        self.get_logger().info('cleaned up: unconfigured')
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        if self.active:
            self.active = False
            self.deactivate()
        if state.label != 'unconfigured':
            self.cleanup()
        self._destroy_configured()
        return TransitionCallbackReturn.SUCCESS

    def on_error(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.active = False
        self.deactivate()
        self._destroy_configured()
        return TransitionCallbackReturn.SUCCESS

    # -- start-up ------------------------------------------------------------------------
    def autostart(self) -> None:
        """Configure and activate when ``autostart`` is true.

        ValueError with the reason if the configuration fails (a standalone node then exits 2).
        """
        if not self.get_parameter(AUTOSTART).value:
            self.get_logger().info('unconfigured: waiting for lifecycle transitions')
            return
        self.configure_error = None
        if self.trigger_configure() != TransitionCallbackReturn.SUCCESS:
            raise ValueError(self.configure_error or 'configure failed (see the log above)')
        self.trigger_activate()
