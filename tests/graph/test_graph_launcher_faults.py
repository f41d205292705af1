"""Launcher behaviour under faults: Ctrl-C mid-run, restart policy, a shared domain."""
import json
import os
import signal
import subprocess
import sys
import textwrap
import time

from graph_tools import (bag_stamps, launcher_domain, launcher_pids, sigint_when_tracking,
                         tracking_commands, wait_for_line)
import pytest
from robcutt_bringup.launch.processes import executable_path
from robcutt_bringup.recording.reader import read_messages
from robcutt_bringup.scenario import load_scenario
from robcutt_common.conversions import stamp_to_ns
from robcutt_common.fin import FinSetpoint
from robcutt_common.isolation import claim_domain_id
from robcutt_common.spec import from_mapping
from robcutt_control.allocation.allocator import AllocationParams, FinAllocator
from robcutt_control.allocation.rate_limit import FinRateLimiter
from robcutt_msgs.msg import FinCommand
from rosbags.highlevel import AnyReader

pytestmark = pytest.mark.graph


def _bringup(*args, **kw):
    return subprocess.Popen([executable_path('robcutt_bringup', 'bringup'), '--quiet', *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def test_sigint_mid_run_stops_every_child_promptly_and_the_bag_is_valid(tmp_path, probe):
    """SIGINT mid-run stops every child promptly and the bag is valid.

    Promptly: within the launcher's stop bounds plus 2 s (see test_graph_supervision); the recorder
    is not killed (a finished bag), so it had the time it needed.
    """
    bag = tmp_path / 'bag'
    seen = tracking_commands(probe)
    launcher = _bringup('--scenario', 'paper_n1', '--clock', 'realtime', '--record', str(bag),
                        '--run-dir', str(tmp_path / 'run'), *launcher_domain())
    sigint_when_tracking(launcher, probe, seen, tmp_path / 'run')
    with AnyReader([bag]) as reader:                     # a third-party reader opens it
        counts = {c.topic: c.msgcount for c in reader.connections}

        def stamps(suffix, keep=lambda m: True):
            return bag_stamps(reader, suffix, keep)
        # Commands computed from a pose carry its stamp; the allocation's watchdog, which
        # makes the fins safe once the vehicle has stopped, stamps its command with the time.
        commands = stamps('fin_command', lambda m: m.mode == m.MODE_TRACKING)
        answered = set(stamps('fin_command'))   # tracking, or safe for stale efforts
        # a controller that found its input stale (a loaded machine) says so, and sends
        # no effort for that pose
        skipped = {s for suffix in ('surge/state', 'heading/state', 'depth/state')
                   for s in stamps(suffix, lambda m: m.safe)}
        poses = stamps('pose')
    assert len(commands) >= 40                         # several seconds at 20 Hz
    # nothing lost up to the stop: every pose between the first and the last fin command
    # has its fin command in the bag (or a controller's word that it was stale), and no
    # command lacks its pose
    assert set(commands) <= set(poses)
    between = [p for p in poses if commands[0] <= p <= commands[-1]]
    unanswered = [p for p in between if p not in answered and p not in skipped]
    assert unanswered == [], f'{len(unanswered)} of {len(between)} poses'
    assert counts['/robcutt/ground_truth'] >= len(commands)


def test_restart_policy_restarts_a_killed_controller_and_the_fins_ramp_back(tmp_path, probe):
    bag = tmp_path / 'bag'
    seen = tracking_commands(probe)
    launcher = _bringup('--scenario', 'paper_n1', '--clock', 'realtime', '--run-dir',
                        str(tmp_path / 'run'), '--on-node-exit', 'restart', '--record', str(bag),
                        *launcher_domain())
    try:
        pids = launcher_pids(tmp_path / 'run')
        allocation_log = tmp_path / 'run' / 'fin_allocation.log'
        wait_for_line(allocation_log, 'first fin command')
        assert probe.spin_until(lambda: len(seen) >= 20, 60, [launcher])   # a second
        os.kill(pids['heading_controller'], signal.SIGKILL)
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            new = json.loads((tmp_path / 'run' / 'pids.json').read_text())
            if new['heading_controller'] != pids['heading_controller']:
                break
            time.sleep(0.2)
        assert new['heading_controller'] != pids['heading_controller']
        wait_for_line(allocation_log, 'fresh efforts after the safe command')
        # the resumed run: 40 more tracking commands (the check below needs 20)
        resumed = len(seen)
        assert probe.spin_until(lambda: len(seen) >= resumed + 40, 60, [launcher])
        assert launcher.poll() is None                   # the run goes on
        log = (tmp_path / 'run' / 'heading_controller.log').read_text()
        assert log.count('heading_controller parameters') == 2   # started twice
        launcher.send_signal(signal.SIGINT)
        out, err = launcher.communicate(timeout=15)
    finally:
        if launcher.poll() is None:
            launcher.kill()
    assert 'node heading_controller exited with code -9; restarting it (1/3)' in err
    assert launcher.returncode == 128 + signal.SIGINT
    _assert_the_fins_ramp_back_after_the_safe_command(bag)


def _assert_the_fins_ramp_back_after_the_safe_command(bag):
    """Replay the allocation's rate limiter on the recorded demands (``wrench``).

    From the first safe command on (the restart can give more than one): every tracking command is
    the limiter's, and none moves faster than the fins' rate limits from the one before (the first
    after a safe command: one period from it).
    """
    params = from_mapping(AllocationParams,
                          load_scenario('paper_n1').algorithm_parameters('fin_allocation'))
    allocator, limiter = FinAllocator(params), FinRateLimiter(params)
    commands, demands = [], {}
    for m in read_messages(bag, ['/robcutt/fin_command', '/robcutt/wrench']):
        stamp = stamp_to_ns(m.msg.header.stamp.sec, m.msg.header.stamp.nanosec)
        if m.topic.endswith('wrench'):
            w = m.msg.wrench
            demands[stamp] = (w.force.x, w.torque.z, w.force.z)
        elif not commands or stamp != commands[-1][0]:      # a repeat re-sends the same
            commands.append((stamp, m.msg))
    modes = [c.mode for _, c in commands]
    first_safe = modes.index(FinCommand.MODE_SAFE)            # the controller was down
    resume = modes.index(FinCommand.MODE_TRACKING, first_safe)  # and came back
    first_demand = allocator.allocate(*demands[commands[resume][0]])
    # without the limiter this first command would step by more than the rate limit
    assert max(abs(first_demand.freq_left), abs(first_demand.freq_right)) > \
        params.freq_rate_max * params.period
    compared, previous, previous_stamp, after_safe = 0, None, None, False
    for stamp, cmd in commands[first_safe:]:
        got = _setpoint(cmd)
        if cmd.mode == FinCommand.MODE_SAFE:      # sent as it is; the ramp starts from it
            limiter.hold(got, stamp)
            previous, previous_stamp, after_safe = got, stamp, True
            continue
        expected = limiter.limit(allocator.allocate(*demands[stamp]), stamp)
        assert got.as_tuple() == pytest.approx(expected.as_tuple(), abs=1e-12)
        span = params.period if after_safe else \
            max((stamp - previous_stamp) * 1e-9, params.period)
        for field, rate in (('freq_left', params.freq_rate_max),
                            ('freq_right', params.freq_rate_max),
                            ('deflection', params.deflection_rate_max)):
            assert abs(getattr(got, field) - getattr(previous, field)) <= rate * span + 1e-9
        previous, previous_stamp, after_safe = got, stamp, False
        compared += 1
    assert compared >= 20                         # seconds of the resumed run


def _setpoint(cmd) -> FinSetpoint:
    return FinSetpoint(cmd.freq_left, cmd.freq_right, cmd.amplitude, cmd.phase, cmd.deflection)


def test_the_launcher_refuses_a_domain_that_has_robcutt_nodes(tmp_path):
    domain = claim_domain_id()
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain))
    squatter = subprocess.Popen([sys.executable, '-c', textwrap.dedent("""
        import rclpy
        rclpy.init()
        node = rclpy.create_node('vehicle', namespace='robcutt')
        print('ready', flush=True)
        try:
            rclpy.spin(node)
        except KeyboardInterrupt:
            pass
    """)], env=env, stdout=subprocess.PIPE, text=True)
    try:
        assert squatter.stdout.readline().strip() == 'ready'
        _wait_until_discoverable(domain, ('vehicle', '/robcutt'))
        out = subprocess.run([executable_path('robcutt_bringup', 'bringup'), '--quiet',
                              '--domain-id', str(domain), '--time-limit', '1'],
                             capture_output=True, text=True, timeout=60, env=env)
    finally:
        squatter.send_signal(signal.SIGINT)
        squatter.wait(timeout=10)
    assert out.returncode == 2
    assert f'ROS_DOMAIN_ID {domain} already has robcutt nodes (/robcutt/vehicle)' in out.stderr


def _wait_until_discoverable(domain: int, node: tuple, timeout: float = 30.0) -> None:
    """Wait until a participant on ``domain`` sees ``node`` (name, namespace)."""
    import rclpy
    context = rclpy.context.Context()
    rclpy.init(context=context, domain_id=domain)
    try:
        probe = rclpy.create_node('discovery_probe', context=context)
        deadline = time.monotonic() + timeout
        while node not in probe.get_node_names_and_namespaces():
            assert time.monotonic() < deadline, f'{node} not discoverable on {domain}'
            time.sleep(0.05)
        probe.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
