"""The ``recorder`` node: records robcutt topics into a rosbag2 (Jazzy) MCAP bag.

Like ``ros2 bag record`` (which this workspace does not have): it discovers the topics every
``discovery_period`` s, subscribes each one raw once it has a publisher, with a QoS adapted
to the publishers', and writes the CDR bytes as received, in batches
(:class:`.bag_writer.BagWriter`). Its time stamps are those of ``ros2 bag record`` (with
``--use-sim-time`` when ``use_sim_time`` is true: :class:`.sim_stamps.SimClockStamper`).
SIGINT and SIGTERM drain the subscriptions and finish the bag; after a SIGKILL
:func:`.bag_writer.recover` makes it readable. ``DESCRIPTION`` below is its ``--help`` text.

Details: doc/bags.md#the-recorder-recorder_node
"""
from __future__ import annotations

import dataclasses
import signal
import sys
import threading
import time

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rclpy.topic_or_service_is_hidden import topic_or_service_is_hidden
from robcutt_bringup.recording import msgdef
from robcutt_bringup.recording.bag_writer import BagWriter, DEFAULT_CHUNK_SIZE
from robcutt_bringup.recording.sim_stamps import SimClockStamper
from robcutt_common import stop_signals
from robcutt_common.output_paths import check_new_folder
from robcutt_ros.message_source import SourcedSubscription
from robcutt_ros.node_main import command_line, dump_stacks_on_sigusr1, run_session


# The --help text.
DESCRIPTION = """\
The ``recorder`` node: records robcutt topics into a rosbag2 (Jazzy) MCAP bag.

Like ``ros2 bag record`` (which this workspace does not have):

* topics are discovered every ``discovery_period`` s (``get_topic_names_and_types``):
  by default every topic in the node's namespace (all topics for ``/``) and the global
  ``/rosout`` and ``/diagnostics`` (the nodes' logs and health), except
  ``/parameter_events`` and hidden topics; or exactly the ``topics`` list;
* a topic is subscribed once it has a publisher, with a QoS adapted to the publishers'
  (rosbag2's rule: reliable if every publisher is reliable, transient local if every
  publisher is, so a latched helical path is still received), keep-last
  ``queue_depth`` deep so a burst loses nothing;
* subscriptions are raw (``message_source.SourcedSubscription``, on either executor):
  the CDR bytes are written as received, with the type hash the publisher announces
  (RIHS01, as ``ros2 bag record`` stores it), in batches (:class:`.bag_writer.BagWriter`).

Time stamps, as ``ros2 bag record`` (with ``--use-sim-time`` when ``use_sim_time`` is
true):

* wall clock (``use_sim_time`` false): log_time is the receive time; publish_time is
  the DDS source timestamp of the sample (rosbag2 Jazzy's send_timestamp) with the
  ``single`` executor; with the ``events`` executor (the default: rclpy's plain raw
  subscription, whose callback gets no message info) it is the receive time too.
* sim clock (``use_sim_time`` true): ``/clock`` is recorded too (subscribed at start-up,
  before its publisher exists, so its first message is not missed; reliable, or best
  effort once a best-effort clock publisher shows up); log_time and
  publish_time are the receive time on the sim clock: the value of the newest ``/clock``
  the middleware received before the message (its ``received_timestamp``), so ``ros2 bag
  play`` replays at the simulated rate. A message waits until a later ``/clock`` has
  been taken from that queue (:class:`.sim_stamps.SimClockStamper`): the executor serves
  the queues in turn, not in arrival order, so "the newest /clock taken" would depend on
  the load. The node's clock (rclpy's time source, a depth-1 subscription) would jump to
  the newest /clock while older messages still wait in their queues. A ``/clock``
  message is stamped with its own value; messages that arrive before the first
  ``/clock`` get its value. The discovery and flush timers run on the steady clock, so
  they work before ``/clock``.

Stopping: SIGINT and SIGTERM stop spinning, take whatever the subscriptions still
hold (a short drain), then finish the MCAP file and ``metadata.yaml`` and log a
per-topic summary. A second signal skips the drain. SIGKILL cannot be handled: the
bag then holds every chunk closed before the kill (chunks are closed at least every
``flush_period`` s, see :mod:`.bag_writer`) and :func:`.bag_writer.recover` makes it
readable.
"""

