"""``ros2 run robcutt_bringup container``: several robcutt nodes in one process.

Each NODE (``path_generator``, ``guidance``, the three controllers, ``fin_allocation``,
``vehicle``) is built as its own ``rclpy`` ``Node`` with the name, topics and QoS it has as
a process of its own, and all of them spin on one executor; messages between them still go
through the middleware. Parameters come from one ``--params-file`` keyed by full node name.
A composed vehicle drives the executor once the observers named by
``--wait-for-subscribers`` have subscribed. ``DESCRIPTION`` below is its ``--help`` text.

Details: doc/nodes-and-topics.md#the-container-compose
"""
from __future__ import annotations

import argparse
import sys
import time
from typing import Callable

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.signals import SignalHandlerOptions
from rclpy.utilities import remove_ros_args

from robcutt_bringup.run import cli_options as cli
from robcutt_common import stop_signals
from robcutt_common.help_text import one_line
from robcutt_ros.message_source import node_path, resolve_node
from robcutt_ros.node_main import (arm_stop_deadline, begin_spin, check_ros_inputs,
                                   dump_stacks_on_sigusr1, make_executor, profile_folder,
                                   profiled, spin_until_shutdown, stopped_before_start,
                                   USAGE_ERRORS)


# The --help text.
DESCRIPTION = """\
``ros2 run robcutt_bringup container``: several robcutt nodes in one process.

    container NODE [NODE ...] [--wait-for-subscribers NAME,NAME] [--startup-timeout S]
              [--ros-args -r __ns:=/robcutt --params-file all.yaml ...]

Composition as ROS 2 understands it: each NODE (``path_generator``, ``guidance``,
``surge_controller``, ``heading_controller``, ``depth_controller``, ``fin_allocation``,
``vehicle``) is built as its own ``rclpy`` ``Node`` object, with the name, topics and QoS
it has as a process of its own, and all of them are added to one executor
(``ROBCUTT_EXECUTOR``, as for a single node). Messages between them still go through the
middleware, so ``ros2 topic echo``, the recorder and the tests see the same graph;
what is saved is one process, one executor and one wait set instead of one per node.

Parameters: one ``--params-file`` for all, keyed by each node's full name
(``/robcutt/guidance: ros__parameters: ...``); ``bringup --compose`` writes it from the
same per-node parameters as a separate-process run. Any subset can be composed, for
example everything but the vehicle, when a real vehicle's driver runs elsewhere.

The vehicle, if composed, is built with the others and then drives the executor (its
lockstep loop, as in its own process). Before its first step the container waits (at
most ``--startup-timeout``) until every node named by ``--wait-for-subscribers``
subscribes to the composed nodes' topics: once that node subscribes to one of them,
until its set of subscriptions has stayed the same for ``SETTLE`` (the endpoints of one
participant are announced together, and the other side needs the same time to match
ours: a reliable, volatile reader that has not matched a writer yet loses what it
sends). The vehicle then waits for them on its own outputs (its
``node.wait_for_subscribers``), as in its own process.

With ``ROBCUTT_PROFILE=DIR`` (``bringup --compose --profile DIR``) the container runs
under cProfile and writes ``DIR/container.prof`` when it stops (see
``robcutt_ros.node_main.profiled``).

Exit codes: 0 after Ctrl-C or SIGTERM, 2 for bad arguments or an invalid parameter,
4 when the simulated vehicle left its work volume (as ``vehicle``).
"""

SETTLE = 0.3  # [s] a waited-for node's subscriptions unchanged this long: all discovered


def _path_generator():
    from robcutt_guidance.nodes.path_generator_node import PathGeneratorNode
    return PathGeneratorNode()


def _guidance():
    from robcutt_guidance.nodes.guidance_node import GuidanceNode
    return GuidanceNode()


def _controller(channel_name: str) -> Callable[[], object]:
    def make():
        from robcutt_control.nodes import controller_node
        return controller_node.ControllerNode(getattr(controller_node, channel_name))
    return make


