"""A strict decoder of rosbag2 Jazzy bag metadata, for the tests (a plain module).

Modelled on what rosbag2's jazzy branch reads and writes:

* ``rosbag2_storage/include/rosbag2_storage/yaml.hpp``: ``convert<BagMetadata>``,
  ``convert<TopicMetadata>`` (from version 9 ``offered_qos_profiles`` is decoded as a
  YAML *sequence* of QoS maps, for versions 4 to 8 as a string), ``FileInformation``,
  the ``{nanoseconds}`` / ``{nanoseconds_since_epoch}`` maps read ``as<uint64_t>``;
* ``rosbag2_storage/src/rosbag2_storage/qos.cpp``: ``convert<Rosbag2QoS>`` (policies as
  rmw's strings from version 9, durations ``{sec, nsec}`` ``as<uint64_t>``), and
  ``to_rclcpp_qos_vector`` for the MCAP channel's ``offered_qos_profiles`` string;
* ``metadata_io.cpp``: ``metadata.yaml`` holds ``rosbag2_bagfile_information``; the MCAP
  plugin's ``rosbag2`` record holds ``serialize_metadata`` (no root key).

yaml-cpp is stricter than PyYAML: every scalar is text until converted, and
``as<std::string>()`` of a sequence is a "bad conversion" (what Jazzy's ``ros2 bag info``
reported for our old files). So the YAML is loaded with PyYAML's ``BaseLoader`` (all
scalars are strings) and each field is converted here the way yaml-cpp converts it.
Stricter than rosbag2 in one way, on purpose: the key sets must be exactly the ones
rosbag2 Jazzy *writes* (no missing and no extra key), and enum values exactly its names.
"""
from __future__ import annotations

import hashlib
import json
import re

from mcap.reader import make_reader
from mcap.records import Metadata
import yaml

METADATA_VERSION = 9
BAG_KEYS = ('version', 'storage_identifier', 'duration', 'starting_time', 'message_count',
            'topics_with_message_count', 'compression_format', 'compression_mode',
            'relative_file_paths', 'files', 'custom_data', 'ros_distro')
TOPIC_KEYS = ('name', 'type', 'serialization_format', 'offered_qos_profiles',
              'type_description_hash')
FILE_KEYS = ('path', 'starting_time', 'duration', 'message_count')
QOS_KEYS = ('history', 'depth', 'reliability', 'durability', 'deadline', 'lifespan',
            'liveliness', 'liveliness_lease_duration', 'avoid_ros_namespace_conventions')
# rmw_qos_*_policy_to_str, plus 'unknown' that rosbag2 writes for *_UNKNOWN
HISTORY = ('system_default', 'keep_last', 'keep_all', 'unknown')
RELIABILITY = ('system_default', 'reliable', 'best_effort', 'best_available', 'unknown')
DURABILITY = ('system_default', 'transient_local', 'volatile', 'best_available', 'unknown')
LIVELINESS = ('system_default', 'automatic', 'manual_by_topic', 'best_available', 'unknown')
RIHS01 = re.compile(r'^RIHS01_[0-9a-f]{64}$')


class BadConversion(ValueError):
    """What yaml-cpp throws (``YAML::TypedBadConversion``) or rosbag2 rejects."""


# --- yaml-cpp conversions ------------------------------------------------------------
def _where(path: str) -> str:
    return path or '<root>'


def as_string(node, path: str) -> str:
    if not isinstance(node, str):
        raise BadConversion(f'{_where(path)}: bad conversion to std::string '
                            f'(a {type(node).__name__} node, not a scalar)')
    return node


def as_int(node, path: str, lo: int, hi: int) -> int:
    text = as_string(node, path).strip()
    if not re.fullmatch(r'[-+]?[0-9]+', text):
        raise BadConversion(f'{_where(path)}: bad conversion of {text!r} to an integer')
    value = int(text)
    if not lo <= value <= hi:
        raise BadConversion(f'{_where(path)}: {value} is outside [{lo}, {hi}]')
    return value


def as_uint64(node, path: str) -> int:
    return as_int(node, path, 0, 2 ** 64 - 1)


def as_bool(node, path: str) -> bool:
    text = as_string(node, path)
    # yaml-cpp's convert<bool>: y/n, yes/no, true/false, on/off in lower, UPPER or Title
    for truth, words in ((True, ('y', 'yes', 'true', 'on')),
                         (False, ('n', 'no', 'false', 'off'))):
        if any(text in (w, w.upper(), w.title()) for w in words):
            return truth
    raise BadConversion(f'{_where(path)}: bad conversion of {text!r} to bool')


