"""The one reader of robcutt's YAML: parameter files, scenarios, tuning files, values.

Every YAML document robcutt reads (a package's ``config/<node>.yaml``, a scenario, a
tuning file, a ``--set`` value, a node's ``--params-file``) goes through this module, so
one set of rules and one error form (``ValueError`` naming the file, line and problem)
serves them all. A package's parameter file is read once per process
(:func:`package_parameters` hands out copies), and a parameter set is built from it by
:func:`package_defaults`: a node's only defaults are its package file (no code default
repeats a value of it), for the node itself, the in-process simulation and the tests.
"""
from __future__ import annotations

import copy
import functools
import os
from typing import Any, Mapping

from robcutt_common.spec import algorithm_parameters, from_mapping, NODE_KEY, ros_parameters


def yaml_reason(exc: Exception) -> str:
    """One line: the problem and where (line, column are 1-based)."""
    mark = getattr(exc, 'problem_mark', None)
    problem = getattr(exc, 'problem', None) or (str(exc).splitlines() or [''])[0]
    where = f' at line {mark.line + 1}, column {mark.column + 1}' if mark else ''
    return f'{problem}{where}'


def parse_yaml(text: str, what: str) -> Any:
    """Return the YAML value of ``text``; else ValueError ``'<what> not valid YAML: ...'``."""
    import yaml
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ValueError(f'{what} not valid YAML: {yaml_reason(exc)}') from None


def load_yaml(path: str | os.PathLike, what: str) -> Any:
    """Return the YAML document of a file; ValueError naming ``what``, the file and line."""
    try:
        with open(path, encoding='utf-8') as f:
            text = f.read()
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f'{what} {path}: cannot read: {exc}') from None
    return parse_yaml(text, f'{what} {path}:')


def node_parameters(path: str | os.PathLike, node_name: str = '/**') -> dict:
    """Return the ``ros__parameters`` of one node entry of a ROS 2 parameter file."""
    document = load_yaml(path, 'parameter file')
    if not isinstance(document, dict):
        raise ValueError(f'parameter file {path}: not a ROS 2 parameter file '
                         '(NODE: ros__parameters: ...)')
    try:
        return ros_parameters(document, node_name)
    except ValueError as exc:
        raise ValueError(f'{path}: {exc}') from None


def config_path(package: str, node: str) -> str:
    """Return ``share/<package>/config/<node>.yaml`` of an installed package."""
    from ament_index_python.packages import get_package_share_directory
    return os.path.join(get_package_share_directory(package), 'config', f'{node}.yaml')


@functools.lru_cache(maxsize=None)
def _package_parameters(package: str, node: str) -> dict:
    return node_parameters(config_path(package, node))


def package_parameters(package: str, node: str) -> dict:
    """Return the ``ros__parameters`` of ``share/<package>/config/<node>.yaml`` (a copy)."""
    return copy.deepcopy(_package_parameters(package, node))


def package_defaults(cls, package: str, node: str, section: str = '',
                     derived: Mapping[str, Any] | None = None):
    """Return parameter set ``cls`` built from ``share/<package>/config/<node>.yaml``.

    It is built from the node's parameters without the adapter block ``node``, or, with
    ``section``, from the block of that name (``node``, ``fins``); ``derived`` adds the
    values that other files give (the allocation's input scales and rate limits).
    Raises ValueError naming the file and the parameter.
    """
    params = package_parameters(package, node)
    mapping = params if section == NODE_KEY else algorithm_parameters(params)
    mapping = dict((mapping.get(section) or {}) if section else mapping)
    mapping.update(derived or {})
    try:
        return from_mapping(cls, mapping)
    except ValueError as exc:
        where = f' ({section})' if section else ''
        raise ValueError(f'{config_path(package, node)}{where}: {exc}') from None
