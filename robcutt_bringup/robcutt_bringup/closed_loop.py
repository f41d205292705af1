"""The whole control scheme of Fig. 2, closed in-process around the simulated vehicle.

No ROS: the pure modules are called in the order the node graph calls them, at the
same control period (the scenario's), on the same parameters (those of the scenario):

    vehicle.measure()                      -> pose + differentiated velocities
    PathGeneratorParams.generate()         -> helix (once, Algorithm 1)
    make_guidance(...).update()            -> psi_d, z_d, u_d (Algorithm 2; guidance.mode)
    ControllerStep.update() x 3            -> tau_u, tau_r, tau_w (eqs. 15, 20; ADRC or PID)
    AllocationStep.update()                -> fin wave parameters (Sec. III-B), at most
                                              the fins' rates per period
    vehicle.step()                         -> one period of eq. 1 with the fin driver

The graph's messages carry float64 fields, integer nanosecond stamps and headings as
unit quaternions; this loop reads every heading through the same quaternion round trip
(``yaw_through_quaternion``), so both paths run the same floating-point operations and
a lockstep run reproduces this one bit for bit.

A dropped tracking sample publishes nothing in the graph, so nothing downstream
updates: the fins hold the last command, here as there, until the fin driver's
watchdog (robcutt_sim.watchdog) finds it stale. A sample whose stamp is not newer than
the last one (a frozen tracker re-delivering its last frame) is ignored, as the guidance
node ignores it. A run is deterministic for a seed and ends with ``RunResult.end_reason``:
'target reached', 'time limit' or 'left the work volume: ...'.
"""
from __future__ import annotations

import dataclasses
import math
import time
from typing import Callable

import numpy as np

from robcutt_bringup.graph_nodes import GRAPH
from robcutt_bringup.run.run_log import COL, LOG_COLUMNS, log_metrics, summary_object
from robcutt_bringup.scenario import Scenario
from robcutt_common.conversions import (ns_to_seconds, seconds_to_ns,
                                        yaw_through_quaternion)
from robcutt_common.fin import FinSetpoint
from robcutt_common.spec import from_mapping
from robcutt_common.topics import input_publishers
from robcutt_control.allocation.allocator import AllocationParams
from robcutt_control.allocation.step import AllocationStep
from robcutt_control.channel import ControllerStep
from robcutt_control.pid.selection import ControllerParams, make_controller
from robcutt_guidance.helix import HelixResult, PathGeneratorParams
from robcutt_guidance.integral_los import (GuidanceParams, IntegralLosGuidance, make_guidance,
                                           PaperGuidance)
from robcutt_guidance.los import GuidanceOutput
from robcutt_sim.vehicle import SimulatedVehicle, VehicleParams
from robcutt_sim.watchdog import select_command
from robcutt_sim.work_volume import violation


