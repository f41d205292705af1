"""Scenarios: the parameters of every node of one experiment, in one YAML file.

A scenario file (``scenarios/<name>.yaml``) holds a ``scenario`` block (name, seed,
time limit, control period, metric settings, an optional ``tuning`` file) and a
``parameters`` block
with overrides per node. The defaults come from each package's own
``config/<node>.yaml`` (a ROS 2 parameter file); the tuning file
(``robcutt_bringup/config/<tuning>.yaml``) overrides them, then the scenario, then
``NODE.PARAM=VALUE`` overrides from the command line, key by key. The merged mapping of a
node is what the in-process simulation hands to the pure modules and what the launcher
hands to that node with ``--params-file``, so both paths run on the same numbers.

Derived parameters are written nowhere else (:func:`derive`): every periodic node's
``period`` is the scenario's ``period`` (default ``robcutt_common.control_rate``), each
stale-input timeout is 5 of those periods unless set, the allocation's input scales are
the controllers' ``effort_max`` and its rate limits the fin driver's (``vehicle.fins``).
Setting a period, an input scale or a rate limit on a node is an error naming the value
to set instead.
"""
from __future__ import annotations

import copy
import dataclasses
import math
import os
from typing import Any, Mapping

from ament_index_python.packages import get_package_share_directory
from robcutt_bringup.graph_nodes import GRAPH
from robcutt_common.control_rate import CONTROL_PERIOD, stale_timeout
from robcutt_common.param_files import load_yaml, package_parameters, parse_yaml
from robcutt_common.spec import algorithm_parameters, from_mapping, NODE_KEY, param
from robcutt_control.defaults import derived_allocation, INPUT_SCALES, RATE_LIMITS
from robcutt_guidance.mission import LandingRule

# node name -> package (its defaults: share/<package>/config/<node>.yaml)
NODE_CONFIG = {n.name: n.package for n in GRAPH}

# Paper symbol -> parameter (NODE.PARAM), for the hints of --set and the README's table.
# A controller symbol holds for each channel: surge_controller, heading_controller and
# depth_controller have the same keys (Table I: delta_u, delta_psi, delta_z, ...).
PAPER_SYMBOLS = {
    'gamma': 'guidance.lookahead',
    'gamma_g': 'guidance.goal_tolerance',
    'u_d': 'guidance.surge_speed',
    'R_h': 'path_generator.radius',
    'N': 'path_generator.turns',
    'O_H': 'path_generator.axis',
    'P_g': 'path_generator.target',
    'P_s': 'path_generator.start',
    'h': '<channel>_controller.period',
    'delta': '<channel>_controller.delta',
    'h0': '<channel>_controller.h0',
    'omega_o': '<channel>_controller.omega_o',
    'b0': '<channel>_controller.b0',
    'kp': '<channel>_controller.kp',
    'kd': '<channel>_controller.kd',
}
_SYMBOL_ALIASES = {'γ': 'gamma', 'γ_g': 'gamma_g', 'gammag': 'gamma_g', 'r': 'R_h',
                   'rh': 'R_h', 'r_h': 'R_h', 'n': 'N', 'ud': 'u_d', 'omega': 'omega_o',
                   'ω_o': 'omega_o', 'δ': 'delta', 'b_0': 'b0', 'h_0': 'h0'}


def symbol_hint(key: str) -> str:
    """``' (the paper's gamma is guidance.lookahead)'`` if ``key`` names a paper symbol."""
    name = key.split('.')[-1]
    symbol = name if name in PAPER_SYMBOLS else _SYMBOL_ALIASES.get(name.lower())
    if symbol is None:
        symbol = next((s for s in PAPER_SYMBOLS if s.lower() == name.lower()), None)
    if symbol is None or PAPER_SYMBOLS[symbol].endswith('.' + name):
        return ''
    return f" (the paper's {symbol} is {PAPER_SYMBOLS[symbol]})"


def _mapping(value: Any, where: str) -> dict:
    """``value`` as a dict (None: empty); ValueError naming ``where`` otherwise."""
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise ValueError(f'{where} must be a mapping (KEY: VALUE lines), got {value!r}')
    return dict(value)


