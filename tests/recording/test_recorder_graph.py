"""The recorder as a real OS process, fed by a publisher process over DDS.

Never compares CDR bytes (rclpy leaves padding uninitialised): decoded values only.
"""
from pathlib import Path
import signal
import time
import warnings

from mcap.reader import make_reader
import pytest
from robcutt_bringup.recording.bag_writer import qos_profile_list, recover, scan
from robcutt_bringup.recording.reader import read_messages
from robcutt_common import topics
import rosbag2_jazzy
from rosbags.highlevel import AnyReader
from rosbags.interfaces import QosDurability, QosReliability
import yaml

with warnings.catch_warnings():   # its import warns that mcap_ros1.reader is deprecated
    warnings.simplefilter('ignore', DeprecationWarning)
    from mcap_ros2.reader import read_ros2_messages

pytestmark = pytest.mark.graph

FIN, ODOM, PATH = 'robcutt_msgs/msg/FinCommand', 'nav_msgs/msg/Odometry', \
    'robcutt_msgs/msg/HelicalPath'
FAST = {'discovery_period': 0.2}


def metadata(bag: Path) -> dict:
    return yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']


def assert_metadata_agrees_with_file(bag: Path) -> dict:
    """Assert metadata.yaml states exactly what the MCAP file holds, by rosbag2 Jazzy's rules too.

    Returns topic -> count.
    """
    rosbag2_jazzy.check_bag(bag)
    info = metadata(bag)
    mcap_path = bag / f'{bag.name}_0.mcap'
    assert info['version'] == 9
    assert info['storage_identifier'] == 'mcap'
    assert info['ros_distro'] == 'jazzy'
    assert info['compression_format'] == '' and info['compression_mode'] == ''
    assert info['relative_file_paths'] == [mcap_path.name]
    assert 'custom_data' in info
    with open(mcap_path, 'rb') as stream:
        reader = make_reader(stream)
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
        times = [m.log_time for _, _, m in reader.iter_messages()]
    channels = {c.topic: c for c in summary.channels.values()}
    counts = {channels[c.topic].topic: summary.statistics.channel_message_counts.get(c.id, 0)
              for c in summary.channels.values()}
    listed = {t['topic_metadata']['name']: t for t in info['topics_with_message_count']}
    assert set(listed) == set(channels)
    for name, entry in listed.items():
        meta, channel = entry['topic_metadata'], channels[name]
        schema = summary.schemas[channel.schema_id]
        assert meta['type'] == schema.name
        assert schema.encoding == 'ros2msg'
        assert channel.message_encoding == 'cdr' == meta['serialization_format']
        assert meta['offered_qos_profiles'] == \
            qos_profile_list(channel.metadata['offered_qos_profiles'])
        assert meta['type_description_hash'] == channel.metadata['topic_type_hash']
        assert meta['type_description_hash'].startswith('RIHS01_')
        assert entry['message_count'] == counts[name]
    assert info['message_count'] == sum(counts.values()) == len(times)
    assert info['starting_time']['nanoseconds_since_epoch'] == min(times)
    assert info['duration']['nanoseconds'] == max(times) - min(times)
    (file_info,) = info['files']
    assert file_info['path'] == mcap_path.name
    assert file_info['message_count'] == len(times)
    assert file_info['starting_time'] == info['starting_time']
    assert file_info['duration'] == info['duration']
    return counts


def rosbags_read(bag: Path) -> dict:
    """Read topic -> (msgtype, [decoded messages]) through rosbags' AnyReader."""
    out = {}
    with AnyReader([bag]) as reader:
        for conn in reader.connections:
            out.setdefault(conn.topic, (conn.msgtype, [], conn))
        for conn, _, raw in reader.messages():
            out[conn.topic][1].append(reader.deserialize(raw, conn.msgtype))
    return out


def assert_fin_values(msgs, indices):
    assert [m.freq_left for m in msgs] == [float(i) for i in indices]
    assert [m.freq_right for m in msgs] == [-0.5 * i for i in indices]
    assert [m.deflection for m in msgs] == pytest.approx([-0.01 * i for i in indices], abs=0)
    assert all(m.amplitude == 0.5236 and m.phase == 0.7854 and m.mode == 0 for m in msgs)
    assert [(m.header.stamp.sec, m.header.stamp.nanosec) for m in msgs] == \
        [(100 + i, 7) for i in indices]
    assert all(m.header.frame_id == topics.BODY_FRAME for m in msgs)


def assert_odom_values(msgs, indices):
    assert [m.pose.pose.position.x for m in msgs] == [float(i) for i in indices]
    assert all(m.pose.covariance[35] == 0.25 and m.twist.twist.linear.x == 0.1
               and m.child_frame_id == topics.BODY_FRAME for m in msgs)


