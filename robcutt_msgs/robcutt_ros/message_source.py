"""Who sent a message: subscriptions that hand the publisher's GID to their callback.

rclpy (Jazzy) gives a subscription callback the message info without the publisher's GID, although
rmw takes it with every message (``rmw_message_info_t.publisher_gid``).
:class:`SourcedSubscription` takes the serialized message through rcl itself
(``rcl_take_serialized_message``, via ctypes on rclpy's own subscription handle, which
``robcutt_ros.rclpy_private`` holds: rclpy's private API lives there alone) and calls
``callback(msg, source)`` with a :class:`Source`: the publisher's GID and its sequence number.
:class:`PublisherDirectory` maps a GID to the node that owns that publisher (from
``get_publishers_info_by_topic``, whose ``endpoint_gid`` is the same 16 bytes with rmw_fastrtps):
:class:`PublisherGuard`, the input guard of the fin driver and of every managed node's
control-chain input (``robcutt_common.topics.GUARDED``), takes messages from the expected node only
(what it cannot stop: ``doc/security.md``). The subscription is an rclpy ``Waitable``, waited on as
any subscription (checked with the ``SingleThreadedExecutor`` and rclpy's ``EventsExecutor``).
"""
from __future__ import annotations

import ctypes
import dataclasses
import functools
import math
import time

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message
from rclpy.type_support import check_is_valid_msg_type
from rclpy.waitable import NumberOfEntities, Waitable

from robcutt_ros.rclpy_private import RawSubscription

GID_SIZE = 16               # RMW_GID_STORAGE_SIZE in Jazzy's rmw/types.h
RCL_RET_OK = 0
RCL_RET_SUBSCRIPTION_TAKE_FAILED = 401
INITIAL_CAPACITY = 1024     # [bytes] serialized-message buffer (rcl grows it as needed)


class _Gid(ctypes.Structure):
    _fields_ = [('implementation_identifier', ctypes.c_char_p),
                ('data', ctypes.c_uint8 * GID_SIZE)]


class _MessageInfo(ctypes.Structure):          # rmw_message_info_t
    _fields_ = [('source_timestamp', ctypes.c_int64),
                ('received_timestamp', ctypes.c_int64),
                ('publication_sequence_number', ctypes.c_uint64),
                ('reception_sequence_number', ctypes.c_uint64),
                ('publisher_gid', _Gid),
                ('from_intra_process', ctypes.c_bool)]


class _Allocator(ctypes.Structure):            # rcutils_allocator_t
    _fields_ = [('allocate', ctypes.c_void_p), ('deallocate', ctypes.c_void_p),
                ('reallocate', ctypes.c_void_p), ('zero_allocate', ctypes.c_void_p),
                ('state', ctypes.c_void_p)]


class _Uint8Array(ctypes.Structure):           # rcutils_uint8_array_t
    _fields_ = [('buffer', ctypes.POINTER(ctypes.c_uint8)),
                ('buffer_length', ctypes.c_size_t),
                ('buffer_capacity', ctypes.c_size_t),
                ('allocator', _Allocator)]


def _loaded_library(name: str) -> str:
    """Path of a shared library this process has already loaded (rclpy loads rcl)."""
    with open('/proc/self/maps') as maps:
        for line in maps:
            path = line.split()[-1]
            if path.endswith('/' + name):
                return path
    return name


@functools.lru_cache(maxsize=None)
def _libs():
    rcl = ctypes.CDLL(_loaded_library('librcl.so'))
    rcutils = ctypes.CDLL(_loaded_library('librcutils.so'))
    rcl.rcl_take_serialized_message.argtypes = [ctypes.c_void_p, ctypes.POINTER(_Uint8Array),
                                                ctypes.POINTER(_MessageInfo), ctypes.c_void_p]
    rcl.rcl_take_serialized_message.restype = ctypes.c_int32
    rcutils.rcutils_get_default_allocator.restype = _Allocator
    rcutils.rcutils_uint8_array_init.argtypes = [ctypes.POINTER(_Uint8Array), ctypes.c_size_t,
                                                 ctypes.POINTER(_Allocator)]
    rcutils.rcutils_uint8_array_init.restype = ctypes.c_int32
    rcutils.rcutils_uint8_array_fini.argtypes = [ctypes.POINTER(_Uint8Array)]
    rcutils.rcutils_uint8_array_fini.restype = ctypes.c_int32
    return rcl, rcutils


