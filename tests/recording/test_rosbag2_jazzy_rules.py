"""Bags from BagWriter decode under rosbag2 Jazzy's rules (see rosbag2_jazzy.py)."""
import time

import pytest
import rclpy
from rclpy.duration import Duration
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile,
                       ReliabilityPolicy)
from rclpy.serialization import serialize_message
from robcutt_bringup.recording import msgdef
from robcutt_bringup.recording.bag_writer import BagWriter, recover
from robcutt_msgs.msg import FinCommand
from robcutt_ros import qos
import rosbag2_jazzy as jazzy
import yaml

INFINITE = {'sec': 9223372036, 'nsec': 854775807}      # RMW_DURATION_INFINITE
TYPES = ('robcutt_msgs/msg/FinCommand', 'robcutt_msgs/msg/HelicalPath',
         'robcutt_msgs/msg/GuidanceSetpoint', 'robcutt_msgs/msg/ControllerState',
         'nav_msgs/msg/Odometry', 'geometry_msgs/msg/PoseStamped',
         'rosgraph_msgs/msg/Clock', 'visualization_msgs/msg/MarkerArray')


def write_bag(path):
    odd = QoSProfile(history=HistoryPolicy.KEEP_ALL, depth=3,
                     reliability=ReliabilityPolicy.BEST_EFFORT,
                     durability=DurabilityPolicy.VOLATILE,
                     deadline=Duration(nanoseconds=2 ** 63 - 1),
                     lifespan=Duration(seconds=1, nanoseconds=5),
                     liveliness=LivelinessPolicy.MANUAL_BY_TOPIC,
                     liveliness_lease_duration=Duration(seconds=2))
    with BagWriter(path, chunk_size=4096) as bag:
        bag.add_topic('/a/fin_command', 'robcutt_msgs/msg/FinCommand', [qos.CONTROL, odd])
        bag.add_topic('/a/helical_path', 'robcutt_msgs/msg/HelicalPath', [qos.LATCHED])
        bag.add_topic('/a/unused', 'nav_msgs/msg/Odometry', [])
        for i in range(50):
            msg = FinCommand()
            msg.freq_left = float(i)
            bag.write('/a/fin_command', serialize_message(msg), 2_000_000_000 + 50_000_000 * i)
    return path


def test_writer_bag_decodes_with_jazzy_rules(tmp_path):
    info = jazzy.check_bag(write_bag(tmp_path / 'b'))
    assert info['version'] == 9 and info['message_count'] == 50
    assert info['starting_time'] == 2_000_000_000
    assert info['duration'] == 49 * 50_000_000
    topics = {t['topic_metadata']['name']: t for t in info['topics_with_message_count']}
    control, odd = topics['/a/fin_command']['topic_metadata']['offered_qos_profiles']
    assert control == {'history': 'keep_last', 'depth': qos.CONTROL.depth,
                       'reliability': 'reliable', 'durability': 'volatile', 'deadline': 0,
                       'lifespan': 0, 'liveliness': 'system_default',
                       'liveliness_lease_duration': 0,
                       'avoid_ros_namespace_conventions': False}
    assert odd == {'history': 'keep_all', 'depth': 3, 'reliability': 'best_effort',
                   'durability': 'volatile', 'deadline': 2 ** 63 - 1,
                   'lifespan': 1_000_000_005, 'liveliness': 'manual_by_topic',
                   'liveliness_lease_duration': 2_000_000_000,
                   'avoid_ros_namespace_conventions': False}
    (latched,) = topics['/a/helical_path']['topic_metadata']['offered_qos_profiles']
    assert (latched['durability'], latched['depth']) == ('transient_local', 1)
    assert topics['/a/unused']['topic_metadata']['offered_qos_profiles'] == []
    assert topics['/a/unused']['message_count'] == 0


def test_metadata_yaml_holds_qos_as_a_yaml_sequence(tmp_path):
    bag = write_bag(tmp_path / 'b')
    raw = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    entry = raw['topics_with_message_count'][0]['topic_metadata']
    assert isinstance(entry['offered_qos_profiles'], list)
    assert entry['offered_qos_profiles'][1]['deadline'] == INFINITE


def _metadata_text(bag) -> str:
    return (bag / 'metadata.yaml').read_text()


def test_the_old_string_form_is_refused(tmp_path):
    """The checker fails on what the writer produced before (versions 4-8 form)."""
    bag = write_bag(tmp_path / 'b')
    doc = yaml.safe_load(_metadata_text(bag))
    topic = doc['rosbag2_bagfile_information']['topics_with_message_count'][0]
    topic['topic_metadata']['offered_qos_profiles'] = yaml.safe_dump(
        topic['topic_metadata']['offered_qos_profiles'])
    with pytest.raises(jazzy.BadConversion, match='offered_qos_profiles: expected a sequence'):
        jazzy.read_metadata_yaml(yaml.safe_dump(doc, sort_keys=False))