def as_map(node, path: str, keys) -> dict:
    if not isinstance(node, dict):
        raise BadConversion(f'{_where(path)}: expected a map, got {type(node).__name__}')
    if keys is not None and tuple(node) != tuple(keys):
        raise BadConversion(f'{_where(path)}: keys {list(node)}, rosbag2 Jazzy writes '
                            f'{list(keys)}')
    return node


def as_sequence(node, path: str) -> list:
    if not isinstance(node, list):
        raise BadConversion(f'{_where(path)}: expected a sequence, got '
                            f'{type(node).__name__}')
    return node


def load(text: str):
    """YAML the yaml-cpp way: every scalar stays text."""
    return yaml.load(text, Loader=yaml.BaseLoader)


# --- rosbag2 structures --------------------------------------------------------------
def decode_enum(node, path: str, names) -> str:
    value = as_string(node, path)
    if value not in names:
        raise BadConversion(f'{_where(path)}: {value!r} is not one of {list(names)}')
    return value


def decode_rmw_time(node, path: str) -> int:
    m = as_map(node, path, ('sec', 'nsec'))
    sec, nsec = as_uint64(m['sec'], f'{path}.sec'), as_uint64(m['nsec'], f'{path}.nsec')
    if nsec >= 1_000_000_000 and (sec, nsec) != (0, 0):
        raise BadConversion(f'{path}: nsec {nsec} is not below one second')
    return sec * 1_000_000_000 + nsec


def decode_qos(node, path: str) -> dict:
    m = as_map(node, path, QOS_KEYS)
    return {
        'history': decode_enum(m['history'], f'{path}.history', HISTORY),
        'depth': as_int(m['depth'], f'{path}.depth', -2 ** 31, 2 ** 31 - 1),
        'reliability': decode_enum(m['reliability'], f'{path}.reliability', RELIABILITY),
        'durability': decode_enum(m['durability'], f'{path}.durability', DURABILITY),
        'deadline': decode_rmw_time(m['deadline'], f'{path}.deadline'),
        'lifespan': decode_rmw_time(m['lifespan'], f'{path}.lifespan'),
        'liveliness': decode_enum(m['liveliness'], f'{path}.liveliness', LIVELINESS),
        'liveliness_lease_duration': decode_rmw_time(
            m['liveliness_lease_duration'], f'{path}.liveliness_lease_duration'),
        'avoid_ros_namespace_conventions': as_bool(
            m['avoid_ros_namespace_conventions'], f'{path}.avoid_ros_namespace_conventions'),
    }


def decode_qos_sequence(node, path: str) -> list:
    return [decode_qos(q, f'{path}[{i}]') for i, q in enumerate(as_sequence(node, path))]


def decode_channel_qos(text: str, path: str = 'offered_qos_profiles') -> list:
    """``to_rclcpp_qos_vector(serialized, 9)``: '' is none, otherwise a YAML sequence."""
    if text == '':
        return []
    return decode_qos_sequence(load(text), path)


def decode_topic(node, path: str) -> dict:
    m = as_map(node, path, TOPIC_KEYS)
    h = as_string(m['type_description_hash'], f'{path}.type_description_hash')
    if not RIHS01.match(h):
        raise BadConversion(f'{path}.type_description_hash: {h!r} is not RIHS01_<64 hex>')
    return {'name': as_string(m['name'], f'{path}.name'),
            'type': as_string(m['type'], f'{path}.type'),
            'serialization_format': as_string(m['serialization_format'],
                                              f'{path}.serialization_format'),
            'offered_qos_profiles': decode_qos_sequence(m['offered_qos_profiles'],
                                                        f'{path}.offered_qos_profiles'),
            'type_description_hash': h}


