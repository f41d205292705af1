"""Output paths, checked before a run writes anything (ROS-free).

A folder is writable when a file can be made in it: each check creates and removes a
probe file (``.robcutt-probe-*``) there rather than asking ``os.access``, which says
yes to root everywhere, ``/proc`` included, and no for a network file system whose
server would say yes. Each raises ``ValueError`` naming the flag, the path and why.
"""
from __future__ import annotations

import os
import tempfile


def probe_folder(folder: str, flag: str, path: str, what: str = 'folder') -> None:
    """Create and remove a probe file in ``folder``; ValueError naming ``flag`` if it fails."""
    try:
        fd, probe = tempfile.mkstemp(prefix='.robcutt-probe-', dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise ValueError(f'{flag} {path}: {what} {folder} is not writable '
                         f'({exc.strerror or exc})') from None


def check_output_file(path: str, flag: str) -> str:
    """Check a file the run will write at its end; returns ``path``.

    Its folder must exist and take a new file, it must not be a folder, and if it exists
    it must open for writing (opened to append, so nothing in it changes).
    """
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise ValueError(f'{flag} {path}: is a folder; give a file name')
    if not os.path.isdir(folder):
        raise ValueError(f'{flag} {path}: folder {folder} does not exist')
    probe_folder(folder, flag, path)
    if os.path.exists(path):
        try:
            with open(path, 'ab'):
                pass
        except OSError as exc:
            raise ValueError(f'{flag} {path}: file is not writable '
                             f'({exc.strerror or exc})') from None
    return path


def check_new_folder(path: str, flag: str, may_exist: bool = False) -> str:
    """Check a folder the run will create; returns ``path``.

    It must not exist (unless ``may_exist`` and it is a folder that takes a new file), and
    its parent must exist and take a new file.
    """
    if os.path.exists(path):
        if not may_exist:
            raise ValueError(f'{flag} {path}: exists; choose a new folder')
        if not os.path.isdir(path):
            raise ValueError(f'{flag} {path}: exists and is not a folder')
        probe_folder(path, flag, path)
        return path
    parent = os.path.dirname(os.path.abspath(path.rstrip(os.sep) or path))
    if not os.path.isdir(parent):
        raise ValueError(f'{flag} {path}: parent folder {parent} does not exist')
    probe_folder(parent, flag, path, 'parent folder')
    return path