@pytest.mark.parametrize('edit, message', [
    (lambda q: q.update(reliability=1), "'1' is not one of"),          # version <= 8 ints
    (lambda q: q.update(durability='transient'), 'is not one of'),
    (lambda q: q.pop('lifespan'), 'keys'),
    (lambda q: q.update(deadline={'sec': -1, 'nsec': 0}), 'to an integer|outside'),
    (lambda q: q.update(avoid_ros_namespace_conventions='maybe'), 'to bool'),
])
def test_each_qos_field_is_checked(tmp_path, edit, message):
    bag = write_bag(tmp_path / 'b')
    doc = yaml.safe_load(_metadata_text(bag))
    qos_list = doc['rosbag2_bagfile_information']['topics_with_message_count'][0][
        'topic_metadata']['offered_qos_profiles']
    edit(qos_list[0])
    with pytest.raises(jazzy.BadConversion, match=message):
        jazzy.read_metadata_yaml(yaml.safe_dump(doc, sort_keys=False))


@pytest.mark.parametrize('key', ['ros_distro', 'custom_data', 'files', 'compression_mode'])
def test_version_9_field_set_is_required(tmp_path, key):
    doc = yaml.safe_load(_metadata_text(write_bag(tmp_path / 'b')))
    del doc['rosbag2_bagfile_information'][key]
    with pytest.raises(jazzy.BadConversion, match='keys'):
        jazzy.read_metadata_yaml(yaml.safe_dump(doc, sort_keys=False))


def test_mcap_record_alone_describes_the_bag(tmp_path):
    """``ros2 bag info file.mcap`` reads the rosbag2 record: the same BagMetadata."""
    bag = write_bag(tmp_path / 'b')
    in_file = jazzy.read_mcap(str(bag / 'b_0.mcap'))
    assert in_file['metadata'] == jazzy.read_metadata_yaml(_metadata_text(bag))
    assert in_file['ros_distro'] == 'jazzy'
    assert in_file['channels']['/a/fin_command']['message_count'] == 50
    assert [q['reliability'] for q in
            in_file['channels']['/a/fin_command']['offered_qos_profiles']] == \
        ['reliable', 'best_effort']


def test_recovered_bag_decodes_with_jazzy_rules(tmp_path):
    bag = tmp_path / 'r'
    writer = BagWriter(bag, chunk_size=1024).open()
    writer.add_topic('/fc', 'robcutt_msgs/msg/FinCommand', [qos.CONTROL])
    for i in range(200):
        writer.write('/fc', serialize_message(FinCommand()), 10 ** 9 + i)
    writer.flush()
    writer._stream.close()          # the process "died": no summary, no footer
    result = recover(bag)
    assert not result.complete and result.counts == {'/fc': 200}
    info = jazzy.check_bag(bag)
    assert info['message_count'] == 200
    (q,) = info['topics_with_message_count'][0]['topic_metadata']['offered_qos_profiles']
    assert q['reliability'] == 'reliable'


@pytest.mark.parametrize('type_name', TYPES)
def test_rihs01_computed_here_matches_the_installed_hash(type_name):
    assert jazzy.rihs01(jazzy.installed_description(type_name)) == msgdef.type_hash(type_name)


def test_rihs01_matches_what_rclpy_announces(context):
    """The hash a publisher announces in the graph is the one the bag stores."""
    from geometry_msgs.msg import PoseStamped
    from robcutt_msgs.msg import HelicalPath
    from rosgraph_msgs.msg import Clock
    from visualization_msgs.msg import MarkerArray
    classes = {'robcutt_msgs/msg/FinCommand': FinCommand,
               'robcutt_msgs/msg/HelicalPath': HelicalPath,
               'geometry_msgs/msg/PoseStamped': PoseStamped,
               'rosgraph_msgs/msg/Clock': Clock,
               'visualization_msgs/msg/MarkerArray': MarkerArray}
    node = rclpy.create_node('rihs01_probe', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    topics = {t: f'rihs01_{i}_{time.monotonic_ns()}' for i, t in enumerate(classes)}
    for t, cls in classes.items():
        node.create_publisher(cls, topics[t], 1)
    announced = {}
    deadline = time.monotonic() + 10.0
    while len(announced) < len(classes) and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
        for t, name in topics.items():
            infos = node.get_publishers_info_by_topic(name)
            if infos:
                announced[t] = str(infos[0].topic_type_hash)
    assert set(announced) == set(classes)
    for t, h in announced.items():
        assert h == jazzy.rihs01(jazzy.installed_description(t)), t
