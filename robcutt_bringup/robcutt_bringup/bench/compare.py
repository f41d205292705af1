"""Old beside new in one run: a benchmark measured on another built work tree, then on this one.

``--baseline DIR`` names a built robcutt work tree (``make build`` done there, e.g. a
``git worktree`` of an older commit). Its ``bringup`` runs in a clean environment made
by that tree's ``tools/env.bash`` (:func:`baseline_command`), so its own packages and
its own default executor are measured; then this tree's. :func:`table` puts the figures
side by side with the load average before each run, and :func:`write_results` writes
the page ``doc/results/<name>.md`` (``results_page.write_page``).
"""
from __future__ import annotations

import os
import shlex

from robcutt_bringup.bench.results_page import command_text, write_page


def check_baseline(folder: str | None) -> str | None:
    """Return the baseline work tree's absolute path, checked; raise ValueError naming it."""
    if folder is None:
        return None
    folder = os.path.abspath(folder)
    for need in ('tools/env.bash', 'install/setup.bash',
                 'install/robcutt_bringup/lib/robcutt_bringup/bringup'):
        if not os.path.exists(os.path.join(folder, need)):
            raise ValueError(f'--baseline {folder}: no {need} (a built robcutt work tree: '
                             'make build there)')
    return folder


def baseline_command(folder: str, program: str, args: list, env: dict) -> list:
    """Return the command that runs ``program args`` of the tree ``folder`` in its own env.

    The environment is made from nothing but ``HOME``, ``PATH`` and the ROS/robcutt
    variables of ``env`` the run needs (domain, discovery, executor), then that tree's
    ``tools/env.bash``.
    """
    keep = {k: v for k, v in env.items()
            if k in ('HOME', 'PATH', 'ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE',
                     'ROBCUTT_EXECUTOR', 'TMPDIR')}
    exe = os.path.join(folder, 'install', 'robcutt_bringup', 'lib', 'robcutt_bringup', program)
    script = (f'source {shlex.quote(os.path.join(folder, "tools", "env.bash"))} >/dev/null '
              f'&& exec {shlex.quote(exe)} "$@"')
    return ['env', '-i', *(f'{k}={v}' for k, v in keep.items()), 'bash', '-c', script,
            program, *args]


def table(columns: list, rows: list) -> str:
    """Return a markdown table: one column per run (label, figures), one row per figure.

    ``rows``: (figure label, key, format) with ``figures[key]`` a number (or None).
    """
    out = ['| figure | ' + ' | '.join(label for label, _ in columns) + ' |',
           '|---|' + '---|' * len(columns)]
    for label, key, fmt in rows:
        cells = []
        for _, figures in columns:
            value = figures.get(key)
            cells.append('-' if value is None else format(value, fmt))
        out.append(f'| {label} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(out)


def write_results(name: str, title: str, text: str, note: str = '') -> None:
    """Write ``doc/results/<name>.md`` (the command as typed) and say where."""
    path = write_page(name, title, command_text(name), text, note=note)
    if path:
        print(f'results page: {path}')
