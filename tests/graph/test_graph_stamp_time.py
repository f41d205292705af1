"""Event-driven nodes on their input stamps (``node.time_source`` stamps).

1. In lockstep ``/clock`` reaches only the nodes that need the sim clock (the path
   generator, the recorder), in separate processes and composed.
2. A stamps-mode controller goes safe when its reference lags its measurement by more
   than the stale timeout, and not before; a stamps-mode allocation's watchdog runs on
   the stamps (no timer) and makes the fins safe once when a channel stops.
3. A bad ``node.time_source`` stops a node with exit 2 and the parameter's name.
"""
import collections
import signal
import subprocess

from geometry_msgs.msg import WrenchStamped
from graph_tools import launcher_domain, launcher_pids, tracking_commands
from nav_msgs.msg import Odometry
import pytest
from rclpy.parameter import Parameter
from robcutt_bringup.launch.processes import executable_path
from robcutt_common.conversions import ns_to_stamp, stamp_to_ns
from robcutt_control.allocation.step import WATCHDOG
from robcutt_control.nodes.controller_node import ControllerNode, DEPTH
from robcutt_control.nodes.fin_allocation_node import FinAllocationNode
from robcutt_msgs.msg import FinCommand, GuidanceSetpoint

pytestmark = pytest.mark.graph

H = 50_000_000       # the control period [ns]
NS = 'robcutt'       # the launcher's namespace


def _stamp(m) -> int:
    return stamp_to_ns(m.header.stamp.sec, m.header.stamp.nanosec)


def _stamped(msg, k: int):
    msg.header.stamp.sec, msg.header.stamp.nanosec = ns_to_stamp(k * H)
    return msg


class Recorded:
    """A node's publisher replaced by a list (and one subscriber, so it is used)."""

    def __init__(self):
        self.sent = []

    def get_subscription_count(self) -> int:
        return 1

    def publish(self, msg) -> None:
        self.sent.append(msg)


# Not a robcutt node's name: these nodes stay in the domain's discovery data for a while,
# and the launcher's domain guard of a later test on this domain must not take them for
# a running graph.
RENAME = ['--ros-args', '-r', '__node:=stamp_time_node']


def _stamps_node(make, context):
    node = make(context=context, namespace='stamp_time', cli_args=RENAME,
                parameter_overrides=[Parameter('node.time_source', value='stamps')])
    node.autostart()
    assert node.time_source == 'stamps' and node.active
    return node


def test_a_stamps_controller_goes_safe_when_its_reference_lags_by_more_than_the_timeout(
        context):
    ctrl = _stamps_node(lambda **kw: ControllerNode(DEPTH, **kw), context)
    try:
        assert not ctrl.get_parameter('use_sim_time').value
        timeout = round(ctrl.settings.stale_timeout * 1e9 / H)    # [periods]
        assert timeout == 5
        ctrl.pub_effort, ctrl.pub_state = Recorded(), Recorded()

        def feed(k_odometry: int, k_setpoint: int) -> None:
            """Feed the odometry of pose k_odometry, then the setpoint of pose k_setpoint.

            No setpoint for one already joined: a repeated stamp makes the node re-send.
            """
            od = _stamped(Odometry(), k_odometry)
            od.pose.pose.position.z = 0.3 + 0.001 * k_odometry
            ctrl._input('odometry', od)
            if ctrl.join.last_stamp is None or k_setpoint * H > ctrl.join.last_stamp:
                sp = _stamped(GuidanceSetpoint(), k_setpoint)
                sp.depth = 0.5
                ctrl._input('setpoint', sp)

        for k in range(1, 11):                    # in step: an effort for every pose
            feed(k, k)
        assert [_stamp(m) for m in ctrl.pub_effort.sent] == [k * H for k in range(1, 11)]
        # the setpoints lag the odometry by timeout - 1 periods: still fresh
        for k in range(11, 11 + 10):
            feed(k, k - (timeout - 1))
        fresh = [k * H for k in range(11, 21 - (timeout - 1))]
        assert [_stamp(m) for m in ctrl.pub_effort.sent[10:]] == fresh
        assert ctrl.step.age == pytest.approx((timeout - 1) * H * 1e-9)
        assert not ctrl.pub_state.sent[-1].safe
        n_efforts, n_states = len(ctrl.pub_effort.sent), len(ctrl.pub_state.sent)
        # now by timeout + 1 periods: stale, the safe output and no effort
        for k in range(21, 21 + 10):
            feed(k, k - (timeout + 1))
        assert len(ctrl.pub_effort.sent) == n_efforts
        stale = ctrl.pub_state.sent[n_states:]
        assert [_stamp(s) for s in stale] == \
            [k * H for k in range(21 - (timeout - 1), 31 - (timeout + 1))]
        assert all(s.safe for s in stale) and ctrl.step.safe
        assert ctrl.step.age == pytest.approx((timeout + 1) * H * 1e-9)
        assert ctrl.input_age() == 0.0           # the newest input is "now" by definition
        feed(31, 31)                             # in step again: effort, from a restart
        assert _stamp(ctrl.pub_effort.sent[-1]) == 31 * H and ctrl.step.restarts == 1
        assert not ctrl.pub_state.sent[-1].safe
        status = {kv.key: kv.value for kv in ctrl.diagnostic_status().values}
        assert status['time source'] == 'stamps'
        assert ctrl.now_msg().sec == 1 and ctrl.now_msg().nanosec == 550_000_000   # 31 H
    finally:
        ctrl.destroy_node()


