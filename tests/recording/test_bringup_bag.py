"""A bag from the launcher in lockstep (what ``make run`` records).

Checked by rosbag2 Jazzy's rules, on the sim clock, and decoded in full by rosbags and
mcap-ros2-support.
"""
import subprocess
import warnings

import pytest
from robcutt_bringup.launch.processes import executable_path
from robcutt_bringup.recording.reader import read_messages
from robcutt_bringup.scenario import load_scenario
import rosbag2_jazzy
from rosbags.highlevel import AnyReader

with warnings.catch_warnings():   # its import warns that mcap_ros1.reader is deprecated
    warnings.simplefilter('ignore', DeprecationWarning)
    from mcap_ros2.reader import read_ros2_messages

pytestmark = pytest.mark.graph

SIM_SECONDS = 6.0


@pytest.fixture(scope='module')
def bag(tmp_path_factory):
    tmp = tmp_path_factory.mktemp('bringup_bag')
    bag = tmp / 'bag'
    run = subprocess.run([executable_path('robcutt_bringup', 'bringup'), '--quiet',
                          '--scenario', 'paper_n1', '--clock', 'lockstep',
                          '--time-limit', str(SIM_SECONDS), '--markers',
                          '--record', str(bag), '--run-dir', str(tmp / 'run')],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 3, run.stderr             # 3: the time limit, as asked
    return bag


def test_bag_passes_the_jazzy_rules(bag):
    info = rosbag2_jazzy.check_bag(bag)
    topics = {t['topic_metadata']['name']: t for t in info['topics_with_message_count']}
    for name in ('/clock', '/robcutt/pose', '/robcutt/fin_command', '/robcutt/helical_path',
                 '/robcutt/markers/path', '/robcutt/markers/state'):
        assert topics[name]['message_count'] > 0, name
    (clock_qos,) = topics['/clock']['topic_metadata']['offered_qos_profiles']
    assert (clock_qos['reliability'], clock_qos['durability']) == ('reliable', 'volatile')
    (path_qos,) = topics['/robcutt/markers/path']['topic_metadata']['offered_qos_profiles']
    assert path_qos['durability'] == 'transient_local'


def test_log_times_are_sim_time(bag):
    """Log times follow /clock and the pose stamps, not the wall clock."""
    h = load_scenario('paper_n1').parameters['vehicle']['period']
    clock = list(read_messages(bag, topics=['/clock']))
    values = [m.msg.clock.sec * 10 ** 9 + m.msg.clock.nanosec for m in clock]
    assert [m.log_time_ns for m in clock] == values
    # the launcher stops the run a few steps after the limit
    assert SIM_SECONDS * 1e9 <= values[-1] <= (SIM_SECONDS + 1.0) * 1e9
    step = round(h * 1e9)
    # one step apart; 0 while the vehicle re-sends its first pose until the graph answers
    assert {b - a for a, b in zip(values, values[1:])} <= {0, step}
    info = rosbag2_jazzy.check_bag(bag)
    assert info['duration'] == values[-1] - values[0]
    lags = []
    for m in read_messages(bag, topics=['/robcutt/pose']):
        stamp = m.msg.header.stamp.sec * 10 ** 9 + m.msg.header.stamp.nanosec
        lags.append(m.log_time_ns - stamp)
    # received on the sim clock at its own step: stamped with the newest /clock received
    # before it (sim_stamps), whatever order the recorder took its queues in (before,
    # with the newest /clock *taken*: up to -5 steps under two busy loops). The vehicle
    # publishes /clock before the pose, so the pose's own step, or the one before when
    # the middleware delivered the pose first.
    assert set(lags) <= {0, -step}, sorted(set(lags))
    assert lags.count(0) >= 0.95 * len(lags), lags


def test_every_message_decodes_in_rosbags_and_mcap_ros2(bag):
    info = rosbag2_jazzy.check_bag(bag)
    expected = {t['topic_metadata']['name']: t['message_count']
                for t in info['topics_with_message_count']}
    counts = {}
    with AnyReader([bag]) as reader:
        for conn, _, raw in reader.messages():
            reader.deserialize(raw, conn.msgtype)
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
    assert counts == {k: v for k, v in expected.items() if v}
    counts = {}
    for m in read_ros2_messages(str(bag / 'bag_0.mcap')):
        assert m.ros_msg is not None
        counts[m.channel.topic] = counts.get(m.channel.topic, 0) + 1
    assert counts == {k: v for k, v in expected.items() if v}


def test_applied_wrench_is_recorded_at_every_step(bag):
    """The vehicle publishes applied_wrench only while somebody subscribes.

    The recorder does from the first step (the vehicle waits for it), so with the default
    decimation (1) the bag has one per step: stamps k * h for every step k made.
    """
    h = round(load_scenario('paper_n1').parameters['vehicle']['period'] * 1e9)

    def stamps(topic: str) -> list:
        return sorted({m.msg.header.stamp.sec * 10 ** 9 + m.msg.header.stamp.nanosec
                       for m in read_messages(bag, topics=[topic])})
    truth, wrench = stamps('/robcutt/ground_truth'), stamps('/robcutt/applied_wrench')
    assert truth[0] == 0 and wrench[0] == h          # after the first step
    # one per step, and the last truth's step too (a stop between the step and its
    # state may leave one wrench more)
    assert wrench == [k * h for k in range(1, len(wrench) + 1)]
    assert len(truth) - 1 <= len(wrench) <= len(truth)
    # up to the time limit: the stop may end the recording before it takes the last
    # step's messages (ground_truth alike), so the last wrench is at most one step short
    assert SIM_SECONDS * 1e9 - h <= wrench[-1]
