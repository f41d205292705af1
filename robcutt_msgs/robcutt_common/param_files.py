"""The one reader of robcutt's YAML: parameter files, scenarios, tuning files, values.

Every YAML document robcutt reads (a package's ``config/<node>.yaml``, a scenario, a
tuning file, a ``--set`` value, a node's ``--params-file``, a bag's ``metadata.yaml``)
goes through this module, so one set of rules and one error form (``ValueError`` naming
the file, line and problem) serves them all. The rules: at most ``MAX_BYTES``, nested at
most ``MAX_DEPTH`` deep, at most ``MAX_VALUES`` values once anchors and aliases are
expanded (a 329-byte file of anchors expands to gigabytes), no key twice in a mapping.
A package's parameter file is read once per process (:func:`package_parameters` hands
out copies), and a parameter set is built from it by :func:`package_defaults`: a node's
only defaults are its package file, for the node, the in-process simulation and tests.
"""
from __future__ import annotations

import copy
import functools
import os
from typing import Any, Mapping

from robcutt_common.help_text import short
from robcutt_common.spec import algorithm_parameters, from_mapping, NODE_KEY, ros_parameters

MAX_BYTES = 1 << 20      # [bytes] a YAML document (a scenario is ~2 kB, a bag's metadata ~5)
MAX_DEPTH = 32           # [levels] of nested mappings and lists (parameter files use 4)
MAX_VALUES = 100_000     # [-] nodes of a document with every alias expanded


def yaml_reason(exc: Exception) -> str:
    """One line: the problem and where (line, column are 1-based)."""
    mark = getattr(exc, 'problem_mark', None)
    problem = getattr(exc, 'problem', None) or (str(exc).splitlines() or [''])[0]
    where = f' at line {mark.line + 1}, column {mark.column + 1}' if mark else ''
    return f'{problem}{where}'


@functools.lru_cache(maxsize=None)
def _loader_class():
    """Return a ``yaml.SafeLoader`` class that bounds the depth and refuses duplicate keys."""
    import yaml
    from yaml.constructor import ConstructorError
    from yaml.nodes import MappingNode

    class Loader(yaml.SafeLoader):
        depth = 0

        def compose_node(self, parent, index):
            self.depth += 1
            try:
                if self.depth > MAX_DEPTH:
                    raise yaml.composer.ComposerError(
                        None, None, f'nested deeper than {MAX_DEPTH} levels',
                        self.peek_event().start_mark)
                return super().compose_node(parent, index)
            finally:
                self.depth -= 1

        def construct_mapping(self, node, deep=False):
            if isinstance(node, MappingNode):
                seen = set()
                for key_node, _ in node.value:
                    if key_node.tag == 'tag:yaml.org,2002:merge' or \
                            not isinstance(key_node.value, str):
                        continue
                    key = (key_node.tag, key_node.value)
                    if key in seen:
                        raise ConstructorError(None, None, f'duplicate key '
                                               f'{short(key_node.value)}',
                                               key_node.start_mark)
                    seen.add(key)
            return super().construct_mapping(node, deep)
    return Loader


def _expanded_size(root) -> int:
    """Nodes of the document with every alias expanded (a shared node counted each time).

    Raises ValueError for an alias that contains itself, or one that nests the expanded
    document deeper than ``MAX_DEPTH``.
    """
    from yaml.nodes import MappingNode, SequenceNode
    memo: dict = {}          # id(node) -> (size, height), None while being walked

    def walk(node, depth: int) -> tuple:
        if depth > MAX_DEPTH:
            raise ValueError(f'nested deeper than {MAX_DEPTH} levels through its aliases')
        key = id(node)
        if key in memo:
            if memo[key] is None:
                raise ValueError('an anchor contains an alias of itself')
            if depth + memo[key][1] > MAX_DEPTH:
                raise ValueError(f'nested deeper than {MAX_DEPTH} levels through its '
                                 'aliases')
            return memo[key]
        memo[key] = None
        children = []
        if isinstance(node, SequenceNode):
            children = node.value
        elif isinstance(node, MappingNode):
            children = [n for pair in node.value for n in pair]
        size, height = 1, 0
        for child in children:
            child_size, child_height = walk(child, depth + 1)
            size, height = min(size + child_size, MAX_VALUES + 1), max(height, child_height + 1)
        memo[key] = (size, height)
        return memo[key]
    return walk(root, 1)[0]


def parse_yaml(text: str, what: str) -> Any:
    """Return the YAML value of ``text``; else ValueError ``'<what> not valid YAML: ...'``.

    Also refused, naming ``what``: more than ``MAX_BYTES``, ``MAX_DEPTH`` or (aliases
    expanded) ``MAX_VALUES``, and a key given twice in one mapping.
    """
    import yaml
    if len(text) > MAX_BYTES:
        raise ValueError(f'{what} larger than {MAX_BYTES} bytes: not read')
    loader = None
    try:
        loader = _loader_class()(text)        # its reader refuses control characters
        node = loader.get_single_node()
        if node is None:
            return None
        if _expanded_size(node) > MAX_VALUES:
            raise ValueError(f'{what} more than {MAX_VALUES} values once its anchors and '
                             'aliases are expanded: not read')
        return loader.construct_document(node)
    except yaml.YAMLError as exc:
        raise ValueError(f'{what} not valid YAML: {yaml_reason(exc)}') from None
    except ValueError as exc:
        if str(exc).startswith(what):
            raise
        raise ValueError(f'{what} not valid YAML: {exc}') from None
    finally:
        if loader is not None:
            loader.dispose()


def load_yaml(path: str | os.PathLike, what: str) -> Any:
    """Return the YAML document of a file; ValueError naming ``what``, the file and line."""
    try:
        with open(path, encoding='utf-8') as f:
            text = f.read(MAX_BYTES + 1)
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, 'strerror', None) or exc
        raise ValueError(f'{what} {path}: cannot read: {reason}') from None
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
