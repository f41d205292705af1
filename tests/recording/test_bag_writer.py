"""BagWriter, QoS serialization and crash recovery, without a DDS graph."""
from pathlib import Path
import signal
import subprocess
import sys
import textwrap
import warnings

from nav_msgs.msg import Odometry
import pytest
from rclpy.duration import Duration
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from robcutt_bringup.recording.bag_writer import (BagWriter, qos_profile_dict,
                                                  qos_profiles_yaml, recover, scan)
from robcutt_bringup.recording.reader import bag_topics, read_messages
from robcutt_msgs.msg import FinCommand
from robcutt_ros import qos
from rosbags.highlevel import AnyReader
from rosbags.interfaces import QosDurability, QosHistory, QosReliability
import yaml

with warnings.catch_warnings():   # its import warns that mcap_ros1.reader is deprecated
    warnings.simplefilter('ignore', DeprecationWarning)
    from mcap_ros2.reader import read_ros2_messages


def fin(i: int) -> FinCommand:
    msg = FinCommand()
    msg.header.stamp.sec = i
    msg.freq_left, msg.deflection = float(i), -0.001 * i
    return msg


def test_qos_yaml_is_rosbag2_jazzy_format():
    infinite = Duration(nanoseconds=2 ** 63 - 1)
    profile = QoSProfile(depth=7, reliability=ReliabilityPolicy.BEST_EFFORT, deadline=infinite)
    d = qos_profile_dict(profile)
    assert list(d) == ['history', 'depth', 'reliability', 'durability', 'deadline', 'lifespan',
                       'liveliness', 'liveliness_lease_duration',
                       'avoid_ros_namespace_conventions']
    assert (d['history'], d['depth'], d['reliability'], d['durability']) == \
        ('keep_last', 7, 'best_effort', 'volatile')
    assert d['deadline'] == {'sec': 9223372036, 'nsec': 854775807}   # RMW_DURATION_INFINITE
    text = qos_profiles_yaml([profile, qos.LATCHED])
    assert yaml.safe_load(text) == [d, qos_profile_dict(qos.LATCHED)]
    assert qos_profiles_yaml([]) == ''


def test_round_trip_readable_by_rosbags_and_mcap(tmp_path):
    bag = tmp_path / 'unit'
    with BagWriter(bag, chunk_size=4096) as writer:
        writer.add_topic('/a/fin_command', 'robcutt_msgs/msg/FinCommand', [qos.CONTROL])
        writer.add_topic('/a/odom', 'nav_msgs/Odometry', qos_profiles_yaml([qos.LATCHED]))
        writer.add_topic('/a/empty', 'robcutt_msgs/msg/FinCommand', [qos.CONTROL])
        for i in range(300):
            writer.write('/a/fin_command', serialize_message(fin(i)), 1_000 + 10 * i)
        odom = Odometry()
        odom.pose.pose.position.z = 0.6
        writer.write('/a/odom', serialize_message(odom), 500, publish_time_ns=400)
        assert writer.counts == {'/a/fin_command': 300, '/a/odom': 1, '/a/empty': 0}
    info = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert info['message_count'] == 301
    assert info['starting_time']['nanoseconds_since_epoch'] == 500
    assert info['duration']['nanoseconds'] == 1_000 + 10 * 299 - 500
    assert bag_topics(bag) == {'/a/fin_command': 'robcutt_msgs/msg/FinCommand',
                               '/a/odom': 'nav_msgs/msg/Odometry',
                               '/a/empty': 'robcutt_msgs/msg/FinCommand'}

    with AnyReader([Path(bag)]) as reader:
        conns = {c.topic: c for c in reader.connections}
        assert {t: c.msgcount for t, c in conns.items()} == \
            {'/a/fin_command': 300, '/a/odom': 1, '/a/empty': 0}
        (q,) = conns['/a/odom'].ext.offered_qos_profiles
        assert (q.history, q.depth, q.reliability, q.durability) == (
            QosHistory.KEEP_LAST, 1, QosReliability.RELIABLE, QosDurability.TRANSIENT_LOCAL)
        decoded = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages()]
    assert decoded[0].pose.pose.position.z == 0.6     # log-time order: odom first
    assert [m.freq_left for m in decoded[1:]] == [float(i) for i in range(300)]

    msgs = list(read_ros2_messages(str(bag / 'unit_0.mcap')))
    assert len(msgs) == 301
    assert (msgs[0].log_time_ns, msgs[0].publish_time_ns) == (500, 400)
    ours = list(read_messages(bag, topics=['/a/fin_command']))
    assert [m.msg.deflection for m in ours] == pytest.approx([-0.001 * i for i in range(300)])
    assert all(isinstance(m.msg, FinCommand) for m in ours)


def test_misuse_is_refused(tmp_path):
    bag = tmp_path / 'b'
    with BagWriter(bag) as writer:
        writer.add_topic('/x', 'robcutt_msgs/msg/FinCommand')
        with pytest.raises(ValueError, match='already recorded'):
            writer.add_topic('/x', 'nav_msgs/msg/Odometry')
        with pytest.raises(KeyError, match='not registered'):
            writer.write('/y', b'', 0)
    with pytest.raises(FileExistsError, match='not empty'):
        BagWriter(bag).open()
    with pytest.raises(RuntimeError, match='not open'):
        writer.write('/x', b'', 0)
    with pytest.raises(ValueError, match='compression'):
        BagWriter(tmp_path / 'c', compression='gzip')


def test_empty_bag_opens(tmp_path):
    BagWriter(tmp_path / 'empty').open().close()
    with AnyReader([tmp_path / 'empty']) as reader:
        assert list(reader.messages()) == []


KILLED_WRITER = textwrap.dedent("""
    import os, signal, sys
    from rclpy.serialization import serialize_message
    from robcutt_bringup.recording.bag_writer import BagWriter
    from robcutt_msgs.msg import FinCommand
    bag = BagWriter(sys.argv[1], chunk_size=2048).open()
    bag.add_topic('/fc', 'robcutt_msgs/msg/FinCommand', '')
    for i in range(500):
        msg = FinCommand()
        msg.freq_left = float(i)
        bag.write('/fc', serialize_message(msg), 10**9 + i)
        if i == 299:
            bag.flush()
    os.kill(os.getpid(), signal.SIGKILL)
""")


def test_sigkilled_writer_keeps_its_closed_chunks(tmp_path):
    bag = tmp_path / 'killed'
    proc = subprocess.run([sys.executable, '-c', KILLED_WRITER, str(bag)], timeout=60)
    assert proc.returncode == -signal.SIGKILL
    found = scan(bag / 'killed_0.mcap')
    assert not found.complete
    # 300 flushed, then 2 KiB chunks closed by size; only the open chunk is lost
    assert 300 <= found.counts()['/fc'] < 500
    with pytest.raises(Exception, match='magic'):
        with AnyReader([bag]) as reader:
            list(reader.messages())
    result = recover(bag)
    assert result.counts == found.counts() and not result.complete
    with AnyReader([bag]) as reader:
        values = [reader.deserialize(raw, c.msgtype).freq_left for c, _, raw in reader.messages()]
    assert values == [float(i) for i in range(found.counts()['/fc'])]
    assert recover(bag).complete      # a finished bag is left alone
