"""Parameter parity: a bare node and the same node under bringup.

A bare node (``ros2 run``, no parameter file) and the same node under ``bringup`` declare
the same parameters, with the same values except those the scenario sets. Every node of the
graph and the markers is started twice, as ``ros2 run`` would start it (bare) and as
``bringup`` does (its ``<node>.params.yaml`` of the launch plan, ``autostart:=false``), and
its effective parameters are read over the parameter services (``list_parameters``,
``get_parameters``). The bare nodes are active (they configure themselves), the bringup
ones still unconfigured: the two lists are equal because every parameter is declared at
construction, none in configure. "Set by the scenario": the values of the scenario file's
``parameters.<node>`` block, and what the launcher adds to the node's file (its time
settings, the vehicle's seed and clock mode, the landing rule, ``autostart``).
"""
import os
import subprocess

from graph_tools import call_service, stop, unique_namespace
from lifecycle_msgs.srv import GetState
import pytest
from rcl_interfaces.srv import GetParameters, ListParameters
from rclpy.parameter import parameter_value_to_python
from robcutt_bringup.graph_nodes import NODES
from robcutt_bringup.launch import launch_plan, launcher
from robcutt_bringup.launch.processes import executable_path
from robcutt_bringup.scenario import load_scenario
from robcutt_common.param_files import load_yaml, package_parameters
from robcutt_common.spec import flatten
from robcutt_control.defaults import RATE_LIMITS
import yaml

pytestmark = pytest.mark.graph

ALL = [name for name, _, _ in NODES] + ['markers']
PACKAGE = {**{name: package for name, package, _ in NODES}, 'markers': 'robcutt_guidance'}


def _parameters(probe, proc, node: str) -> dict:
    names = call_service(probe, proc, ListParameters, f'{node}/list_parameters',
                         ListParameters.Request(depth=0)).result.names
    values = call_service(probe, proc, GetParameters, f'{node}/get_parameters',
                          GetParameters.Request(names=list(names))).values
    return {n: _plain(parameter_value_to_python(v)) for n, v in zip(names, values)}


def _plain(value):
    return [float(v) if isinstance(v, float) else v for v in value] \
        if isinstance(value, (list, tuple)) or type(value).__name__ == 'array' else value


def _file(path) -> dict:
    with open(path) as f:
        return flatten(yaml.safe_load(f)['/**']['ros__parameters'])


def _start_bare(name: str, ns: str, log_dir) -> subprocess.Popen:
    log = open(log_dir / f'bare_{name}.log', 'w')
    return subprocess.Popen([executable_path(PACKAGE[name], name), '--ros-args', '-r',
                             f'__ns:=/{ns}'], stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)


@pytest.mark.parametrize('scenario_name', ['paper_n2'])
def test_a_bare_node_has_its_bringup_parameters_but_for_the_scenario_s(
        probe, tmp_path, scenario_name):
    scenario = load_scenario(scenario_name)
    bare_ns, plan_ns = unique_namespace('bare'), unique_namespace('plan')
    args = launcher.build_parser().parse_args(['--scenario', scenario_name, '--markers',
                                               '--namespace', plan_ns])
    planned, _ = launch_plan.make_processes(args, scenario, scenario.seed, str(tmp_path))
    bare = {name: _start_bare(name, bare_ns, tmp_path) for name in ALL}
    for p in planned:
        p.start(dict(os.environ))
    plan = {p.name: p for p in planned}
    try:
        scenario_file = load_yaml(scenario.source, 'scenario')['parameters']
        for name in ALL:
            got_bare = _parameters(probe, bare[name], f'/{bare_ns}/{name}')
            got_plan = _parameters(probe, plan[name].process, f'/{plan_ns}/{name}')
            planned_file = _file(tmp_path / f'{name}.params.yaml')
            set_here = (set(flatten(scenario_file.get(name, {}))) | {'autostart'} |
                        {k for k, v in planned_file.items()
                         if k not in flatten(scenario.parameters.get(name, {})) or
                         flatten(scenario.parameters[name])[k] != v})
            states = [call_service(probe, proc, GetState, f'/{ns}/{name}/get_state',
                                   GetState.Request()).current_state.label
                      for proc, ns in ((bare[name], bare_ns), (plan[name].process, plan_ns))]
            assert states == ['active', 'unconfigured'], name
            assert set(got_bare) == set(got_plan), name
            differ = {k for k in got_bare if got_bare[k] != got_plan[k]}
            assert differ <= set_here, (name, sorted(differ - set_here))
            for key in set_here & set(got_plan):        # bringup runs on the plan's values
                assert got_plan[key] == planned_file.get(key, got_plan[key]), (name, key)
            if name != 'markers':                       # bare: the package file's values
                package = flatten(package_parameters(PACKAGE[name], name))
                assert {k: got_bare[k] for k in package} == package, name
            if name == 'fin_allocation':                # derived, bare as under bringup
                fins = package_parameters('robcutt_sim', 'vehicle')['fins']
                assert {k: got_bare[k] for k in RATE_LIMITS} == \
                    {k: fins[k] for k in RATE_LIMITS}
            if name == 'path_generator':                # the scenario's start and turns
                assert got_bare['use_first_pose'] and not got_plan['use_first_pose']
                assert (got_bare['turns'], got_plan['turns']) == (1, 2)
            assert got_bare['autostart'] and not got_plan['autostart']
    finally:
        codes = {name: stop(p) for name, p in bare.items()}
        codes.update({p.name: stop(p.process) for p in planned})
    assert set(codes.values()) == {0}, codes
