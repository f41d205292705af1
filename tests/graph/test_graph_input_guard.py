"""The input guard on the control chain drops a spoofed input and names its publisher.

The input guard on the control chain: a spoofed pose, odometry, setpoint or effort is dropped and
its publisher named (issue 22, defect 1).

A foreign node (``/intruder``) publishes, for 10 s of wall time during a lockstep run of paper_n1,
a pose 1 m off the vehicle's, odometry 1 m off with a hostile surge speed, a setpoint heading 1 rad
off and the largest efforts, each at 20 Hz and stamped with the newest ``/clock`` (the stamp the
graph joins the real messages by, the strongest spoof). Before the guard, the guidance followed the
spoofed pose. With it, every node takes these topics from their one publisher only (by the
publisher GID of each message), so the run is the in-process run to 1e-9 in every column, the path
error during the intrusion included; the intruder is named in the nodes' logs, on ``/diagnostics``
and in the summary.
"""
import json
import signal
import subprocess
import sys
import textwrap

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from graph_tools import launcher_domain
import numpy as np
import pytest
from robcutt_bringup.launch.processes import executable_path
from robcutt_bringup.run.trajectory import read_csv

pytestmark = pytest.mark.graph

INTRUDER = textwrap.dedent('''
    """Spoofs the chain's inputs at 20 Hz, stamped with the newest /clock, from sim time
    START s on for WINDOW s of wall time; prints its first and last stamp [ns]."""
    import signal, sys, time, rclpy
    from rclpy.executors import SingleThreadedExecutor
    from geometry_msgs.msg import PoseStamped, WrenchStamped
    from nav_msgs.msg import Odometry
    from rosgraph_msgs.msg import Clock
    from robcutt_msgs.msg import GuidanceSetpoint
    from robcutt_ros import qos
    ns, start, window = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    rclpy.init(signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    node = rclpy.create_node('intruder')
    pubs = {t: node.create_publisher(m, f'/{ns}/{t}', qos.CONTROL) for t, m in (
        ('pose', PoseStamped), ('odometry', Odometry), ('guidance/setpoint', GuidanceSetpoint),
        ('surge/effort', WrenchStamped), ('heading/effort', WrenchStamped),
        ('depth/effort', WrenchStamped), ('wrench', WrenchStamped))}
    clock, stamps, began = [None], [], [None]
    node.create_subscription(Clock, '/clock', lambda m: clock.__setitem__(0, m.clock),
                             qos.CLOCK)
    def send():
        c = clock[0]
        if c is None or c.sec + c.nanosec * 1e-9 < start:
            return
        if began[0] is None:
            began[0] = time.monotonic()
            print('intruding', flush=True)
        if time.monotonic() - began[0] > window:
            return
        stamps.append(c.sec * 10**9 + c.nanosec)
        pose = PoseStamped()
        pose.header.stamp = c
        pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = 3.5, 3.0, 0.9
        pose.pose.orientation.w = 1.0
        odom = Odometry()
        odom.header.stamp, odom.pose.pose = c, pose.pose
        odom.twist.twist.linear.x = 0.5
        sp = GuidanceSetpoint()
        sp.header.stamp, sp.heading, sp.depth, sp.surge_speed = c, 1.0, 0.9, 0.5
        pubs['pose'].publish(pose)
        pubs['odometry'].publish(odom)
        pubs['guidance/setpoint'].publish(sp)
        for topic in ('surge/effort', 'heading/effort', 'depth/effort', 'wrench'):
            w = WrenchStamped()
            w.header.stamp = c
            w.wrench.force.x, w.wrench.torque.z, w.wrench.force.z = 2.0, 0.6, -1.5
            pubs[topic].publish(w)
    node.create_timer(0.05, send)
    stop = []
    signal.signal(signal.SIGINT, lambda *a: stop.append(1))
    print('ready', flush=True)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    while not stop:
        executor.spin_once(timeout_sec=0.05)
    print(len(stamps), min(stamps, default=-1), max(stamps, default=-1), flush=True)
''')

LIMIT = 40.0     # [s] of sim time
START = 8.0      # [s] of sim time before the intrusion
WINDOW = 10.0    # [s] of wall time the intruder publishes


def _path_errors(run: dict) -> np.ndarray:
    """Return the path-following error [m] of a trajectory's true positions.

    Path-following error [m] of a trajectory's true positions, on paper_n1's helix from its
    first tracked pose (use_first_pose, as the run made it).
    """
    from types import SimpleNamespace

    from robcutt_bringup.analysis.metrics import path_error_series
    from robcutt_bringup.closed_loop import make_helix
    from robcutt_bringup.scenario import load_scenario
    first = SimpleNamespace(x=run['x_meas'][0], y=run['y_meas'][0], z=run['z_meas'][0])
    helix = make_helix(load_scenario('paper_n1'), first).helix
    return path_error_series(helix, np.stack([run['x'], run['y'], run['z']], axis=1))