@dataclasses.dataclass
class ControlStack:
    """The pure modules of the graph's nodes, one instance each.

    Each controller channel is the :class:`ControllerStep` its node calls, around the
    control law of its node's ``algorithm`` parameter (``adrc`` by default, or ``pid``),
    chosen by the same ``make_controller``; the allocation is the node's
    :class:`AllocationStep`. Each step's stale timeout is its node's ``node.stale_timeout``.
    """

    guidance: PaperGuidance | IntegralLosGuidance    # guidance.mode
    surge: ControllerStep        # .controller: SurgeADRC or SurgePID
    heading: ControllerStep      # .controller: HeadingADRC or HeadingPID
    depth: ControllerStep        # .controller: DepthADRC or DepthPID
    allocation: AllocationStep

    @classmethod
    def from_scenario(cls, scenario: Scenario, helix) -> 'ControlStack':
        p = scenario.algorithm_parameters

        def step(name: str) -> ControllerStep:
            node = f'{name}_controller'
            return ControllerStep(
                make_controller(name, from_mapping(ControllerParams, p(node))),
                scenario.node_settings(node)['stale_timeout'])

        return cls(
            guidance=make_guidance(helix, from_mapping(GuidanceParams, p('guidance'))),
            surge=step('surge'), heading=step('heading'), depth=step('depth'),
            allocation=AllocationStep(from_mapping(AllocationParams, p('fin_allocation')),
                                      scenario.node_settings('fin_allocation')
                                      ['stale_timeout']),
        )

    def update(self, meas) -> tuple:
        """Run one control step from one tracking sample, in the graph's order.

        Returns (guidance output, efforts, fin setpoint). A dropped (non-finite) input
        gives a NaN effort and no setpoint (None), as no message follows it in the graph.
        """
        stamp = seconds_to_ns(meas.stamp)
        psi = yaw_through_quaternion(meas.psi)     # as the nodes read it from the pose
        g = self.guidance.update(meas.x, meas.y, meas.z, ns_to_seconds(stamp), psi)
        efforts = (self.surge.update(stamp, g.surge_speed, meas.u),
                   self.heading.update(stamp, g.psi_d, psi),
                   self.depth.update(stamp, g.z_d, meas.z))
        if None in efforts:
            return g, tuple(math.nan if e is None else e for e in efforts), None
        out = self.allocation.update(stamp, *efforts)
        return g, efforts, None if out is None else out.setpoint


@dataclasses.dataclass
class RunResult:
    scenario: Scenario
    seed: int
    helix_result: HelixResult
    log: np.ndarray            # (steps, len(LOG_COLUMNS)): run_log's per-step table
    reached: bool
    wall_time_s: float
    metrics: dict
    end_reason: str = 'time limit'   # or 'target reached', 'left the work volume: ...'

    @property
    def sim_time_s(self) -> float:
        return float(self.log[-1, COL['t']]) if len(self.log) else 0.0

    def column(self, name: str) -> np.ndarray:
        return self.log[:, COL[name]]

    def summary(self) -> dict:
        """Return the JSON summary shared by ``simulate --json`` and ``bringup --json``."""
        out = summary_object(self.scenario.name, self.seed, self.helix_result,
                             self.metrics, self.sim_time_s, self.wall_time_s)
        out['outcome'] = self.end_reason
        return out


def check_parameters(scenario: Scenario) -> None:
    """Build every node's parameter set once; raise ValueError naming a bad value."""
    p = scenario.algorithm_parameters
    built = {}
    for node in GRAPH:
        try:
            built[node.name] = from_mapping(node.parameter_class(), p(node.name))
            check_node_settings(node, scenario.node_settings(node.name))
        except ValueError as exc:
            raise ValueError(f'{node.name}: {exc}') from None
    # Cross-parameter checks, shared with the nodes (the parameter classes hold them).
    try:
        built['guidance'].check_radius(built['path_generator'].radius)
    except ValueError as exc:
        raise ValueError(f'guidance: {exc}') from None
    vehicle, path = built['vehicle'], built['path_generator']
    outside = violation(vehicle.work_volume, vehicle.initial_pose[:3])
    if outside is not None:
        raise ValueError(f'vehicle: initial_pose is outside the work volume: {outside}')
    try:     # the helix from the vehicle's initial position (the first pose without noise)
        path.generate(vehicle.initial_pose[:3] if path.use_first_pose else None)
    except ValueError as exc:
        raise ValueError(f'path_generator: {exc}') from None


# node.* keys every managed node has beside its settings class (robcutt_ros.lifecycle)
_MANAGED_SETTINGS = ('time_source', 'input_publishers')


def check_node_settings(node, settings: dict) -> None:
    """Build a node's ``node.*`` settings as the node would; ValueError naming a bad one.

    The in-process run does not use them, but ``bringup`` hands them to the node: a bad
    ``--set guidance.node.stale_timeout=-1`` must fail here, not after the start.
    """
    own = {k: v for k, v in settings.items() if k not in _MANAGED_SETTINGS}
    try:
        from_mapping(node.settings_class(), own)
    except ValueError as exc:
        raise ValueError(f'node settings: {exc}') from None
    if 'input_publishers' in settings:
        input_publishers(settings['input_publishers'])