EXCLUDED_BY_DEFAULT = ('/parameter_events',)
GLOBAL_BY_DEFAULT = ('/rosout', '/diagnostics')   # recorded without a topic list too
CLOCK_TOPIC = '/clock'
CLOCK_TYPE = 'rosgraph_msgs/msg/Clock'
# the QoS of the /clock subscription made before any publisher exists (the vehicle's)
CLOCK_QOS_RELIABILITY = ReliabilityPolicy.RELIABLE


def clock_ns(cdr: bytes) -> int:
    """Return the time [ns] in a CDR-serialized ``rosgraph_msgs/Clock`` (int32 sec, uint32 ns)."""
    if len(cdr) < 12:
        raise ValueError(f'a Clock message has 12 bytes or more, not {len(cdr)}')
    order = 'little' if cdr[1] & 1 else 'big'   # CDR encapsulation: 0x0001 = CDR_LE
    sec = int.from_bytes(cdr[4:8], order, signed=True)
    nsec = int.from_bytes(cdr[8:12], order, signed=False)
    return sec * 1_000_000_000 + nsec


@dataclasses.dataclass(frozen=True)
class RecorderParams:
    """Parameters of the recorder node, read once at start-up."""

    output: str                 # bag folder; '' -> robcutt_<date>-<time> in the cwd
    topics: tuple               # topics to record; () -> every topic of the namespace
    discovery_period: float     # [s] between topic discoveries
    flush_period: float         # [s] longest time a message waits in an open chunk
    queue_depth: int            # keep-last depth of each subscription [messages]
    chunk_size: int             # [bytes] MCAP chunk size
    include_hidden: bool        # also record hidden topics (a token starting with '_')


def adapted_qos(publisher_profiles, depth: int) -> QoSProfile:
    """Return a subscription QoS compatible with every offered profile (rosbag2's rule)."""
    reliable = bool(publisher_profiles) and all(
        p.reliability == ReliabilityPolicy.RELIABLE for p in publisher_profiles)
    latched = bool(publisher_profiles) and all(
        p.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in publisher_profiles)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def announced_hash(publishers) -> str | None:
    """Return the RIHS01 type hash the publishers announce (None: let the bag look it up)."""
    for info in publishers:
        text = str(getattr(info, 'topic_type_hash', '') or '')
        if text.startswith('RIHS01_'):
            return text
    return None


def _events_executor() -> bool:
    """Return True if this process spins rclpy's EventsExecutor (``$ROBCUTT_EXECUTOR``)."""
    import os
    from robcutt_ros.node_main import DEFAULT_EXECUTOR, EXECUTOR_ENV
    return (os.environ.get(EXECUTOR_ENV) or DEFAULT_EXECUTOR) == 'events'


class _Plain:
    """An rclpy subscription with the ``destroy()`` of a SourcedSubscription."""

    def __init__(self, node, subscription):
        self._node, self.subscription = node, subscription

    def destroy(self) -> None:
        self._node.destroy_subscription(self.subscription)


def _info(info, key: str):
    """Return a timestamp of a message's info (a ``Source`` or rclpy's dict), or None."""
    return info.get(key) if isinstance(info, dict) else getattr(info, key, None)


def _frange(lo, hi):
    return [FloatingPointRange(from_value=lo, to_value=hi)]


def _irange(lo, hi):
    return [IntegerRange(from_value=lo, to_value=hi, step=1)]