@dataclasses.dataclass(frozen=True)
class MetricsParams(LandingRule):
    """How the path-following metrics of Sec. VI are summarised.

    The landing rule (one definition for the run metrics and the FollowHelix action) and the
    approach record.
    """

    approach_within: float = param(0.1, 'path error whose first crossing starts the '
                                   'approach record (largest error after it)', 'm', min=0.0,
                                   min_exclusive=True)


@dataclasses.dataclass(frozen=True)
class Scenario:
    name: str
    description: str
    seed: int
    time_limit: float                   # [s] of simulated time
    metrics: MetricsParams
    parameters: dict                    # node name -> merged ros__parameters mapping
    source: str                         # file the scenario came from
    period: float = CONTROL_PERIOD      # [s] control period h of every periodic node

    def algorithm_parameters(self, node: str) -> dict:
        """Return the node's parameters without the node-adapter settings."""
        return algorithm_parameters(self.parameters[node])

    def node_settings(self, node: str) -> dict:
        return dict(self.parameters[node].get(NODE_KEY, {}))


# Longest simulated time of one run [s]: the run's per-step table is allocated up front
# (about 240 bytes a step at 20 Hz), so a day is about 0.4 GB.
TIME_LIMIT_MAX = 86400.0
SEED_MAX = 2 ** 32 - 1   # numpy's SeedSequence takes any non-negative int; keep it 32-bit


def check_seed(value: Any, where: str) -> int:
    """Return a seed: an integer in [0, 2^32 - 1]; ValueError naming ``where`` otherwise."""
    if isinstance(value, bool) or not isinstance(value, int):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise ValueError(f'{where} = {value!r}: must be an integer in [0, {SEED_MAX}]')
    if not 0 <= value <= SEED_MAX:
        raise ValueError(f'{where} = {value}: must be an integer in [0, {SEED_MAX}]')
    return value


def check_time_limit(value: Any, where: str) -> float:
    """Return a time limit: a finite number of seconds in (0, TIME_LIMIT_MAX]."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        if isinstance(value, str):          # YAML 1.1 reads 1e3 as a string
            try:
                return check_time_limit(float(value), where)
            except ValueError:
                pass
        raise ValueError(f'{where} = {value!r}: must be a number of seconds')
    value = float(value)
    if not (math.isfinite(value) and 0.0 < value <= TIME_LIMIT_MAX):
        raise ValueError(f'{where} = {value!r} s: must be finite, > 0 and '
                         f'<= {TIME_LIMIT_MAX:g} s')
    return value


def check_period(value: Any, where: str) -> float:
    """Return a control period: a finite number of seconds in (0, 1]."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or \
            not (math.isfinite(value) and 0.0 < value <= 1.0):
        raise ValueError(f'{where} = {value!r}: must be a number of seconds in (0, 1]')
    return float(value)


def _set_dotted(mapping: dict, dotted: str, value: Any) -> None:
    *parents, leaf = dotted.split('.')
    for key in parents:
        mapping = mapping.setdefault(key, {})
    mapping[leaf] = value


def refuse_derived(node: str, values: Mapping[str, Any], where: str) -> None:
    """Raise ValueError if ``values`` (one node's overrides) set a derived parameter."""
    spec = next(n for n in GRAPH if n.name == node)
    if spec.periodic and 'period' in values:
        raise ValueError(f"{where}{node}.period is the scenario's control period: set "
                         '`period` in the scenario block instead')
    sources = {**{key: f'{controller}.effort_max' for key, controller in INPUT_SCALES.items()},
               **{key: f'vehicle.fins.{key}' for key in RATE_LIMITS}}
    for key, source in sources.items():
        if node == 'fin_allocation' and key in values:
            raise ValueError(f'{where}fin_allocation.{key} is derived from {source}: set '
                             'that instead')


def derive(parameters: dict, period: float, limits_only: bool = False) -> None:
    """Write the derived parameters into ``parameters`` (node -> mapping), in place.

    They are every periodic node's ``period``, the stale timeouts (``STALE_PERIODS``
    periods), the allocation's input scales (the controllers' ``effort_max``) and its
    rate limits (the fin driver's, ``vehicle.fins``); ``limits_only``: the last two.
    """
    if not limits_only:
        for node in GRAPH:
            if node.periodic:
                parameters[node.name]['period'] = period
            _set_dotted(parameters[node.name], node.timeout, stale_timeout(period))
    parameters['fin_allocation'].update(derived_allocation(parameters))


