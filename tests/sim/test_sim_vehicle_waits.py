"""The vehicle node's ``node.wait_for_subscribers``: which nodes, on which outputs."""
import pytest

from robcutt_sim.nodes.vehicle_node import node_settings_defaults, OUTPUTS, waited_subscribers


def test_a_plain_name_waits_on_every_output_and_name_colon_outputs_on_those():
    assert waited_subscribers('bringup_monitor, recorder,markers:pose+ground_truth,',
                              OUTPUTS) == [('bringup_monitor', None), ('recorder', None),
                                           ('markers', ['pose', 'ground_truth'])]
    assert waited_subscribers('', OUTPUTS) == []
    assert OUTPUTS == ('pose', 'odometry', 'ground_truth', 'applied_wrench')


def test_an_unknown_output_is_a_parameter_error_naming_it():
    with pytest.raises(ValueError, match=r"node.wait_for_subscribers: 'markers:posee': "
                                         r"unknown output 'posee'"):
        node_settings_defaults(wait_for_subscribers='markers:posee')
    node_settings_defaults(wait_for_subscribers='markers:pose')