def test_a_stamps_allocation_has_no_watchdog_timer_and_its_watchdog_runs_on_the_stamps(
        context):
    alloc = _stamps_node(FinAllocationNode, context)
    try:
        # only the diagnostics timer (steady clock); the clock mode has the watchdog's too
        assert len(list(alloc.timers)) == 1
        alloc.pub_cmd, alloc.pub_wrench = Recorded(), Recorded()
        timeout = round(alloc.settings.stale_timeout * 1e9 / H)

        def efforts(k: int, channels=('surge', 'heading', 'depth')) -> None:
            for name in channels:
                w = _stamped(WrenchStamped(), k)
                w.wrench.force.x, w.wrench.torque.z, w.wrench.force.z = 0.3, 0.1, 0.1
                alloc._input(name, w)

        for k in range(1, 6):
            efforts(k)
        sent = alloc.pub_cmd.sent
        assert [(_stamp(c), c.mode) for c in sent] == \
            [(k * H, FinCommand.MODE_TRACKING) for k in range(1, 6)]
        # the heading controller stops; the others go on with newer poses
        for k in range(6, 6 + 3 * timeout):
            efforts(k, ('surge', 'depth'))
        assert len(sent) == 6                    # the safe command, once
        assert sent[-1].mode == FinCommand.MODE_SAFE and alloc.step.last.reason == WATCHDOG
        # stamped with the first effort stamp more than the timeout after the last command
        assert _stamp(sent[-1]) == (5 + timeout + 1) * H
        assert (sent[-1].freq_left, sent[-1].freq_right, sent[-1].deflection) == (0, 0, 0)
        k = 6 + 3 * timeout
        efforts(k)                               # every channel again: tracking
        assert _stamp(sent[-1]) == k * H and sent[-1].mode == FinCommand.MODE_TRACKING
    finally:
        alloc.destroy_node()


def test_the_clock_source_keeps_the_watchdog_timer(context):
    alloc = FinAllocationNode(context=context, namespace='stamp_time', cli_args=RENAME)
    try:
        alloc.autostart()
        assert alloc.time_source == 'clock' and alloc.stamp_clock is None
        assert len(list(alloc.timers)) == 2      # diagnostics and the watchdog
    finally:
        alloc.destroy_node()


@pytest.mark.parametrize('value', ['sundial', '3'])
@pytest.mark.parametrize('command', [('robcutt_guidance', 'guidance'),
                                     ('robcutt_control', 'fin_allocation'),
                                     ('robcutt_bringup', 'container', 'surge_controller')],
                         ids=['guidance', 'fin_allocation', 'container'])
def test_a_bad_time_source_stops_the_node_with_exit_2_naming_it(command, value):
    package, exe, *nodes = command
    out = subprocess.run([executable_path(package, exe), *nodes, '--ros-args', '-r',
                          '__ns:=/bad_time_source', '-p', f'node.time_source:={value}'],
                         capture_output=True, text=True, timeout=60)
    text = out.stdout + out.stderr
    assert out.returncode == 2, text
    assert 'node.time_source' in text and 'must be one of clock, stamps' in text
    assert 'Traceback' not in text


def _clock_subscribers(probe) -> collections.Counter:
    return collections.Counter(i.node_name for i in
                               probe.node.get_subscriptions_info_by_topic('/clock'))


def _clock_publishers(probe) -> list:
    return [i.node_name for i in probe.node.get_publishers_info_by_topic('/clock')]


def _subscribers(probe, topic: str) -> set:
    return {i.node_name for i in probe.node.get_subscriptions_info_by_topic(f'/{NS}/{topic}')}


@pytest.mark.parametrize('compose', [False, True], ids=['separate', 'composed'])
def test_in_lockstep_the_clock_reaches_only_the_nodes_that_need_it(probe, tmp_path, compose):
    seen = tracking_commands(probe, NS)
    run_dir = tmp_path / 'run'
    launcher = subprocess.Popen(
        [executable_path('robcutt_bringup', 'bringup'), '--quiet', '--scenario', 'paper_n2',
         '--clock', 'lockstep', '--record', str(tmp_path / 'bag'),
         '--markers', '--run-dir', str(run_dir), *launcher_domain(),
         *(['--compose'] if compose else [])],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        launcher_pids(run_dir, timeout=120, want='container' if compose else 'vehicle')
        assert probe.spin_until(lambda: len(seen) >= 20, 120, [launcher])
        assert probe.spin_until(lambda: _clock_publishers(probe) == ['vehicle'], 30,
                                [launcher]), _clock_publishers(probe)
        # every node's subscriptions discovered (a use_sim_time node makes its /clock
        # subscription at construction, before these)
        wanted = {'pose': {'path_generator', 'guidance', 'markers', 'recorder'},
                  'odometry': {'surge_controller', 'heading_controller', 'depth_controller'},
                  'surge/effort': {'fin_allocation'}}
        assert probe.spin_until(lambda: all(nodes <= _subscribers(probe, topic)
                                            for topic, nodes in wanted.items()), 60,
                                [launcher]), {t: _subscribers(probe, t) for t in wanted}
        # the path generator: use_sim_time; the recorder: use_sim_time and the /clock it
        # records
        expected = collections.Counter({'path_generator': 1, 'recorder': 2})
        assert probe.spin_until(lambda: _clock_subscribers(probe) == expected, 30,
                                [launcher]), _clock_subscribers(probe)
    finally:
        if launcher.poll() is None:
            launcher.send_signal(signal.SIGINT)
        try:
            _, err = launcher.communicate(timeout=30)
            print(err[-3000:])          # shown when the test fails
        finally:
            if launcher.poll() is None:
                launcher.kill()
                launcher.wait()
