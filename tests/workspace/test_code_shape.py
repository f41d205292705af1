"""The shape of the code: no function in the tracked Python files is longer than 60 lines.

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
