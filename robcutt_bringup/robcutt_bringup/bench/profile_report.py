"""Where a profiled process's time goes: the ``.prof`` files of ``bringup --profile DIR``.

:func:`report` prints, for each ``DIR/<name>.prof``, its own time split into the
categories of :data:`CATEGORIES` (every function counted once, in the first category
that claims it, so the parts add up to the total), then the functions with the most
own time. cProfile measures wall time, so a process that waits shows it under
"blocked in wait"; the EventsExecutor's C++ loop takes and deserialises the messages
itself, so with it "take" is part of that loop's own time. Profiling itself slows the
run (about 2x here), most for code that makes many small Python calls (the
executor's).
"""
from __future__ import annotations

import os
import pstats

#: (category, test of a pstats key (file, line, function)), in the order they are tried.
CATEGORIES = (
    ('blocked in wait (SingleThreadedExecutor)',
     lambda path, fn: '_rclpy_pybind11.wait>' in fn),
    ('EventsExecutor C++ loop (wait, take + deserialise, dispatch)',
     lambda path, fn: '_rclpy_pybind11.spin' in fn),
    ('publish: serialise + DDS write', lambda path, fn: '_rclpy_pybind11.publish>' in fn),
    ('take: DDS read + deserialise',
     lambda path, fn: any(k in fn for k in ('take_message', 'rclpy_deserialize',
                                            'take_request', 'take_response'))),
    ('message objects (rosidl Python classes)',
     lambda path, fn: any(k in path for k in ('/msg/_', '/srv/_', '/action/_'))),
    ('rclpy executor, wait set, callbacks dispatch',
     lambda path, fn: '/rclpy/' in path or path.endswith('contextlib.py')
     or '_rclpy_pybind11' in fn),
    ('our code (robcutt packages)', lambda path, fn: '/robcutt_' in path),
    ('numpy', lambda path, fn: 'numpy' in path or 'numpy' in fn),
    ('other (builtins, standard library)', lambda path, fn: True),
)


def categorize(stats: pstats.Stats) -> dict:
    """Return category -> own time [s] of the profile; the values add up to its total."""
    out = {name: 0.0 for name, _ in CATEGORIES}
    for (path, _line, fn), (_cc, _nc, own, _cum, _callers) in stats.stats.items():
        for name, test in CATEGORIES:
            if test(path, fn):
                out[name] += own
                break
    return out


def _where(path: str, line: int, fn: str) -> str:
    if path == '~':
        return fn
    short = path.split('site-packages/')[-1]
    return f'{short}:{line}({fn})'


def report(folder: str, top: int = 12) -> str:
    """Return the text report of every ``.prof`` file in ``folder`` (sorted by name)."""
    lines = []
    for name in sorted(f for f in os.listdir(folder) if f.endswith('.prof')):
        stats = pstats.Stats(os.path.join(folder, name))
        total = stats.total_tt or 1e-12
        lines.append(f'{name}: {stats.total_tt:.2f} s of own time under cProfile')
        for category, seconds in sorted(categorize(stats).items(), key=lambda c: -c[1]):
            lines.append(f'  {seconds:8.2f} s {100 * seconds / total:5.1f}%  {category}')
        lines.append(f'  top {top} functions by own time (s, %, calls):')
        rows = sorted(stats.stats.items(), key=lambda r: -r[1][2])[:top]
        for (path, line, fn), (_cc, calls, own, _cum, _callers) in rows:
            lines.append(f'  {own:8.2f} s {100 * own / total:5.1f}% {calls:9d}  '
                         f'{_where(path, line, fn)}')
    return '\n'.join(lines)
