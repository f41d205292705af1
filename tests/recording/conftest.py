"""Processes and helpers of the recording tests.

The publisher runs as its own OS process and obeys commands on stdin, one per line,
answering one JSON line on stdout:

    (start)              -> {"ready": true} once the recorder subscribed to all topics
    publish N            -> N FinCommand and N Odometry (running index i: freq_left = i,
                            position.x = i); waits until the recorder acknowledged them
    burst HZ SECONDS     -> FinCommand at HZ for SECONDS on the burst topic
    quit

All topics live under a namespace unique to the test.
"""
import json
import os
import select
import signal
import subprocess
import sys
import textwrap
import time

import pytest

PUBLISHER = textwrap.dedent("""
    import json, sys, time
    import rclpy
    from nav_msgs.msg import Odometry
    from rosgraph_msgs.msg import Clock
    from robcutt_common import topics
    from robcutt_ros import qos
    from robcutt_msgs.msg import FinCommand, HelicalPath

    ns, wait_for = sys.argv[1], sys.argv[2].split(',')
    rclpy.init()
    node = rclpy.create_node('recording_test_publisher', namespace=ns)
    path_pub = node.create_publisher(HelicalPath, 'helical_path', qos.LATCHED)
    fin_pub = node.create_publisher(FinCommand, 'fin_command', qos.CONTROL)
    odom_pub = node.create_publisher(Odometry, 'ground_truth', qos.CONTROL)
    burst_pub = node.create_publisher(FinCommand, 'burst', qos.CONTROL)
    clock_pub = None
    pubs = {'helical_path': path_pub, 'fin_command': fin_pub, 'ground_truth': odom_pub,
            'burst': burst_pub}
    path = HelicalPath()
    path.header.frame_id = topics.EARTH_FRAME
    path.axis.x, path.axis.y = 2.3, 2.0
    path.radius, path.turns, path.alpha = 1.1, 2, 1.0471975511965976
    path.handedness = HelicalPath.LEFT_HANDED
    path_pub.publish(path)

    def say(**kw):
        sys.stdout.write(json.dumps(kw) + '\\n')
        sys.stdout.flush()

    deadline = time.monotonic() + 20.0
    while any(pubs[t].get_subscription_count() < 1 for t in wait_for):
        if time.monotonic() > deadline:
            say(ready=False)
            sys.exit(3)
        time.sleep(0.02)
    say(ready=True)
    published = {'fin_command': 0, 'ground_truth': 0, 'burst': 0}
    for line in sys.stdin:
        cmd = line.split()
        if not cmd or cmd[0] == 'quit':
            break
        if cmd[0] == 'publish':
            for _ in range(int(cmd[1])):
                i = published['fin_command']
                fin = FinCommand()
                fin.header.stamp.sec, fin.header.stamp.nanosec = 100 + i, 7
                fin.header.frame_id = topics.BODY_FRAME
                fin.freq_left, fin.freq_right = float(i), -0.5 * i
                fin.amplitude, fin.phase, fin.deflection = 0.5236, 0.7854, -0.01 * i
                fin.mode = FinCommand.MODE_TRACKING
                fin_pub.publish(fin)
                odom = Odometry()
                odom.header.stamp.sec = 100 + i
                odom.header.frame_id, odom.child_frame_id = topics.EARTH_FRAME, topics.BODY_FRAME
                odom.pose.pose.position.x = float(i)
                odom.pose.covariance[35] = 0.25
                odom.twist.twist.linear.x = 0.1
                odom_pub.publish(odom)
                published['fin_command'] += 1
                published['ground_truth'] += 1
        elif cmd[0] == 'lockstep':
            # a sim clock: /clock at t0 + k*dt, then a FinCommand stamped with it
            n, t0_ns, dt_ns = int(cmd[1]), int(cmd[2]), int(cmd[3])
            if clock_pub is None:
                clock_pub = node.create_publisher(Clock, '/clock', qos.CLOCK)
                pubs['clock'] = clock_pub
                deadline = time.monotonic() + 20.0
                # the recorder's /clock subscription and its clock's (use_sim_time)
                while clock_pub.get_subscription_count() < 2:
                    if time.monotonic() > deadline:
                        say(ready=False)
                        sys.exit(3)
                    time.sleep(0.02)
            for k in range(n):
                t = t0_ns + k * dt_ns
                clock = Clock()
                clock.clock.sec, clock.clock.nanosec = divmod(t, 1_000_000_000)
                clock_pub.publish(clock)
                time.sleep(0.005)     # pacing, as a vehicle steps (acks take ~3 s each)
                i = published['fin_command']
                fin = FinCommand()
                fin.header.stamp.sec, fin.header.stamp.nanosec = divmod(t, 1_000_000_000)
                fin.freq_left = float(i)
                fin_pub.publish(fin)
                time.sleep(0.005)
                published['fin_command'] += 1
        elif cmd[0] == 'burst':
            hz, seconds = float(cmd[1]), float(cmd[2])
            n = int(round(hz * seconds))
            t0 = time.perf_counter()
            for k in range(n):
                while time.perf_counter() < t0 + k / hz:   # pace at hz
                    time.sleep(0.0002)
                msg = FinCommand()
                msg.freq_left = float(published['burst'])
                burst_pub.publish(msg)
                published['burst'] += 1
        acked = all(p.wait_for_all_acked(rclpy.duration.Duration(seconds=10.0))
                    for p in pubs.values())
        say(published=published, acked=acked)
    node.destroy_node()
    rclpy.shutdown()
""")


