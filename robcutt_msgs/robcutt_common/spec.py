"""Parameter specifications shared by the pure modules and the ROS nodes.

A parameter set is a frozen dataclass whose fields are declared with :func:`param`.
Each field carries its description, unit and admissible range as metadata, so that
one declaration serves three users:

* the pure module, which validates a new instance in ``__post_init__``
  (:func:`validate`) and raises ``ValueError`` naming the field and the reason;
* the ROS node, which declares one ROS parameter per field with a
  ``ParameterDescriptor`` built from the same metadata (``robcutt_ros.ros_params``);
* the YAML files in each package's ``config/``, read as nested mappings
  (:func:`from_mapping`).

This module imports neither rclpy nor any ROS package.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any, Mapping, Sequence


def _metadata(description: str, unit: str, lo, hi, min_exclusive: bool, choices,
              read_only: bool, **extra) -> dict:
    return {'description': description, 'unit': unit, 'min': lo, 'max': hi,
            'min_exclusive': min_exclusive,
            'choices': tuple(choices) if choices is not None else None,
            'read_only': read_only, **extra}


def param(default: Any, description: str, unit: str = '', *,
          min: float | None = None,  # noqa: A002 (the range's keyword names)
          max: float | None = None,  # noqa: A002
          min_exclusive: bool = False,
          choices: Sequence[Any] | None = None, read_only: bool = False):
    """Declare one dataclass field with its default, description, unit and range.

    ``min``/``max`` bound the value (inclusive unless ``min_exclusive``); for a
    sequence they bound every element.  ``choices`` restricts a string. A code default
    is for a value no parameter file holds (a derived one, such as the control period);
    a value a file holds is declared with :func:`required`.
    """
    meta = _metadata(description, unit, min, max, min_exclusive, choices, read_only)
    if isinstance(default, (list, tuple)):
        default_tuple = tuple(default)
        return dataclasses.field(default_factory=lambda: default_tuple, metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


class _Required:
    """The value of a required field not given (one object: copies are itself)."""

    def __repr__(self) -> str:
        return '<required>'

    def __copy__(self):
        return self

    def __deepcopy__(self, memo):
        return self

    def __reduce__(self):
        return 'REQUIRED'


REQUIRED = _Required()
KINDS = (float, int, bool, str, tuple)


def required(description: str, unit: str = '', *, kind: type = float,
             length: int | None = None, min: float | None = None,  # noqa: A002
             max: float | None = None, min_exclusive: bool = False,  # noqa: A002
             choices: Sequence[Any] | None = None, read_only: bool = False):
    """Declare a field with no default: its value comes from the parameter file.

    A number written once in a package's ``config/<node>.yaml`` (a Table I gain, a
    plant mass, a topic setting) is not repeated as a code default; the field holds
    :data:`REQUIRED` until it is given, and :func:`validate` names it (``must be
    given``) if it never is. ``kind`` is its type, one of :data:`KINDS` (a ``tuple``
    of ``length`` elements, if given); the bounds are those of :func:`param`.
    """
    if kind not in KINDS:
        raise TypeError(f'required: kind {kind!r} must be one of {KINDS}')
    meta = _metadata(description, unit, min, max, min_exclusive, choices, read_only,
                     kind=kind, length=length)
    return dataclasses.field(default=REQUIRED, metadata=meta)


def nested(cls: type, description: str = ''):
    """Declare a field that holds a nested parameter set ``cls``, given by its file block."""
    meta = _metadata(description or cls.__name__, '', None, None, False, None, False,
                     kind=cls, nested=cls)
    return dataclasses.field(default=REQUIRED, metadata=meta)


def is_required(f: dataclasses.Field) -> bool:
    """Return True if field ``f`` has no code default (its value comes from a file)."""
    return f.default is REQUIRED


def field_doc(f: dataclasses.Field) -> str:
    """One-line human description of a field: text, unit and range."""
    meta = f.metadata
    text = meta.get('description', '')
    if meta.get('unit'):
        text += f' [{meta["unit"]}]'
    lo, hi = meta.get('min'), meta.get('max')
    if lo is not None or hi is not None:
        left = '(' if meta.get('min_exclusive') else '['
        text += f' range {left}{"-inf" if lo is None else lo}, {"inf" if hi is None else hi}]'
    if meta.get('choices'):
        text += f' one of {list(meta["choices"])}'
    return text


def _check_scalar(owner: str, name: str, value: Any, meta: Mapping[str, Any]) -> None:
    if isinstance(value, bool) or isinstance(value, str):
        choices = meta.get('choices')
        if choices and value not in choices:
            raise ValueError(f'{owner}.{name} = {value!r}: must be one of {list(choices)}')
        return
    if not isinstance(value, (int, float)):
        raise ValueError(f'{owner}.{name} = {value!r}: must be a number')
    if not math.isfinite(value):
        raise ValueError(f'{owner}.{name} = {value!r}: must be finite')
    unit = f' {meta["unit"]}' if meta.get('unit') else ''
    lo, hi = meta.get('min'), meta.get('max')
    if lo is not None:
        if meta.get('min_exclusive') and not value > lo:
            raise ValueError(f'{owner}.{name} = {value}{unit}: must be > {lo}{unit}')
        if not meta.get('min_exclusive') and not value >= lo:
            raise ValueError(f'{owner}.{name} = {value}{unit}: must be >= {lo}{unit}')
    if hi is not None and not value <= hi:
        raise ValueError(f'{owner}.{name} = {value}{unit}: must be <= {hi}{unit}')


def validate(obj: Any) -> None:
    """Check every field of a parameter dataclass against its metadata.

    Raises ``ValueError`` whose message names the class, the field, the value and
    the violated bound.  Nested parameter dataclasses are validated by their own
    ``__post_init__``.
    """
    owner = type(obj).__name__
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if value is REQUIRED:
            raise ValueError(f'{owner}.{f.name}: must be given (no default: it comes from the '
                             "node's parameter file)")
        if dataclasses.is_dataclass(value):
            continue
        if isinstance(value, (list, tuple)):
            for i, item in enumerate(value):
                _check_scalar(owner, f'{f.name}[{i}]', item, f.metadata)
        else:
            _check_scalar(owner, f.name, value, f.metadata)


def require_ordered(obj: Any, low: str, high: str) -> None:
    """Raise ``ValueError`` unless ``obj.low <= obj.high`` (a min/max pair)."""
    lo, hi = getattr(obj, low), getattr(obj, high)
    if lo > hi:
        raise ValueError(f'{type(obj).__name__}: {low} = {lo} must not exceed {high} = {hi}')


def field_kind(f: dataclasses.Field) -> type:
    """Return the type of field ``f``: its declared ``kind``, else its default's type."""
    kind = f.metadata.get('kind')
    if kind is not None:
        return kind
    if f.default_factory is not dataclasses.MISSING:
        return type(f.default_factory())
    return type(f.default)


