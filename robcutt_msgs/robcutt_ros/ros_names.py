"""ROS's own rules for names, as one-line ``ValueError``s, checked before a node exists.

rcl checks a namespace or node name only when it parses the arguments (with a lexer
message such as ``Expected lexeme type 19``) or builds the node (an ``RCLError``
traceback). These functions apply the same rules first, through rclpy's public
validators (``validate_namespace``, ``validate_node_name``, ``validate_full_topic_name``,
which call rmw's ``rmw_validate_namespace`` and friends), and say which input broke
which rule: the ``bringup --namespace`` and a node's ``-r __ns:=`` / ``-r __node:=``.
"""
from __future__ import annotations

from rclpy.exceptions import NameValidationException
from rclpy.validate_full_topic_name import validate_full_topic_name
from rclpy.validate_namespace import validate_namespace
from rclpy.validate_node_name import validate_node_name

from robcutt_common import topics

_SHOWN = 60      # [characters] of a bad name quoted in a message


def _reason(exc: NameValidationException) -> str:
    """``'<rule> (at character N)'`` of rclpy's three-line message."""
    lines = str(exc).splitlines()
    rule = lines[0].split(': ', 1)[-1].rstrip(':')
    where = lines[2].index('^') - 3 if len(lines) > 2 and '^' in lines[2] else None
    return rule if where is None else f'{rule} (at character {where})'


def _quoted(name: str) -> str:
    return repr(name if len(name) <= _SHOWN else name[:_SHOWN] + '...')


def check_namespace(namespace: str, where: str) -> str:
    """Return ``namespace`` (absolute) if ROS accepts it and every robcutt topic in it.

    Raises ValueError naming ``where`` and the rule broken.
    """
    try:
        validate_namespace(namespace)
    except NameValidationException as exc:
        raise ValueError(f'{where} {_quoted(namespace)}: not a ROS namespace: '
                         f'{_reason(exc)}') from None
    for name in topics.ALL:
        topic = f'{namespace.rstrip("/")}/{name}'
        try:
            validate_full_topic_name(topic)
        except NameValidationException as exc:
            raise ValueError(f'{where} {_quoted(namespace)}: its topic {_quoted(topic)} '
                             f'is not a ROS topic name: {_reason(exc)}') from None
    return namespace


def check_node_name(name: str, where: str) -> str:
    """Return ``name`` if ROS accepts it as a node name; ValueError naming ``where``."""
    try:
        validate_node_name(name)
    except NameValidationException as exc:
        raise ValueError(f'{where} {_quoted(name)}: not a ROS node name: '
                         f'{_reason(exc)}') from None
    return name


def check_remaps(argv) -> None:
    """Check the ``__ns`` and ``__node`` remaps of the ``--ros-args`` sections of ``argv``.

    Raises ValueError naming the rule (``-r __ns:=/a b``, ``--remap node:__node:=9x``).
    """
    args = list(argv)
    inside = False
    for i, arg in enumerate(args):
        if arg == '--ros-args':
            inside = True
        elif arg == '--':
            inside = False
        elif inside and arg in ('-r', '--remap') and i + 1 < len(args):
            rule = args[i + 1]
            target, _, value = rule.partition(':=')
            key = target.rsplit(':', 1)[-1]
            if key == '__ns':
                check_namespace(value, f'{arg} {target}:=')
            elif key in ('__node', '__name'):
                check_node_name(value, f'{arg} {target}:=')
