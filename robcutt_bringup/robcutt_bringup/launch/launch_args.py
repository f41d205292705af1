"""``bringup``'s own options, and every check that can be made before a node starts.

:func:`check` validates the flags, the scenario, its parameters and the output paths,
and computes the run's isolated environment; a bad one raises ValueError with a
one-line reason (``bringup`` prints it and exits 2).
"""
from __future__ import annotations

import argparse
import os
import sys

from robcutt_bringup.launch.goal_client import parse_point
from robcutt_bringup.launch.processes import realtime_refusal
from robcutt_bringup.run import cli_options as cli
from robcutt_bringup.run.run_options import prepare
from robcutt_common.isolation import isolate_environment
from robcutt_ros.node_main import PROFILE_ENV
from robcutt_ros.ros_names import check_namespace as check_ros_namespace

EXIT_INCOMPLETE = cli.EXIT_INCOMPLETE


def add_launch_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``bringup`` beyond those it shares with ``simulate``."""
    _add_graph_arguments(parser)
    _add_supervision_arguments(parser)


def _add_graph_arguments(parser: argparse.ArgumentParser) -> None:
    """Add what runs, and where: clock, outputs, namespace, domain and discovery."""
    parser.add_argument('--clock', choices=('realtime', 'lockstep'), default='lockstep',
                        help='lockstep: sim time, deterministic, as fast as the graph allows')
    parser.add_argument('--record', metavar='PATH', help='record an MCAP bag folder here')
    parser.add_argument('--markers', action='store_true',
                        help='also run the markers node (MarkerArray on markers/path and '
                        'markers/state, for RViz / Foxglove)')
    parser.add_argument('--namespace', default='robcutt', help='namespace of the nodes')
    parser.add_argument('--run-dir', help='folder for parameter files and node logs '
                        '(default: a new temporary folder)')
    parser.add_argument('--domain-id', type=cli.domain_id, default=None,
                        help=f'ROS domain, 0-{cli.max_domain_id()} (the RTPS port formula); '
                        'default: claim a free one in 1-100')
    parser.add_argument('--quiet', action='store_true', help='no progress lines')
    parser.add_argument('--realtime-priority', type=_fifo_priority, metavar='N',
                        help='run the control chain (the seven nodes, or the container) '
                        'under SCHED_FIFO priority N, 1-99 (needs CAP_SYS_NICE or an '
                        'RLIMIT_RTPRIO >= N; checked before any node starts); the recorder '
                        'always runs niced')
    parser.add_argument('--profile', metavar='DIR',
                        help='cProfile every process of the run (the launcher, each node '
                        'or the container, the recorder) into DIR/<name>.prof, written when '
                        'it stops; off by default (it slows the run)')


def _fifo_priority(text: str) -> int:
    value = cli.non_negative_int(text)
    if not 1 <= value <= 99:
        raise argparse.ArgumentTypeError(f'{text}: must be in [1, 99]')
    return value


def _add_supervision_arguments(parser: argparse.ArgumentParser) -> None:
    """Add how the run is supervised, shared, composed and driven."""
    parser.add_argument('--on-node-exit', choices=('stop', 'restart'), default='stop',
                        help='a control-chain node that exits: stop every node (default) '
                        'or restart it (at most --max-restarts times); the vehicle and the '
                        'recorder always stop the run')
    parser.add_argument('--max-restarts', type=cli.non_negative_int, default=3, metavar='N',
                        help='restarts allowed in one run with --on-node-exit restart, >= 0')
    parser.add_argument('--allow-shared-domain', action='store_true',
                        help='start even if the domain already has robcutt nodes on it')
    parser.add_argument('--across-hosts', action='store_true',
                        help='let nodes on other machines join the run: discovery on this '
                        'machine plus the hosts named by --peer (ROS_STATIC_PEERS)')
    parser.add_argument('--peer', action='append', default=[], metavar='HOST',
                        help='with --across-hosts: a host (name or IP address) whose nodes '
                        'may join; repeat for several')
    parser.add_argument('--whole-subnet', action='store_true',
                        help='with --across-hosts: discover on the whole subnet instead '
                        '(anyone on it who knows the domain ID can join the graph)')
    parser.add_argument('--strict', action='store_true',
                        help=f'exit {EXIT_INCOMPLETE} if the monitor missed any message '
                        'the summary or the trajectory depends on (a warning otherwise)')
    parser.add_argument('--compose', action='store_true',
                        help='run the control-chain nodes and the vehicle as nodes of one '
                        'process on one executor (robcutt_bringup container)')
    parser.add_argument('--goal', type=parse_point, metavar='X,Y,Z',
                        help='run as a FollowHelix action goal to this target [m, world '
                        "frame]: sent before the vehicle starts, its result in the summary's "
                        '"action"')
    parser.add_argument('--manual-lifecycle', action='store_true',
                        help='leave every node unconfigured, for `ros2 lifecycle set '
                        '/<namespace>/<node> configure` and `activate` by hand (default: the '
                        'launcher configures and activates them in dependency order)')


def check_namespace(namespace: str) -> str:
    """Return ``--namespace`` without its leading '/', checked by ROS's own rules.

    Not empty (the run's topics must not be global); ValueError naming the flag.
    """
    name = namespace[1:] if namespace.startswith('/') else namespace
    if not name:
        raise ValueError(f'--namespace {namespace!r}: must name a namespace (the nodes and '
                         'their topics live in it)')
    check_ros_namespace('/' + name, '--namespace')
    return name


def check(args: argparse.Namespace) -> tuple:
    """Check everything that can be checked before a node starts.

    Returns (scenario, env): the scenario and the run's isolated environment; raises
    ValueError with a one-line reason. A domain whose ports fall into the ephemeral
    range only gets a warning on stderr.
    """
    scenario = prepare(args)
    args.namespace = check_namespace(args.namespace)
    if args.record:
        cli.check_new_folder(args.record, '--record')
    if args.run_dir:
        cli.check_new_folder(args.run_dir, '--run-dir', may_exist=True)
    if args.profile:
        cli.check_new_folder(args.profile, '--profile', may_exist=True)
    if args.compose and args.on_node_exit == 'restart':
        raise ValueError('--on-node-exit restart needs separate processes, not --compose')
    if args.compose and args.manual_lifecycle:
        raise ValueError('--manual-lifecycle needs separate processes, not --compose (the '
                         'container configures and activates its nodes itself)')
    if args.domain_id is not None and cli.ephemeral_overlap(args.domain_id):
        lo, hi = cli.ephemeral_overlap(args.domain_id)
        print(f'bringup: warning: --domain-id {args.domain_id} uses ports inside the '
              f'ephemeral range {lo}-{hi} of this machine; another program may hold them',
              file=sys.stderr)
    if (args.peer or args.whole_subnet) and not args.across_hosts:
        raise ValueError('--peer and --whole-subnet need --across-hosts')
    if args.across_hosts and not (args.peer or args.whole_subnet):
        raise ValueError('--across-hosts needs the hosts that may join: --peer HOST '
                         '(repeatable), or --whole-subnet to open discovery to the whole '
                         'subnet')
    try:
        env = isolate_environment(dict(os.environ), domain_id=args.domain_id,
                                  peers=args.peer, whole_subnet=args.whole_subnet)
    except ValueError as exc:
        raise ValueError(f'--peer: {exc}') from None
    if args.realtime_priority is not None:
        refusal = realtime_refusal(args.realtime_priority)
        if refusal is not None:
            raise ValueError(f'--realtime-priority {args.realtime_priority}: {refusal}')
    if args.profile:        # every node's run_session (and the container) honours it
        env[PROFILE_ENV] = os.path.abspath(args.profile)
    return scenario, env
