"""The launcher's parts, each alone (no node process, no ROS graph).

The pre-start checks, the run's plan, the supervisor's restart policy and stop flag, the watch's
end conditions and the summary writer's warnings and exit codes.
"""
import json
import signal
import time

import pytest
from robcutt_bringup.launch import launch_args, launch_plan, launcher, run_summary, run_watch
from robcutt_bringup.launch.supervisor import Interrupted, StopRequest, Supervisor
from robcutt_bringup.run import cli_options as cli
from robcutt_common import topics
import yaml


def _args(*argv):
    return launcher.build_parser().parse_args(list(argv))


# --- launch_args: what is refused before a node starts ---

@pytest.mark.parametrize('argv, reason', [
    (('--peer', 'hostx'), '--peer and --whole-subnet need --across-hosts'),
    (('--whole-subnet',), '--peer and --whole-subnet need --across-hosts'),
    (('--across-hosts',), '--across-hosts needs the hosts that may join: --peer HOST'),
    (('--compose', '--on-node-exit', 'restart'),
     '--on-node-exit restart needs separate processes, not --compose'),
    (('--compose', '--manual-lifecycle'), '--manual-lifecycle needs separate processes'),
    (('--record', '/nonexistent-robcutt/bag'), '--record /nonexistent-robcutt/bag: parent '
     'folder /nonexistent-robcutt does not exist'),
    (('--set', 'guidance.lookahead=['),
     "override 'guidance.lookahead=[': the value is not valid YAML"),
])
def test_check_refuses_with_a_one_line_reason(argv, reason):
    with pytest.raises(ValueError) as exc:
        launch_args.check(_args(*argv))
    assert str(exc.value).startswith(reason)
    assert '\n' not in str(exc.value)


def test_check_returns_the_scenario_and_an_isolated_environment():
    scenario, env = launch_args.check(_args('--scenario', 'paper_n2', '--domain-id', '17',
                                            '--time-limit', '12.5'))
    assert scenario.name == 'paper_n2' and scenario.time_limit == 12.5
    assert env['ROS_DOMAIN_ID'] == '17'
    assert env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'


# --- launch_plan: the processes and their parameter files ---

def _params(path):
    with open(path) as f:
        return yaml.safe_load(f)['/**']['ros__parameters']


def test_plan_lockstep_with_recorder_and_markers(tmp_path):
    args = _args('--record', str(tmp_path / 'bag'), '--markers', '--namespace', 'rc',
                 '--time-limit', '30')
    scenario, _ = launch_args.check(args)
    nodes, recorder = launch_plan.make_processes(args, scenario, 42, str(tmp_path))
    names = [p.name for p in nodes]
    assert names == [n for n, _, _ in launch_plan.NODES[:-1]] + ['markers', 'vehicle']
    vehicle = _params(tmp_path / 'vehicle.params.yaml')
    assert vehicle['use_sim_time'] is False
    assert vehicle['node']['seed'] == 42 and vehicle['node']['clock_mode'] == 'lockstep'
    assert vehicle['node']['stop_at_target'] is True
    assert vehicle['node']['time_limit'] == 30.0
    # the monitor on the vehicle's outputs of its summary, the recorder on every output
    assert vehicle['node']['wait_for_subscribers'] == \
        f'bringup_monitor:ground_truth+odometry,recorder,markers:{topics.POSE}'
    assert launch_plan.waited_subscribers(args, composed=True) == 'bringup_monitor,recorder'
    # /clock only where the sim clock is needed: the path generator, the recorder; the
    # event-driven nodes and the markers run on their input stamps
    for name in ('guidance', 'surge_controller', 'heading_controller', 'depth_controller',
                 'fin_allocation', 'markers'):
        params = _params(tmp_path / f'{name}.params.yaml')
        assert params['use_sim_time'] is False and \
            params['node']['time_source'] == 'stamps', name
    guidance = _params(tmp_path / 'guidance.params.yaml')['node']
    assert guidance['stale_timeout'] == scenario.node_settings('guidance')['stale_timeout']
    path_generator = _params(tmp_path / 'path_generator.params.yaml')
    assert path_generator['use_sim_time'] is True
    assert 'time_source' not in path_generator.get('node', {})
    mission = _params(tmp_path / 'path_generator.params.yaml')['mission']
    assert mission['landing_threshold'] == scenario.metrics.landing_threshold
    markers = _params(tmp_path / 'markers.params.yaml')
    assert markers['lookahead'] == scenario.algorithm_parameters('guidance')['lookahead']
    assert nodes[0].ros_args[:4] == ['-r', '__ns:=/rc', '-r', '__node:=path_generator']
    assert nodes[0].ros_args[-2:] == ['-p', 'autostart:=false']
    assert recorder.name == 'recorder'
    assert 'use_sim_time:=true' in recorder.ros_args
    assert f'output:={tmp_path / "bag"}' in recorder.ros_args