def decode_bag_metadata(node, path: str = '') -> dict:
    """``convert<BagMetadata>::decode`` for version 9, with the exact key set."""
    m = as_map(node, path, BAG_KEYS)
    version = as_int(m['version'], f'{path}.version', -2 ** 31, 2 ** 31 - 1)
    if version != METADATA_VERSION:
        raise BadConversion(f'{path}.version: {version}, expected {METADATA_VERSION}')
    topics = []
    for i, t in enumerate(as_sequence(m['topics_with_message_count'],
                                      f'{path}.topics_with_message_count')):
        tp = f'{path}.topics_with_message_count[{i}]'
        tm = as_map(t, tp, ('topic_metadata', 'message_count'))
        topics.append({'topic_metadata': decode_topic(tm['topic_metadata'],
                                                      f'{tp}.topic_metadata'),
                       'message_count': as_uint64(tm['message_count'],
                                                  f'{tp}.message_count')})
    files = []
    for i, f in enumerate(as_sequence(m['files'], f'{path}.files')):
        fp = f'{path}.files[{i}]'
        fm = as_map(f, fp, FILE_KEYS)
        files.append({
            'path': as_string(fm['path'], f'{fp}.path'),
            'starting_time': as_uint64(as_map(fm['starting_time'], f'{fp}.starting_time',
                                              ('nanoseconds_since_epoch',))[
                'nanoseconds_since_epoch'], f'{fp}.starting_time'),
            'duration': as_uint64(as_map(fm['duration'], f'{fp}.duration',
                                         ('nanoseconds',))['nanoseconds'], f'{fp}.duration'),
            'message_count': as_uint64(fm['message_count'], f'{fp}.message_count')})
    custom = m['custom_data']
    if custom != {} and not isinstance(custom, dict):
        raise BadConversion(f'{path}.custom_data: expected a map')
    return {
        'version': version,
        'storage_identifier': as_string(m['storage_identifier'],
                                        f'{path}.storage_identifier'),
        'duration': as_uint64(as_map(m['duration'], f'{path}.duration',
                                     ('nanoseconds',))['nanoseconds'], f'{path}.duration'),
        'starting_time': as_uint64(as_map(m['starting_time'], f'{path}.starting_time',
                                          ('nanoseconds_since_epoch',))[
            'nanoseconds_since_epoch'], f'{path}.starting_time'),
        'message_count': as_uint64(m['message_count'], f'{path}.message_count'),
        'topics_with_message_count': topics,
        'compression_format': as_string(m['compression_format'],
                                        f'{path}.compression_format'),
        'compression_mode': as_string(m['compression_mode'], f'{path}.compression_mode'),
        'relative_file_paths': [as_string(p, f'{path}.relative_file_paths[{i}]') for i, p in
                                enumerate(as_sequence(m['relative_file_paths'],
                                                      f'{path}.relative_file_paths'))],
        'files': files,
        'custom_data': {as_string(k, f'{path}.custom_data'): as_string(v, f'{path}.{k}')
                        for k, v in custom.items()},
        'ros_distro': as_string(m['ros_distro'], f'{path}.ros_distro'),
    }


def read_metadata_yaml(text: str) -> dict:
    """``MetadataIo::read_metadata``: the file's ``rosbag2_bagfile_information``."""
    root = as_map(load(text), '', ('rosbag2_bagfile_information',))
    return decode_bag_metadata(root['rosbag2_bagfile_information'],
                               'rosbag2_bagfile_information')


def read_mcap(path: str) -> dict:
    """Return what the MCAP storage plugin reads from the file alone (``ros2 bag info x.mcap``).

    Returns ``{'metadata': <the rosbag2 record's BagMetadata>, 'ros_distro': ...,
    'channels': {topic: {'type', 'encoding', 'schema_encoding', 'offered_qos_profiles',
    'type_description_hash', 'message_count'}}}``.
    """
    with open(path, 'rb') as stream:
        reader = make_reader(stream)
        if reader.get_header().profile != 'ros2':
            raise BadConversion(f'{path}: MCAP profile is not ros2')
        summary = reader.get_summary()
    # the plugin finds the record through the summary's metadata index
    indexed = [i for i in summary.metadata_indexes if i.name == 'rosbag2']
    with open(path, 'rb') as stream:
        metadata_records = [r for r in _all_records(stream) if isinstance(r, Metadata)
                            and r.name == 'rosbag2']
    if len(indexed) != 1 or len(metadata_records) != 1:
        raise BadConversion(f'{path}: {len(metadata_records)} rosbag2 metadata records '
                            f'({len(indexed)} indexed), expected one')
    record = metadata_records[0].metadata
    if 'serialized_metadata' not in record:
        raise BadConversion(f'{path}: the rosbag2 record has no serialized_metadata')
    channels = {}
    for c in summary.channels.values():
        schema = summary.schemas[c.schema_id]
        for key in ('offered_qos_profiles', 'topic_type_hash'):
            if key not in c.metadata:
                raise BadConversion(f'{path}: channel {c.topic} has no {key}')
        if not RIHS01.match(c.metadata['topic_type_hash']):
            raise BadConversion(f'{path}: channel {c.topic}: topic_type_hash '
                                f'{c.metadata["topic_type_hash"]!r}')
        channels[c.topic] = {
            'type': schema.name, 'encoding': c.message_encoding,
            'schema_encoding': schema.encoding,
            'offered_qos_profiles': decode_channel_qos(
                c.metadata['offered_qos_profiles'], f'{c.topic}.offered_qos_profiles'),
            'type_description_hash': c.metadata['topic_type_hash'],
            'message_count': summary.statistics.channel_message_counts.get(c.id, 0)}
    return {'metadata': decode_bag_metadata(load(record['serialized_metadata']),
                                            'serialized_metadata'),
            'ros_distro': record.get('ROS_DISTRO'), 'channels': channels}