def assert_full_bag(bag: Path, ns: str, n: int, extra_topics=()):
    fin, odom, path = f'{ns}/fin_command', f'{ns}/ground_truth', f'{ns}/helical_path'
    counts = assert_metadata_agrees_with_file(bag)
    assert counts == {fin: n, odom: n, path: 1, **dict.fromkeys(extra_topics, 0)}

    # rosbags, on the bag folder
    read = rosbags_read(bag)
    assert {t: v[0] for t, v in read.items()} == {
        fin: FIN, odom: ODOM, path: PATH, **{t: FIN for t in extra_topics}}
    assert_fin_values(read[fin][1], range(n))
    assert_odom_values(read[odom][1], range(n))
    (helix,) = read[path][1]
    assert (helix.radius, helix.turns, helix.axis.x) == (1.1, 2, 2.3)
    path_qos = read[path][2].ext.offered_qos_profiles
    assert [(q.reliability, q.durability) for q in path_qos] == \
        [(QosReliability.RELIABLE, QosDurability.TRANSIENT_LOCAL)]

    # mcap-ros2-support, on the file
    by_topic = {}
    for m in read_ros2_messages(str(bag / f'{bag.name}_0.mcap')):
        by_topic.setdefault(m.channel.topic, []).append(m)
        assert m.schema.name == {fin: FIN, odom: ODOM, path: PATH}[m.channel.topic]
        assert m.log_time_ns > 0 and m.publish_time_ns > 0
    assert_fin_values([m.ros_msg for m in by_topic[fin]], range(n))
    assert_odom_values([m.ros_msg for m in by_topic[odom]], range(n))
    assert by_topic[path][0].ros_msg.radius == 1.1

    # the schema text is the full definition, nested types included, each once
    schema = by_topic[odom][0].schema.data.decode()
    for dep in ('geometry_msgs/PoseWithCovariance', 'geometry_msgs/TwistWithCovariance',
                'geometry_msgs/Pose', 'geometry_msgs/Point', 'geometry_msgs/Quaternion',
                'geometry_msgs/Vector3', 'std_msgs/Header', 'builtin_interfaces/Time'):
        assert schema.count(f'\n{"=" * 80}\nMSG: {dep}\n') == 1, dep

    # our own reader gives rclpy objects
    ours = [m for m in read_messages(bag) if m.topic == fin]
    assert_fin_values([m.msg for m in ours], range(n))
    assert type(ours[0].msg).__module__.startswith('robcutt_msgs.msg')


def test_round_trip_sigint(tmp_path, namespace, processes):
    n = 150
    topics = [f'{namespace}/{t}' for t in ('fin_command', 'ground_truth', 'helical_path')]
    bag = tmp_path / 'round_trip'
    recorder = processes.recorder(bag, tmp_path / 'recorder.log',
                                  {'topics': '[' + ','.join(topics) + ']', **FAST})
    publisher = processes.publisher(namespace, ['helical_path', 'fin_command', 'ground_truth'])
    assert publisher.lines.read(30)['ready'], recorder.log
    answer = publisher.command(f'publish {n}')
    assert answer['acked'] and answer['published']['fin_command'] == n

    assert recorder.stop(signal.SIGINT) == 0, recorder.log
    assert publisher.stop() == 0
    assert_full_bag(bag, namespace, n)
    assert f'{namespace}/fin_command: {n}' in recorder.log   # the summary at close


def test_sigterm_records_the_namespace_by_discovery(tmp_path, namespace, processes):
    """No topic list: every topic of the recorder's namespace, not /rosout."""
    n = 40
    bag = tmp_path / 'discovered'
    recorder = processes.recorder(bag, tmp_path / 'recorder.log', FAST, ns=namespace)
    publisher = processes.publisher(
        namespace, ['helical_path', 'fin_command', 'ground_truth', 'burst'])
    assert publisher.lines.read(30)['ready'], recorder.log
    assert publisher.command(f'publish {n}')['acked']

    assert recorder.stop(signal.SIGTERM) == 0, recorder.log
    assert publisher.stop() == 0
    assert_full_bag(bag, namespace, n, extra_topics=[f'{namespace}/burst'])


