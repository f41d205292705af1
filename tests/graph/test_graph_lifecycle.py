"""Managed nodes over the lifecycle_msgs services, from this (another) process.

1. Every node goes unconfigured -> configure -> activate -> deactivate -> cleanup ->
   configure -> activate -> shutdown, each transition checked with get_state.
2. A whole graph started with autostart:=false and driven by the services: it moves
   only once active; the fins are safe whenever the vehicle is not active.
3. An invalid parameter makes configure fail with the reason; the node stays
   unconfigured. The launcher reports a node that fails a transition, and with
   --manual-lifecycle leaves every node unconfigured.
"""
import os
import signal
import subprocess
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from graph_tools import (GRAPH_NODES, launcher_domain, start_node, start_realtime_graph, stop,
                         unique_namespace)
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState
import pytest
from robcutt_bringup.launch.lifecycle_driver import LifecycleDriver, TransitionFailed
from robcutt_bringup.launch.processes import executable_path
from robcutt_common import topics
from robcutt_msgs.msg import FinCommand
from robcutt_ros import qos

pytestmark = pytest.mark.graph


class Lifecycle:
    """The launcher's LifecycleDriver on the nodes ``/<ns>/<name>``.

    It re-sends a request that was sent before the service was matched both ways.
    """

    ID = {Transition.TRANSITION_CONFIGURE: 'configure',
          Transition.TRANSITION_ACTIVATE: 'activate',
          Transition.TRANSITION_DEACTIVATE: 'deactivate',
          Transition.TRANSITION_CLEANUP: 'cleanup'}

    def __init__(self, probe, ns, names):
        self.probe, self.ns = probe, ns
        self.driver = LifecycleDriver(probe.node, [f'/{ns}/{n}' for n in names])

    @staticmethod
    def _alive(procs):
        return lambda: all(p.poll() is None for p in procs)

    def state(self, name, procs=()):
        label = self.driver.state(self.probe.executor, f'/{self.ns}/{name}',
                                  alive=self._alive(procs))
        assert label is not None, f'{name}: no answer from get_state'
        return label

    def change(self, name, transition_id, procs=()):
        if transition_id not in self.ID:   # shutdown: one plain request on the driver's
            request = ChangeState.Request()  # client (matched by the transitions before)
            request.transition.id = transition_id
            client = self.driver.change[f'/{self.ns}/{name}']
            assert self.probe.spin_until(client.service_is_ready, 30.0, procs)
            future = client.call_async(request)
            assert self.probe.spin_until(future.done, 30.0, procs), client.srv_name
            return future.result().success
        try:
            self.driver.transition(self.probe.executor, f'/{self.ns}/{name}',
                                   self.ID[transition_id], alive=self._alive(procs))
        except TransitionFailed:
            return False
        return True


CYCLE = ((Transition.TRANSITION_CONFIGURE, 'inactive'),
         (Transition.TRANSITION_ACTIVATE, 'active'),
         (Transition.TRANSITION_DEACTIVATE, 'inactive'),
         (Transition.TRANSITION_CLEANUP, 'unconfigured'),
         (Transition.TRANSITION_CONFIGURE, 'inactive'),
         (Transition.TRANSITION_ACTIVATE, 'active'),
         (Transition.TRANSITION_ACTIVE_SHUTDOWN, 'finalized'))


@pytest.mark.parametrize('name, package', GRAPH_NODES)
def test_each_node_moves_through_every_transition_over_the_services(probe, tmp_path, name,
                                                                    package):
    ns = unique_namespace('lc')
    params = {'autostart': False}
    if name == 'vehicle':
        params['node'] = {'clock_mode': 'realtime'}
    proc = start_node(package, name, ns, params, tmp_path)
    try:
        lc = Lifecycle(probe, ns, [name])
        assert lc.state(name, [proc]) == 'unconfigured'
        for i, (transition, state) in enumerate(CYCLE):
            assert lc.change(name, transition, [proc]), (transition, state)
            assert lc.state(name, [proc]) == state
            if i == 0:    # a transition invalid in this state is refused; the node lives on
                assert not lc.change(name, Transition.TRANSITION_ACTIVE_SHUTDOWN, [proc])
                assert lc.state(name, [proc]) == 'inactive' and proc.poll() is None
        log = (tmp_path / f'{name}.log').read_text()
        assert log.count('configured') >= 2 and 'cleaned up: unconfigured' in log
    finally:
        assert stop(proc) == 0


def test_an_invalid_parameter_fails_configure_and_the_node_stays_unconfigured(probe,
                                                                              tmp_path):
    ns = unique_namespace('lcbad')
    proc = start_node('robcutt_guidance', 'guidance', ns,
                      {'autostart': False, 'lookahead': -0.3}, tmp_path)
    try:
        lc = Lifecycle(probe, ns, ['guidance'])
        assert not lc.change('guidance', Transition.TRANSITION_CONFIGURE, [proc])
        assert lc.state('guidance', [proc]) == 'unconfigured'
        log = (tmp_path / 'guidance.log').read_text()
        assert 'configure failed: invalid parameters: GuidanceParams.lookahead' in log
    finally:
        assert stop(proc) == 0


