"""Parameter descriptors carry every range ROS can carry, one-sided ranges included."""
import dataclasses
import sys
import time

import pytest
from rcl_interfaces.msg import Parameter as ParameterMsg, ParameterType, ParameterValue
from rcl_interfaces.srv import DescribeParameters, SetParameters
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from robcutt_common.spec import param, validate
from robcutt_guidance.defaults import los_defaults
from robcutt_guidance.los import LosParams
from robcutt_ros.ros_params import descriptor_range, INT64_MAX, INT64_MIN, ParameterBinding

DBL_MAX = sys.float_info.max


@dataclasses.dataclass(frozen=True)
class Sample:
    positive: float = param(0.3, 'strictly positive', 'm', min=0.0, min_exclusive=True)
    at_most: float = param(-1.0, 'bounded above', 'm', max=2.5)
    both: float = param(0.5, 'two-sided', min=0.0, max=1.0)
    count: int = param(5, 'at least one', min=1)
    above_zero: int = param(3, 'strictly positive integer', min=0, min_exclusive=True)
    capped: int = param(0, 'at most 10', max=10)
    free: float = param(1.0, 'unbounded')
    vector: tuple = param((1.0, 2.0), 'elements >= 0', min=0.0)
    flag: bool = param(True, 'a switch')

    def __post_init__(self):
        validate(self)


def meta(name):
    return next(f for f in dataclasses.fields(Sample) if f.name == name).metadata


@pytest.mark.parametrize('name, default, floats, ints', [
    ('positive', 0.3, (0.0, DBL_MAX), None),
    ('at_most', -1.0, (-DBL_MAX, 2.5), None),
    ('both', 0.5, (0.0, 1.0), None),
    ('count', 5, None, (1, INT64_MAX)),
    ('above_zero', 3, None, (1, INT64_MAX)),        # > 0 is exact for an integer
    ('capped', 0, None, (INT64_MIN, 10)),
    ('free', 1.0, None, None),
    ('vector', [1.0, 2.0], None, None),             # ROS has no ranges for arrays
    ('flag', True, None, None),
])
def test_descriptor_range(name, default, floats, ints):
    float_range, int_range = descriptor_range(meta(name), default)
    assert (None if float_range is None else
            (float_range.from_value, float_range.to_value)) == floats
    assert (None if int_range is None else (int_range.from_value, int_range.to_value)) == ints
    if int_range is not None:
        assert int_range.step == 1
    if float_range is not None:
        assert float_range.step == 0.0


@pytest.fixture
def two_contexts():
    """Start a node with bound LosParams, and a client in a second context (``ros2 param``)."""
    contexts = [rclpy.context.Context(), rclpy.context.Context()]
    for c in contexts:
        rclpy.init(context=c)
    ns = f'descr_{time.monotonic_ns()}'
    server = rclpy.create_node('guidance', namespace=ns, context=contexts[0])
    binding = ParameterBinding(server, LosParams, defaults=los_defaults())
    client = rclpy.create_node('param_cli', context=contexts[1])
    executors = []
    for node, c in ((server, contexts[0]), (client, contexts[1])):
        e = SingleThreadedExecutor(context=c)
        e.add_node(node)
        executors.append(e)

    def call(srv_type, name, request):
        cli = client.create_client(srv_type, f'/{ns}/guidance/{name}')
        deadline = time.monotonic() + 15
        while not cli.service_is_ready() and time.monotonic() < deadline:
            for e in executors:
                e.spin_once(timeout_sec=0.02)
        future = cli.call_async(request)
        while not future.done() and time.monotonic() < deadline:
            for e in executors:
                e.spin_once(timeout_sec=0.02)
        assert future.done(), f'{name}: no answer'
        return future.result()

    yield call, binding
    for e in executors:
        e.shutdown()
    for c in contexts:
        rclpy.try_shutdown(context=c)


def test_describe_shows_one_sided_ranges_across_contexts(two_contexts):
    """What ``ros2 param describe /ns/guidance lookahead reach_samples`` prints."""
    call, _ = two_contexts
    answer = call(DescribeParameters, 'describe_parameters', DescribeParameters.Request(
        names=['lookahead', 'goal_tolerance', 'surge_speed', 'reach_samples']))
    d = {x.name: x for x in answer.descriptors}
    for name in ('lookahead', 'goal_tolerance', 'surge_speed'):
        (r,) = d[name].floating_point_range
        assert (r.from_value, r.to_value) == (0.0, DBL_MAX), name
    assert 'range (0.0, inf]' in d['lookahead'].description
    (r,) = d['reach_samples'].integer_range
    assert (r.from_value, r.to_value, r.step) == (1, INT64_MAX, 1)


def _set(call, name, ptype, **value):
    msg = ParameterMsg(name=name, value=ParameterValue(type=ptype, **value))
    return call(SetParameters, 'set_parameters',
                SetParameters.Request(parameters=[msg])).results[0]


def test_the_ranges_are_enforced_and_the_edge_of_an_open_bound_by_the_dataclass(two_contexts):
    call, binding = two_contexts
    result = _set(call, 'lookahead', ParameterType.PARAMETER_DOUBLE, double_value=-0.5)
    assert not result.successful and 'out of range' in result.reason     # the descriptor
    result = _set(call, 'lookahead', ParameterType.PARAMETER_DOUBLE, double_value=0.0)
    assert not result.successful and 'lookahead = 0.0 m: must be > 0.0' in result.reason
    result = _set(call, 'reach_samples', ParameterType.PARAMETER_INTEGER, integer_value=0)
    assert not result.successful and 'out of range' in result.reason
    result = _set(call, 'lookahead', ParameterType.PARAMETER_DOUBLE, double_value=0.45)
    assert result.successful and binding.value.lookahead == 0.45


def test_an_override_outside_the_range_names_the_field_in_the_dataclass_words(context):
    node = rclpy.create_node('g', context=context, parameter_overrides=[
        Parameter('lookahead', value=-0.3)])
    with pytest.raises(ValueError, match=r'lookahead = -0.3 m: must be > 0.0 m'):
        ParameterBinding(node, LosParams, defaults=los_defaults())
