"""Who may drive the fins: only the allocation node's FinCommand reaches the fins.

1. An intruder process publishes FinCommand (2 Hz left, -2 Hz right, stamped with the
   current sim time) at 60 Hz through a lockstep run with ``on_foreign_publisher =
   ignore``: the trajectory and the applied fin commands equal the in-process run's,
   the vehicle's log names the intruder, the summary counts its dropped commands. It
   also holds silent publishers on ``pose`` and ``surge/effort``, topics the launcher's
   monitor does not subscribe to: the launcher names them from the graph.
2. The default ``safe``, with either executor (``ROBCUTT_EXECUTOR``): once an intruder
   appears, the vehicle applies the safe command (the poses are those of the plant
   stepped with the safe command from one step on) from its first dropped command on,
   and says so.
3. The launcher's discovery flags: --across-hosts needs --peer or --whole-subnet.
"""
import json
import re
import signal
import subprocess
import sys
import textwrap

from geometry_msgs.msg import PoseStamped
from graph_tools import launcher_domain, start_node, stop, unique_namespace
import numpy as np
import pytest
import rclpy
from robcutt_bringup.launch.processes import executable_path
from robcutt_bringup.run.trajectory import read_csv
from robcutt_common import topics
from robcutt_common.conversions import stamp_to_ns
from robcutt_common.fin import FinSetpoint
from robcutt_msgs.msg import FinCommand
from robcutt_ros import qos
from robcutt_sim.defaults import vehicle_defaults
from robcutt_sim.vehicle import SimulatedVehicle
from rosgraph_msgs.msg import Clock

pytestmark = pytest.mark.graph

INTRUDER = textwrap.dedent('''
    """Publishes a hostile FinCommand at 60 Hz, stamped with the newest /clock; holds
    a publisher that never publishes on each further topic (a pose or a wrench)."""
    import signal, sys, rclpy
    from rclpy.executors import SingleThreadedExecutor
    from geometry_msgs.msg import PoseStamped, WrenchStamped
    from rosgraph_msgs.msg import Clock
    from robcutt_msgs.msg import FinCommand
    from robcutt_ros import qos
    rclpy.init(signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    node = rclpy.create_node('intruder')
    pub = node.create_publisher(FinCommand, sys.argv[1], qos.CONTROL)
    silent = [node.create_publisher(PoseStamped if t.endswith('/pose') else WrenchStamped,
                                    t, qos.CONTROL) for t in sys.argv[2:]]
    clock = [None]
    node.create_subscription(Clock, '/clock', lambda m: clock.__setitem__(0, m.clock),
                             qos.CLOCK)
    sent = [0]
    def send():
        msg = FinCommand()
        if clock[0] is not None:
            msg.header.stamp = clock[0]
        msg.freq_left, msg.freq_right, msg.amplitude, msg.phase = 2.0, -2.0, 0.5236, 0.6981
        msg.mode = FinCommand.MODE_TRACKING
        pub.publish(msg)
        sent[0] += 1
        if sent[0] == 1:
            print('publishing', flush=True)
    node.create_timer(1.0 / 60.0, send)
    stop = []
    signal.signal(signal.SIGINT, lambda *a: stop.append(1))
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    while not stop:
        executor.spin_once(timeout_sec=0.05)
    print(sent[0], flush=True)
''')


def _intruder(topic: str, *silent: str) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, '-c', INTRUDER, topic, *silent],
                            stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == 'publishing'
    return proc


def _stop_intruder(proc) -> int:
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=30)
    return int(out.split()[-1])