def _watch_the_graph(probe, ns) -> tuple:
    """Collect the poses and fin commands in ``ns`` and the vehicle's diagnostics.

    Returns (the poses, the fin commands, ``vehicle_report(after)``: the values of the latest
    vehicle status received after monotonic time ``after``, or None).
    """
    poses, commands, vehicle = [], [], []
    probe.node.create_subscription(PoseStamped, f'/{ns}/{topics.POSE}', poses.append,
                                   qos.CONTROL)
    probe.node.create_subscription(FinCommand, f'/{ns}/{topics.FIN_COMMAND}',
                                   commands.append, qos.CONTROL)

    def on_diag(msg):
        for st in msg.status:
            if st.name.startswith('vehicle:'):
                vehicle.append((time.monotonic(), {kv.key: kv.value for kv in st.values}))
    probe.node.create_subscription(DiagnosticArray, '/diagnostics', on_diag, 50)

    def vehicle_report(after):
        return next((v for t, v in reversed(vehicle) if t > after), None)
    return poses, commands, vehicle_report


def test_a_graph_driven_over_the_services_moves_only_while_active_and_fins_stay_safe(
        probe, tmp_path):
    ns = unique_namespace('lcgraph')
    procs = start_realtime_graph(ns, tmp_path, common={'autostart': False})
    alive = list(procs.values())
    poses, commands, vehicle_report = _watch_the_graph(probe, ns)
    try:
        names = [n for n, _ in GRAPH_NODES]
        lc = Lifecycle(probe, ns, names)
        # unconfigured: nothing moves, nothing is commanded
        assert probe.spin_until(lambda: vehicle_report(0.0) is not None, 10.0, alive)
        assert vehicle_report(0.0)['safe mode'] == 'True'
        assert vehicle_report(0.0)['lifecycle state'] == 'unconfigured'
        for transition in (Transition.TRANSITION_CONFIGURE, Transition.TRANSITION_ACTIVATE):
            for n in names[:-1]:
                assert lc.change(n, transition, alive), n
        assert lc.change('vehicle', Transition.TRANSITION_CONFIGURE, alive)
        t = time.monotonic()
        probe.spin_until(lambda: False, 1.5, alive)
        assert not poses, 'an inactive vehicle published poses'
        r = vehicle_report(t)
        assert r['lifecycle state'] == 'inactive' and r['safe mode'] == 'True'

        assert lc.change('vehicle', Transition.TRANSITION_ACTIVATE, alive)
        assert probe.spin_until(lambda: sum(c.mode == FinCommand.MODE_TRACKING
                                            for c in commands) >= 20, 30.0, alive)
        t = time.monotonic()
        assert probe.spin_until(lambda: (r := vehicle_report(t)) is not None and
                                r['safe mode'] == 'False', 5.0, alive)

        # deactivated: no more poses, the fin driver holds the safe command
        assert lc.change('vehicle', Transition.TRANSITION_DEACTIVATE, alive)
        t = time.monotonic()
        probe.spin_until(lambda: False, 0.3, alive)
        n_poses = len(poses)
        assert probe.spin_until(lambda: vehicle_report(t + 0.1) is not None, 5.0, alive)
        r = vehicle_report(t + 0.1)
        assert r['lifecycle state'] == 'inactive' and r['safe mode'] == 'True'
        assert len(poses) == n_poses
        # back to active: it moves again
        assert lc.change('vehicle', Transition.TRANSITION_ACTIVATE, alive)
        assert probe.spin_until(lambda: len(poses) > n_poses + 10, 10.0, alive)

        # the allocation deactivated: the active vehicle's watchdog makes the fins safe
        assert lc.change('fin_allocation', Transition.TRANSITION_DEACTIVATE, alive)
        t = time.monotonic()
        assert probe.spin_until(lambda: (r := vehicle_report(t + 0.3)) is not None and
                                r['safe mode'] == 'True', 5.0, alive)
    finally:
        for p in procs.values():
            assert stop(p) == 0


def _bringup(tmp_path, *extra):
    ns = unique_namespace('lcl')
    cmd = [executable_path('robcutt_bringup', 'bringup'), '--scenario', 'paper_n1',
           '--clock', 'realtime', '--quiet', '--namespace', ns, '--run-dir',
           str(tmp_path / 'run'), *launcher_domain(), *extra]
    return ns, cmd


def test_the_launcher_names_a_node_that_fails_a_transition(tmp_path):
    _, cmd = _bringup(tmp_path, '--set', 'guidance.node.stale_timeout=-1')
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert run.returncode == 1
    assert 'node guidance failed to configure: the node refused the transition' in run.stderr
    assert 'GuidanceNodeSettings.stale_timeout' in run.stderr


def test_manual_lifecycle_leaves_every_node_unconfigured_for_ros2_lifecycle_set(probe,
                                                                                tmp_path):
    ns, cmd = _bringup(tmp_path, '--manual-lifecycle', '--time-limit', '3')
    launcher = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True, start_new_session=True)
    try:
        names = [n for n, _ in GRAPH_NODES]
        lc = Lifecycle(probe, ns, names)
        for n in names:
            assert lc.state(n, [launcher]) == 'unconfigured', n
        poses = []
        probe.node.create_subscription(PoseStamped, f'/{ns}/{topics.POSE}', poses.append,
                                       qos.CONTROL)
        for transition in (Transition.TRANSITION_CONFIGURE, Transition.TRANSITION_ACTIVATE):
            for n in names:
                assert lc.change(n, transition, [launcher]), n
        assert probe.spin_until(lambda: len(poses) >= 20, 30.0, [launcher])
        # the run then ends on its 3 s time limit, as an automatic one does
        _, err = launcher.communicate(timeout=60)
    finally:
        if launcher.poll() is None:
            os.killpg(launcher.pid, signal.SIGKILL)
            launcher.wait()
    assert launcher.returncode == 3, err[-2000:]
    assert 'ros2 lifecycle set /' in err