def test_plan_realtime_runs_on_no_time_limit_in_the_graph(tmp_path):
    args = _args('--clock', 'realtime')
    scenario, _ = launch_args.check(args)
    nodes, recorder = launch_plan.make_processes(args, scenario, 1, str(tmp_path))
    assert recorder is None and nodes[-1].name == 'vehicle'
    settings = _params(tmp_path / 'vehicle.params.yaml')['node']
    assert settings['stop_at_target'] is False and settings['time_limit'] == 0.0  # defaults
    assert settings['clock_mode'] == 'realtime'
    assert settings['wait_for_subscribers'] == 'bringup_monitor:ground_truth+odometry'
    for name in ('guidance', 'fin_allocation', 'path_generator'):
        params = _params(tmp_path / f'{name}.params.yaml')
        assert params['use_sim_time'] is False, name
        assert 'time_source' not in params.get('node', {}), name     # the node clock


def test_plan_composed_with_markers_keeps_the_markers_beside_the_container(tmp_path):
    args = _args('--compose', '--markers', '--run-dir', str(tmp_path))
    scenario, _ = launch_args.check(args)
    _, nodes, _ = launch_plan.prepare_run(args, scenario, 1)
    assert [p.name for p in nodes] == ['markers', 'container']    # the container last
    container = nodes[-1]
    assert container.arguments[:len(launch_plan.NODES)] == [n for n, _, _ in launch_plan.NODES]
    with open(tmp_path / 'container.params.yaml') as f:
        combined = yaml.safe_load(f)
    assert '/robcutt/markers' not in combined
    guidance = combined['/robcutt/guidance']['ros__parameters']
    assert guidance['use_sim_time'] is False and guidance['node']['time_source'] == 'stamps'
    assert combined['/robcutt/path_generator']['ros__parameters']['use_sim_time'] is True


# --- supervisor: restart policy, pids.json, the stop flag ---

class FakeProcess:
    def __init__(self, name, code=None):
        self.name, self.code, self.stopping, self.starts = name, code, False, 0
        self.process = type('P', (), {'pid': 1000 + len(name)})()

    def start(self, env):
        self.starts += 1
        self.code = None            # running again

    def poll(self):
        return self.code


def test_supervisor_restarts_a_chain_node_at_most_max_restarts_times(tmp_path, capsys):
    sup = Supervisor({}, str(tmp_path), lambda text: None, 'restart', max_restarts=1)
    guidance, vehicle = FakeProcess('guidance'), FakeProcess('vehicle')
    for p in (guidance, vehicle):
        sup.start(p)
    pids = json.loads((tmp_path / 'pids.json').read_text())
    assert pids == {'guidance': 1008, 'vehicle': 1007}
    brought_up = []
    assert sup.exited(brought_up.append) is None            # all running
    guidance.code = -9
    assert sup.exited(brought_up.append) is None            # restarted
    assert (guidance.starts, sup.restarts, brought_up) == (2, 1, [guidance])
    assert 'node guidance exited with code -9; restarting it (1/1)' in capsys.readouterr().err
    guidance.code = 3
    assert sup.exited(brought_up.append) == ('guidance', 3)  # no restart left
    assert guidance.starts == 2


def test_supervisor_never_restarts_the_vehicle_and_ignores_a_stopping_node(tmp_path):
    sup = Supervisor({}, str(tmp_path), lambda text: None, 'restart', max_restarts=5)
    chain, vehicle = FakeProcess('fin_allocation'), FakeProcess('vehicle')
    sup.start(chain)
    sup.start(vehicle, write_pids=False)
    assert list(json.loads((tmp_path / 'pids.json').read_text())) == ['fin_allocation']
    chain.code, chain.stopping = 0, True
    vehicle.code = 1
    assert sup.exited() == ('vehicle', 1) and sup.restarts == 0
    stop = Supervisor({}, str(tmp_path), lambda text: None)    # default: stop the run
    stop.started = [FakeProcess('guidance', code=2)]
    assert stop.exited() == ('guidance', 2)


