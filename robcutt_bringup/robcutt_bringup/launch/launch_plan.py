"""What one ``bringup`` run starts: the node processes, their parameters, the run folder.

Each node gets its scenario parameters in ``<run-dir>/<node>.params.yaml`` (what a
``ros2 run ... --params-file`` would read) and starts unconfigured
(``autostart:=false``): the launcher drives the lifecycle itself (start_order).

Time in lockstep: the vehicle publishes ``/clock``; it reaches only the nodes that need
the sim clock: the path generator (its action server, ``graph_nodes``) and the recorder
(it records ``/clock`` and stamps the bag on sim time). The guidance, the controllers,
the allocation and the markers run on their input stamps (``node.time_source`` stamps,
``use_sim_time`` false).
"""
from __future__ import annotations

import dataclasses
import os
import tempfile

# NODES: (name, package, executable), in start order
from robcutt_bringup.graph_nodes import LOCKSTEP_TIME, NODES, SIM_TIME, STAMPS
from robcutt_bringup.launch import compose
from robcutt_bringup.launch.graph_monitor import MONITOR, SUMMARY_TOPICS
from robcutt_bringup.launch.processes import NodeProcess
from robcutt_common import topics
from robcutt_guidance.defaults import marker_sources
from robcutt_guidance.mission import LandingRule
from robcutt_ros import time_source
import yaml

# topic -> the one node that publishes it; another publisher is an ERROR (the vehicle's
# fin driver itself drops fin commands from any other node, see vehicle_node)
EXPECTED_PUBLISHERS = {
    topics.POSE: 'vehicle', topics.ODOMETRY: 'vehicle', topics.GROUND_TRUTH: 'vehicle',
    topics.APPLIED_WRENCH: 'vehicle', topics.SETPOINT: 'guidance',
    topics.SURGE_EFFORT: 'surge_controller', topics.HEADING_EFFORT: 'heading_controller',
    topics.DEPTH_EFFORT: 'depth_controller', topics.WRENCH: 'fin_allocation',
    topics.FIN_COMMAND: 'fin_allocation',
}


def _dump_params(path: str, params: dict) -> str:
    with open(path, 'w') as f:
        yaml.safe_dump({'/**': {'ros__parameters': params}}, f, sort_keys=False)
    return path


def write_params(run_dir: str, scenario, node: str, extra: dict) -> str:
    params = dict(scenario.parameters[node])
    for key, value in extra.items():
        params[key] = value
    return _dump_params(os.path.join(run_dir, f'{node}.params.yaml'), params)


def waited_subscribers(args, composed: bool = False) -> str:
    """Return the nodes the vehicle waits for before its first step.

    That is ``node.wait_for_subscribers``: the monitor on the vehicle's outputs it
    takes (those of ``graph_monitor.SUMMARY_TOPICS``), the recorder on every output; the
    markers node, in its own process, on the pose it draws (a short lockstep run is over
    before late discovery ends). ``composed``: the container's ``--wait-for-subscribers``,
    node names only.
    """
    monitor = '+'.join(t for t in SUMMARY_TOPICS if EXPECTED_PUBLISHERS.get(t) == 'vehicle')
    waited = [MONITOR if composed else f'{MONITOR}:{monitor}']
    waited += ['recorder'] if args.record else []
    if args.markers and not composed:
        waited.append(f'markers:{topics.POSE}')
    return ','.join(waited)


def _vehicle_settings(args, scenario, seed: int) -> dict:
    settings = dict(scenario.parameters['vehicle'].get('node', {}))
    settings.update({'seed': seed, 'clock_mode': args.clock})
    if args.clock == 'lockstep':
        # the run ends in the graph: no step after the target or the time limit
        settings.update({'stop_at_target': True,
                         'time_limit': float(scenario.time_limit)})
    # the launcher's monitor (and the recorder) must see every step
    settings['wait_for_subscribers'] = waited_subscribers(args)
    return settings