def _length(f: dataclasses.Field) -> int | None:
    """Return the number of elements a tuple field must have (None: any)."""
    if 'length' in f.metadata:
        return f.metadata['length']
    if f.default_factory is not dataclasses.MISSING:
        return len(f.default_factory()) or None
    return None


def _coerce(f: dataclasses.Field, value: Any, owner: str) -> Any:
    kind = field_kind(f)
    number = isinstance(value, (int, float)) and not isinstance(value, bool)
    if kind is bool:
        if not isinstance(value, bool):
            raise ValueError(f'{owner}.{f.name} = {value!r}: must be true or false')
        return value
    if kind is float:
        if not number:
            raise ValueError(f'{owner}.{f.name} = {value!r}: must be a number')
        return float(value)
    if kind is int:
        if isinstance(value, float) and value.is_integer():
            return int(value)
        if not isinstance(value, int) or isinstance(value, bool):
            raise ValueError(f'{owner}.{f.name} = {value!r}: must be an integer')
    if kind is tuple:
        if not isinstance(value, (list, tuple)):
            raise ValueError(f'{owner}.{f.name} = {value!r}: must be a list')
        length = _length(f)
        if length is not None and len(value) != length:
            raise ValueError(f'{owner}.{f.name} = {value!r}: must have {length} elements')
        return tuple(float(v) if isinstance(v, int) and not isinstance(v, bool) else v
                     for v in value)
    return value


