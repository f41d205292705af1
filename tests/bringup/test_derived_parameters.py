"""Derived parameters.

The control period once per scenario, the stale timeouts from it, the allocation's input scales
from the controllers' effort limits and its rate limits from the fin driver's, one node table.
"""
import pytest
from robcutt_bringup import closed_loop
from robcutt_bringup.graph_nodes import GRAPH, NODES
from robcutt_bringup.scenario import load_scenario, NODE_CONFIG
from robcutt_common.control_rate import CONTROL_PERIOD, STALE_PERIODS
from robcutt_common.spec import from_mapping
from robcutt_control.defaults import INPUT_SCALES, RATE_LIMITS

PERIODIC = [n.name for n in GRAPH if n.periodic]


def _timeout(parameters: dict, node) -> float:
    value = parameters[node.name]
    for key in node.timeout.split('.'):
        value = value[key]
    return value


def _stack(scenario):
    return closed_loop.ControlStack.from_scenario(scenario, closed_loop.make_helix(scenario,
                                                                                   None).helix)


def _scenario_with(tmp_path, head: str):
    """paper_n1 with extra lines in its scenario block."""
    text = load_scenario('paper_n1').source
    with open(text, encoding='utf-8') as f:
        body = f.read().replace('scenario:\n', f'scenario:\n{head}', 1)
    path = tmp_path / 'custom.yaml'
    path.write_text(body)
    return str(path)


def test_the_default_period_reaches_every_periodic_node_and_sets_the_timeouts():
    sc = load_scenario('paper_n1')
    assert sc.period == CONTROL_PERIOD
    assert PERIODIC == ['surge_controller', 'heading_controller', 'depth_controller',
                        'fin_allocation', 'vehicle']
    for name in PERIODIC:
        assert sc.parameters[name]['period'] == CONTROL_PERIOD, name
    for node in GRAPH:
        assert _timeout(sc.parameters, node) == STALE_PERIODS * CONTROL_PERIOD, node.name


def test_a_scenario_period_sets_every_period_and_timeout(tmp_path):
    sc = load_scenario(_scenario_with(tmp_path, '  period: 0.1\n'))
    assert sc.period == 0.1
    for name in PERIODIC:
        assert sc.parameters[name]['period'] == 0.1, name
    for node in GRAPH:
        assert _timeout(sc.parameters, node) == pytest.approx(STALE_PERIODS * 0.1), node.name
    stack = _stack(sc)
    for step in (stack.surge, stack.heading, stack.depth):
        assert step.controller.params.period == 0.1
        assert step.stale_timeout == pytest.approx(STALE_PERIODS * 0.1)
    assert stack.allocation.limiter.params.period == 0.1
    assert stack.allocation.stale_timeout == pytest.approx(STALE_PERIODS * 0.1)
    assert closed_loop.make_vehicle(sc, 1).params.period == 0.1


@pytest.mark.parametrize('value', ['0.0', '-0.05', '2.0', 'fast', '.nan'])
def test_a_bad_scenario_period_is_refused_by_name(tmp_path, value):
    with pytest.raises(ValueError, match='scenario.period'):
        load_scenario(_scenario_with(tmp_path, f'  period: {value}\n'))


@pytest.mark.parametrize('node', PERIODIC)
def test_a_node_period_cannot_be_set_apart_from_the_scenario(node):
    with pytest.raises(ValueError, match=f"{node}.period is the scenario's control period"):
        load_scenario('paper_n1', [f'{node}.period=0.1'])


def test_a_stale_timeout_may_still_be_set_alone():
    sc = load_scenario('paper_n1', ['guidance.node.stale_timeout=1.5'])
    assert sc.parameters['guidance']['node']['stale_timeout'] == 1.5
    assert sc.parameters['surge_controller']['node']['stale_timeout'] == \
        STALE_PERIODS * CONTROL_PERIOD


@pytest.mark.parametrize('key, controller', sorted(INPUT_SCALES.items()))
def test_the_allocation_input_scale_is_the_controller_effort_max(key, controller):
    sc = load_scenario('paper_n1')
    limit = sc.parameters[controller]['effort_max']
    assert sc.parameters['fin_allocation'][key] == limit
    changed = load_scenario('paper_n1', [f'{controller}.effort_max={limit + 0.25}',
                                         f'{controller}.effort_min={-limit - 0.25}'])
    assert changed.parameters['fin_allocation'][key] == limit + 0.25
    assert getattr(_stack(changed).allocation.allocator.params, key) == limit + 0.25


def test_the_tuning_file_scales_follow_its_effort_limits():
    sc = load_scenario('paper_n1', tuning='simulated_vehicle_gains')
    for key, controller in INPUT_SCALES.items():
        assert sc.parameters['fin_allocation'][key] == sc.parameters[controller]['effort_max']
    assert sc.parameters['surge_controller']['effort_max'] != \
        load_scenario('paper_n1').parameters['surge_controller']['effort_max']


@pytest.mark.parametrize('key, controller', sorted(INPUT_SCALES.items()))
def test_an_input_scale_cannot_be_set_apart_from_the_controller(key, controller):
    with pytest.raises(ValueError, match=f'derived from {controller}.effort_max'):
        load_scenario('paper_n1', [f'fin_allocation.{key}=0.9'])


@pytest.mark.parametrize('key', RATE_LIMITS)
def test_the_allocation_rate_limits_are_the_fin_driver_s(key):
    sc = load_scenario('paper_n1')
    limit = sc.parameters['vehicle']['fins'][key]
    assert sc.parameters['fin_allocation'][key] == limit
    changed = load_scenario('paper_n1', [f'vehicle.fins.{key}={2 * limit}'])
    assert changed.parameters['fin_allocation'][key] == 2 * limit
    assert getattr(_stack(changed).allocation.limiter.params, key) == 2 * limit
    with pytest.raises(ValueError, match=f'derived from vehicle.fins.{key}: set that'):
        load_scenario('paper_n1', [f'fin_allocation.{key}=0.9'])


def test_one_node_table_serves_the_launcher_the_scenario_and_the_loop():
    assert [name for name, _, _ in NODES] == list(NODE_CONFIG) == [n.name for n in GRAPH]
    sc = load_scenario('paper_n2')
    for node in GRAPH:       # each node's parameter class takes its merged parameters
        built = from_mapping(node.parameter_class(), sc.algorithm_parameters(node.name))
        assert type(built).__name__ == node.parameters.split(':')[1]
