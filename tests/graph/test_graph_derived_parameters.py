"""Nodes started without a parameter file take their package's config file and derived values.

The config file holds Table I; the period, the scenario's, cannot be changed on a running node.
"""
from graph_tools import call_service, start_node, stop, unique_namespace
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from robcutt_common.control_rate import CONTROL_PERIOD, STALE_TIMEOUT
from robcutt_control.defaults import controller_defaults, INPUT_SCALES

pytestmark = pytest.mark.graph

TABLE_I = ('delta', 'h0', 'omega_o', 'b0', 'kp', 'kd', 'effort_min', 'effort_max')


def _get(probe, proc, node, names):
    values = call_service(probe, proc, GetParameters, f'{node}/get_parameters',
                          GetParameters.Request(names=list(names))).values
    return dict(zip(names, (v.double_value for v in values)))


def _set(probe, proc, node, name, value):
    param = Parameter(name=name, value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                      double_value=value))
    return call_service(probe, proc, SetParameters, f'{node}/set_parameters',
                        SetParameters.Request(parameters=[param])).results[0]


def test_a_controller_without_a_params_file_runs_table_one_and_keeps_its_period(
        probe, tmp_path):
    ns = unique_namespace('heading_defaults')
    proc = start_node('robcutt_control', 'heading_controller', ns, {}, tmp_path)
    node = f'/{ns}/heading_controller'
    try:
        got = _get(probe, proc, node, TABLE_I + ('period', 'node.stale_timeout'))
        expected = controller_defaults('heading')
        for name in TABLE_I:
            assert got[name] == getattr(expected, name), name
        assert (got['period'], got['node.stale_timeout']) == (CONTROL_PERIOD, STALE_TIMEOUT)
        refused = _set(probe, proc, node, 'period', 0.1)
        assert not refused.successful and 'read-only' in refused.reason
        assert _get(probe, proc, node, ['period'])['period'] == CONTROL_PERIOD
        assert _set(probe, proc, node, 'kp', 9.0).successful     # a gain still may change
    finally:
        assert stop(proc) == 0


def test_the_allocation_without_a_params_file_scales_by_the_controllers_limits(probe,
                                                                               tmp_path):
    ns = unique_namespace('allocation_defaults')
    proc = start_node('robcutt_control', 'fin_allocation', ns, {}, tmp_path)
    node = f'/{ns}/fin_allocation'
    try:
        got = _get(probe, proc, node, list(INPUT_SCALES) + ['period'])
        for key, controller in INPUT_SCALES.items():
            assert got[key] == controller_defaults(controller.split('_')[0]).effort_max, key
        assert got['period'] == CONTROL_PERIOD
    finally:
        assert stop(proc) == 0
