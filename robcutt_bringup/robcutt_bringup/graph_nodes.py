"""The nodes of the control graph, in one table.

The launcher reads the start order, packages and executables from it, the scenario
loader each node's parameter file (``share/<package>/config/<name>.yaml``) and which of
its parameters are derived (the control period, the stale-input timeout), and the
in-process loop each node's parameter class; none keeps its own list.

Time in lockstep (``GraphNode.lockstep_time``): the vehicle publishes ``/clock``
(``CLOCK_SOURCE``); the nodes that only compute on their inputs (the guidance, the
controllers, the allocation) take "now" from their input stamps (``STAMPS``:
``node.time_source`` stamps, ``use_sim_time`` false, no ``/clock`` subscription; the
stamps are the sim time); the path generator keeps the sim clock (``SIM_TIME``): its
FollowHelix action server stamps the goals' status and expires their results on the
node clock, which rcl_action reads itself, not from a message stamp.
"""
from __future__ import annotations

import dataclasses
import importlib

# GraphNode.lockstep_time
STAMPS = 'stamps'            # node.time_source stamps, no /clock
SIM_TIME = 'sim_time'        # use_sim_time: the node subscribes /clock
CLOCK_SOURCE = 'clock_source'   # the node publishes /clock


@dataclasses.dataclass(frozen=True)
class GraphNode:
    """One node: its name is also its executable and ``config/<name>.yaml``."""

    name: str
    package: str
    parameters: str          # 'module:Class' of its parameter set (a pure module)
    periodic: bool = False   # has a ``period`` (the scenario's control period)
    timeout: str = 'node.stale_timeout'   # its stale-input timeout (5 periods)
    lockstep_time: str = STAMPS   # its time in lockstep: STAMPS, SIM_TIME or CLOCK_SOURCE
    settings: str = 'robcutt_control.nodes.settings:StaleInputSettings'   # its node.* set

    @property
    def executable(self) -> str:
        return self.name

    @property
    def config_file(self) -> str:
        return f'{self.name}.yaml'

    def parameter_class(self) -> type:
        module, name = self.parameters.split(':')
        return getattr(importlib.import_module(module), name)

    def settings_class(self) -> type:
        """Return the dataclass of its adapter settings (``node.*``; a ROS-free module)."""
        module, name = self.settings.split(':')
        return getattr(importlib.import_module(module), name)


_CONTROLLER = 'robcutt_control.pid.selection:ControllerParams'
_POSE_INPUT = 'robcutt_guidance.nodes.settings:PoseInputSettings'

# In start order; the vehicle, the beat, comes last.
GRAPH = (
    GraphNode('path_generator', 'robcutt_guidance', 'robcutt_guidance.helix:PathGeneratorParams',
              lockstep_time=SIM_TIME, settings=_POSE_INPUT),
    GraphNode('guidance', 'robcutt_guidance', 'robcutt_guidance.integral_los:GuidanceParams',
              settings=_POSE_INPUT),
    GraphNode('surge_controller', 'robcutt_control', _CONTROLLER, periodic=True),
    GraphNode('heading_controller', 'robcutt_control', _CONTROLLER, periodic=True),
    GraphNode('depth_controller', 'robcutt_control', _CONTROLLER, periodic=True),
    GraphNode('fin_allocation', 'robcutt_control',
              'robcutt_control.allocation.allocator:AllocationParams', periodic=True),
    GraphNode('vehicle', 'robcutt_sim', 'robcutt_sim.vehicle:VehicleParams', periodic=True,
              timeout='command_timeout', lockstep_time=CLOCK_SOURCE,
              settings='robcutt_sim.nodes.settings:VehicleNodeSettings'),
)

# (name, package, executable) in start order: the launcher's view of GRAPH
NODES = tuple((n.name, n.package, n.executable) for n in GRAPH)
# name -> GraphNode.lockstep_time
LOCKSTEP_TIME = {n.name: n.lockstep_time for n in GRAPH}