@pytest.mark.timeout(600)
def test_an_intruder_on_fin_command_changes_nothing_and_is_named_and_counted(tmp_path):
    limit = '40'
    intruder = _intruder('/robcutt/fin_command', '/robcutt/pose', '/robcutt/surge/effort')
    try:
        graph = subprocess.run(
            [executable_path('robcutt_bringup', 'bringup'), '--scenario', 'paper_n1',
             '--clock', 'lockstep', '--json', '--quiet', '--time-limit', limit,
             *launcher_domain(),
             '--set', 'vehicle.node.on_foreign_publisher=ignore',
             '--trajectory', str(tmp_path / 'graph.csv'), '--run-dir', str(tmp_path / 'run')],
            capture_output=True, text=True, timeout=500)
    finally:
        sent = _stop_intruder(intruder)
    assert graph.returncode == 3, graph.stderr[-3000:]     # the time limit, not reached
    subprocess.run([executable_path('robcutt_bringup', 'simulate'), '--scenario',
                    'paper_n1', '--json', '--time-limit', limit,
                    '--trajectory', str(tmp_path / 'local.csv')],
                   capture_output=True, text=True, timeout=300)
    g, loc = read_csv(str(tmp_path / 'graph.csv')), read_csv(str(tmp_path / 'local.csv'))
    assert len(g['t']) == len(loc['t']) == 801
    for col in ('x', 'y', 'z', 'psi', 'u', 'v', 'w', 'r', 'fin_left_hz', 'fin_right_hz',
                'amplitude', 'phase', 'deflection'):
        np.testing.assert_allclose(g[col], loc[col], rtol=0, atol=1e-9, err_msg=col)
    assert np.all(np.abs(g['fin_left_hz'] - 2.0) > 1e-6)   # never the intruder's command

    summary = json.loads(graph.stdout)
    dropped = summary['foreign_messages']['/robcutt/fin_command']['/intruder']
    assert 60 <= dropped <= sent              # at 60 Hz for the run's wall time
    assert summary['foreign_publishers'] == {
        t: ['/intruder'] for t in ('/robcutt/fin_command', '/robcutt/pose',
                                   '/robcutt/surge/effort')}
    for topic, owner in (('fin_command', 'fin_allocation'), ('pose', 'vehicle'),
                         ('surge/effort', 'surge_controller')):
        assert (f'unexpected publisher on /robcutt/{topic}: /intruder (only /robcutt/{owner} '
                'should publish there)') in graph.stderr
    assert list(summary['foreign_messages']) == ['/robcutt/fin_command']   # none elsewhere
    log = (tmp_path / 'run' / 'vehicle.log').read_text()
    assert '[ERROR]' in log and 'second publisher on /robcutt/fin_command: /intruder' in log
    assert "/robcutt/fin_command from /intruder, not from ['/robcutt/fin_allocation']: " \
        'dropped' in log
    assert "dropped fin commands from foreign publishers: {'/intruder': " in log


MAX_STEPS = 4000         # the vehicle's own bound (200 s of sim time); the test stops it
SAFE_STEPS = 60          # the test stops the run this many poses after the switch shows
SAFE = FinSetpoint.safe(vehicle_defaults().fins.amplitude_min,
                        vehicle_defaults().fins.phase_initial)
CRUISE = FinSetpoint(1.2, 1.0, 0.5236, 0.6981, 0.05)
HOSTILE = FinSetpoint(2.0, -2.0, 0.5236, 0.6981, 0.0)


def _replay(switch: int, steps: int) -> dict:
    """Stamp [ns] -> measured position of the plant stepped with CRUISE, then SAFE.

    SAFE from step ``switch`` on, for the poses of steps 0 .. steps - 1.
    """
    vehicle = SimulatedVehicle(vehicle_defaults(), 4)
    out = {}
    for k in range(steps):
        m = vehicle.measure()
        if m is not None:
            out[k * 50_000_000] = (m.x, m.y, m.z)
        vehicle.step(CRUISE if k < switch else SAFE)
    return out


def _answer_each_pose(probe, ns) -> tuple:
    """Answer every pose of the vehicle in ``ns`` with CRUISE; from step 20 on, HOSTILE too.

    HOSTILE comes from a second node, ``intruder``. Returns (stamp [ns] -> first pose of the
    stamp, a list that gets the step of the first pose that is not the cruise run's).
    """
    node = probe.node
    intruder_node = rclpy.create_node('intruder', context=probe.context)
    probe.executor.add_node(intruder_node)
    cmd_pub = node.create_publisher(FinCommand, f'/{ns}/{topics.FIN_COMMAND}', qos.CONTROL)
    bad_pub = []
    cruise_only = _replay(MAX_STEPS, MAX_STEPS)
    poses = {}
    diverged = []          # step of the first pose that is not the cruise run's

    def on_pose(msg):
        stamp = stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)
        k = round(stamp / 50_000_000)
        if stamp not in poses:
            poses[stamp] = msg
            p = msg.pose.position
            if not diverged and (p.x, p.y, p.z) != cruise_only.get(stamp):
                diverged.append(k)
        if k == 20 and not bad_pub:
            bad_pub.append(intruder_node.create_publisher(
                FinCommand, f'/{ns}/{topics.FIN_COMMAND}', qos.CONTROL))
        # every copy is answered: the first pose is re-sent until an answer arrives
        for pub, setpoint in [(cmd_pub, CRUISE)] + [(b, HOSTILE) for b in bad_pub]:
            cmd = FinCommand()
            cmd.header.stamp = msg.header.stamp
            (cmd.freq_left, cmd.freq_right, cmd.amplitude, cmd.phase,
             cmd.deflection) = setpoint.as_tuple()
            pub.publish(cmd)
    node.create_subscription(PoseStamped, f'/{ns}/{topics.POSE}', on_pose, qos.CONTROL)
    node.create_subscription(Clock, '/clock', lambda m: None, qos.CLOCK)
    return poses, diverged