def _fin_allocation():
    from robcutt_control.nodes.fin_allocation_node import FinAllocationNode
    return FinAllocationNode()


def _vehicle():
    from robcutt_sim.nodes.vehicle_node import VehicleNode
    return VehicleNode()


def _vehicle_spin(node, executor) -> bool:
    """Run the vehicle's own loop.

    True if it ended on SIGINT/SIGTERM (the vehicle's handler took the signal, so the container
    must end too rather than spin on).
    """
    from robcutt_sim.nodes.vehicle_node import spin, stop_requested
    spin(node, executor)
    return stop_requested()


#: node name -> factory of its Node, in the order a graph starts them (vehicle last).
COMPONENTS: dict = {
    'path_generator': _path_generator,
    'guidance': _guidance,
    'surge_controller': _controller('SURGE'),
    'heading_controller': _controller('HEADING'),
    'depth_controller': _controller('DEPTH'),
    'fin_allocation': _fin_allocation,
    'vehicle': _vehicle,
}
DRIVER = 'vehicle'      # the node whose own loop spins the executor


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser(
        'container', DESCRIPTION, (cli.EXIT_OK, cli.EXIT_FAILED, cli.EXIT_USAGE),
        epilog='ROS arguments (remappings, --params-file) follow --ros-args and apply to '
               'every composed node.')
    # choices checked in parse_arguments: argparse 3.11 rejects an empty '*' list
    parser.add_argument('nodes', nargs='*', metavar='NODE',
                        help=f'nodes to compose: {", ".join(COMPONENTS)}')
    parser.add_argument('--wait-for-subscribers', default='', metavar='NAME,NAME',
                        help='before building the vehicle, wait for these nodes to '
                             "subscribe to the other composed nodes' topics")
    parser.add_argument('--startup-timeout', type=cli.positive_float, default=30.0, metavar='S',
                        help='longest wait for --wait-for-subscribers (default 30 s)')
    return parser


def parse_arguments(argv: list) -> argparse.Namespace:
    parser = build_parser()
    try:
        check_ros_inputs(argv)
        user = remove_ros_args(['container', *argv])[1:]
    except Exception as exc:     # a ValueError of ours or rcl's RCLInvalidROSArgsError
        parser.error(one_line(str(exc).split(', at ')[0]))
    # unknown flags are named before a missing NODE (argparse would say NODE first)
    args, unknown = parser.parse_known_args(user)
    if unknown:
        parser.error(f'unrecognized arguments: {" ".join(unknown)}')
    if not args.nodes:
        parser.error('the following arguments are required: NODE')
    for name in args.nodes:
        if name not in COMPONENTS:
            parser.error(f'argument NODE: invalid choice: {name!r} (choose from '
                         f'{", ".join(COMPONENTS)})')
    if len(set(args.nodes)) != len(args.nodes):
        parser.error(f'a node is named twice: {" ".join(args.nodes)}')
    if not args.startup_timeout > 0:
        parser.error(f'--startup-timeout {args.startup_timeout}: must be > 0')
    # the start order of a graph, whatever the order on the command line
    args.nodes = [n for n in COMPONENTS if n in args.nodes]
    return args


def _subscriptions_of(name: str, nodes: list) -> frozenset:
    """Return (topic, node) pairs of what node ``name`` subscribes to.

    The topics of ``nodes`` that node ``name`` (relative: in their namespace) subscribes to,
    as the publishing side sees it.
    """
    found = set()
    for node in nodes:
        wanted = resolve_node(name, node.get_namespace())
        for pub in node.publishers:
            infos = node.get_subscriptions_info_by_topic(pub.topic_name)
            if any(node_path((i.node_namespace, i.node_name)) == wanted for i in infos):
                found.add(pub.topic_name)
    return frozenset(found)


