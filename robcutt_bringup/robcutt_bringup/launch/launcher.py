"""bringup: run a scenario through the node graph.

Starts every node as its own process with the scenario's parameters, on a private ROS domain,
supervises them, ends the run at the target or the time limit (in lockstep, in the graph
itself), stops the nodes in order and prints a summary (the object of ``simulate --json``).
Flags, scenario, parameters and output paths are checked before any node starts.
``DESCRIPTION`` below is its ``--help`` text (usage, ``--strict``, ``--profile``, signals).

Details: doc/architecture.md#the-launcher-launcher
"""
from __future__ import annotations

import argparse
import os
import signal
import sys
import time

from robcutt_bringup.launch import launch_args, run_summary, start_order
from robcutt_bringup.launch.goal_client import GoalError
from robcutt_bringup.launch.launch_plan import (EXPECTED_PUBLISHERS, make_processes, NODES,
                                                prepare_run, write_params)
from robcutt_bringup.launch.lifecycle_driver import bring_up, TransitionFailed
from robcutt_bringup.launch.run_watch import drain, plain_spin, report_foreign, RunWatch
from robcutt_bringup.launch.supervisor import (GraphSession, Interrupted,
                                               RECORDER_STOP_TIMEOUT, spin, STOP,
                                               STOP_GRACE, STOP_TIMEOUT, Supervisor)
from robcutt_bringup.run import cli_options as cli
from robcutt_bringup.run.run_options import add_run_arguments
from robcutt_common.help_text import one_line
from robcutt_ros.node_main import profiled


# The --help text.
DESCRIPTION = """\
bringup: run a scenario through the node graph.

    ros2 run robcutt_bringup bringup --scenario paper_n1 [--clock realtime|lockstep]
        [--record PATH] [--markers] [--seed N] [--set NODE.PARAM=VALUE ...] [--json]
        [--trajectory PATH] [--goal X,Y,Z] [--manual-lifecycle]

Starts every node as its own process (as ros2 run would) with the scenario's
parameters, on a private ROS domain with localhost discovery; supervises them; ends
the run when the target is reached or the time limit passes; stops the nodes in order
(the vehicle first, then the chain with the recorder, which drains and finalises the
bag); prints a summary (the same object as simulate --json). If a node exits on its
own, every other node is stopped and the launcher exits non-zero, naming the node and
its exit code. Flags, scenario, parameters and output paths are checked before any
node starts.

In lockstep the run ends in the graph itself: the vehicle stops stepping after the
step whose guidance setpoint says the target is reached, or at the time limit
(``node.stop_at_target``, ``node.time_limit``), so the trajectory, the summary and a
bag hold the same steps at any machine load. The launcher then takes what is still
queued and stops the nodes. Messages the launcher's monitor never got (gaps in the
publishers' sequence numbers; in lockstep also steps without ground truth) are counted
in the summary (``missed_messages``, ``missing_steps``) and named in a warning;
``--strict`` turns them into exit code 5.

``--profile DIR`` runs every process of the run under cProfile (off by default): the
launcher writes ``DIR/bringup.prof``, each node ``DIR/<node>.prof`` (or the container
``DIR/container.prof``), the recorder ``DIR/recorder.prof``, each when it stops.

Ctrl-C / SIGTERM only set a flag that the run loop checks between two spins (the
handler never raises inside rclpy); the nodes are stopped in order and the summary of
the run so far is printed, marked interrupted. A signal after the run ended (during the
stop, the drain or the summary) exits 130/143 once they are done.
"""

# The parts (launch_args, launch_plan, start_order, supervisor, run_watch, run_summary)
# are importable alone; these names stay importable from here too.
__all__ = ['main', 'build_parser', 'EXIT_CODES', 'EXIT_INCOMPLETE', 'NODES',
           'EXPECTED_PUBLISHERS', 'make_processes', 'write_params', 'STOP_TIMEOUT',
           'STOP_GRACE', 'RECORDER_STOP_TIMEOUT']

EXIT_INCOMPLETE = cli.EXIT_INCOMPLETE
EXIT_CODES = (cli.EXIT_OK, cli.EXIT_FAILED, cli.EXIT_USAGE, cli.EXIT_NOT_REACHED,
              cli.EXIT_INCOMPLETE, cli.EXIT_SIGINT, cli.EXIT_SIGTERM)


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser('bringup', DESCRIPTION, EXIT_CODES)
    add_run_arguments(parser)
    launch_args.add_launch_arguments(parser)
    return parser


def _say(quiet: bool):
    if quiet:
        return lambda text: None
    return lambda text: print(text, file=sys.stderr, flush=True)