@dataclasses.dataclass(frozen=True)
class Source:
    """Where a message came from."""

    gid: bytes                  # the publisher's GID (16 bytes)
    sequence: int               # its publication sequence number (1, 2, ...)
    source_timestamp: int       # [ns] when it was published (middleware clock)
    received_timestamp: int = 0  # [ns] when it reached this reader (middleware clock)


def gid_bytes(endpoint_gid) -> bytes:
    """Return the GID of a ``TopicEndpointInfo`` as bytes (its list form has 16 or 24 ints)."""
    return bytes(endpoint_gid)[:GID_SIZE]


class SourcedSubscription(Waitable):
    """``node.create_subscription`` whose callback is ``callback(msg, source)``.

    ``raw``: the callback gets the serialized (CDR) bytes instead of the message, as
    ``create_subscription(..., raw=True)``, on either executor (rclpy's EventsExecutor
    cannot hand a plain subscription's callback its message info).
    """

    def __init__(self, node, msg_type, topic: str, qos_profile: QoSProfile, callback,
                 callback_group=None, raw: bool = False):
        super().__init__(callback_group or node.default_callback_group)
        self._node, self.msg_type, self.callback = node, msg_type, callback
        self.raw = raw
        check_is_valid_msg_type(msg_type)       # imports the type support if needed
        self.handle = RawSubscription(node, msg_type, topic, qos_profile)
        self.topic_name = self.handle.topic_name
        self._rcl, rcutils = _libs()
        self._buffer = _Uint8Array()
        allocator = rcutils.rcutils_get_default_allocator()
        if rcutils.rcutils_uint8_array_init(ctypes.byref(self._buffer), INITIAL_CAPACITY,
                                            ctypes.byref(allocator)) != RCL_RET_OK:
            raise MemoryError('rcutils_uint8_array_init failed')
        self._fini = rcutils.rcutils_uint8_array_fini
        self._info = _MessageInfo()
        self._index = None
        node.add_waitable(self)

    # -- Waitable -----------------------------------------------------------------------
    def __enter__(self):
        self.handle.__enter__()

    def __exit__(self, t, v, tb):
        self.handle.__exit__(t, v, tb)

    def get_num_entities(self) -> NumberOfEntities:
        return NumberOfEntities(num_subs=1)

    def add_to_wait_set(self, wait_set) -> None:
        self._index = self.handle.add_to(wait_set)

    def is_ready(self, wait_set) -> bool:
        return self._index is not None and self.handle.is_ready(wait_set, self._index)

    def take_data(self):
        """One message and its source, or None if none is waiting."""
        with self.handle:
            ret = self._rcl.rcl_take_serialized_message(
                self.handle.pointer, ctypes.byref(self._buffer), ctypes.byref(self._info),
                None)
        if ret == RCL_RET_SUBSCRIPTION_TAKE_FAILED:
            return None
        if ret != RCL_RET_OK:
            raise RuntimeError(f'rcl_take_serialized_message on {self.topic_name}: {ret}')
        data = ctypes.string_at(self._buffer.buffer, self._buffer.buffer_length)
        info = self._info
        source = Source(bytes(info.publisher_gid.data), int(info.publication_sequence_number),
                        int(info.source_timestamp), int(info.received_timestamp))
        return (data if self.raw else deserialize_message(data, self.msg_type)), source

    async def execute(self, taken_data) -> None:
        if taken_data is not None:
            self.callback(*taken_data)

    # -- graph and life -----------------------------------------------------------------
    def get_publisher_count(self) -> int:
        """Return the number of publishers matched with this subscription."""
        return self.handle.publisher_count()

    def destroy(self) -> None:
        self._node.remove_waitable(self)
        self.handle.destroy()
        if self._buffer.buffer:
            self._fini(ctypes.byref(self._buffer))


def _named(owner: tuple | None) -> bool:
    """Return True if the graph knows the node.

    rmw_fastrtps names it once that node's participant info arrived, which can be after
    its first message.
    """
    return owner is not None and not owner[1].startswith('_NODE_NAME_UNKNOWN')