def wait_for_subscribers(executor, nodes: list, names: list, timeout: float) -> list:
    """Spin until each of ``names`` subscribes to the composed nodes' topics.

    See the module docstring; returns the names that did not within ``timeout``.
    """
    deadline = time.monotonic() + timeout
    missing = []
    for name in names:
        seen, since = frozenset(), None
        while rclpy.ok():
            now = time.monotonic()
            current = _subscriptions_of(name, nodes)
            if current != seen:
                seen, since = current, now
            elif current and now - since >= SETTLE:
                break
            if now > deadline:
                missing.append(name)
                break
            executor.spin_once(timeout_sec=0.05)
    return missing


def container_process(nodes: list, namespace: str, run_dir: str, wait_for: str):
    """Return the one ``container`` process of ``bringup --compose``.

    It takes the place of the separate node processes ``nodes`` (``processes.NodeProcess``,
    with their parameter files): their parameters in one file keyed by full node name, the
    same namespace.
    """
    import os

    import yaml

    from robcutt_bringup.launch.processes import NodeProcess
    from robcutt_common.param_files import node_parameters

    combined = {}
    for p in nodes:
        params = node_parameters(p.ros_args[p.ros_args.index('--params-file') + 1])
        combined[f'/{namespace}/{p.name}'] = {'ros__parameters': params}
    path = os.path.join(run_dir, 'container.params.yaml')
    with open(path, 'w') as f:
        yaml.safe_dump(combined, f, sort_keys=False)
    arguments = [p.name for p in nodes]
    if wait_for:
        arguments += ['--wait-for-subscribers', wait_for]
    return NodeProcess('container', 'robcutt_bringup', 'container',
                       ['-r', f'__ns:=/{namespace}', '--params-file', path],
                       os.path.join(run_dir, 'container.log'), arguments=arguments)


def _compose_and_spin(args, nodes: list) -> int:
    """Build the nodes (appended to ``nodes``) on one executor and spin until the stop."""
    executor = make_executor()
    for name in args.nodes:
        node = COMPONENTS[name]()
        executor.add_node(node)
        nodes.append(node)
        if hasattr(node, 'autostart'):   # managed: configure + activate, in start order
            node.autostart()
        if stopped_before_start('container'):
            return 0
    if DRIVER in args.nodes:
        names = [n.strip() for n in args.wait_for_subscribers.split(',') if n.strip()]
        missing = wait_for_subscribers(executor, nodes, names, args.startup_timeout)
        vehicle = nodes[-1]
        if missing:
            vehicle.get_logger().warning(
                f'{missing} did not subscribe to the composed nodes within '
                f'{args.startup_timeout} s; starting anyway')
        # returns when the vehicle has finished, or on a signal: then the container
        # ends now, as a separate vehicle process would
        if _vehicle_spin(vehicle, executor):
            return 0
    if begin_spin('container'):
        spin_until_shutdown(executor)
    return 0


def main(argv=None) -> int:
    stop_signals.install()
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parse_arguments(argv)
    if stopped_before_start('container'):
        return 0
    try:
        profile_folder()                 # a bad $ROBCUTT_PROFILE: one line, before init
    except ValueError as exc:
        print(f'container: {exc}', file=sys.stderr)
        return 2
    dump_stacks_on_sigusr1()
    # signals stay noted through the start-up; rclpy's handlers come with the spin
    rclpy.init(args=['container', *argv], signal_handler_options=SignalHandlerOptions.NO)
    nodes = []
    code = 0
    try:
        with profiled('container'):     # written before the nodes are destroyed
            code = _compose_and_spin(args, nodes)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except USAGE_ERRORS as exc:
        rclpy.logging.get_logger('container').fatal(f'invalid parameters: '
                                                    f'{one_line(str(exc))}')
        code = 2
    except RuntimeError:
        if rclpy.ok():
            raise
    finally:
        arm_stop_deadline()             # as a node process's stop (robcutt_ros.node_main)
        for node in reversed(nodes):
            node.destroy_node()
        rclpy.try_shutdown()
    return code


if __name__ == '__main__':
    sys.exit(main())