class LineReader:
    """Reads JSON lines from a process' stdout with a deadline (no fixed sleeps)."""

    def __init__(self, proc):
        self.proc = proc
        self.buffer = b''

    def read(self, timeout: float) -> dict:
        deadline = time.monotonic() + timeout
        while b'\n' not in self.buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                raise AssertionError(f'no answer from the publisher within {timeout} s')
            ready, _, _ = select.select([self.proc.stdout], [], [], min(left, 0.2))
            if ready:
                chunk = os.read(self.proc.stdout.fileno(), 65536)
                if not chunk:
                    raise AssertionError(f'publisher exited, code {self.proc.wait(5)}')
                self.buffer += chunk
        line, self.buffer = self.buffer.split(b'\n', 1)
        return json.loads(line)


class Publisher:
    def __init__(self, ns: str, wait_for: list):
        self.proc = subprocess.Popen([sys.executable, '-c', PUBLISHER, ns, ','.join(wait_for)],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE)
        self.lines = LineReader(self.proc)

    def command(self, text: str, timeout: float = 20.0) -> dict:
        self.proc.stdin.write(text.encode() + b'\n')
        self.proc.stdin.flush()
        return self.lines.read(timeout)

    def stop(self) -> int:
        if self.proc.poll() is None:
            try:
                self.proc.stdin.write(b'quit\n')
                self.proc.stdin.close()
            except BrokenPipeError:
                pass
            try:
                return self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
        return self.proc.wait(timeout=10)


class RecorderProcess:
    """``python -m robcutt_bringup.recording.recorder_node`` with its log in a file."""

    def __init__(self, output, log_path, params: dict, ns: str | None = None):
        args = [sys.executable, '-m', 'robcutt_bringup.recording.recorder_node', '--ros-args']
        if ns:
            args += ['-r', f'__ns:={ns}']
        args += ['-p', f'output:={output}']
        for key, value in params.items():
            args += ['-p', f'{key}:={value}']
        self.log_path = log_path
        self._log = open(log_path, 'wb')
        self.proc = subprocess.Popen(args, stdout=self._log, stderr=subprocess.STDOUT)

    def stop(self, sig=signal.SIGINT, timeout: float = 20.0) -> int:
        self.proc.send_signal(sig)
        try:
            return self.proc.wait(timeout=timeout)
        finally:
            self._log.close()

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(timeout=10)
        self._log.close()

    @property
    def log(self) -> str:
        with open(self.log_path, encoding='utf-8', errors='replace') as stream:
            return stream.read()


@pytest.fixture
def namespace(request):
    name = ''.join(c if c.isalnum() else '_' for c in request.node.name)[:40]
    return f'/rec_{name}_{os.getpid()}_{time.monotonic_ns() % 10**9}'


@pytest.fixture
def processes():
    """Start publishers and recorders; whatever a test leaves running is ended."""
    started = []

    class Factory:
        @staticmethod
        def publisher(ns, wait_for):
            p = Publisher(ns, wait_for)
            started.append(p)
            return p

        @staticmethod
        def recorder(output, log_path, params, ns=None):
            r = RecorderProcess(output, log_path, params, ns)
            started.append(r)
            return r

    yield Factory
    for p in started:
        if isinstance(p, Publisher):
            p.stop()
        else:
            p.kill()