def test_sigkill_loses_at_most_the_open_chunk(tmp_path, namespace, processes):
    """SIGKILL loses at most the open chunk.

    No summary or footer, so readers refuse the file; recover() restores every chunk closed before
    the kill.

    Found: rosbags raises 'File end magic is invalid' (mcap-ros2-support a record-length
    error). After recovery the messages are a prefix of the published ones holding at
    least the first batch (flushed before the kill): either exactly n (the second batch
    was still in the open chunk) or n + m (a flush came between the ack and the kill).
    """
    n, m = 100, 300
    bag = tmp_path / 'killed'
    mcap_path = bag / 'killed_0.mcap'
    fin, odom = f'{namespace}/fin_command', f'{namespace}/ground_truth'
    recorder = processes.recorder(bag, tmp_path / 'recorder.log', {
        'topics': f'[{fin},{odom},{namespace}/helical_path]', 'flush_period': 0.2, **FAST})
    publisher = processes.publisher(namespace, ['helical_path', 'fin_command', 'ground_truth'])
    assert publisher.lines.read(30)['ready'], recorder.log
    assert publisher.command(f'publish {n}')['acked']
    # deadline loop: the flush timer closes the chunk holding the first batch
    deadline = time.monotonic() + 10.0
    while scan(mcap_path).counts().get(fin, 0) < n and time.monotonic() < deadline:
        time.sleep(0.05)
    assert scan(mcap_path).counts() == {fin: n, odom: n, f'{namespace}/helical_path': 1}

    assert publisher.command(f'publish {m}')['acked']
    recorder.kill()                                    # SIGKILL, right after the 2nd batch
    assert recorder.proc.returncode == -signal.SIGKILL
    assert publisher.stop() == 0

    with pytest.raises(Exception, match='magic'):
        rosbags_read(bag)
    result = recover(bag)
    assert not result.complete
    counts = assert_metadata_agrees_with_file(bag)
    assert n <= counts[fin] <= n + m and n <= counts[odom] <= n + m
    read = rosbags_read(bag)
    assert_fin_values(read[fin][1], range(counts[fin]))      # a prefix: nothing in between lost
    assert_odom_values(read[odom][1], range(counts[odom]))
    assert len(list(read_ros2_messages(str(mcap_path)))) == sum(counts.values())
    assert result.counts == counts


def test_burst_1khz_loses_nothing(tmp_path, namespace, processes):
    bag = tmp_path / 'burst'
    topic = f'{namespace}/burst'
    recorder = processes.recorder(bag, tmp_path / 'recorder.log',
                                  {'topics': f'[{topic}]', **FAST})
    publisher = processes.publisher(namespace, ['burst'])
    assert publisher.lines.read(30)['ready'], recorder.log
    answer = publisher.command('burst 1000 3', timeout=30)
    published = answer['published']['burst']
    assert answer['acked'] and published == 3000

    assert recorder.stop(signal.SIGINT) == 0, recorder.log
    assert publisher.stop() == 0
    assert assert_metadata_agrees_with_file(bag) == {topic: published}
    values = [m.msg.freq_left for m in read_messages(bag)]
    assert values == [float(i) for i in range(published)]


def test_sim_time_stamps_and_clock(tmp_path, namespace, processes):
    """With use_sim_time, /clock is recorded and log/publish times are sim time.

    As with ``ros2 bag record --use-sim-time``.
    """
    n, t0, dt = 60, 200 * 10 ** 9, 50_000_000          # sim clock 200 s, 20 Hz
    fin, path = f'{namespace}/fin_command', f'{namespace}/helical_path'
    bag = tmp_path / 'simtime'
    recorder = processes.recorder(bag, tmp_path / 'recorder.log', {
        'topics': f'[{fin},{path}]', 'use_sim_time': 'true', **FAST})
    publisher = processes.publisher(namespace, ['helical_path', 'fin_command'])
    assert publisher.lines.read(30)['ready'], recorder.log
    answer = publisher.command(f'lockstep {n} {t0} {dt}', timeout=60)
    assert answer['acked'] and answer['published']['fin_command'] == n
    assert recorder.stop(signal.SIGINT) == 0, recorder.log
    assert publisher.stop() == 0

    counts = assert_metadata_agrees_with_file(bag)
    assert counts == {'/clock': n, fin: n, path: 1}
    clock_values = [t0 + k * dt for k in range(n)]
    by_topic = {}
    for m in read_messages(bag):
        by_topic.setdefault(m.topic, []).append(m)
    assert [m.log_time_ns for m in by_topic['/clock']] == clock_values
    assert [m.msg.clock.sec * 10 ** 9 + m.msg.clock.nanosec
            for m in by_topic['/clock']] == clock_values
    (helix,) = by_topic[path]
    assert helix.log_time_ns in clock_values            # never 0, the unset sim clock
    stamps = [m.msg.header.stamp.sec * 10 ** 9 + m.msg.header.stamp.nanosec
              for m in by_topic[fin]]
    assert stamps == clock_values
    log_times = [m.log_time_ns for m in by_topic[fin]]
    for m, stamp in zip(by_topic[fin], stamps):
        # the receive time on the sim clock: a /clock value, at most one step before the
        # message's own (taken before its /clock), later when the recorder lags behind
        assert m.log_time_ns in clock_values and m.log_time_ns >= stamp - dt
        assert m.publish_time_ns == m.log_time_ns
    assert log_times == sorted(log_times)
    info = metadata(bag)
    assert info['starting_time']['nanoseconds_since_epoch'] == t0
    assert info['duration']['nanoseconds'] == (n - 1) * dt    # sim seconds, not wall
    assert [m.msg.freq_left for m in by_topic[fin]] == [float(i) for i in range(n)]
