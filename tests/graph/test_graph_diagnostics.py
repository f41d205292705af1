"""/diagnostics from the seven node processes in real time.

One status per node per second with the standard name and hardware id and the key values; stale
input turns a node's level to WARN or ERROR.
"""
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseStamped, WrenchStamped
from graph_tools import GRAPH_NODES, Probe, start_realtime_graph, stop, unique_namespace
import pytest

pytestmark = pytest.mark.graph

TASKS = {'path_generator': 'path_generator: helical path and FollowHelix mission',
         'guidance': 'guidance: LOS guidance',
         'surge_controller': 'surge_controller: surge ADRC controller',
         'heading_controller': 'heading_controller: heading ADRC controller',
         'depth_controller': 'depth_controller: depth ADRC controller',
         'fin_allocation': 'fin_allocation: fuzzy fin allocation',
         'vehicle': 'vehicle: simulated vehicle and fin driver'}
LEVEL = {DiagnosticStatus.OK: 'OK', DiagnosticStatus.WARN: 'WARN',
         DiagnosticStatus.ERROR: 'ERROR', DiagnosticStatus.STALE: 'STALE'}


class Reports:
    def __init__(self, probe):
        self.all = []          # (receive time, node, status)
        probe.node.create_subscription(DiagnosticArray, '/diagnostics', self._on, 50)

    def _on(self, msg):
        for st in msg.status:
            node = st.name.split(':')[0]
            self.all.append((time.monotonic(), node, st))

    def latest(self, node, after=0.0):
        found = [st for t, n, st in self.all if n == node and t > after]
        return found[-1] if found else None


def _values(st):
    return {kv.key: kv.value for kv in st.values}


def _assert_every_node_reports_at_1_hz(probe, reports, procs, names):
    def running():
        return all((st := reports.latest(n)) is not None and
                   _values(st).get('lifecycle state') == 'active' and
                   st.level != DiagnosticStatus.ERROR for n in names)
    assert probe.spin_until(running, 60.0, procs.values()), \
        {n: reports.latest(n) for n in names}
    t0 = time.monotonic()
    probe.spin_until(lambda: False, 4.0, procs.values())
    for name in names:
        got = [st for t, n, st in reports.all if n == name and t0 < t <= t0 + 4.0]
        assert 3 <= len(got) <= 5, (name, len(got))           # 1 Hz
        st = got[-1]
        assert st.name == TASKS[name] and st.hardware_id == 'robcutt'
        v = _values(st)
        for key in ('lifecycle state', 'input age [s]', 'stale timeout [s]', 'safe mode',
                    'messages dropped', 'restarts'):
            assert key in v, (name, key)
        assert float(v['input age [s]']) < float(v['stale timeout [s]']), (name, v)
        assert v['safe mode'] == 'False' and v['messages dropped'] == '0'
    for name in ('surge_controller', 'heading_controller', 'depth_controller'):
        v = _values(reports.latest(name))
        assert 0.0 <= float(v['saturation fraction (10 s)']) <= 1.0
        float(v['ESO z3 (total disturbance estimate)'])


def _assert_a_second_publisher_is_reported(probe, reports, procs, ns, names):
    # A second node publishes the pose and the heading effort (it sends nothing: the
    # graph shows it): the guidance, the path generator, the controllers (pose
    # / odometry users) and the allocation (effort user) report it.
    intruder = Probe('diag_intruder', namespace=ns)
    try:
        intruder.node.create_publisher(PoseStamped, f'/{ns}/pose', 10)
        intruder.node.create_publisher(WrenchStamped, f'/{ns}/heading/effort', 10)
        t_in = time.monotonic()
        users = {'guidance': f'/{ns}/pose', 'fin_allocation': f'/{ns}/heading/effort'}

        def reported():
            return all((st := reports.latest(n, t_in)) is not None and
                       st.level == DiagnosticStatus.ERROR and
                       f'second publisher on {topic}: ' in st.message and
                       f'/{ns}/diag_intruder' in st.message
                       for n, topic in users.items())
        assert probe.spin_until(reported, 15.0, procs.values()), {
            n: reports.latest(n, t_in) and reports.latest(n, t_in).message for n in users}
        owner = {'guidance': 'vehicle', 'fin_allocation': 'heading_controller'}
        for name, topic in users.items():
            v = _values(reports.latest(name, t_in))
            assert v[f'publishers on {topic}'] == \
                f'/{ns}/diag_intruder, /{ns}/{owner[name]}', (name, v)
    finally:
        intruder.close()
    t_out = time.monotonic()
    assert probe.spin_until(
        lambda: all((st := reports.latest(n, t_out + 1.0)) is not None and
                    st.level != DiagnosticStatus.ERROR for n in names), 15.0,
        procs.values())


def _assert_stale_input_turns_the_levels(probe, reports, procs):
    # The allocation stops: the vehicle's fin commands go stale.
    assert stop(procs.pop('fin_allocation')) == 0
    t_stop = time.monotonic()
    assert probe.spin_until(
        lambda: (st := reports.latest('vehicle', t_stop + 1.0)) is not None and
        st.level == DiagnosticStatus.ERROR, 10.0, procs.values())
    assert 'stale input' in reports.latest('vehicle', t_stop + 1.0).message

    # The vehicle stops: every node downstream of the pose has stale input.
    assert stop(procs.pop('vehicle')) == 0
    t_stop = time.monotonic()
    want = {'path_generator': DiagnosticStatus.WARN, 'guidance': DiagnosticStatus.WARN,
            'surge_controller': DiagnosticStatus.ERROR,
            'heading_controller': DiagnosticStatus.ERROR,
            'depth_controller': DiagnosticStatus.ERROR}

    def stale():
        return all((st := reports.latest(n, t_stop + 1.0)) is not None and
                   st.level == level for n, level in want.items())
    assert probe.spin_until(stale, 10.0, procs.values()), {
        n: (LEVEL[reports.latest(n).level], reports.latest(n).message) for n in want}
    for name in want:
        st = reports.latest(name, t_stop + 1.0)
        assert st.message.startswith('stale input'), (name, st.message)


def test_every_node_reports_and_stale_input_turns_its_status_to_warn_or_error(tmp_path):
    ns = unique_namespace('diag')
    procs = start_realtime_graph(ns, tmp_path)
    probe = Probe('diag_probe')
    try:
        reports = Reports(probe)
        names = [n for n, _ in GRAPH_NODES]
        _assert_every_node_reports_at_1_hz(probe, reports, procs, names)
        _assert_a_second_publisher_is_reported(probe, reports, procs, ns, names)
        _assert_stale_input_turns_the_levels(probe, reports, procs)
    finally:
        probe.close()
        for p in procs.values():
            stop(p)
