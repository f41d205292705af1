"""The shape of the code: no function longer than 60 lines, no module docstring over 15.

A function's length is ``end_lineno - lineno + 1`` of its ``ast`` node: from its ``def`` line
(decorators not counted) to its last line, docstring and nested functions included.
"""
import ast
import functools
from pathlib import Path
import subprocess

ROOT = Path(__file__).resolve().parents[2]
MAX_LINES = 60


def _tracked_python_files() -> list:
    out = subprocess.run(['git', 'ls-files', '*.py'], cwd=ROOT, capture_output=True,
                         text=True, check=True)
    return [name for name in out.stdout.splitlines() if (ROOT / name).is_file()]


@functools.lru_cache(maxsize=None)
def _long_functions() -> dict:
    """Return (path, qualified name) -> length of every function longer than MAX_LINES."""
    found = {}

    def visit(node, path, prefix):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                qualified = prefix + child.name
                length = child.end_lineno - child.lineno + 1
                if not isinstance(child, ast.ClassDef) and length > MAX_LINES:
                    found[(path, qualified)] = length
                visit(child, path, qualified + '.')
            else:
                visit(child, path, prefix)

    for name in _tracked_python_files():
        visit(ast.parse((ROOT / name).read_text(), filename=name), name, '')
    return found


def test_no_function_is_longer_than_60_lines():
    long = _long_functions()
    assert not long, 'functions longer than %d lines:\n%s' % (MAX_LINES, '\n'.join(
        f'  {path}: {name} ({n} lines)' for (path, name), n in sorted(long.items())))


# --- module docstrings: what the module does and its sources, in at most 15 lines ---

PACKAGES = ('robcutt_msgs', 'robcutt_guidance', 'robcutt_control', 'robcutt_sim',
            'robcutt_bringup')
MAX_DOCSTRING_LINES = 15
# being changed on other branches; remove each once shortened
ALLOWED_LONG_DOCSTRINGS = {
    'robcutt_bringup/robcutt_bringup/bench/adrc_vs_pid.py',
    'robcutt_bringup/robcutt_bringup/closed_loop.py',
    'robcutt_bringup/robcutt_bringup/launch/graph_monitor.py',
    'robcutt_bringup/robcutt_bringup/scenario.py',
    'robcutt_control/robcutt_control/adrc/controllers.py',
    'robcutt_control/robcutt_control/adrc/eso.py',
    'robcutt_control/robcutt_control/allocation/rules.py',
    'robcutt_control/robcutt_control/allocation/step.py',
    'robcutt_control/robcutt_control/channel.py',
    'robcutt_control/robcutt_control/nodes/controller_node.py',
    'robcutt_control/robcutt_control/nodes/fin_allocation_node.py',
    'robcutt_control/robcutt_control/pid/controllers.py',
    'robcutt_guidance/robcutt_guidance/integral_los.py',
    'robcutt_guidance/robcutt_guidance/nodes/guidance_node.py',
    'robcutt_guidance/robcutt_guidance/nodes/path_generator_node.py',
    'robcutt_sim/robcutt_sim/nodes/vehicle_node.py',
    'robcutt_sim/robcutt_sim/vehicle.py',
}


@functools.lru_cache(maxsize=None)
def _long_docstrings() -> dict:
    """Return path -> length of every module docstring of the packages over the limit.

    A docstring's length counts its lines from the opening to the closing quotes' line.
    """
    found = {}
    for name in _tracked_python_files():
        if name.split('/')[0] not in PACKAGES:
            continue
        body = ast.parse((ROOT / name).read_text(), filename=name).body
        if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
                and isinstance(body[0].value.value, str):
            length = body[0].end_lineno - body[0].lineno + 1
            if length > MAX_DOCSTRING_LINES:
                found[name] = length
    return found


def test_no_module_docstring_is_longer_than_15_lines():
    """Derivations, design reasons and measured facts go to doc/, not the module header."""
    offenders = {path: n for path, n in _long_docstrings().items()
                 if path not in ALLOWED_LONG_DOCSTRINGS}
    assert not offenders, 'module docstrings longer than %d lines:\n%s' % (
        MAX_DOCSTRING_LINES, '\n'.join(f'  {path} ({n} lines)'
                                       for path, n in sorted(offenders.items())))


def test_every_allowed_long_docstring_is_still_long():
    """A module whose docstring got short (or went away) is taken off the list."""
    stale = sorted(set(ALLOWED_LONG_DOCSTRINGS) - set(_long_docstrings()))
    assert not stale, (f'module docstring within {MAX_DOCSTRING_LINES} lines, remove from '
                       f'ALLOWED_LONG_DOCSTRINGS: {stale}')
