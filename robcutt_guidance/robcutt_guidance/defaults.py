"""The package's default parameters, read from its ``config/<node>.yaml``: the one place.

Algorithm 1's parameters (``path_generator.yaml``) and Algorithm 2's (``guidance.yaml``)
are written once, in those files; the nodes started without a ``--params-file``, the
in-process code and the tests take their defaults from here, so no value of those files
is repeated in code (``robcutt_common.param_files.package_defaults``).

Derived, not written: the markers node draws the guidance's circles, so its
``lookahead`` and ``goal_tolerance`` are the guidance's and its ``sample_spacing`` the
path generator's (:data:`MARKER_SOURCES`).
"""
from __future__ import annotations

import dataclasses
import functools

from robcutt_common.param_files import package_defaults
from robcutt_guidance.helix import PathGeneratorParams
from robcutt_guidance.integral_los import GuidanceParams, IntegralParams
from robcutt_guidance.los import LosParams
from robcutt_guidance.markers import MarkerParams

PACKAGE = 'robcutt_guidance'

# marker parameter -> the node whose parameter of the same name it is
MARKER_SOURCES = {'lookahead': 'guidance', 'goal_tolerance': 'guidance',
                  'sample_spacing': 'path_generator'}


@functools.lru_cache(maxsize=None)
def _guidance() -> GuidanceParams:
    return package_defaults(GuidanceParams, PACKAGE, 'guidance')


@functools.lru_cache(maxsize=None)
def _path_generator() -> PathGeneratorParams:
    return package_defaults(PathGeneratorParams, PACKAGE, 'path_generator')


def guidance_defaults(**changes) -> GuidanceParams:
    """Return the guidance's parameters of ``config/guidance.yaml``, with ``changes``."""
    return dataclasses.replace(_guidance(), **changes)


def los_defaults(**changes) -> LosParams:
    """Return Algorithm 2's parameters of ``config/guidance.yaml``, with ``changes``."""
    return dataclasses.replace(_guidance().los_params(), **changes)


def integral_defaults(**changes) -> IntegralParams:
    """Return the integral mode's parameters (``integral.*``), with ``changes``."""
    return dataclasses.replace(_guidance().integral, **changes)


def path_generator_defaults(**changes) -> PathGeneratorParams:
    """Return Algorithm 1's parameters of ``config/path_generator.yaml``, with ``changes``."""
    return dataclasses.replace(_path_generator(), **changes)


def marker_sources(parameters) -> dict:
    """Return the markers' derived parameters from ``parameters`` (node -> mapping)."""
    return {key: parameters[node][key] for key, node in MARKER_SOURCES.items()}


def marker_defaults(**changes) -> MarkerParams:
    """Return the markers' parameters: the derived ones of the two files, with ``changes``."""
    files = {'guidance': dataclasses.asdict(_guidance()),
             'path_generator': dataclasses.asdict(_path_generator())}
    return dataclasses.replace(MarkerParams(**marker_sources(files)), **changes)