def from_mapping(cls, mapping: Mapping[str, Any] | None):
    """Build parameter dataclass ``cls`` from a nested mapping (YAML), defaults elsewhere.

    Unknown keys raise ``ValueError``: a typo in a parameter file must not be
    silently ignored.  Nested dataclass fields take nested mappings.
    """
    mapping = dict(mapping or {})
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(mapping) - set(fields))
    if unknown:
        raise ValueError(f'{cls.__name__}: unknown parameter(s) {unknown}; '
                         f'known: {sorted(fields)}')
    kwargs = {}
    for name, value in mapping.items():
        f = fields[name]
        nested = nested_type(cls, f)
        if nested is not None:
            if not isinstance(value, Mapping):
                raise ValueError(f'{cls.__name__}.{name}: expected a mapping')
            kwargs[name] = from_mapping(nested, value)
        else:
            kwargs[name] = _coerce(f, value, cls.__name__)
    return cls(**kwargs)


def nested_type(cls, f: dataclasses.Field):
    """Return the dataclass type of field ``f`` if it holds a nested parameter set."""
    if f.metadata.get('nested') is not None:
        return f.metadata['nested']
    if f.default_factory is not dataclasses.MISSING:
        sample = f.default_factory()
        if dataclasses.is_dataclass(sample):
            return type(sample)
    if f.default is not dataclasses.MISSING and dataclasses.is_dataclass(f.default):
        return type(f.default)
    return None


def leaf_fields(cls, prefix: str = '') -> dict:
    """Return dotted name -> ``dataclasses.Field`` of every leaf field of ``cls``.

    Nested parameter sets are walked (``plant.m11``); no instance is built, so a class
    whose values come from a parameter file needs none.
    """
    out = {}
    for f in dataclasses.fields(cls):
        nested = nested_type(cls, f)
        if nested is not None:
            out.update(leaf_fields(nested, f'{prefix}{f.name}.'))
        else:
            out[f'{prefix}{f.name}'] = f
    return out


def to_mapping(obj: Any) -> dict:
    """Return the nested mapping of a parameter dataclass (inverse of :func:`from_mapping`)."""
    out = {}
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if dataclasses.is_dataclass(value):
            out[f.name] = to_mapping(value)
        elif isinstance(value, tuple):
            out[f.name] = list(value)
        else:
            out[f.name] = value
    return out


def flatten(mapping: Mapping[str, Any], prefix: str = '') -> dict:
    """Flatten ``{'a': {'b': 1}}`` -> ``{'a.b': 1}``, the way ROS 2 names nested parameters."""
    out = {}
    for key, value in mapping.items():
        name = f'{prefix}{key}'
        if isinstance(value, Mapping):
            out.update(flatten(value, name + '.'))
        else:
            out[name] = value
    return out


def unflatten(flat: Mapping[str, Any]) -> dict:
    """Inverse of :func:`flatten`."""
    out: dict = {}
    for name, value in flat.items():
        node = out
        *parents, leaf = name.split('.')
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = value
    return out


def ros_parameters(document: Mapping[str, Any], node_name: str = '/**') -> dict:
    """Return the ``ros__parameters`` mapping of one node entry of a ROS 2 parameter file.

    Parameter files in ``config/`` use the ROS 2 layout so that ``--params-file``
    loads them directly; the in-process simulation reads the same files here.
    """
    entry = document.get(node_name)
    if entry is None:
        raise ValueError(f'parameter file has no entry {node_name!r} '
                         f'(entries: {sorted(document)})')
    try:
        return dict(entry['ros__parameters'])
    except (TypeError, KeyError):
        raise ValueError(f'entry {node_name!r} has no ros__parameters mapping') from None


# Key of a node's adapter settings (topics, timeouts, clock mode) inside its parameters;
# the pure module of the node gets every other key.
NODE_KEY = 'node'


def algorithm_parameters(params: Mapping[str, Any]) -> dict:
    """Return a node's ``ros__parameters`` without the node-adapter settings under ``node``."""
    return {k: v for k, v in params.items() if k != NODE_KEY}
