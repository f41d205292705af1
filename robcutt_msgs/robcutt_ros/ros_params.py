"""Declare a parameter dataclass (``robcutt_common.spec``) as ROS 2 parameters.

One ROS parameter per leaf field, named with dots for nested sets (``plant.m11``),
with a ``ParameterDescriptor`` carrying the field's description, unit and range.
Values from ``--params-file`` override the dataclass defaults at declaration.

Changes through ``set_parameters`` are validated by building a new dataclass from the
current values plus the change: an invalid change is rejected with the dataclass'
reason and the old value stays. Invalid values at start-up raise ``ValueError``, so a
node refuses to start with a clear message.
"""
from __future__ import annotations

import dataclasses
import math
import sys
from typing import Any, Callable

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rcl_interfaces.msg import SetParametersResult
from rclpy.exceptions import InvalidParameterValueException

from robcutt_common.spec import (field_doc, flatten, from_mapping, leaf_fields, to_mapping,
                                 unflatten)


INT64_MIN, INT64_MAX = -2 ** 63, 2 ** 63 - 1     # the range of a ROS integer parameter
DOUBLE_MAX = sys.float_info.max                  # the largest ROS double parameter


def descriptor_range(meta, default: Any) -> tuple:
    """Return the ROS range of a scalar number field.

    ``(FloatingPointRange | None, IntegerRange | None)``.

    ROS ranges are closed on both sides, so a one-sided bound gets the type's largest
    value on the other side (``lookahead > 0`` becomes ``[0, 1.797e308]``), so that
    ``ros2 param describe`` shows it and ``set_parameters`` is refused outside it. An
    exclusive lower bound is exact for an integer (``lo + 1``); for a double ROS compares
    with a relative tolerance and accepts the edge, so the range is ``[lo, ...]`` and the
    dataclass refuses ``lo`` itself (the description says ``(lo, ...``). Sequences,
    booleans and strings get no range.
    """
    lo, hi = meta.get('min'), meta.get('max')
    if (lo is None and hi is None) or isinstance(default, bool) or \
            not isinstance(default, (int, float)):
        return None, None
    if isinstance(default, float):
        return FloatingPointRange(
            from_value=-DOUBLE_MAX if lo is None else float(lo),
            to_value=DOUBLE_MAX if hi is None else float(hi), step=0.0), None
    low = INT64_MIN if lo is None else math.ceil(lo)
    if lo is not None and meta.get('min_exclusive') and float(lo).is_integer():
        low = int(lo) + 1
    high = INT64_MAX if hi is None else math.floor(hi)
    return None, IntegerRange(from_value=int(low), to_value=int(high), step=1)


def _descriptor(f: dataclasses.Field, default: Any) -> ParameterDescriptor:
    meta = f.metadata
    d = ParameterDescriptor(description=field_doc(f), read_only=bool(meta.get('read_only')))
    float_range, int_range = descriptor_range(meta, default)
    if float_range is not None:
        d.floating_point_range = [float_range]
    if int_range is not None:
        d.integer_range = [int_range]
    if meta.get('choices'):
        d.additional_constraints = f'one of {list(meta["choices"])}'
    return d


def _ros_value(value: Any) -> Any:
    if isinstance(value, tuple):
        value = list(value)
    if isinstance(value, list) and value and all(isinstance(v, (int, float)) and
                                                 not isinstance(v, bool) for v in value):
        return [float(v) for v in value]
    return value


class ParameterBinding:
    """Keeps a node's parameters and a frozen parameter dataclass in step.

    ``binding.value`` is the current, valid dataclass. ``on_change(new)`` is called
    after an accepted change. ``defaults`` (an instance of ``cls``) replaces the
    dataclass defaults, e.g. a channel's Table I row. ``check(candidate)`` may raise
    ``ValueError`` to reject a change that is valid alone but not with the node's state
    (e.g. a lookahead against the current helix); the old value stays.
    """

    def __init__(self, node, cls, prefix: str = '',
                 on_change: Callable[[Any], None] | None = None, defaults: Any = None,
                 check: Callable[[Any], None] | None = None):
        self._node = node
        self._check = check
        self._cls = cls
        self._prefix = prefix
        self._on_change = on_change
        self._fields = leaf_fields(cls)
        defaults = flatten(to_mapping(cls() if defaults is None else defaults))
        declared = {}
        for name, f in self._fields.items():
            default = _ros_value(defaults[name])
            if node.has_parameter(prefix + name):    # a managed node configured again
                param = node.get_parameter(prefix + name)
            else:
                try:
                    param = node.declare_parameter(prefix + name, default,
                                                   _descriptor(f, default))
                except InvalidParameterValueException as exc:
                    # an override outside the descriptor's range: say why in the
                    # dataclass' words (field, value, unit, bound), not rclpy's
                    raise ValueError(self._reason(node, name, defaults) or str(exc)) from None
            declared[name] = _from_ros(param.value)
        # Invalid start-up values: raise with the dataclass' reason.
        self.value = from_mapping(cls, unflatten(declared))
        self._flat = flatten(to_mapping(self.value))
        node.add_on_set_parameters_callback(self._on_set)
        node.add_post_set_parameters_callback(self._post_set)
        self._pending = None
        if hasattr(node, 'track'):      # a managed node removes the callbacks on cleanup
            node.track(self.close)

    def close(self) -> None:
        """Stop following the node's parameters (they stay declared)."""
        self._node.remove_on_set_parameters_callback(self._on_set)
        self._node.remove_post_set_parameters_callback(self._post_set)

    def _reason(self, node, name: str, defaults: dict) -> str | None:
        override = getattr(node, '_parameter_overrides', {}).get(self._prefix + name)
        if override is None:
            return None
        flat = dict(defaults)
        flat[name] = _from_ros(override.value)
        try:
            from_mapping(self._cls, unflatten(flat))
        except (ValueError, TypeError) as exc:
            return str(exc)
        return None

    def _on_set(self, params) -> SetParametersResult:
        changes = {p.name[len(self._prefix):]: _from_ros(p.value) for p in params
                   if p.name.startswith(self._prefix) and p.name[len(self._prefix):]
                   in self._fields}
        if not changes:
            return SetParametersResult(successful=True)
        flat = dict(self._flat)
        flat.update(changes)
        try:
            candidate = from_mapping(self._cls, unflatten(flat))
            if self._check is not None:     # cross-parameter / run-time state checks
                self._check(candidate)
        except (ValueError, TypeError) as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        self._pending = candidate
        return SetParametersResult(successful=True)

    def _post_set(self, params) -> None:
        if self._pending is None:
            return
        self.value, self._pending = self._pending, None
        self._flat = flatten(to_mapping(self.value))
        if self._on_change is not None:
            self._on_change(self.value)


def _from_ros(value: Any) -> Any:
    if isinstance(value, (list, tuple)) or type(value).__name__ == 'array':
        return tuple(value)
    return value


def log_summary(node, title: str, value: Any) -> None:
    """Log a parameter set once at start-up."""
    flat = flatten(to_mapping(value))
    text = ', '.join(f'{k}={_short(v)}' for k, v in flat.items())
    node.get_logger().info(f'{title}: {text}')


def _short(v: Any) -> str:
    if isinstance(v, float):
        return f'{v:.6g}' if math.isfinite(v) else str(v)
    if isinstance(v, (list, tuple)):
        return '[' + ', '.join(_short(x) for x in v) + ']'
    return str(v)