# (name, default, description, range) of every parameter; read once at start-up.
PARAMETERS = (
    ('output', '', 'bag folder to create (must not exist); empty: robcutt_<date>-<time>', {}),
    ('topics', [''], 'topics to record (relative names resolve in the namespace); '
     "[''] or []: every topic of the namespace", {}),
    ('discovery_period', 1.0, 'period of topic discovery [s]',
     {'floating_point_range': _frange(0.01, 3600.0)}),
    ('flush_period', 0.5, 'longest time a message stays in an open MCAP chunk, i.e. what a '
     'SIGKILL may lose [s]', {'floating_point_range': _frange(0.01, 3600.0)}),
    ('queue_depth', 1000, 'keep-last depth of each subscription [messages]',
     {'integer_range': _irange(1, 1_000_000)}),
    ('chunk_size', DEFAULT_CHUNK_SIZE, 'MCAP chunk size [bytes]',
     {'integer_range': _irange(1024, 1 << 30)}),
    ('include_hidden', False, 'also record hidden topics (a name token starting with an '
     'underscore)', {}),
)


def parameters_help() -> str:
    """Return the parameter list of ``recorder --help``."""
    return ('parameters (ROS 2, set with --ros-args -p NAME:=VALUE):\n' + '\n'.join(
        f'  {name} = {default!r}: {text}' for name, default, text, _ in PARAMETERS))


def default_output() -> str:
    return time.strftime('robcutt_%Y_%m_%d-%H_%M_%S')