def _supervise(args, scenario, session, supervisor) -> tuple:
    """Spin until the run ends: (outcome, None), or ('node failed', (name, exit code))."""
    def bring_up_again(p) -> None:
        if not args.manual_lifecycle:
            bring_up(session.executor, session.lifecycle, [p], supervisor.say,
                     supervisor.started)
    watch = RunWatch(session.executor, session.monitor, args.clock == 'lockstep',
                     scenario.algorithm_parameters('vehicle')['period'],
                     scenario.time_limit, supervisor.say)
    while True:
        spin(session.executor, 0.05)
        session.monitor.resolve_pending()
        failed = supervisor.exited(bring_up_again)
        if failed:
            return 'node failed', failed
        outcome = watch.ended()
        if outcome is not None:
            report_foreign(session.monitor)   # the graph once more, at the last step
            return outcome, None
        watch.tick()


def _run_graph(args, scenario, session, supervisor, nodes, recorder) -> dict:
    """Start, supervise and stop the graph; what happened, as a dict."""
    run = {'outcome': 'time limit', 'failed': None, 'interrupted': None,
           'goal_error': None, 'action': None}
    try:
        start_order.start_graph(args, session, nodes, recorder, supervisor)
        run['outcome'], run['failed'] = _supervise(args, scenario, session, supervisor)
        if session.goal_client is not None:
            run['action'] = session.goal_client.wait_result(
                session.executor, 2.0 if run['outcome'] == 'target reached' else 0.0)
    except GoalError as exc:
        run['outcome'], run['goal_error'] = 'goal rejected', str(exc)
    except TransitionFailed as exc:
        run['outcome'], run['failed'] = 'node failed', (exc.node, exc)
    except Interrupted as exc:
        run['outcome'], run['interrupted'] = 'interrupted', exc.signum
    finally:
        run['codes'] = supervisor.stop()
    return run


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:       # everything that can be checked before a node starts
        scenario, env = launch_args.check(args)
    except ValueError as exc:
        print(f'bringup: {one_line(str(exc))}', file=sys.stderr)
        return cli.EXIT_USAGE
    os.environ.update(env)
    with profiled('bringup', folder=args.profile or ''):   # '': not $ROBCUTT_PROFILE
        return _launch(args, scenario, env)


def _launch(args, scenario, env: dict) -> int:
    """Run the checked scenario through the graph; the exit code."""
    seed = scenario.seed if args.seed is None else args.seed
    run_dir, nodes, recorder = prepare_run(args, scenario, seed)
    say = _say(args.quiet)
    peers = f' + {env["ROS_STATIC_PEERS"]}' if env.get('ROS_STATIC_PEERS') else ''
    say(f'bringup: {scenario.name}, seed {seed}, {args.clock}, ROS_DOMAIN_ID '
        f'{env["ROS_DOMAIN_ID"]}, discovery {env["ROS_AUTOMATIC_DISCOVERY_RANGE"]}{peers}, '
        f'logs in {run_dir}')
    session = GraphSession(args.namespace, EXPECTED_PUBLISHERS, [p.name for p in nodes],
                           goal=bool(args.goal),
                           steps_path=os.path.join(run_dir, 'steps.bin'))
    supervisor = Supervisor(env, run_dir, say, args.on_node_exit, args.max_restarts)
    wall0 = time.perf_counter()
    code = start_order.guard_domain(session, env['ROS_DOMAIN_ID'], args.allow_shared_domain)
    if code is not None:
        return code
    run = _run_graph(args, scenario, session, supervisor, nodes, recorder)
    run_summary.recover_bag(args.record, run['codes'].get('recorder'))
    # Take what is still queued from the stopped graph (no stop check: we are stopping).
    drain(session.executor, session.monitor, 0.1, 5.0, spin=plain_spin)
    wall = time.perf_counter() - wall0
    if run['failed']:
        run_summary.report_failure(run['failed'], run['codes'], supervisor.started)
    if run['goal_error'] is not None:
        print(f'bringup: --goal: {run["goal_error"]}', file=sys.stderr)
        session.close()
        return cli.EXIT_USAGE
    summary, log = run_summary.summarize(session.monitor, scenario, seed, wall, args.clock,
                                         run['outcome'])
    if summary is not None and session.goal_client is not None:
        summary['action'] = run['action']
    incomplete = run_summary.write_outputs(summary, log, args.json, args.trajectory)
    sys.stdout.flush()
    late = _late_signal(run)
    session.close()
    return run_summary.exit_code(run['outcome'], run['failed'], late, incomplete,
                                 args.strict)


def _late_signal(run: dict) -> int | None:
    """Return the signal that interrupted the run, or one that came after it ended.

    A SIGINT/SIGTERM during the stop, the drain or the summary is honoured once they are
    done (130/143); the run's own outcome stays in the summary.
    """
    if run['interrupted'] is not None or STOP.signum is None:
        return run['interrupted']
    print(f'bringup: {signal.Signals(STOP.signum).name} after the run ended '
          f'({run["outcome"]}), during the stop: exit {128 + STOP.signum}', file=sys.stderr,
          flush=True)
    return STOP.signum


if __name__ == '__main__':
    sys.exit(main())
