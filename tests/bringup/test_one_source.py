"""One source per number: a node's only defaults are its package parameter file.

For every node of the graph (and the markers), every value of its ``config/<node>.yaml``
is a field with no code default (``robcutt_common.spec.required``), and the fields the
file does not hold are exactly the derived ones: the control period and the stale
timeouts (``robcutt_common.control_rate``, code defaults) and the values other files
give (required, filled in by ``package_defaults(..., derived=...)``).
"""
import pytest

from robcutt_bringup.graph_nodes import GRAPH
from robcutt_common.param_files import package_parameters
from robcutt_common.spec import (algorithm_parameters, flatten, is_required, leaf_fields,
                                 NODE_KEY)
from robcutt_control.defaults import INPUT_SCALES, RATE_LIMITS
from robcutt_control.nodes.settings import StaleInputSettings
from robcutt_guidance.defaults import MARKER_SOURCES
from robcutt_guidance.markers import MarkerParams
from robcutt_guidance.nodes.settings import PoseInputSettings
from robcutt_sim.nodes.vehicle_node import VehicleNodeSettings

# node -> (fields not in its file with a code default, fields not in it derived from others)
NOT_IN_THE_FILE = {
    'path_generator': (set(), set()),
    'guidance': (set(), set()),
    'surge_controller': ({'period'}, set()),
    'heading_controller': ({'period'}, set()),
    'depth_controller': ({'period'}, set()),
    'fin_allocation': ({'period'}, {*INPUT_SCALES, *RATE_LIMITS}),
    'vehicle': ({'period', 'command_timeout'}, set()),
}
# node -> the class of its ``node.*`` adapter settings
SETTINGS = {'path_generator': PoseInputSettings, 'guidance': PoseInputSettings,
            'surge_controller': StaleInputSettings, 'heading_controller': StaleInputSettings,
            'depth_controller': StaleInputSettings, 'fin_allocation': StaleInputSettings,
            'vehicle': VehicleNodeSettings}


def _split(fields: dict) -> tuple:
    required = {name for name, f in fields.items() if is_required(f)}
    return required, set(fields) - required


@pytest.mark.parametrize('node', GRAPH, ids=lambda n: n.name)
def test_no_code_default_repeats_a_value_of_the_file(node):
    file_values = set(flatten(algorithm_parameters(package_parameters(node.package,
                                                                      node.name))))
    required, defaulted = _split(leaf_fields(node.parameter_class()))
    code_defaults, derived = NOT_IN_THE_FILE[node.name]
    assert not file_values & defaulted              # no value of the file repeated in code
    assert defaulted == code_defaults
    assert required == file_values | derived and not file_values & derived


@pytest.mark.parametrize('node', GRAPH, ids=lambda n: n.name)
def test_the_adapter_settings_are_the_file_s_or_the_control_rate_s(node):
    block = package_parameters(node.package, node.name).get(NODE_KEY, {})
    required, defaulted = _split(leaf_fields(SETTINGS[node.name]))
    assert required == set(block)                   # every node.* value of the file ...
    assert defaulted == ({'stale_timeout'} if node.name != 'vehicle' else set())  # ... or 5 h


def test_the_markers_take_the_guidance_s_circles_and_draw_their_own_sizes():
    required, defaulted = _split(leaf_fields(MarkerParams))
    assert required == set(MARKER_SOURCES) == {'lookahead', 'goal_tolerance', 'sample_spacing'}
    assert defaulted == {'arrow_length', 'line_width'}