class Recorder(Node):
    """Subscribes (raw) to the chosen topics and writes every message into a bag."""

    def __init__(self, node_name: str = 'recorder', **node_kwargs):
        super().__init__(node_name, **node_kwargs)
        self.params = self._declare_parameters()
        output = self.params.output or default_output()
        check_new_folder(output, 'output')      # probed: a ValueError naming it, exit 2
        self.bag = BagWriter(output, chunk_size=self.params.chunk_size).open()
        self._explicit = tuple(self.resolve_topic_name(t) for t in self.params.topics)
        self._subscriptions_by_topic: dict = {}
        self._skipped: dict = {}      # topic -> reason, reported once
        self._closed = False
        self.sim_time = bool(self.get_parameter('use_sim_time').value)
        # sim-clock receive times; a backlog of queue_depth messages spans 4 x as many
        # /clock messages for a topic at a quarter of the clock's rate
        self._stamper = SimClockStamper(history=max(4096, 4 * self.params.queue_depth))
        self._clock_checked = False   # the /clock subscription QoS was adapted
        if self.sim_time:
            self._subscribe_clock()
        self.get_logger().info(
            f'recording to {self.bag.path}: '
            + (f'topics {list(self._explicit)}' if self._explicit
               else f'every topic under {self.get_namespace()}')
            + f', discovery every {self.params.discovery_period} s, chunks closed every '
            f'{self.params.flush_period} s or at {self.params.chunk_size} B, '
            f'queue depth {self.params.queue_depth}, '
            + ('sim-time stamps, /clock recorded' if self.sim_time else 'wall-clock stamps'))
        self.discover()
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._discovery_timer = self.create_timer(self.params.discovery_period, self.discover,
                                                  clock=steady)
        self._flush_timer = self.create_timer(self.params.flush_period, self.bag.flush,
                                              clock=steady)

    def _declare_parameters(self) -> RecorderParams:
        p = {name: self.declare_parameter(name, default, ParameterDescriptor(
                 description=text, read_only=True, **ranges))
             for name, default, text, ranges in PARAMETERS}
        v = {k: param.value for k, param in p.items()}
        return RecorderParams(
            output=str(v['output']), topics=tuple(t for t in (v['topics'] or ()) if t),
            discovery_period=float(v['discovery_period']),
            flush_period=float(v['flush_period']), queue_depth=int(v['queue_depth']),
            chunk_size=int(v['chunk_size']), include_hidden=bool(v['include_hidden']))

    # --- discovery --------------------------------------------------------------------
    def wanted(self, topic: str) -> bool:
        """Whether ``topic`` (a fully qualified name) is to be recorded."""
        if topic == CLOCK_TOPIC and self.sim_time:
            return False     # subscribed at start-up by _subscribe_clock
        if self._explicit:
            return topic in self._explicit
        if topic in EXCLUDED_BY_DEFAULT:
            return False
        if topic in GLOBAL_BY_DEFAULT:
            return True
        if not self.params.include_hidden and topic_or_service_is_hidden(topic):
            return False
        ns = self.get_namespace()
        return ns == '/' or topic.startswith(ns.rstrip('/') + '/')

    def discover(self) -> None:
        """Subscribe to every wanted topic that has a publisher and no subscription yet."""
        if self._closed:
            return
        if self.sim_time and not self._clock_checked:
            self._adapt_clock_qos()
        for topic, types in self.get_topic_names_and_types():
            if topic in self._subscriptions_by_topic or topic in self._skipped:
                continue
            if self.wanted(topic):
                self._subscribe(topic, types)

    def _skip(self, topic: str, reason: str) -> None:
        self._skipped[topic] = reason
        self.get_logger().warning(f'not recording {topic}: {reason}')

    def _subscribe(self, topic: str, types: list) -> None:
        if len(types) != 1:
            self._skip(topic, f'it has several types {types}')
            return
        type_name = types[0]
        publishers = self.get_publishers_info_by_topic(topic)
        if not publishers:
            return   # only subscribers so far: the offered QoS is unknown, retry later
        profiles = [info.qos_profile for info in publishers]
        try:
            msg_class = msgdef.get_message(type_name)
            self.bag.add_topic(topic, type_name, profiles, announced_hash(publishers))
        except (LookupError, ValueError, OSError) as exc:
            self._skip(topic, str(exc))
            return

        qos = adapted_qos(profiles, self.params.queue_depth)
        if not self.sim_time and _events_executor():
            # rclpy's own raw subscription, served by the events executor's C++ loop: it
            # cannot hand the callback its message info, so publish_time is the receive
            # time; a SourcedSubscription (below) takes 2-3x the CPU per message
            def on_bytes(data: bytes) -> None:
                self._record(topic, data, {})
            self._subscriptions_by_topic[topic] = _Plain(self, self.create_subscription(
                msg_class, topic, on_bytes, qos, raw=True))
        else:
            def on_message(data: bytes, source) -> None:
                self._record(topic, data, source)
            self._subscriptions_by_topic[topic] = SourcedSubscription(
                self, msg_class, topic, qos, on_message, raw=True)
        self.get_logger().info(
            f'recording {topic} [{type_name}], {qos.reliability.name.lower()}, '
            f'{qos.durability.name.lower()}')

    # --- time stamps ------------------------------------------------------------------
    def _adapt_clock_qos(self) -> None:
        """Match the /clock subscription's QoS to its publishers, once there are some.

        A best-effort one (rclcpp's ClockQoS, a bag player's clock) does not match the reliable
        subscription, so subscribe best effort.
        """
        publishers = self.get_publishers_info_by_topic(CLOCK_TOPIC)
        if not publishers:
            return
        self._clock_checked = True
        if all(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE for p in publishers):
            return
        self._subscriptions_by_topic.pop(CLOCK_TOPIC).destroy()
        self._subscribe_clock(ReliabilityPolicy.BEST_EFFORT)
        self.get_logger().info(f'{CLOCK_TOPIC} has a best-effort publisher: subscribed '
                               'best effort')

    def _subscribe_clock(self, reliability=CLOCK_QOS_RELIABILITY) -> None:
        """Subscribe to /clock now; the topic enters the bag with its first message."""
        from rosgraph_msgs.msg import Clock as ClockMsg
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=self.params.queue_depth,
                         reliability=reliability, durability=DurabilityPolicy.VOLATILE)

        def on_clock(data: bytes, info) -> None:
            if CLOCK_TOPIC not in self.bag.topics:
                publishers = self.get_publishers_info_by_topic(CLOCK_TOPIC)
                self.bag.add_topic(CLOCK_TOPIC, CLOCK_TYPE,
                                   [p.qos_profile for p in publishers],
                                   announced_hash(publishers))
            self._record(CLOCK_TOPIC, data, info)

        self._subscriptions_by_topic[CLOCK_TOPIC] = SourcedSubscription(
            self, ClockMsg, CLOCK_TOPIC, qos, on_clock, raw=True)

    def _record(self, topic: str, data: bytes, info) -> None:
        """Write one message; ``info``: its ``message_source.Source``, or rclpy's info dict."""
        if not self.sim_time:
            now = self.get_clock().now().nanoseconds
            self.bag.write(topic, data, now, _info(info, 'source_timestamp') or now)
            return
        received = int(_info(info, 'received_timestamp') or 0)
        if topic == CLOCK_TOPIC:
            stamp = clock_ns(data)
            self.bag.write(topic, data, stamp, stamp)
            ready = self._stamper.add_clock(stamp, received)
        else:
            ready = self._stamper.add_message((topic, bytes(data)), received)
            if not self._stamper.started and self._stamper.held == 1000:
                self.get_logger().warning(f'use_sim_time but no {CLOCK_TOPIC} yet: holding '
                                          f'{self._stamper.held} messages until it comes')
        for stamp, (held_topic, held) in ready:
            self.bag.write(held_topic, held, stamp, stamp)

    # --- shutdown ---------------------------------------------------------------------
    @property
    def counts(self) -> dict:
        """Messages recorded so far, per topic."""
        return self.bag.counts

    def drain(self, executor, quiet: float = 0.2, limit: float = 10.0,
              slice_s: float = 0.02) -> None:
        """Spin until ``quiet`` s of spinning brought no message (at most ``limit`` s).

        Quiet is counted in spins that waited their whole ``slice_s`` for nothing, not in
        wall time: the recorder runs niced, and a starved process that was not scheduled
        for ``quiet`` s has not found its queues empty.
        """
        deadline = time.monotonic() + limit
        count, empty = self.bag.message_count, 0
        while time.monotonic() < deadline and empty * slice_s < quiet:
            executor.spin_once(timeout_sec=slice_s)
            if self.bag.message_count != count:
                count, empty = self.bag.message_count, 0
            else:
                empty += 1

    def close(self) -> None:
        """Stop recording, finish the bag and log what it holds. Idempotent."""
        if self._closed:
            return
        self._closed = True
        for timer in (self._discovery_timer, self._flush_timer):
            self.destroy_timer(timer)
        for sub in self._subscriptions_by_topic.values():
            sub.destroy()
        if self.sim_time and self._stamper.held and not self._stamper.started:
            self.get_logger().warning(f'{self._stamper.held} messages arrived but /clock '
                                      'never did: written with time 0')
        for stamp, (held_topic, held) in self._stamper.flush():
            self.bag.write(held_topic, held, stamp, stamp)
        self.bag.close()
        counts = self.bag.counts
        lines = ''.join(f'\n  {topic}: {n}' for topic, n in sorted(counts.items()))
        self.get_logger().info(
            f'closed {self.bag.path}: {sum(counts.values())} messages on {len(counts)} '
            f'topics{lines}')

    def destroy_node(self):
        self.close()
        return super().destroy_node()


def main(args=None) -> int:
    code = command_line('recorder', DESCRIPTION, args, parameters=parameters_help(),
                        exit_codes={2: 'bad argument or parameter, or the bag folder exists'})
    if code is not None:          # --help or a bad argument: no node, no bag folder
        return code
    dump_stacks_on_sigusr1()
    # Our own SIGINT/SIGTERM handling: rclpy's would shut the context down before the
    # subscriptions are drained.
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    stop = threading.Event()

    def on_signal(signum, frame):
        if stop.is_set():
            raise KeyboardInterrupt   # second signal: skip the drain, still finish the bag
        stop.set()

    def spin(node, executor) -> None:
        while not stop.is_set() and rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
        if rclpy.ok():
            node.drain(executor)

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    if stop_signals.received() is not None:   # noted since the entry point's first line
        stop.set()
    try:        # the session destroys the node, which closes the bag
        # no stop deadline: the bag is finished whatever the drain takes (the launcher
        # bounds it with RECORDER_STOP_TIMEOUT)
        return run_session('recorder', Recorder, spin,
                           usage_errors=(FileExistsError, ValueError), stop_deadline=None)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


if __name__ == '__main__':
    sys.exit(main())
