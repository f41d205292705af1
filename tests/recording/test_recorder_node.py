"""The Recorder node as a class, in this process, on its own rclpy Context."""
import time

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from robcutt_bringup.recording.recorder_node import adapted_qos, Recorder
from robcutt_msgs.msg import FinCommand, HelicalPath
from robcutt_ros import qos
from rosbags.highlevel import AnyReader


def test_adapted_qos_follows_rosbag2():
    best_effort = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT)
    q = adapted_qos([qos.LATCHED], 100)
    assert (q.reliability, q.durability, q.depth) == (
        ReliabilityPolicy.RELIABLE, DurabilityPolicy.TRANSIENT_LOCAL, 100)
    q = adapted_qos([qos.LATCHED, qos.CONTROL], 100)
    assert (q.reliability, q.durability) == (ReliabilityPolicy.RELIABLE,
                                             DurabilityPolicy.VOLATILE)
    q = adapted_qos([qos.CONTROL, best_effort], 100)
    assert q.reliability == ReliabilityPolicy.BEST_EFFORT


def spin_until(executor, condition, timeout=15.0):
    deadline = time.monotonic() + timeout
    while not condition() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    return condition()


def test_recorder_class_records_its_namespace(tmp_path, context):
    ns = f'/rec_class_{time.monotonic_ns()}'
    bag = tmp_path / 'class_bag'
    source = rclpy.create_node('source', namespace=ns, context=context)
    fin_pub = source.create_publisher(FinCommand, 'fin_command', qos.CONTROL)
    path_pub = source.create_publisher(HelicalPath, 'helical_path', qos.LATCHED)
    path = HelicalPath()
    path.radius = 1.1
    path_pub.publish(path)
    recorder = Recorder(namespace=ns, context=context, parameter_overrides=[
        Parameter('output', value=str(bag)), Parameter('discovery_period', value=0.1)])
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(source)
    executor.add_node(recorder)
    try:
        assert recorder.params.discovery_period == 0.1 and recorder.params.topics == ()
        assert recorder.describe_parameter('discovery_period').floating_point_range
        assert recorder.wanted(f'{ns}/anything') and not recorder.wanted('/elsewhere/x')
        assert not recorder.wanted('/rosout') and not recorder.wanted(f'{ns}/_hidden')
        assert spin_until(executor, lambda: fin_pub.get_subscription_count() >= 1 and
                          recorder.counts.get(f'{ns}/helical_path') == 1)
        for i in range(25):
            msg = FinCommand()
            msg.freq_left = float(i)
            fin_pub.publish(msg)
        assert spin_until(executor, lambda: recorder.counts.get(f'{ns}/fin_command') == 25)
        recorder.close()
        recorder.close()   # idempotent
        assert recorder.counts == {f'{ns}/fin_command': 25, f'{ns}/helical_path': 1}
    finally:
        executor.shutdown()
        recorder.destroy_node()
        source.destroy_node()
    with AnyReader([bag]) as reader:
        got = {}
        for conn, _, raw in reader.messages():
            got.setdefault(conn.topic, []).append(reader.deserialize(raw, conn.msgtype))
    assert [m.freq_left for m in got[f'{ns}/fin_command']] == [float(i) for i in range(25)]
    assert got[f'{ns}/helical_path'][0].radius == 1.1


def test_clock_ns_decodes_cdr():
    from rclpy.serialization import serialize_message
    from rosgraph_msgs.msg import Clock
    from robcutt_bringup.recording.recorder_node import clock_ns
    msg = Clock()
    msg.clock.sec, msg.clock.nanosec = 151, 300_000_001
    assert clock_ns(serialize_message(msg)) == 151_300_000_001
    with pytest.raises(ValueError, match='12 bytes'):
        clock_ns(b'\x00\x01\x00\x00')


def test_sim_time_holds_messages_until_the_first_clock(tmp_path, context):
    """Before any /clock the sim clock reads 0.

    Such messages wait for the first /clock and are written with its value; later ones get the
    latest clock value.
    """
    from rclpy.serialization import serialize_message
    from rosgraph_msgs.msg import Clock
    from robcutt_bringup.recording.reader import read_messages
    bag = tmp_path / 'held'
    recorder = Recorder(context=context, parameter_overrides=[
        Parameter('output', value=str(bag)), Parameter('use_sim_time', value=True),
        Parameter('topics', value=['/fc'])])
    try:
        assert recorder.sim_time
        recorder.bag.add_topic('/fc', 'robcutt_msgs/msg/FinCommand', [qos.CONTROL])
        cdr = serialize_message(FinCommand())
        recorder._record('/fc', cdr, {})
        recorder._record('/fc', cdr, {})
        assert recorder.counts == {'/fc': 0}                 # held
        clock = Clock()
        clock.clock.sec = 42
        recorder.bag.add_topic('/clock', 'rosgraph_msgs/msg/Clock', [qos.CLOCK])
        recorder._record('/clock', serialize_message(clock), {})
        recorder._record('/fc', cdr, {'source_timestamp': 123})   # DDS wall time: unused
        recorder.close()
    finally:
        recorder.destroy_node()
    times = [(m.topic, m.log_time_ns, m.publish_time_ns) for m in read_messages(bag)]
    assert sorted(times) == sorted([('/fc', 42 * 10 ** 9, 42 * 10 ** 9)] * 3
                                   + [('/clock', 42 * 10 ** 9, 42 * 10 ** 9)])


def test_a_best_effort_clock_is_recorded_too(tmp_path, context):
    """The ClockQoS of rclcpp (and a bag player's clock) is best effort: the recorder follows."""
    from rosgraph_msgs.msg import Clock
    ns = f'/rec_be_{time.monotonic_ns()}'
    source = rclpy.create_node('clock_source', namespace=ns, context=context)
    best_effort = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)
    clock_pub = source.create_publisher(Clock, '/clock', best_effort)
    recorder = Recorder(namespace=ns, context=context, parameter_overrides=[
        Parameter('output', value=str(tmp_path / 'be')), Parameter('use_sim_time', value=True),
        Parameter('discovery_period', value=0.1)])
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(source)
    executor.add_node(recorder)
    sent = [0]

    def tick():
        sent[0] += 1
        msg = Clock()
        msg.clock.sec = 10 + sent[0]
        clock_pub.publish(msg)
        return recorder.counts.get('/clock', 0) >= 3

    try:
        assert spin_until(executor, tick, timeout=20.0), recorder.counts
        recorder.close()
    finally:
        executor.shutdown()
        recorder.destroy_node()
        source.destroy_node()
    from robcutt_bringup.recording.reader import read_messages
    clocks = [m for m in read_messages(tmp_path / 'be') if m.topic == '/clock']
    assert [m.log_time_ns for m in clocks] == [m.msg.clock.sec * 10 ** 9 for m in clocks]
