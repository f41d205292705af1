"""The simulated vehicle's default parameters, read from ``config/vehicle.yaml``.

The plant, the fins, the disturbances, the tracking system, the faults and the work
volume are written once, in that file; the node started without a ``--params-file``, the
in-process code and the tests take them from here
(``robcutt_common.param_files.package_defaults``), so no value of the file is repeated
in code. Not in the file: ``period`` and ``command_timeout``
(``robcutt_common.control_rate``, or the scenario's period).
"""
from __future__ import annotations

import dataclasses
import functools

from robcutt_common.param_files import package_defaults
from robcutt_sim.vehicle import VehicleParams

PACKAGE = 'robcutt_sim'
NODE = 'vehicle'


@functools.lru_cache(maxsize=None)
def _vehicle() -> VehicleParams:
    return package_defaults(VehicleParams, PACKAGE, NODE)


def vehicle_defaults(**changes) -> VehicleParams:
    """Return the vehicle's parameters of ``config/vehicle.yaml``, with ``changes``.

    ``changes`` replace whole fields (``fins=dataclasses.replace(defaults.fins, ...)``).
    """
    return dataclasses.replace(_vehicle(), **changes)


def vehicle_section(name: str, **changes):
    """Return one block of ``config/vehicle.yaml`` (``fins``, ``tracking``), with ``changes``."""
    return dataclasses.replace(getattr(_vehicle(), name), **changes)
