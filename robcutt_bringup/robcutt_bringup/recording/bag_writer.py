"""A rosbag2 (Jazzy) bag folder with one MCAP file, written without rosbag2.

Writes the layout that ``ros2 bag record -s mcap`` makes and rosbags / mcap readers expect
(``<bag>/<bag>_0.mcap`` and ``<bag>/metadata.yaml``, version 9). :meth:`BagWriter.write`
queues the bytes; they go into the MCAP writer in batches, once ``chunk_size`` bytes are
queued and at every :meth:`BagWriter.flush`, which also closes the chunk in progress. A
closed chunk survives a SIGKILL; :func:`recover` copies the complete chunks of a killed
writer's file into a finished one. ``metadata.yaml`` is always replaced atomically.

Details: doc/bags.md#the-writer-bag_writer
"""
from __future__ import annotations

import dataclasses
import io
import os
import threading

from mcap.records import Channel, Footer, Message, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer
from robcutt_bringup.recording import msgdef
import yaml

PROFILE = 'ros2'
SCHEMA_ENCODING = 'ros2msg'
MESSAGE_ENCODING = 'cdr'
METADATA_VERSION = 9
ROS_DISTRO = 'jazzy'
LIBRARY = 'robcutt_bringup.recording'
DEFAULT_CHUNK_SIZE = 256 * 1024   # [bytes] uncompressed chunk size before it is closed
_COMPRESSION = {'': CompressionType.NONE, 'none': CompressionType.NONE,
                'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4}


# --- QoS, in rosbag2's metadata format (version 9: policy names as strings) ------------
QOS_KEYS = ('history', 'depth', 'reliability', 'durability', 'deadline', 'lifespan',
            'liveliness', 'liveliness_lease_duration', 'avoid_ros_namespace_conventions')


def _duration_dict(duration) -> dict:
    ns = int(duration.nanoseconds)
    return {'sec': ns // 1_000_000_000, 'nsec': ns % 1_000_000_000}


def qos_profile_dict(qos) -> dict:
    """One rclpy ``QoSProfile`` as rosbag2 Jazzy serializes it (keys in its order).

    Policy values are rmw's names (``keep_last``, ``best_effort``, ``transient_local``,
    ``manual_by_topic``, ``system_default``, ``best_available``, ``unknown``), which are
    rclpy's enum names in lower case; durations are ``{sec, nsec}`` (an infinite one is
    RMW_DURATION_INFINITE, ``{9223372036, 854775807}``).
    """
    return {
        'history': qos.history.name.lower(),
        'depth': int(qos.depth),
        'reliability': qos.reliability.name.lower(),
        'durability': qos.durability.name.lower(),
        'deadline': _duration_dict(qos.deadline),
        'lifespan': _duration_dict(qos.lifespan),
        'liveliness': qos.liveliness.name.lower(),
        'liveliness_lease_duration': _duration_dict(qos.liveliness_lease_duration),
        'avoid_ros_namespace_conventions': bool(qos.avoid_ros_namespace_conventions),
    }


def qos_profile_list(profiles) -> list:
    """Return the offered profiles as a list of :func:`qos_profile_dict` dicts.

    ``profiles`` is a sequence of rclpy ``QoSProfile`` objects or such dicts, or the YAML
    string of the MCAP channel (``''`` means none).
    """
    if isinstance(profiles, str):
        loaded = yaml.safe_load(profiles) if profiles.strip() else []
        if loaded is None:
            loaded = []
        if not isinstance(loaded, list):
            raise ValueError(f'offered_qos_profiles {profiles!r}: not a YAML sequence')
        profiles = loaded
    out = []
    for p in profiles:
        if isinstance(p, dict):
            missing = [k for k in QOS_KEYS if k not in p]
            if missing:
                raise ValueError(f'QoS profile {p!r}: missing {missing}')
            out.append({k: p[k] for k in QOS_KEYS})
        else:
            out.append(qos_profile_dict(p))
    return out


def qos_profiles_yaml(profiles) -> str:
    """Return the MCAP channel's ``offered_qos_profiles`` string: a YAML sequence ('' if none).

    This is what rosbag2 Jazzy's ``serialize_rclcpp_qos_vector`` stores in the channel;
    ``metadata.yaml`` (version 9) holds the same sequence as YAML nodes, not as a string.
    """
    dicts = qos_profile_list(profiles)
    if not dicts:
        return ''
    return yaml.safe_dump(dicts, sort_keys=False, default_flow_style=False).rstrip('\n')


# --- the metadata file ---------------------------------------------------------------
@dataclasses.dataclass
class TopicRecord:
    """What the bag knows of one topic (one MCAP channel)."""

    name: str
    type: str                      # pkg/msg/Type  # noqa: A003 (rosbag2's field name)
    offered_qos_profiles: list     # qos_profile_dict dicts (a string only in the channel)
    type_description_hash: str     # RIHS01_...
    channel_id: int = 0
    message_count: int = 0


def bag_information(file_name: str, topics, start_ns: int | None,
                    end_ns: int | None) -> dict:
    """rosbag2's ``BagMetadata`` of one file, version 9, keys in the order Jazzy writes.

    ``offered_qos_profiles`` is a YAML sequence of QoS maps (from version 9 on; versions
    4 to 8 held a string); this dict is both the ``rosbag2_bagfile_information`` of
    ``metadata.yaml`` and the ``serialized_metadata`` of the MCAP ``rosbag2`` record.
    """
    count = sum(t.message_count for t in topics)
    start = int(start_ns) if count and start_ns is not None else 0
    duration = int(end_ns - start_ns) if count and start_ns is not None else 0
    return {
        'version': METADATA_VERSION,
        'storage_identifier': 'mcap',
        'duration': {'nanoseconds': duration},
        'starting_time': {'nanoseconds_since_epoch': start},
        'message_count': count,
        'topics_with_message_count': [
            {'topic_metadata': {'name': t.name, 'type': t.type,
                                'serialization_format': MESSAGE_ENCODING,
                                'offered_qos_profiles': [dict(q) for q in
                                                         t.offered_qos_profiles],
                                'type_description_hash': t.type_description_hash},
             'message_count': t.message_count}
            for t in topics],
        'compression_format': '',
        'compression_mode': '',
        'relative_file_paths': [file_name],
        'files': [{'path': file_name,
                   'starting_time': {'nanoseconds_since_epoch': start},
                   'duration': {'nanoseconds': duration},
                   'message_count': count}],
        'custom_data': {},
        'ros_distro': ROS_DISTRO,
    }


def metadata_dict(file_name: str, topics, start_ns: int | None, end_ns: int | None) -> dict:
    """``metadata.yaml`` content for one file: ``rosbag2_bagfile_information``, version 9."""
    return {'rosbag2_bagfile_information': bag_information(file_name, topics, start_ns,
                                                           end_ns)}


def serialized_metadata(info: dict) -> str:
    """Return the MCAP ``rosbag2`` record's ``serialized_metadata``.

    The BagMetadata YAML without the ``rosbag2_bagfile_information`` root (rosbag2's
    ``MetadataIo::serialize_metadata``).
    """
    return yaml.safe_dump(info, sort_keys=False, default_flow_style=False)


def write_metadata(bag_path: str, metadata: dict) -> None:
    """Replace ``<bag>/metadata.yaml`` atomically (write a temporary file, rename)."""
    final = os.path.join(bag_path, 'metadata.yaml')
    tmp = final + '.tmp'
    with open(tmp, 'w', encoding='utf-8') as stream:
        yaml.safe_dump(metadata, stream, sort_keys=False, default_flow_style=False)
        stream.flush()
        os.fsync(stream.fileno())
    os.replace(tmp, final)


class _UnbufferedFile(io.IOBase):
    """A write-only file without a user-space buffer, so a written chunk survives SIGKILL.

    Not a ``RawIOBase``: the mcap writer would wrap that in a ``BufferedWriter``.
    """

    def __init__(self, path: str):
        super().__init__()
        self._fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        self._pos = 0

    def writable(self) -> bool:
        return True

    def write(self, data) -> int:
        view = memoryview(data).cast('B')
        total = len(view)
        while view:
            n = os.write(self._fd, view)
            view = view[n:]
        self._pos += total
        return total

    def tell(self) -> int:
        return self._pos

    def flush(self) -> None:   # nothing is buffered here
        pass

    def fsync(self) -> None:
        os.fsync(self._fd)

    def close(self) -> None:
        if not self.closed:
            os.close(self._fd)
        super().close()


class BagWriter:
    """Writes serialized (CDR) messages into a new rosbag2 bag folder.

    >>> with BagWriter('/tmp/run1') as bag:               # doctest: +SKIP
    ...     bag.add_topic('/fin_command', 'robcutt_msgs/msg/FinCommand', [qos_profile])
    ...     bag.write('/fin_command', cdr_bytes, log_time_ns)

    ``write`` takes bytes exactly as received (or ``rclpy.serialization
    .serialize_message``); nothing is decoded. Thread-safe.
    """

    def __init__(self, path: str, *, chunk_size: int = DEFAULT_CHUNK_SIZE,
                 compression: str = 'zstd'):
        if compression not in _COMPRESSION:
            raise ValueError(f'compression = {compression!r}: must be one of '
                             f'{sorted(_COMPRESSION)}')
        if not chunk_size > 0:
            raise ValueError(f'chunk_size = {chunk_size}: must be > 0 bytes')
        path = os.path.abspath(os.fspath(path)).rstrip(os.sep)
        self.path = path
        self.name = os.path.basename(path)
        self.file_name = f'{self.name}_0.mcap'
        self.file_path = os.path.join(path, self.file_name)
        self._chunk_size = int(chunk_size)
        self._compression = _COMPRESSION[compression]
        self._lock = threading.Lock()
        self._topics: dict = {}        # name -> TopicRecord
        self._schemas: dict = {}       # type -> schema id
        self._stream = None
        self._writer = None
        self._start_ns = None
        self._end_ns = None
        self._queued: list = []         # (channel id, log time, data, publish time, sequence)
        self._queued_bytes = 0
        self.closed = False

    # --- life cycle -------------------------------------------------------------------
    def open(self) -> 'BagWriter':  # noqa: A003 (a file-like open/close pair)
        if self._writer is not None or self.closed:
            raise RuntimeError(f'{self.path}: BagWriter.open() called twice')
        if os.path.exists(self.path) and (not os.path.isdir(self.path) or os.listdir(self.path)):
            raise FileExistsError(f'{self.path}: the bag folder exists and is not empty '
                                  '(rosbag2 never overwrites a bag)')
        os.makedirs(self.path, exist_ok=True)
        self._stream = _UnbufferedFile(self.file_path)
        self._writer = Writer(self._stream, chunk_size=self._chunk_size,
                              compression=self._compression)
        self._writer.start(profile=PROFILE, library=LIBRARY)
        write_metadata(self.path, self.metadata())
        return self

    def __enter__(self) -> 'BagWriter':
        return self.open()

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Write the summary and footer (mcap ``finish``) and the final metadata.yaml."""
        with self._lock:
            if self.closed or self._writer is None:
                self.closed = True
                return
            self._write_queued()
            meta = self.metadata()
            # rosbag2's mcap plugin stores the bag information in the file too, so that
            # `ros2 bag info file.mcap` works without metadata.yaml
            self._writer.add_metadata('rosbag2', {
                'serialized_metadata': serialized_metadata(meta['rosbag2_bagfile_information']),
                'ROS_DISTRO': ROS_DISTRO})
            self._writer.finish()
            self._stream.fsync()
            self._stream.close()
            self._writer = None
            self.closed = True
            write_metadata(self.path, meta)

    # --- content ----------------------------------------------------------------------
    def add_topic(self, name: str, type_name: str, offered_qos_profiles=(),
                  type_description_hash: str | None = None,
                  definition: str | None = None) -> TopicRecord:
        """Register a topic (one schema per type, one channel per topic).

        ``offered_qos_profiles``: rclpy ``QoSProfile`` objects, :func:`qos_profile_dict`
        dicts or a channel YAML string; ``type_description_hash`` defaults to the RIHS01
        hash the interface package installed.
        """
        type_name = '{}/msg/{}'.format(*msgdef.split_type_name(type_name))
        offered_qos_profiles = qos_profile_list(offered_qos_profiles)
        with self._lock:
            self._check_open()
            known = self._topics.get(name)
            if known is not None:
                if known.type != type_name:
                    raise ValueError(f'topic {name}: already recorded as {known.type}, '
                                     f'not {type_name}')
                return known
            if type_description_hash is None:
                type_description_hash = msgdef.type_hash(type_name)
            schema_id = self._schemas.get(type_name)
            if schema_id is None:
                text = msgdef.full_definition(type_name) if definition is None else definition
                schema_id = self._writer.register_schema(type_name, SCHEMA_ENCODING,
                                                         text.encode('utf-8'))
                self._schemas[type_name] = schema_id
            channel_id = self._writer.register_channel(
                name, MESSAGE_ENCODING, schema_id,
                {'offered_qos_profiles': qos_profiles_yaml(offered_qos_profiles),
                 'topic_type_hash': type_description_hash})
            record = TopicRecord(name, type_name, offered_qos_profiles, type_description_hash,
                                 channel_id)
            self._topics[name] = record
            meta = self.metadata()
        write_metadata(self.path, meta)
        return record

    def write(self, topic: str, data: bytes, log_time_ns: int,
              publish_time_ns: int | None = None) -> None:
        """Append one serialized message of a registered topic."""
        log_time_ns = int(log_time_ns)
        publish_time_ns = log_time_ns if publish_time_ns is None else int(publish_time_ns)
        with self._lock:
            self._check_open()
            record = self._topics.get(topic)
            if record is None:
                raise KeyError(f'topic {topic!r}: not registered with add_topic()')
            record.message_count += 1
            data = bytes(data)
            self._queued.append((record.channel_id, log_time_ns, data, publish_time_ns,
                                 record.message_count))
            self._queued_bytes += len(data)
            if self._start_ns is None or log_time_ns < self._start_ns:
                self._start_ns = log_time_ns
            if self._end_ns is None or log_time_ns > self._end_ns:
                self._end_ns = log_time_ns
            if self._queued_bytes >= self._chunk_size:
                self._write_queued()

    def _write_queued(self) -> None:
        """Hand the queued messages to the MCAP writer (under the lock)."""
        add = self._writer.add_message
        for channel_id, log_time, data, publish_time, sequence in self._queued:
            add(channel_id, log_time, data, publish_time, sequence=sequence)
        self._queued, self._queued_bytes = [], 0

    def flush(self) -> None:
        """Write what is queued and close the chunk in progress (it reaches the kernel)."""
        with self._lock:
            if self._writer is None:
                return
            self._write_queued()
            self._writer.flush()

    # --- queries ----------------------------------------------------------------------
    @property
    def topics(self) -> dict:
        return dict(self._topics)

    @property
    def counts(self) -> dict:
        """Messages written so far, per topic."""
        return {name: t.message_count for name, t in self._topics.items()}

    @property
    def message_count(self) -> int:
        return sum(t.message_count for t in self._topics.values())

    def metadata(self) -> dict:
        return metadata_dict(self.file_name, list(self._topics.values()), self._start_ns,
                             self._end_ns)

    def _check_open(self) -> None:
        if self._writer is None:
            raise RuntimeError(f'{self.path}: the bag is not open')


# --- recovery after a crash ------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class Recovery:
    """What :func:`recover` found in a bag."""

    counts: dict            # topic -> messages recovered
    complete: bool          # the file had its footer (the writer finished)
    dropped_bytes: int      # bytes after the last complete record (the lost chunk)


@dataclasses.dataclass(frozen=True)
class Scan:
    """The complete records of an MCAP file, in file order."""

    schemas: dict           # id -> mcap Schema
    channels: dict          # id -> mcap Channel
    messages: list          # mcap Message records
    complete: bool          # the footer was found
    dropped_bytes: int      # bytes after the last complete record

    def counts(self) -> dict:
        counts = {c.topic: 0 for c in self.channels.values()}
        for m in self.messages:
            if m.channel_id in self.channels:
                counts[self.channels[m.channel_id].topic] += 1
        return counts


def scan(mcap_path: str) -> Scan:
    """Read an MCAP file, finished or not, up to its first incomplete record."""
    schemas, channels, messages = {}, {}, []
    complete = False
    good_end = 0
    with open(mcap_path, 'rb') as stream:
        size = os.fstat(stream.fileno()).st_size
        reader = StreamReader(stream, skip_magic=False, emit_chunks=False)
        try:
            for record in reader.records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                elif isinstance(record, Message):
                    messages.append(record)
                elif isinstance(record, Footer):
                    complete = True
                good_end = stream.tell()
        except Exception:   # broad on purpose: any torn record ends the scan
            # the first incomplete record (EndOfFile), or a torn chunk (CRC, zstd): the
            # chunk being written when the process died; everything before it is whole
            pass
    return Scan(schemas, channels, messages, complete, max(0, size - good_end))


def recover(bag_path: str) -> Recovery:
    """Make a bag whose writer died (no ``finish()``) readable again.

    Reads the MCAP file record by record up to the first incomplete record, writes every
    complete schema, channel and message into ``<file>.recovering``, renames it over the
    original and rewrites ``metadata.yaml``. A finished bag is left as it is.
    """
    bag_path = os.path.abspath(os.fspath(bag_path)).rstrip(os.sep)
    file_name = bag_file_name(bag_path)
    file_path = os.path.join(bag_path, file_name)
    found = scan(file_path)
    schemas, channels, messages = found.schemas, found.channels, found.messages
    if found.complete:
        return Recovery(found.counts(), True, 0)
    topics = {}
    tmp = file_path + '.recovering'
    if os.path.exists(tmp):
        os.remove(tmp)
    out = _UnbufferedFile(tmp)
    writer = Writer(out, chunk_size=DEFAULT_CHUNK_SIZE)
    writer.start(profile=PROFILE, library=LIBRARY)
    schema_ids = {sid: writer.register_schema(s.name, s.encoding, s.data)
                  for sid, s in schemas.items()}
    channel_ids = {}
    for cid, c in channels.items():
        if c.schema_id not in schema_ids:
            continue
        channel_ids[cid] = writer.register_channel(c.topic, c.message_encoding,
                                                   schema_ids[c.schema_id], c.metadata)
        topics[cid] = TopicRecord(c.topic, schemas[c.schema_id].name,
                                  qos_profile_list(c.metadata.get('offered_qos_profiles', '')),
                                  c.metadata.get('topic_type_hash', ''), channel_ids[cid])
    start = end = None
    for m in messages:
        if m.channel_id not in channel_ids:
            continue
        writer.add_message(channel_ids[m.channel_id], m.log_time, m.data, m.publish_time,
                           m.sequence)
        topics[m.channel_id].message_count += 1
        start = m.log_time if start is None else min(start, m.log_time)
        end = m.log_time if end is None else max(end, m.log_time)
    meta = metadata_dict(file_name, list(topics.values()), start, end)
    writer.add_metadata('rosbag2', {
        'serialized_metadata': serialized_metadata(meta['rosbag2_bagfile_information']),
        'ROS_DISTRO': ROS_DISTRO})
    writer.finish()
    out.fsync()
    out.close()
    os.replace(tmp, file_path)
    write_metadata(bag_path, meta)
    return Recovery({t.name: t.message_count for t in topics.values()}, False,
                    found.dropped_bytes)


def bag_file_name(bag_path: str) -> str:
    meta_path = os.path.join(bag_path, 'metadata.yaml')
    if os.path.isfile(meta_path):
        from robcutt_common.param_files import load_yaml   # the one YAML reader: its limits
        meta = load_yaml(meta_path, 'bag metadata')
        try:
            info = meta['rosbag2_bagfile_information']
            return os.path.basename(str(info['relative_file_paths'][0]))
        except (TypeError, KeyError, IndexError):
            raise ValueError(f'bag metadata {meta_path}: no rosbag2_bagfile_information.'
                             'relative_file_paths') from None
    candidates = sorted(f for f in os.listdir(bag_path) if f.endswith('.mcap'))
    if not candidates:
        raise FileNotFoundError(f'{bag_path}: no .mcap file in the bag folder')
    return candidates[0]