def test_stop_request_keeps_the_first_signal_and_raises_only_when_checked():
    stop = StopRequest()
    stop.check()                                 # nothing yet
    stop(signal.SIGTERM, None)
    stop(signal.SIGINT, None)                    # a second signal does not replace it
    with pytest.raises(Interrupted) as exc:
        stop.check()
    assert exc.value.signum == signal.SIGTERM


# --- run_watch: when the run is over ---

class FakeMonitor:
    def __init__(self, sim_time=0.0, reached=None, last_truth=None):
        self._t, self.reached_stamp, self.last_truth = sim_time, reached, last_truth
        self.commands, self.measured, self.truth = {}, {}, {}
        self.latest_setpoint = None

    def sim_time(self):
        return self._t


class FakeExecutor:
    def spin_once(self, timeout_sec):
        pass


def test_watch_ends_at_the_target_or_the_time_limit():
    monitor = FakeMonitor(sim_time=10.0)
    watch = run_watch.RunWatch(FakeExecutor(), monitor, lockstep=False, period=0.05,
                               time_limit=20.0, say=lambda text: None)
    assert watch.ended() is None
    monitor.reached_stamp = 7
    monitor.commands[7] = 'command of the step'       # there: no wait
    assert watch.ended() == 'target reached'
    monitor.reached_stamp, monitor._t, monitor.last_truth = None, 20.0, 9
    monitor.commands[9] = 'command'
    assert watch.ended() == 'time limit'


def test_watch_lockstep_limit_is_half_a_period_early_and_a_stall_ends_the_run(capsys):
    monitor = FakeMonitor(sim_time=19.974)
    watch = run_watch.RunWatch(FakeExecutor(), monitor, lockstep=True, period=0.05,
                               time_limit=20.0, say=lambda text: None)
    assert watch.limit == pytest.approx(19.975)
    assert watch.ended() is None
    monitor.last_truth_wall = time.monotonic() - run_watch.STALL_TIMEOUT - 1.0
    assert watch.ended() == 'time limit'
    assert 'no new step for 60 s of wall time at t = 19.97 s' in capsys.readouterr().err


def test_lockstep_end_waits_for_a_fin_command_the_transport_delivers_late(monkeypatch):
    """A starved reliable reader gets a lost sample only at the writer's next heartbeat.

    Until then nothing after it arrives either: the other topics go quiet first. The end of a
    lockstep run waits for every step's fin command, not only for quiet.
    """
    from robcutt_bringup.launch.graph_monitor import GraphMonitor
    h = 50_000_000
    monitor = FakeMonitor()
    monitor.first_truth, monitor.last_truth, monitor.received = 0, 4 * h, lambda: 0
    monitor.resolve_pending = lambda final=False: None
    monitor.missing_steps = lambda period, until=None: GraphMonitor.missing_steps(
        monitor, period, until)
    for k in range(5):
        monitor.truth[k * h] = monitor.measured[k * h] = 'row'
        monitor.commands[k * h] = 'command'
    del monitor.commands[2 * h], monitor.commands[3 * h], monitor.commands[4 * h]
    clock = {'t': 0.0}
    monkeypatch.setattr(run_watch.time, 'monotonic', lambda: clock['t'])

    class LateExecutor:
        def spin_once(self, timeout_sec):
            clock['t'] += timeout_sec
            if clock['t'] >= 3.0:               # the heartbeat: the held samples arrive
                for k in (2, 3, 4):
                    monitor.commands[k * h] = 'command'

    run_watch.await_command(LateExecutor(), monitor, 4 * h, lockstep=True, period=0.05)
    assert 3.0 <= clock['t'] < 3.0 + run_watch.QUIET + 0.1
    assert GraphMonitor.missing_steps(monitor, 0.05, 4 * h) == 0
    # without the period (no step check) it stops at the first quiet moment, as before
    del monitor.commands[4 * h]
    clock['t'] = -10.0                          # the held sample would come at t = 3 s
    run_watch.await_command(LateExecutor(), monitor, 4 * h, lockstep=True)
    assert clock['t'] < -10.0 + run_watch.QUIET + 0.1
    assert 4 * h not in monitor.commands