class PublisherDirectory:
    """GID -> (node namespace, node name) of the publishers on one topic, from the graph.

    Refreshed on demand: a GID not known (or not named) yet triggers a graph query, at
    most one per ``min_refresh`` s. A GID the graph once named keeps that name
    (``named``): a writer's GID is never reused, and the graph can list a known publisher
    as unnamed for a moment (a participant's discovery information being replaced), which
    must not hold back its messages.
    """

    def __init__(self, node, topic: str, min_refresh: float = 0.05):
        self._node, self.topic = node, topic
        self._owners: dict = {}
        self.named: dict = {}           # gid -> (namespace, name), once named
        self._min_refresh = min_refresh
        self._refreshed = -math.inf

    def refresh(self) -> dict:
        self._owners = {gid_bytes(i.endpoint_gid): (i.node_namespace, i.node_name)
                        for i in self._node.get_publishers_info_by_topic(self.topic)}
        self._refreshed = time.monotonic()
        self.named.update((g, o) for g, o in self._owners.items() if _named(o))
        return self._owners

    def due(self) -> bool:
        """Return True once ``min_refresh`` s passed since the last graph query."""
        return time.monotonic() - self._refreshed >= self._min_refresh

    def owner(self, gid: bytes) -> tuple | None:
        """(namespace, name) of the node publishing with ``gid``.

        None while the graph does not name it.
        """
        if gid not in self.named and self.due():
            self.refresh()
        return self.named.get(gid)

    def publishers(self) -> dict:
        """GID -> (namespace, name) of every publisher the graph names now."""
        return {gid: owner for gid, owner in self.refresh().items() if _named(owner)}


def node_path(owner: tuple | None) -> str:
    """'/ns/name' of a (namespace, name) pair; '<unknown>' for None."""
    if owner is None:
        return '<unknown publisher>'
    namespace, name = owner
    return f'{namespace.rstrip("/")}/{name}'


FOREIGN_POLICIES = ('safe', 'ignore')
ANY_PUBLISHER = '*'       # an allowed-publisher entry: any publisher (no check)
PENDING_RETRY = 0.01      # [s] steady time between re-checks of an unnamed publisher


def resolve_node(name: str, namespace: str) -> str:
    """'/ns/name' of a node name: absolute as given, else in ``namespace``."""
    if name.startswith('/'):
        return name
    return f'{namespace.rstrip("/")}/{name}'


def identity_available() -> bool:
    """Return True if messages can be taken with their publisher's GID (rcl via ctypes)."""
    try:
        _libs()
    except (OSError, AttributeError):
        return False
    return True


