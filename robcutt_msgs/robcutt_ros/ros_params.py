"""Declare a parameter dataclass (``robcutt_common.spec``) as ROS 2 parameters.

One ROS parameter per leaf field, named with dots for nested sets (``plant.m11``),
with a ``ParameterDescriptor`` carrying the field's description, unit and range, all
declared when the node is built, with the values of the node's package file (its only
defaults) under those of ``--params-file`` and ``-p``.

Configure builds the dataclass from the declared values: an invalid value raises
``ValueError`` with the dataclass' reason, so the transition fails (a standalone node
exits 2) and says why. From then on each ``set_parameters`` change is validated by
building a new dataclass from the current values plus the change: an invalid change is
rejected with the dataclass' reason and the old value stays.
"""
from __future__ import annotations

import dataclasses
import math
import sys
from typing import Any, Callable

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rcl_interfaces.msg import SetParametersResult
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.parameter import Parameter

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


def declare_taking_override(node, name: str, default: Any, descriptor: ParameterDescriptor):
    """Declare ``name``; return (its parameter, the override its descriptor refused, or None).

    An override of ``--params-file`` or ``-p`` that the descriptor refuses (out of its range,
    of another type) does not raise: the parameter is declared with ``default`` and the
    override is returned, for the caller to report in its own words. Public rclpy API only:
    the override is read by declaring the parameter without constraints, then the
    descriptor is applied with ``default`` as the value that complies.
    """
    try:
        return node.declare_parameter(name, default, descriptor), None
    except (InvalidParameterValueException, InvalidParameterTypeException):
        pass
    given = node.declare_parameter(name, default, ParameterDescriptor(dynamic_typing=True))
    descriptor.type = Parameter.Type.from_parameter_value(default).value
    node.set_descriptor(name, descriptor, Parameter(name, value=default).get_parameter_value())
    return node.get_parameter(name), _from_ros(given.value)


class ParameterBinding:
    """Declares a parameter dataclass as a node's parameters, then keeps the two in step.

    Construction (in the node's ``__init__``, as nav2 does) declares every parameter, with
    the values of ``defaults`` (an instance of ``cls``: the package file's, e.g. a
    channel's Table I row) under the overrides of ``--params-file`` and ``-p``. An override
    the descriptor refuses is kept aside with its reason; :meth:`start` fails with it
    until the parameter is set again.

    :meth:`start` (in ``configure``) builds ``binding.value``, the current valid dataclass,
    from the declared values (``ValueError`` with the dataclass' reason), and from then on
    validates each change: ``on_change(new)`` is called after an accepted one, and
    ``check(candidate)`` may raise ``ValueError`` to reject a change that is valid alone
    but not with the node's state (e.g. a lookahead against the current helix); the old
    value stays. A managed node stops following the changes on cleanup (:meth:`close`).
    """

    def __init__(self, node, cls, prefix: str = '', defaults: Any = None):
        self._node = node
        self._cls = cls
        self._prefix = prefix
        self._fields = leaf_fields(cls)
        self._defaults = flatten(to_mapping(cls() if defaults is None else defaults))
        self.refused: dict = {}      # name -> why its override was refused at declaration
        for name, f in self._fields.items():
            default = _ros_value(self._defaults[name])
            _, given = declare_taking_override(node, prefix + name, default,
                                               _descriptor(f, default))
            if given is not None:
                self.refused[name] = self._reason(name, given)
        if self.refused:
            node.add_post_set_parameters_callback(self._forget_refused)
        self.value = None
        self._on_change = self._check = self._pending = None
        self._flat: dict = {}

    def start(self, on_change: Callable[[Any], None] | None = None,
              check: Callable[[Any], None] | None = None):
        """Build and return the parameter set from the declared values; follow changes.

        Raises ``ValueError`` with the reason of an invalid value (a refused override
        first), so that ``configure`` fails and says why.
        """
        if self.refused:
            raise ValueError('; '.join(self.refused.values()))
        declared = {name: _from_ros(self._node.get_parameter(self._prefix + name).value)
                    for name in self._fields}
        self.value = from_mapping(self._cls, unflatten(declared))
        self._flat = flatten(to_mapping(self.value))
        self._on_change, self._check, self._pending = on_change, check, None
        self._node.add_on_set_parameters_callback(self._on_set)
        self._node.add_post_set_parameters_callback(self._post_set)
        if hasattr(self._node, 'track'):    # a managed node removes the callbacks on cleanup
            self._node.track(self.close)
        return self.value

    def close(self) -> None:
        """Stop following the node's parameters (they stay declared)."""
        self._node.remove_on_set_parameters_callback(self._on_set)
        self._node.remove_post_set_parameters_callback(self._post_set)

    def _reason(self, name: str, given: Any) -> str:
        """One line naming parameter ``name``: the override ``given`` and why it was refused.

        In the dataclass' words where it refuses the value too; an integer given for a
        double (``-p b0:=2``) is named as such, with the spelling that works.
        """
        full, default = self._prefix + name, self._defaults[name]
        flat = dict(self._defaults)
        flat[name] = given
        why = None
        try:
            from_mapping(self._cls, unflatten(flat))
        except (ValueError, TypeError) as exc:
            why = str(exc)
        head = f'parameter {full} = {_short(given)}'
        if type(given) is not type(default):
            kind = {'float': 'a double', 'int': 'an integer', 'bool': 'true or false',
                    'str': 'a string'}.get(type(default).__name__, type(default).__name__)
            hint = (f' (write {float(given)!r})' if isinstance(default, float) and
                    isinstance(given, int) and not isinstance(given, bool) else '')
            return f'{head}: must be {kind}{hint}' + (f'; {why}' if why else '')
        if why:
            return f'{head}: {why}'
        return (f'{head}: refused by its descriptor (a {type(default).__name__} parameter: '
                f'{field_doc(self._fields[name])})')

    def _forget_refused(self, params) -> None:
        """Forget a refused override set again (``ros2 param set``): configure reads it."""
        for p in params:
            if p.name.startswith(self._prefix):
                self.refused.pop(p.name[len(self._prefix):], None)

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
