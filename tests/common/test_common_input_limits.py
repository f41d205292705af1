"""The one YAML reader's limits and the bounded error messages (ROS-free)."""
import os

import pytest

from robcutt_common import topics
from robcutt_common.help_text import MESSAGE_MAX, one_line, short
from robcutt_common.param_files import load_yaml, MAX_BYTES, MAX_DEPTH, MAX_VALUES, parse_yaml


@pytest.mark.parametrize('text, needle', [
    ('[' * (MAX_DEPTH + 1) + ']' * (MAX_DEPTH + 1), f'nested deeper than {MAX_DEPTH} levels'),
    ('a: &a [*a]\n', 'an anchor contains an alias of itself'),
    ('a: 1\nb: 2\na: 3\n', "duplicate key 'a' at line 3, column 1"),
    ('x: {y: 1, y: 2}\n', "duplicate key 'y'"),
    ('a: [1\n', 'not valid YAML'),
    ('\x00', 'not valid YAML'),
], ids=['depth', 'recursive-alias', 'duplicate', 'duplicate-flow', 'unclosed', 'nul'])
def test_a_document_beyond_the_rules_is_refused(text, needle):
    with pytest.raises(ValueError, match='^doc: ') as err:
        parse_yaml(text, 'doc:')
    assert needle in str(err.value) and '\n' not in str(err.value)


def test_the_depth_limit_is_the_last_allowed_level():
    value = parse_yaml('[' * MAX_DEPTH + ']' * MAX_DEPTH, 'doc:')
    depth = 0
    while isinstance(value, list):
        value = value[0] if value else None
        depth += 1
    assert depth == MAX_DEPTH


def test_aliases_are_counted_expanded_and_through_depth():
    # 9 ** 6 = 531441 expanded values from a few hundred bytes
    bomb = 'a: &a [x, x, x, x, x, x, x, x, x]\n' + ''.join(
        f'{n}: &{n} [' + ', '.join([f'*{p}'] * 9) + ']\n' for p, n in zip('abcde', 'bcdef'))
    with pytest.raises(ValueError, match=f'more than {MAX_VALUES} values'):
        parse_yaml(bomb, 'doc:')
    small = parse_yaml('a: &a [1, 2]\nb: [*a, *a]\n', 'doc:')
    assert small == {'a': [1, 2], 'b': [[1, 2], [1, 2]]}
    deep = 'a0: &a0 [1]\n' + ''.join(f'a{i}: &a{i} [[[[*a{i - 1}]]]]\n' for i in range(1, 12))
    with pytest.raises(ValueError, match='through its aliases'):
        parse_yaml(deep, 'doc:')


def test_a_merge_key_may_be_overridden_once():
    assert parse_yaml('base: &b {x: 1, y: 2}\nnew: {<<: *b, x: 3}\n', 'doc:')['new'] == \
        {'x': 3, 'y': 2}


def test_a_file_larger_than_the_limit_is_not_read(tmp_path):
    path = tmp_path / 'big.yaml'
    path.write_text('a: "' + 'x' * MAX_BYTES + '"\n')
    with pytest.raises(ValueError, match=f'big.yaml: larger than {MAX_BYTES} bytes'):
        load_yaml(path, 'scenario')
    with pytest.raises(ValueError, match='cannot read: Is a directory'):
        load_yaml(tmp_path, 'scenario')
    assert os.path.getsize(path) > MAX_BYTES


def test_short_and_one_line_bound_a_message():
    shared = [0] * 9
    for _ in range(12):
        shared = [shared] * 9        # 9**13 values if printed whole
    assert len(short(shared)) < 200
    assert len(short('x' * 10_000)) < 80
    text = one_line('first\n  second\n\n' + 'y' * 5000)
    assert text.startswith('first | second | y') and len(text) == MESSAGE_MAX
    assert text.endswith('...') and '\n' not in text


@pytest.mark.parametrize('spec, pose, setpoint', [
    ('', ('vehicle',), ('guidance',)),
    ('pose=tracker', ('tracker',), ('guidance',)),
    ('*=/test_probe', ('/test_probe',), ('/test_probe',)),
    ('*=/a, guidance/setpoint=b+c', ('/a',), ('b', 'c')),
    ('pose=*', ('*',), ('guidance',)),
])
def test_input_publishers_override_the_graphs(spec, pose, setpoint):
    allowed = topics.input_publishers(spec)
    assert allowed[topics.POSE] == pose and allowed[topics.SETPOINT] == setpoint
    assert set(allowed) == set(topics.GUARDED)


@pytest.mark.parametrize('spec', ['pose', 'pose=', 'fin_command=x', 'posee=vehicle', '=x'])
def test_a_bad_input_publishers_entry_is_named(spec):
    with pytest.raises(ValueError, match='node.input_publishers: .*expected TOPIC=NODE'):
        topics.input_publishers(spec)
