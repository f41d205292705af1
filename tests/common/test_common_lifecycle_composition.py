"""Several managed nodes in one process on one executor (composition).

The lifecycle base keeps no global state, and each node moves through its transitions alone.
"""
from rclpy.executors import SingleThreadedExecutor
from robcutt_control.nodes.controller_node import ControllerNode, DEPTH, HEADING, SURGE
from robcutt_control.nodes.fin_allocation_node import FinAllocationNode
from robcutt_guidance.nodes.guidance_node import GuidanceNode
from robcutt_guidance.nodes.path_generator_node import PathGeneratorNode
from robcutt_sim.nodes.vehicle_node import VehicleNode


def test_seven_managed_nodes_share_one_process_and_one_executor(context):
    kw = {'namespace': 'composed', 'context': context}
    nodes = [PathGeneratorNode(**kw), GuidanceNode(**kw), ControllerNode(SURGE, **kw),
             ControllerNode(HEADING, **kw), ControllerNode(DEPTH, **kw),
             FinAllocationNode(**kw), VehicleNode(**kw)]
    executor = SingleThreadedExecutor(context=context)
    try:
        for n in nodes:
            executor.add_node(n)
            assert n.lifecycle_state == 'unconfigured' and not n.active
        for n in nodes:
            n.trigger_configure()
            n.trigger_activate()
        assert [n.lifecycle_state for n in nodes] == ['active'] * 7
        for _ in range(20):
            executor.spin_once(timeout_sec=0.01)
        names = [n.diagnostic_status().name for n in nodes]
        assert len(set(names)) == 7
        # one node alone goes back to unconfigured and is configured again
        vehicle = nodes[-1]
        vehicle.trigger_deactivate()
        assert vehicle.fins_safe and not vehicle.active
        vehicle.trigger_cleanup()
        assert vehicle.lifecycle_state == 'unconfigured'
        vehicle.trigger_configure()
        assert vehicle.lifecycle_state == 'inactive'
        assert [n.lifecycle_state for n in nodes[:-1]] == ['active'] * 6
    finally:
        for n in nodes:
            executor.remove_node(n)
            n.destroy_node()
