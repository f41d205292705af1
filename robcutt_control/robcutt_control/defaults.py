"""The package's default parameters, read from its ``config/<node>.yaml``: the one place.

Table I (each channel's ``delta``, ``h0``, ``omega_o``, ``b0``, ``kp``, ``kd``), the effort
limits and the PID gains are written once, in ``config/<channel>_controller.yaml``;
the allocation's settings in ``config/fin_allocation.yaml``. A node started without a
``--params-file`` (``ros2 run robcutt_control heading_controller``) and the tests take
their defaults from here, so no number of those files is repeated in code.

Derived, not written: the allocation's input scales (``surge_force_max``,
``yaw_moment_max``, ``heave_force_max``) are the controllers' ``effort_max``
(:func:`input_scales`): effort 1 on an input of the fuzzy allocation is the channel's
effort limit (doc/conventions.md); its rate limits (``freq_rate_max``,
``deflection_rate_max``) are the fin driver's, ``vehicle.fins`` of robcutt_sim's
``config/vehicle.yaml`` (:func:`rate_limits`), so the commands never promise a rate the
fins lack. The control period and the stale timeouts come from
``robcutt_common.control_rate``.
"""
from __future__ import annotations

import dataclasses
import functools
from typing import Mapping

from robcutt_common import param_files
from robcutt_control.adrc.controllers import AdrcParams
from robcutt_control.allocation.allocator import AllocationParams
from robcutt_control.pid.selection import ControllerParams

PACKAGE = 'robcutt_control'
CHANNELS = ('surge', 'heading', 'depth')

# allocation input scale -> the controller node whose effort_max it is
INPUT_SCALES = {'surge_force_max': 'surge_controller',
                'yaw_moment_max': 'heading_controller',
                'heave_force_max': 'depth_controller'}

# allocation rate limit -> the fin driver's limit of the same name (vehicle.fins.<name>)
RATE_LIMITS = ('freq_rate_max', 'deflection_rate_max')
FIN_DRIVER = ('robcutt_sim', 'vehicle')     # the fin driver's parameter file: the vehicle's


def config_path(node: str) -> str:
    """Return ``share/robcutt_control/config/<node>.yaml``."""
    return param_files.config_path(PACKAGE, node)


def config_parameters(node: str) -> dict:
    """Return the ``ros__parameters`` of the node's package parameter file (a copy)."""
    return param_files.package_parameters(PACKAGE, node)


def input_scales(controllers: Mapping[str, Mapping]) -> dict:
    """Return the allocation's input scales from the controllers' parameters.

    ``controllers`` maps node -> parameters; the result is
    ``{'surge_force_max': surge_controller.effort_max, ...}``.
    """
    return {key: controllers[node]['effort_max'] for key, node in INPUT_SCALES.items()}


def rate_limits(vehicle: Mapping) -> dict:
    """Return the allocation's rate limits: the fin driver's, ``vehicle['fins']``."""
    return {key: vehicle['fins'][key] for key in RATE_LIMITS}


def derived_allocation(parameters: Mapping[str, Mapping]) -> dict:
    """Return the allocation's derived parameters from the nodes' (node -> mapping)."""
    return {**input_scales(parameters), **rate_limits(parameters['vehicle'])}


@functools.lru_cache(maxsize=None)
def controller_defaults(channel: str) -> ControllerParams:
    """Return the channel's parameters (Table I row, limits, PID gains) of its file."""
    if channel not in CHANNELS:
        raise ValueError(f'controller_defaults: channel {channel!r} must be one of '
                         f'{list(CHANNELS)}')
    return param_files.package_defaults(ControllerParams, PACKAGE, f'{channel}_controller')


def adrc_defaults(channel: str) -> AdrcParams:
    """Return the channel's ADRC parameters (Table I row, period, effort limits)."""
    return controller_defaults(channel).adrc_params()


def allocation_defaults(**changes) -> AllocationParams:
    """Return the allocation's parameters of its config file, the derived ones derived.

    The input scales from the controllers' files, the rate limits from the fin driver's
    (robcutt_sim's ``config/vehicle.yaml``); with ``changes``.
    """
    return dataclasses.replace(_allocation(), **changes)


@functools.lru_cache(maxsize=None)
def _allocation() -> AllocationParams:
    files = {node: config_parameters(node) for node in INPUT_SCALES.values()}
    files['vehicle'] = param_files.package_parameters(*FIN_DRIVER)
    return param_files.package_defaults(AllocationParams, PACKAGE, 'fin_allocation',
                                        derived=derived_allocation(files))