# --- run_summary: warnings and exit codes ---

def test_warn_missing_counts_every_missed_message(capsys):
    assert run_summary.warn_missing({'missed_messages': {}, 'missing_steps': 0}) is False
    assert capsys.readouterr().err == ''
    assert run_summary.warn_missing({'missed_messages': {'pose': 2, 'fin_command': 3},
                                     'missing_steps': 4}) is True
    err = capsys.readouterr().err
    assert 'missed 5 messages (fin_command: 3, pose: 2, 4 steps without ground truth)' in err


def test_warn_foreign_names_the_publisher_and_what_happened(capsys):
    run_summary.warn_foreign({'foreign_messages': {
        '/robcutt/fin_command': {'/robcutt/intruder': 12}, '/robcutt/pose': {'/x/y': 1}}})
    err = capsys.readouterr().err.splitlines()
    assert err == ['bringup: ERROR: 12 messages on /robcutt/fin_command from '
                   '/robcutt/intruder, dropped by the fin driver',
                   'bringup: ERROR: 1 messages on /robcutt/pose from /x/y, not used']


@pytest.mark.parametrize('outcome, failed, interrupted, incomplete, strict, code', [
    ('target reached', None, None, False, False, cli.EXIT_OK),
    ('time limit', None, None, False, False, cli.EXIT_NOT_REACHED),
    ('node failed', ('guidance', -9), None, False, False, cli.EXIT_FAILED),
    ('interrupted', None, signal.SIGINT, False, False, 130),
    ('interrupted', None, signal.SIGTERM, True, True, 143),
    ('target reached', None, None, True, False, cli.EXIT_OK),
    ('target reached', None, None, True, True, cli.EXIT_INCOMPLETE),
])
def test_exit_code(outcome, failed, interrupted, incomplete, strict, code):
    assert run_summary.exit_code(outcome, failed, interrupted, incomplete, strict) == code


def test_the_launcher_keeps_its_names():
    assert launcher.NODES is launch_plan.NODES and launcher.NODES[-1][0] == 'vehicle'
    assert launcher.STOP_GRACE < launcher.STOP_TIMEOUT
    assert launcher.EXIT_CODES == (0, 1, 2, 3, 5, 130, 143)


# --- run_log.step_table: the monitor's messages as the in-process loop's table ---

def test_step_table_holds_the_last_values_and_applies_the_fin_watchdog():
    from robcutt_bringup.run.run_log import COL, LOG_COLUMNS, step_table
    from robcutt_common.fin import FinSetpoint
    ms = 1_000_000
    t0 = 5_000 * ms                        # the first ground truth's stamp [ns]
    truth = {t0 + k * ms: tuple(float(k + i) for i in range(8)) for k in (0, 50, 100, 400)}
    command = FinSetpoint(1.0, 2.0, 0.3, 0.1, 0.2)
    safe = FinSetpoint.safe(0.5, 0.0)
    table = step_table(truth, {t0: (9.0,) * 8}, {t0: (0.1, 0.2, 0.3, 0.4)},
                       {t0 + 50 * ms: (1.0, 2.0, 3.0)}, {t0: (command, 0)}, 0.25, safe,
                       until_stamp=t0 + 400 * ms)
    assert table.shape == (4, len(LOG_COLUMNS))
    assert list(table[:, COL['t']]) == [0.0, 0.05, 0.1, 0.4]
    assert list(table[:, COL['y']]) == [1.0, 51.0, 101.0, 401.0]
    assert table[0, COL['x_meas']] == 9.0 and all(table[1:, COL['x_meas']] != 9.0)
    assert list(table[:, COL['guidance_error']]) == [0.4] * 4            # held
    assert list(table[:, COL['tau_r']]) == [0.0, 2.0, 2.0, 2.0]          # held from 0.05 s
    fins = table[:, COL['fin_left_hz']:COL['deflection'] + 1]
    assert [tuple(r) for r in fins[:3]] == [command.as_tuple()] * 3      # fresh <= 0.25 s
    assert tuple(fins[3]) == safe.as_tuple()                             # 0.4 s old: safe
    assert step_table(truth, {}, {}, {}, {}, 0.25, safe, until_stamp=t0 - 1).shape == \
        (0, len(LOG_COLUMNS))
