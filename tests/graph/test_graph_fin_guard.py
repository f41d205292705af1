"""Who may drive the fins: only the allocation node's FinCommand reaches the fins.

1. An intruder process publishes FinCommand (2 Hz left, -2 Hz right, stamped with the
   current sim time) at 60 Hz through a lockstep run with ``on_foreign_publisher =
   ignore``: the trajectory and the applied fin commands equal the in-process run's,
   the vehicle's log names the intruder, the summary counts its dropped commands. It
   also holds silent publishers on ``pose`` and ``surge/effort``, topics the launcher's
   monitor does not subscribe to: the launcher names them from the graph.
2. The default ``safe``: once an intruder appears, the vehicle applies the safe
   command (the poses are those of the plant stepped with the safe command from one
   step on), and says so.
3. The launcher's discovery flags: --across-hosts needs --peer or --whole-subnet.
"""
import json
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest
import rclpy
from geometry_msgs.msg import PoseStamped
from rosgraph_msgs.msg import Clock

from graph_tools import launcher_domain, start_node, stop, unique_namespace
from robcutt_bringup.processes import executable_path
from robcutt_bringup.trajectory import read_csv
from robcutt_common import topics
from robcutt_ros import qos
from robcutt_common.conversions import stamp_to_ns
from robcutt_common.fin import FinSetpoint
from robcutt_msgs.msg import FinCommand
from robcutt_sim.vehicle import SimulatedVehicle, VehicleParams

pytestmark = pytest.mark.graph

INTRUDER = textwrap.dedent('''
    """Publishes a hostile FinCommand at 60 Hz, stamped with the newest /clock; holds
    a publisher that never publishes on each further topic (a pose or a wrench)."""
    import signal, sys, rclpy
    from rclpy.executors import SingleThreadedExecutor
    from geometry_msgs.msg import PoseStamped, WrenchStamped
    from rosgraph_msgs.msg import Clock
    from robcutt_ros import qos
    from robcutt_msgs.msg import FinCommand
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
    local = subprocess.run([executable_path('robcutt_bringup', 'simulate'), '--scenario',
                            'paper_n1', '--json', '--time-limit', limit,
                            '--trajectory', str(tmp_path / 'local.csv')],
                           capture_output=True, text=True, timeout=300)
    g, l = read_csv(str(tmp_path / 'graph.csv')), read_csv(str(tmp_path / 'local.csv'))
    assert len(g['t']) == len(l['t']) == 801
    for col in ('x', 'y', 'z', 'psi', 'u', 'v', 'w', 'r', 'fin_left_hz', 'fin_right_hz',
                'amplitude', 'phase', 'deflection'):
        np.testing.assert_allclose(g[col], l[col], rtol=0, atol=1e-9, err_msg=col)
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
        "dropped" in log
    assert "dropped fin commands from foreign publishers: {'/intruder': " in log


STEPS = 200
SAFE = FinSetpoint.safe(VehicleParams().fins.amplitude_min, VehicleParams().fins.phase_initial)


def test_by_default_a_foreign_publisher_makes_the_fins_safe(probe, tmp_path):
    """The vehicle alone in lockstep, answered by the probe (its allowed publisher); a
    second node starts publishing FinCommand at step 20: from some step on, the plant
    is stepped with the safe command, never with the intruder's."""
    ns = unique_namespace('guard')
    proc = start_node('robcutt_sim', 'vehicle', ns,
                      {'node': {'clock_mode': 'lockstep', 'seed': 4, 'max_steps': STEPS,
                                'fin_command_publishers': '/test_probe'}}, tmp_path)
    node = probe.node
    intruder_node = rclpy.create_node('intruder', context=probe.context)
    probe.executor.add_node(intruder_node)
    cmd_pub = node.create_publisher(FinCommand, f'/{ns}/{topics.FIN_COMMAND}', qos.CONTROL)
    bad_pub = []
    cruise = FinSetpoint(1.2, 1.0, 0.5236, 0.6981, 0.05)
    poses = {}

    def on_pose(msg):
        stamp = stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)
        if stamp in poses:
            return
        poses[stamp] = msg
        k = round(stamp / 50_000_000)
        if k == 20 and not bad_pub:
            bad_pub.append(intruder_node.create_publisher(
                FinCommand, f'/{ns}/{topics.FIN_COMMAND}', qos.CONTROL))
        for pub, setpoint in [(cmd_pub, cruise)] + [(p, FinSetpoint(2.0, -2.0, 0.5236,
                                                                     0.6981, 0.0))
                                                    for p in bad_pub]:
            cmd = FinCommand()
            cmd.header.stamp = msg.header.stamp
            (cmd.freq_left, cmd.freq_right, cmd.amplitude, cmd.phase,
             cmd.deflection) = setpoint.as_tuple()
            pub.publish(cmd)
    node.create_subscription(PoseStamped, f'/{ns}/{topics.POSE}', on_pose, qos.CONTROL)
    node.create_subscription(Clock, '/clock', lambda m: None, qos.CLOCK)
    try:
        assert probe.spin_until(lambda: proc.poll() is not None, 120)
    finally:
        code = stop(proc)
    assert code == 0
    log = (tmp_path / 'vehicle.log').read_text()
    assert f'second publisher on /{ns}/fin_command: /intruder' in log
    assert 'applying the safe command (node.on_foreign_publisher = safe)' in log

    def replay(switch: int) -> dict:
        vehicle = SimulatedVehicle(VehicleParams(), 4)
        out = {}
        for k in range(STEPS):
            m = vehicle.measure()
            if m is not None:
                out[k * 50_000_000] = (m.x, m.y, m.z)
            vehicle.step(cruise if k < switch else SAFE)
        return out
    got = {s: (p.pose.position.x, p.pose.position.y, p.pose.position.z)
           for s, p in poses.items()}
    cruise_only = replay(STEPS)
    assert sorted(got) == sorted(cruise_only)
    diverged = [s for s in sorted(got) if got[s] != cruise_only[s]]
    assert diverged, 'the fins never went safe'
    # the tracking latency (75 ms) shows a change of command two or three poses later
    first = round(diverged[0] / 50_000_000)
    switch = [j for j in range(max(20, first - 4), first) if replay(j) == got]
    assert switch, 'not the safe command from one step on'   # never the intruder's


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
