"""Repair the exported CMake files of the ROS 2 message wheels inside a virtual environment.

Why: the ros-jazzy-* message wheels were built on a manylinux host, and their exported
CMake target files (``share/*/cmake/*Export.cmake``) name that host's Python and numpy
include folders, ``/opt/python/cp311-cp311/include/python3.11`` and
``/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include``. CMake
refuses an imported target whose include folder does not exist, so ``colcon build``
of any interface package that depends on them (robcutt_msgs) fails.

What: every occurrence of those two folders is rewritten to this interpreter's include
folder and this numpy's include folder. Files that name no build-host path are left
untouched, so running the repair again changes nothing (idempotent).

Usage: python tools/fix_wheel_cmake.py PREFIX   (PREFIX = the virtual environment)
"""
import pathlib
import sys
import sysconfig

import numpy

BUILD_HOST = '/opt/python/cp311-cp311'
REPLACEMENTS = (
    (f'{BUILD_HOST}/lib/python3.11/site-packages/numpy/_core/include', numpy.get_include()),
    (f'{BUILD_HOST}/include/python3.11', sysconfig.get_paths()['include']),
)


def repair(prefix: pathlib.Path) -> int:
    """Rewrite build-host include paths under ``prefix/share``; return files changed."""
    changed = 0
    for path in sorted((prefix / 'share').glob('*/cmake/*.cmake')):
        text = path.read_text()
        if BUILD_HOST not in text:
            continue
        for old, new in REPLACEMENTS:
            text = text.replace(old, new)
        path.write_text(text)
        changed += 1
    return changed


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    prefix = pathlib.Path(sys.argv[1])
    changed = repair(prefix)
    left = [p for p in (prefix / 'share').glob('*/cmake/*.cmake') if BUILD_HOST in p.read_text()]
    if left:
        print(f'fix_wheel_cmake: build-host paths remain in {left[0]} and others', file=sys.stderr)
        return 1
    print(f'fix_wheel_cmake: {changed} CMake file(s) repaired under {prefix}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