def scenario_dir() -> str:
    return os.path.join(get_package_share_directory('robcutt_bringup'), 'scenarios')


def available_scenarios() -> list:
    return sorted(f[:-5] for f in os.listdir(scenario_dir()) if f.endswith('.yaml'))


def default_parameters(node: str) -> dict:
    """Return the node's defaults, from ``share/<package>/config/<node>.yaml``."""
    return package_parameters(NODE_CONFIG[node], node)


def deep_merge(base: Mapping[str, Any], override: Mapping[str, Any], where: str = '') -> dict:
    """Return ``base`` updated by ``override``; an override key unknown to ``base`` is an error."""
    out = copy.deepcopy(dict(base))
    for key, value in override.items():
        if key not in out:
            raise ValueError(f'unknown parameter {where}{key}{symbol_hint(str(key))}; '
                             f'known: {sorted(out)}')
        if isinstance(out[key], Mapping):
            if not isinstance(value, Mapping):
                raise ValueError(f'{where}{key} is a group of parameters '
                                 f'({", ".join(sorted(out[key]))}): give a mapping, '
                                 f'not {value!r}')
            out[key] = deep_merge(out[key], value, f'{where}{key}.')
        else:
            out[key] = _like(out[key], copy.deepcopy(value))
    return out


def _like(default: Any, value: Any) -> Any:
    """Return ``value`` typed like ``default``: an integer given for a float, a float.

    ROS parameters are typed: ``--set guidance.lookahead=1`` must still be a double; and so
    does a number YAML left as a string (``1e9``).
    """
    def number(x):
        return isinstance(x, (int, float)) and not isinstance(x, bool)
    if isinstance(default, float) and number(value):
        return float(value)
    if isinstance(default, float) and isinstance(value, str):
        try:                  # YAML 1.1 reads 1e9 (no dot) as a string
            return float(value)
        except ValueError:
            return value      # from_mapping names the parameter that is not a number
    if isinstance(default, list) and isinstance(value, list) and \
            any(isinstance(d, float) for d in default) and all(number(v) for v in value):
        return [float(v) for v in value]
    return value


def parse_override(text: str) -> tuple:
    """``'vehicle.tracking.latency=0.1'`` -> ``('vehicle', {'tracking': {'latency': 0.1}})``."""
    if '=' not in text:
        raise ValueError(f'override {text!r}: expected NODE.PARAM=VALUE')
    name, raw = text.split('=', 1)
    parts = name.strip().split('.')
    if len(parts) < 2 or parts[0] not in NODE_CONFIG or not all(parts):
        hint = symbol_hint(parts[-1]) or (", e.g. guidance.lookahead=0.35 (the paper's "
                                          'gamma)')
        raise ValueError(f'override {text!r}: expected NODE.PARAM=VALUE with NODE one of '
                         f'{sorted(NODE_CONFIG)}{hint}')
    value = parse_yaml(raw, f'override {text!r}: the value is')
    nested: Any = value
    for key in reversed(parts[1:]):
        nested = {key: nested}
    return parts[0], nested


def load_tuning(name: str) -> dict:
    """Per-node overrides of ``robcutt_bringup/config/<name>.yaml``."""
    path = os.path.join(get_package_share_directory('robcutt_bringup'), 'config',
                        f'{name}.yaml')
    if not os.path.isfile(path):
        raise ValueError(f'tuning {name!r}: no file {path}')
    doc = _mapping(load_yaml(path, 'tuning file'), f'tuning file {path}')
    bad = sorted(set(doc) - set(NODE_CONFIG))
    if bad:
        raise ValueError(f'{path}: unknown node(s) {bad}; known: {sorted(NODE_CONFIG)}')
    return {node: _mapping(values, f'{path}: {node}') for node, values in doc.items()}


def resolve_path(name_or_path: str) -> str:
    if os.path.isfile(name_or_path):
        return name_or_path
    path = os.path.join(scenario_dir(), f'{name_or_path}.yaml')
    if not os.path.isfile(path):
        raise ValueError(f'scenario {name_or_path!r}: neither a file nor one of '
                         f'{available_scenarios()}')
    return path