@pytest.mark.timeout(300)
@pytest.mark.parametrize('executor', ['single', 'events'])
def test_by_default_a_foreign_publisher_makes_the_fins_safe(probe, tmp_path, monkeypatch,
                                                            executor):
    """The vehicle alone in lockstep drops a foreign FinCommand and names the intruder.

    The vehicle runs on each executor, answered by the probe (its allowed publisher); a second node
    starts publishing FinCommand at step 20. The plant is stepped with the safe command from one
    step on, never with the intruder's, and the vehicle names the intruder as soon as it dropped
    its first command, not at its next graph check. The run goes on until the switch shows in the
    poses (a deadline, not a step count), so the test does not race the end of the run.
    """
    monkeypatch.setenv('ROBCUTT_EXECUTOR', executor)       # the node inherits it
    ns = unique_namespace('guard')
    proc = start_node('robcutt_sim', 'vehicle', ns,
                      {'node': {'clock_mode': 'lockstep', 'seed': 4, 'max_steps': MAX_STEPS,
                                'fin_command_publishers': '/test_probe'}}, tmp_path)
    poses, diverged = _answer_each_pose(probe, ns)

    def safe_long_enough() -> bool:
        return bool(diverged) and len(poses) >= diverged[0] + SAFE_STEPS
    try:
        assert probe.spin_until(lambda: safe_long_enough() or proc.poll() is not None, 180)
        assert safe_long_enough(), f'the fins never went safe ({len(poses)} poses)'
    finally:
        code = stop(proc)
    assert code == 0
    log = (tmp_path / 'vehicle.log').read_text()
    assert f'second publisher on /{ns}/fin_command: /intruder' in log
    assert 'applying the safe command (node.on_foreign_publisher = safe)' in log
    dropped = re.search(r"dropped fin commands from foreign publishers: \{'/intruder': "
                        r'(\d+)\}', log)
    assert dropped, log[-2000:]
    dropped = int(dropped.group(1))

    got = {s: (p.pose.position.x, p.pose.position.y, p.pose.position.z)
           for s, p in poses.items()}
    last = round(max(got) / 50_000_000)
    assert sorted(got) == sorted(_replay(last + 1, last + 1))
    # the tracking latency (75 ms) shows a change of command two or three poses later
    first = diverged[0]
    switch = [j for j in range(max(20, first - 4), first) if _replay(j, last + 1) == got]
    assert switch, 'not the safe command from one step on'   # never the intruder's
    # The first dropped command proves the intruder is there: the vehicle names it at
    # once (the line after the drop, or earlier from the graph), not at its next graph
    # check, and the fins are safe from the next step on.
    lines = log.splitlines()
    first_drop = next(i for i, line in enumerate(lines)
                      if f'/{ns}/fin_command from /intruder, not from' in line)
    named = next(i for i, line in enumerate(lines) if 'second publisher on' in line)
    assert named <= first_drop + 1, lines[first_drop:named + 1]
    assert dropped >= 1


@pytest.mark.parametrize('flags, message', [
    (['--across-hosts'], '--across-hosts needs the hosts that may join'),
    (['--peer', 'robot1'], '--peer and --whole-subnet need --across-hosts'),
    (['--across-hosts', '--peer', 'a;b'], "peer 'a;b': expected a host name"),
])
def test_discovery_across_hosts_is_named_explicitly(flags, message):
    out = subprocess.run([executable_path('robcutt_bringup', 'bringup'), '--quiet', *flags],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2
    assert message in out.stderr and 'Traceback' not in out.stderr