def _all_records(stream):
    from mcap.stream_reader import StreamReader
    yield from StreamReader(stream, skip_magic=False, emit_chunks=False).records


# --- type description hashes ---------------------------------------------------------
def rihs01(type_description_msg: dict) -> str:
    """RIHS01 of a ``type_description_msg`` (``share/<pkg>/msg/<T>.json``), computed here.

    REP-2011 / rosidl_generator_type_description: sha256 of the JSON of
    ``{type_description, referenced_type_descriptions}`` with every field's
    ``default_value`` removed, keys in their order, separators ``', '`` and ``': '``.
    """
    def strip(td):
        return {'type_name': td['type_name'],
                'fields': [{k: v for k, v in f.items() if k != 'default_value'}
                           for f in td['fields']]}
    hashable = {'type_description': strip(type_description_msg['type_description']),
                'referenced_type_descriptions': [
                    strip(td) for td in type_description_msg['referenced_type_descriptions']]}
    text = json.dumps(hashable, ensure_ascii=True, allow_nan=False, indent=None,
                      separators=(', ', ': '), sort_keys=False)
    return 'RIHS01_' + hashlib.sha256(text.encode('utf-8')).hexdigest()


def installed_description(type_name: str) -> dict:
    """Return the ``type_description_msg`` installed for ``pkg/msg/Type``."""
    from ament_index_python.packages import get_package_share_directory
    package, _, name = type_name.split('/')
    path = f'{get_package_share_directory(package)}/msg/{name}.json'
    with open(path, encoding='utf-8') as stream:
        return json.load(stream)['type_description_msg']


# --- a whole bag ---------------------------------------------------------------------
def check_bag(bag) -> dict:
    """Decode a bag folder with Jazzy's rules and check that its parts agree.

    metadata.yaml and the MCAP ``rosbag2`` record decode to the same BagMetadata; every
    topic's QoS sequence, type hash and count equal its channel's; every type hash is
    the RIHS01 computed here from the installed type description. Returns the decoded
    metadata.yaml.
    """
    import os
    bag = os.fspath(bag)
    with open(os.path.join(bag, 'metadata.yaml'), encoding='utf-8') as stream:
        info = read_metadata_yaml(stream.read())
    (rel,) = info['relative_file_paths']
    in_file = read_mcap(os.path.join(bag, rel))
    if in_file['metadata'] != info:
        raise BadConversion('the MCAP rosbag2 record differs from metadata.yaml')
    if in_file['ros_distro'] != info['ros_distro']:
        raise BadConversion(f"ROS_DISTRO {in_file['ros_distro']!r} != {info['ros_distro']!r}")
    if info['storage_identifier'] != 'mcap' or info['ros_distro'] != 'jazzy':
        raise BadConversion(f"storage {info['storage_identifier']!r}, "
                            f"distro {info['ros_distro']!r}")
    channels = in_file['channels']
    topics = {t['topic_metadata']['name']: t for t in info['topics_with_message_count']}
    if set(topics) != set(channels):
        raise BadConversion(f'topics {sorted(topics)} != channels {sorted(channels)}')
    for name, t in topics.items():
        meta, channel = t['topic_metadata'], channels[name]
        if (meta['type'], meta['serialization_format']) != (channel['type'],
                                                            channel['encoding']):
            raise BadConversion(f'{name}: type/encoding differ from the channel')
        if channel['schema_encoding'] != 'ros2msg' or channel['encoding'] != 'cdr':
            raise BadConversion(f'{name}: schema {channel["schema_encoding"]}, '
                                f'messages {channel["encoding"]}')
        if meta['offered_qos_profiles'] != channel['offered_qos_profiles']:
            raise BadConversion(f'{name}: QoS of metadata.yaml differs from the channel')
        if meta['type_description_hash'] != channel['type_description_hash']:
            raise BadConversion(f'{name}: type hash differs from the channel')
        if t['message_count'] != channel['message_count']:
            raise BadConversion(f'{name}: {t["message_count"]} messages listed, '
                                f'{channel["message_count"]} in the file')
        computed = rihs01(installed_description(meta['type']))
        if meta['type_description_hash'] != computed:
            raise BadConversion(f'{name}: type hash {meta["type_description_hash"]} is not '
                                f'the RIHS01 of {meta["type"]} ({computed})')
    total = sum(t['message_count'] for t in topics.values())
    if info['message_count'] != total:
        raise BadConversion(f"message_count {info['message_count']} != sum {total}")
    (f,) = info['files']
    if (f['path'], f['message_count'], f['starting_time'], f['duration']) != (
            rel, total, info['starting_time'], info['duration']):
        raise BadConversion(f'files[0] {f} disagrees with the bag')
    return info