def _read_scenario_file(path: str) -> tuple:
    """Return (the ``scenario`` head, node -> parameter overrides) of a scenario file.

    Its keys are checked; ValueError naming the file and the key.
    """
    doc = _mapping(load_yaml(path, 'scenario'), f'scenario file {path}')
    unknown = sorted(set(doc) - {'scenario', 'parameters'})
    head_keys = {'name', 'description', 'seed', 'time_limit', 'period', 'metrics', 'tuning'}
    if unknown:
        raise ValueError(f'{path}: unknown top-level key(s) {unknown}; known: '
                         "['parameters', 'scenario']")
    head = _mapping(doc.get('scenario'), f'{path}: scenario')
    if sorted(set(head) - head_keys):
        raise ValueError(f'{path}: unknown scenario key(s) {sorted(set(head) - head_keys)}; '
                         f'known: {sorted(head_keys)}')
    node_overrides = _mapping(doc.get('parameters'), f'{path}: parameters')
    bad = sorted(set(node_overrides) - set(NODE_CONFIG), key=str)
    if bad:
        raise ValueError(f'{path}: unknown node(s) {bad}; known: {sorted(NODE_CONFIG)}')
    node_overrides = {node: _mapping(values, f'{path}: parameters.{node}')
                      for node, values in node_overrides.items()}
    return head, node_overrides


def _merged_parameters(path: str, head: dict, node_overrides: dict, tuning: str | None,
                       overrides) -> tuple:
    """Return (every node's parameters, the scenario's control period [s]).

    The defaults (with the values derived from the scenario's period), under the tuning
    file (if any), under the scenario file's values, under the ``--set`` overrides.
    """
    layers = [(f'tuning {tuning}', load_tuning(tuning))] if tuning else []
    layers.append((path, node_overrides))
    period = check_period(head.get('period', CONTROL_PERIOD), f'{path}: scenario.period')
    parameters = {node: default_parameters(node) for node in NODE_CONFIG}
    derive(parameters, period)
    for source, layer in layers:
        for node, values in layer.items():
            try:
                refuse_derived(node, values, '')
                parameters[node] = deep_merge(parameters[node], values, f'{node}.')
            except ValueError as exc:
                raise ValueError(f'{source}: {exc}') from None
    for text in overrides:
        node, nested = parse_override(text)
        try:
            refuse_derived(node, nested, '')
            parameters[node] = deep_merge(parameters[node], nested, f'{node}.')
        except ValueError as exc:
            raise ValueError(f'--set {text}: {exc}') from None
    derive(parameters, period, limits_only=True)     # the limits may have been overridden
    return parameters, period


def load_scenario(name_or_path: str, overrides: list | tuple = (), seed: int | None = None,
                  time_limit: float | None = None, tuning: str | None = None) -> Scenario:
    """Load a scenario by name (``paper_n1``) or path, apply ``NODE.PARAM=VALUE`` overrides.

    ``tuning`` names a file of ``robcutt_bringup/config/`` applied under the scenario's own
    values (it replaces the scenario's ``tuning`` entry, if any).
    """
    path = resolve_path(name_or_path)
    head, node_overrides = _read_scenario_file(path)
    tuning = tuning or head.get('tuning')
    if tuning is not None and not isinstance(tuning, str):
        raise ValueError(f'{path}: scenario.tuning = {tuning!r}: must be a file name')
    parameters, period = _merged_parameters(path, head, node_overrides, tuning, overrides)
    metrics = _mapping(head.get('metrics'), f'{path}: scenario.metrics')
    try:
        metrics = from_mapping(MetricsParams, metrics)
    except ValueError as exc:
        raise ValueError(f'{path}: scenario.metrics: {exc}') from None
    for key in ('name', 'description'):
        if key in head and not isinstance(head[key], str):
            raise ValueError(f'{path}: scenario.{key} = {head[key]!r}: must be a string')
    head_seed = check_seed(head.get('seed', 0), f'{path}: scenario.seed')
    head_limit = check_time_limit(head.get('time_limit', 600.0), f'{path}: scenario.time_limit')
    seed = head_seed if seed is None else check_seed(seed, 'seed')
    time_limit = head_limit if time_limit is None else check_time_limit(time_limit,
                                                                        'time limit')
    return Scenario(
        name=str(head.get('name', os.path.splitext(os.path.basename(path))[0])),
        description=str(head.get('description', '')),
        seed=seed,
        time_limit=time_limit,
        metrics=metrics,
        parameters=parameters,
        source=path,
        period=period,
    )