def make_vehicle(scenario: Scenario, seed: int) -> SimulatedVehicle:
    params = from_mapping(VehicleParams, scenario.algorithm_parameters('vehicle'))
    return SimulatedVehicle(params, seed)


def make_helix(scenario: Scenario, first_measurement) -> HelixResult:
    params = from_mapping(PathGeneratorParams, scenario.algorithm_parameters('path_generator'))
    first = None
    if first_measurement is not None:
        first = (first_measurement.x, first_measurement.y, first_measurement.z)
    return params.generate(first)


def run(scenario: Scenario, seed: int | None = None,
        progress: Callable[[float, GuidanceOutput], None] | None = None) -> RunResult:
    """Run ``scenario`` to the target or its time limit; deterministic for ``seed``."""
    seed = scenario.seed if seed is None else seed
    wall0 = time.perf_counter()
    vehicle = make_vehicle(scenario, seed)
    period = vehicle.params.period
    max_steps = int(round(scenario.time_limit / period))
    meas = vehicle.measure()
    helix_result = make_helix(scenario, meas)
    stack = ControlStack.from_scenario(scenario, helix_result.helix)
    log = np.full((max_steps + 1, len(LOG_COLUMNS)), np.nan)
    safe = FinSetpoint.safe(*_neutral_wave(stack))
    cmd, cmd_stamp = None, None       # newest fin command and the pose stamp it came from
    seen = None                       # stamp of the newest sample the stack handled
    efforts = (0.0, 0.0, 0.0)
    g = None
    reached = False
    for k in range(max_steps + 1):
        if k:
            meas = vehicle.measure()
        row = log[k]
        row[COL['t']] = ns_to_seconds(seconds_to_ns(vehicle.time))   # as the graph logs it
        row[COL['x']:COL['r'] + 1] = vehicle.true_state
        row[COL['psi']] = yaw_through_quaternion(row[COL['psi']])
        if meas is not None:
            row[COL['x_meas']:COL['r_meas'] + 1] = (meas.x, meas.y, meas.z,
                                                    yaw_through_quaternion(meas.psi),
                                                    meas.u, meas.v, meas.w, meas.r)
        if meas is not None and (seen is None or meas.stamp > seen):
            g, efforts, new_cmd = stack.update(meas)
            seen = meas.stamp
            if new_cmd is not None:       # else the fins hold the last command
                cmd, cmd_stamp = new_cmd, meas.stamp
            reached = g.reached
        applied, _ = select_command(cmd, cmd_stamp, vehicle.time,
                                    vehicle.params.command_timeout, safe)
        if vehicle.outside_work_volume is not None:
            applied = vehicle.safe_setpoint      # what the vehicle applies from now on
        if g is not None:
            row[COL['psi_d']:COL['guidance_error'] + 1] = (g.psi_d, g.z_d, g.surge_speed,
                                                           g.path_error)
        row[COL['tau_u']:COL['tau_w'] + 1] = efforts
        row[COL['fin_left_hz']:COL['deflection'] + 1] = applied.as_tuple()
        if progress is not None and g is not None:
            progress(vehicle.time, g)
        if reached or k == max_steps or vehicle.outside_work_volume is not None:
            log = log[:k + 1]
            break
        vehicle.step(applied)
    end_reason = ('target reached' if reached else vehicle.outside_work_volume or 'time limit')
    return RunResult(scenario, seed, helix_result, log, reached, time.perf_counter() - wall0,
                     log_metrics(helix_result.helix, log, reached, scenario), end_reason)


def _neutral_wave(stack: ControlStack) -> tuple:
    neutral = stack.allocation.params.neutral()
    return neutral.amplitude, neutral.phase
