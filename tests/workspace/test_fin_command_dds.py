"""Two OS processes exchange a robcutt_msgs/FinCommand over DDS."""
import subprocess
import sys
import textwrap
import time

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor

from robcutt_common import topics
from robcutt_msgs.msg import FinCommand

PUBLISHER = textwrap.dedent("""
    import sys, time
    import rclpy
    from robcutt_common import topics
    from robcutt_msgs.msg import FinCommand
    rclpy.init()
    node = rclpy.create_node('fin_command_test_publisher')
    pub = node.create_publisher(FinCommand, sys.argv[1], 10)
    msg = FinCommand()
    msg.header.frame_id = topics.BODY_FRAME
    msg.header.stamp.sec, msg.header.stamp.nanosec = 12, 345
    msg.freq_left, msg.freq_right = 1.25, -0.75
    msg.amplitude, msg.phase, msg.deflection = 0.5236, 0.7854, -0.2618
    msg.mode = FinCommand.MODE_SAFE
    deadline = time.monotonic() + 20.0
    while time.monotonic() < deadline:
        pub.publish(msg)
        rclpy.spin_once(node, timeout_sec=0.05)
    rclpy.shutdown()
""")


def test_fin_command_crosses_processes(context):
    topic = f'fin_command_dds_test_{int(time.time() * 1e6)}'
    publisher = subprocess.Popen([sys.executable, '-c', PUBLISHER, topic])
    try:
        node = rclpy.create_node('fin_command_test_receiver', context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        received = []
        node.create_subscription(FinCommand, topic, received.append, 10)
        deadline = time.monotonic() + 15.0
        while not received and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.1)
            assert publisher.poll() is None, 'publisher process died'
        assert received, 'no FinCommand received from the publisher process within 15 s'
        msg = received[0]
        assert msg.header.frame_id == topics.BODY_FRAME
        assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (12, 345)
        assert msg.freq_left == pytest.approx(1.25, abs=0)
        assert msg.freq_right == pytest.approx(-0.75, abs=0)
        assert msg.amplitude == pytest.approx(0.5236, abs=0)
        assert msg.phase == pytest.approx(0.7854, abs=0)
        assert msg.deflection == pytest.approx(-0.2618, abs=0)
        assert msg.mode == FinCommand.MODE_SAFE
    finally:
        publisher.terminate()
        publisher.wait(timeout=10)