def _time_settings(lockstep: bool, lockstep_time: str, node_settings: dict) -> dict:
    """Return the ``use_sim_time`` and ``node`` parameters of a node's time.

    ``lockstep_time`` is its ``GraphNode.lockstep_time``; ``node_settings`` its other
    ``node.*`` parameters. Real time: the node clock (wall time) for every node.
    """
    if lockstep and lockstep_time == STAMPS:
        return {'use_sim_time': False,
                'node': dict(node_settings, time_source=time_source.STAMPS)}
    return {'use_sim_time': lockstep and lockstep_time == SIM_TIME}


def _node_ros_args(namespace: str, name: str, params: str) -> list:
    return ['-r', f'__ns:=/{namespace}', '-r', f'__node:={name}', '--params-file', params,
            '-p', 'autostart:=false']


def _markers_process(args, scenario, run_dir: str) -> NodeProcess:
    # the circles it draws are the guidance's and the path generator's parameters
    # its only "now" is the stamp of its diagnostics: no /clock needed
    extra = {**_time_settings(args.clock == 'lockstep', STAMPS, {}),
             **marker_sources(scenario.parameters)}
    params = _dump_params(os.path.join(run_dir, 'markers.params.yaml'), extra)
    return NodeProcess('markers', 'robcutt_guidance', 'markers',
                       _node_ros_args(args.namespace, 'markers', params),
                       os.path.join(run_dir, 'markers.log'))


def _recorder_process(args, run_dir: str) -> NodeProcess:
    # In lockstep the recorder stamps on the sim clock and records /clock (as
    # `ros2 bag record --use-sim-time`); its timers run on the steady clock.
    lockstep = args.clock == 'lockstep'
    ros_args = ['-r', f'__ns:=/{args.namespace}', '-p', f'output:={args.record}',
                '-p', 'discovery_period:=0.1',
                '-p', f'use_sim_time:={str(lockstep).lower()}']
    return NodeProcess('recorder', 'robcutt_bringup', 'recorder', ros_args,
                       os.path.join(run_dir, 'recorder.log'))


def make_processes(args, scenario, seed: int, run_dir: str) -> tuple:
    """Return (the nodes in start order, the vehicle last; the recorder or None)."""
    lockstep = args.clock == 'lockstep'
    nodes = []
    for name, package, exe in NODES:
        extra = _time_settings(lockstep, LOCKSTEP_TIME[name], scenario.node_settings(name))
        if name == 'path_generator':   # the FollowHelix result's landing rule
            extra['mission'] = {f.name: getattr(scenario.metrics, f.name)
                                for f in dataclasses.fields(LandingRule)}
        if name == 'vehicle':
            extra['node'] = _vehicle_settings(args, scenario, seed)
        params = write_params(run_dir, scenario, name, extra)
        nodes.append(NodeProcess(name, package, exe,
                                 _node_ros_args(args.namespace, name, params),
                                 os.path.join(run_dir, f'{name}.log')))
    if args.markers:
        nodes.insert(len(nodes) - 1, _markers_process(args, scenario, run_dir))
    recorder = _recorder_process(args, run_dir) if args.record else None
    return nodes, recorder


def prepare_run(args, scenario, seed: int) -> tuple:
    """Return (run_dir, nodes, recorder): the run folder and the processes to start.

    The folder is ``--run-dir`` or a new temporary one; with ``--compose`` the graph's
    nodes are one container, started last, after the nodes it cannot compose (the
    markers) in their own processes.
    """
    run_dir = args.run_dir or tempfile.mkdtemp(prefix=f'robcutt-{scenario.name}-')
    os.makedirs(run_dir, exist_ok=True)
    nodes, recorder = make_processes(args, scenario, seed, run_dir)
    if args.compose:
        composed = [p for p in nodes if p.name in compose.COMPONENTS]
        nodes = [p for p in nodes if p.name not in compose.COMPONENTS] + [
            compose.container_process(composed, args.namespace, run_dir,
                                      waited_subscribers(args, composed=True))]
    return run_dir, nodes, recorder