def _watch_diagnostics(probe, statuses: list) -> None:
    probe.node.create_subscription(
        DiagnosticArray, '/diagnostics',
        lambda m: statuses.extend(s for s in m.status if s.level == DiagnosticStatus.ERROR),
        10)


def _assert_intruder_named(summary: dict, run_dir, statuses: list) -> None:
    """Check the intruder is named in the summary, in each node's log and on /diagnostics."""
    for topic in ('pose', 'odometry', 'guidance/setpoint', 'surge/effort', 'heading/effort',
                  'depth/effort', 'wrench'):
        assert summary['foreign_publishers'][f'/robcutt/{topic}'] == ['/intruder'], topic
    logs = {n: (run_dir / f'{n}.log').read_text() for n in (
        'guidance', 'path_generator', 'heading_controller', 'fin_allocation')}
    assert "/robcutt/pose from /intruder, not from ['/robcutt/vehicle']: dropped" in \
        logs['guidance']
    assert "/robcutt/odometry from /intruder, not from ['/robcutt/vehicle']: dropped" in \
        logs['heading_controller']
    assert ("/robcutt/guidance/setpoint from /intruder, not from ['/robcutt/guidance']: "
            'dropped') in logs['heading_controller']
    assert ('/robcutt/heading/effort from /intruder, not from '
            "['/robcutt/heading_controller']: dropped") in logs['fin_allocation']
    named = [s for s in statuses if s.name.startswith('guidance:') and
             '/intruder on /robcutt/pose: its messages are dropped' in s.message]
    assert named, sorted({s.message for s in statuses})[:5]


@pytest.mark.timeout(900)
def test_a_spoofed_pose_odometry_setpoint_and_effort_change_nothing(probe, tmp_path):
    intruder = subprocess.Popen([sys.executable, '-c', INTRUDER, 'robcutt', str(START),
                                 str(WINDOW)], stdout=subprocess.PIPE, text=True)
    statuses: list = []
    _watch_diagnostics(probe, statuses)
    try:
        assert intruder.stdout.readline().strip() == 'ready'
        graph = subprocess.Popen(
            [executable_path('robcutt_bringup', 'bringup'), '--scenario', 'paper_n1',
             '--clock', 'lockstep', '--json', '--quiet', '--time-limit', str(LIMIT),
             *launcher_domain(), '--trajectory', str(tmp_path / 'graph.csv'),
             '--run-dir', str(tmp_path / 'run')],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            # spin the probe (the diagnostics) until the run is over
            assert probe.spin_until(lambda: graph.poll() is not None, 800)
            out, err = graph.communicate(timeout=60)
        finally:
            if graph.poll() is None:
                graph.kill()
    finally:
        intruder.send_signal(signal.SIGINT)
        spoofed, first, last = (int(v) for v in intruder.communicate(timeout=30)[0].split()[-3:])
    assert graph.returncode == 3, err[-3000:]          # the time limit, not reached
    assert spoofed >= 20, 'the intruder never ran during the run'

    local = subprocess.run([executable_path('robcutt_bringup', 'simulate'), '--scenario',
                            'paper_n1', '--json', '--time-limit', str(LIMIT),
                            '--trajectory', str(tmp_path / 'local.csv')],
                           capture_output=True, text=True, timeout=300)
    assert local.returncode == 3, local.stderr[-2000:]
    g, loc = read_csv(str(tmp_path / 'graph.csv')), read_csv(str(tmp_path / 'local.csv'))
    assert len(g['t']) == len(loc['t']) == round(LIMIT / 0.05) + 1
    for col in ('x', 'y', 'z', 'psi', 'u', 'v', 'w', 'r', 'x_meas', 'y_meas', 'z_meas',
                'psi_meas', 'fin_left_hz', 'fin_right_hz', 'amplitude', 'phase',
                'deflection'):
        np.testing.assert_allclose(g[col], loc[col], rtol=0, atol=1e-9, err_msg=col)
    # the path error during the intrusion is the one without it, and stays at its level
    errors = {name: _path_errors(run) for name, run in (('graph', g), ('local', loc))}
    during = (g['t'] >= first * 1e-9 - 1e-9) & (g['t'] <= last * 1e-9 + 1e-9)
    before = (g['t'] < first * 1e-9 - 1e-9) & (g['t'] >= first * 1e-9 - 5.0)
    assert during.sum() >= 20 and before.sum() >= 20
    np.testing.assert_allclose(errors['graph'][during], errors['local'][during], rtol=0,
                               atol=1e-9)
    assert np.max(errors['graph'][during]) <= np.max(errors['graph'][before])

    _assert_intruder_named(json.loads(out), tmp_path / 'run', statuses)