class PublisherGuard:
    """Take a topic's messages from the named nodes only (an input of the control chain).

    Every message's publisher GID is looked up in the graph. A message from an allowed
    node goes to ``callback(msg)``; any other is dropped, counted per publisher
    (``dropped``) and logged (an ERROR the first time, then a throttled count). A
    publisher whose node the graph cannot name yet (its node's discovery info is late)
    is re-checked every ``PENDING_RETRY`` s (a steady-clock timer while one waits) for
    ``pending_timeout`` s before its newest message is dropped: a message nobody can
    vouch for is not used.

    ``foreign_present`` says a publisher of another node is on the topic; the owner
    decides what that means for the actuator. It is set, with an ERROR naming that node
    the first time, as soon as a message from it is dropped: that message is the proof,
    so it does not wait for the graph. ``check_graph()`` (called periodically) sets it
    from the graph: an ERROR when a publisher of another node appears, a WARNING when it
    is gone, and ``foreign_present`` while one is listed. ``allowed`` empty or holding
    ``'*'``: no check.

    Without the publisher's identity (``identity`` false: rcl's take cannot be reached
    through ctypes), it fails safe: a plain subscription whose messages are used only
    while the graph shows no publisher but the allowed ones; while another is there
    every message is dropped (counted as ``'<unidentified>'``), so the input goes stale.
    """

    UNIDENTIFIED = '<unidentified>'

    def __init__(self, node, msg_type, topic: str, qos_profile, allowed, callback,
                 pending_timeout: float = 1.0, identity: bool | None = None,
                 callback_group=None):
        self._node, self._callback = node, callback
        names = [n for n in allowed if n]
        self.checked = bool(names) and ANY_PUBLISHER not in names
        self.allowed = {resolve_node(n, node.get_namespace()) for n in names
                        if n != ANY_PUBLISHER}
        self.identity = identity_available() if identity is None else identity
        if self.identity:
            self.subscription = SourcedSubscription(node, msg_type, topic, qos_profile,
                                                    self._on_message, callback_group)
        else:
            # rclpy's own subscription (not a managed node's, which would guard it again)
            self.subscription = Node.create_subscription(
                node, msg_type, topic, self._on_unidentified, qos_profile,
                callback_group=callback_group)
        self.topic = (self.subscription.topic_name if self.identity
                      else node.resolve_topic_name(topic))
        self.directory = PublisherDirectory(node, self.topic)
        self.pending_timeout = pending_timeout
        self.dropped: dict = {}           # '/ns/node' -> messages dropped from it
        self.foreign_present = False
        self._reported: set = set()       # foreign publishers already logged
        self._pending: dict = {}          # gid -> (msg, monotonic arrival)
        self._retry = None                # the timer of check_pending while one waits

    def destroy(self) -> None:
        """Destroy the subscription (once; later calls do nothing)."""
        subscription, self.subscription = self.subscription, None
        if subscription is None:
            return
        self._stop_retry()
        if self.identity:
            subscription.destroy()
        else:
            self._node.destroy_subscription(subscription)

    @property
    def topic_name(self) -> str:
        """Return the resolved topic (as an rclpy subscription's ``topic_name``)."""
        return self.topic

    def get_publisher_count(self) -> int:
        """Return the number of publishers matched with the guarded subscription."""
        return self.subscription.get_publisher_count()

    def foreign(self) -> set:
        """Return the publishers of other nodes seen now (graph) or that sent (messages)."""
        return set(self._reported)

    def _owner_path(self, gid: bytes) -> str | None:
        owner = self.directory.owner(gid)
        return None if owner is None else node_path(owner)

    def _on_message(self, msg, source: Source) -> None:
        if not self.checked:
            self._callback(msg)
            return
        if self._pending:
            self.check_pending()
        path = self._owner_path(source.gid)
        if path is None:
            self._hold(source.gid, msg)
            return
        self._decide(msg, path)

    def _hold(self, gid: bytes, msg) -> None:
        """Keep ``msg`` until the graph names its publisher; re-check on a timer meanwhile."""
        self._pending[gid] = (msg, time.monotonic())
        if self._retry is None:
            self._retry = Node.create_timer(self._node, PENDING_RETRY, self._retry_pending,
                                            clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _retry_pending(self) -> None:
        self.directory.refresh()
        self.check_pending()
        if not self._pending:
            self._stop_retry()

    def _stop_retry(self) -> None:
        timer, self._retry = self._retry, None
        if timer is not None:
            self._node.destroy_timer(timer)

    def _on_unidentified(self, msg) -> None:
        """Fail safe: use a message only while the graph lists allowed publishers only."""
        if not self.checked:
            self._callback(msg)
            return
        if self.directory.due():
            self._report(self._graph_foreign())
        if self.foreign_present:
            self._count(self.UNIDENTIFIED)
            return
        self._callback(msg)

    def _decide(self, msg, path: str) -> None:
        if path in self.allowed:
            self._callback(msg)
            return
        self._count(path)
        self._report(self._reported | {path})     # it sent: it is there, now

    def _count(self, path: str) -> None:
        count = self.dropped.get(path, 0) + 1
        self.dropped[path] = count
        log = self._node.get_logger()
        if count == 1:
            log.error(f'{self.topic} from {path}, not from {sorted(self.allowed)}: dropped')
        else:
            log.warning(f'{self.topic}: dropped {count} messages from {path}',
                        throttle_duration_sec=5.0)

    def check_pending(self) -> None:
        """Decide the messages whose publisher could not be named on arrival."""
        now = time.monotonic()
        for gid, (msg, arrived) in list(self._pending.items()):
            path = self._owner_path(gid)
            if path is None and now - arrived < self.pending_timeout:
                continue
            del self._pending[gid]
            self._decide(msg, path or node_path(None))

    def check_graph(self) -> None:
        """Log a publisher of another node on the topic; keep ``foreign_present``."""
        self.check_pending()
        if not self.checked:
            return
        self._report(self._graph_foreign())

    def _graph_foreign(self) -> set:
        """Return the publishers of other nodes in the graph (unnamed too, without identity)."""
        if self.identity:
            return {node_path(o) for o in self.directory.publishers().values()} - self.allowed
        return {node_path(o if _named(o) else None)
                for o in self.directory.refresh().values()} - self.allowed

    def _report(self, foreign: set) -> None:
        """Make ``foreign`` the foreign publishers now; log who came and who went."""
        log = self._node.get_logger()
        for path in sorted(foreign - self._reported):
            log.error(f'second publisher on {self.topic}: {path}, not one of '
                      f'{sorted(self.allowed)}')
        for path in sorted(self._reported - foreign):
            log.warning(f'{path} no longer publishes on {self.topic}')
        self._reported = foreign
        self.foreign_present = bool(foreign)
