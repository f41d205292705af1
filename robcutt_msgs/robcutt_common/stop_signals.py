"""SIGINT and SIGTERM from an executable's first line: noted, never lost, no traceback.

Every robcutt executable starts in :func:`entry_point`: it installs :func:`install`
before it imports anything slow (rclpy, numpy, the node's module). During the imports a
stop signal ends the process at once with one line (nothing exists yet to clean up, and
an exception raised inside an import can come out as another, e.g. numpy's
``ImportError``). From the program's start on, a node only notes it (:func:`received`)
and ends at its next check; a command-line tool gets one ``KeyboardInterrupt`` (exit
128 + signal). The handler replaces an inherited ``SIG_IGN`` (a shell's background job),
and inherited blocked signals are unblocked once it is in place: the launcher starts its
children so (:func:`block_in_child`), and a signal sent while a child's interpreter
starts waits for the handler. The limits are in ``doc/failure-behaviour.md``. Standard
library only.
"""
from __future__ import annotations

import importlib
import os
import signal
import sys
from typing import Callable

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
NODE, CLI = 'node', 'cli'        # what entry_point starts: a node exits 0 on a stop

_state: dict = {'signum': None, 'raising': False, 'installed': False, 'exit_now': None}
_callbacks: list = []


def _on_signal(signum, frame) -> None:
    first = _state['signum'] is None
    if first:
        _state['signum'] = signum
    if _state['exit_now'] is not None:           # an entry point's imports: end now
        prog, code = _state['exit_now']
        os.write(2, f'{prog}: interrupted ({signal_name(signum)}) while starting\n'.encode())
        os._exit(code(signum))
    for callback in list(_callbacks):
        callback(signum)
    if first and _state['raising']:
        raise KeyboardInterrupt


def install(raising: bool | None = None) -> None:
    """Take SIGINT and SIGTERM with the noting handler (idempotent), then unblock them.

    ``raising``: the first signal also raises ``KeyboardInterrupt`` (None: unchanged).
    """
    if raising is not None:
        _state['raising'] = raising
    for s in STOP_SIGNALS:
        signal.signal(s, _on_signal)
    _state['installed'] = True
    signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS)


def set_raising(raising: bool) -> None:
    """Whether the first stop signal raises ``KeyboardInterrupt`` from now on."""
    _state['raising'] = raising


def handler() -> Callable:
    """Return the noting handler, to re-install it after another one."""
    return _on_signal


def received() -> int | None:
    """Return the number of the first stop signal received, or None."""
    return _state['signum']


def note(signum: int) -> None:
    """Note ``signum`` as received, as the handler does (for handlers that replace it)."""
    if _state['signum'] is None:
        _state['signum'] = signum


def on_stop(callback: Callable[[int], None]) -> None:
    """Call ``callback(signum)`` from the handler on every stop signal."""
    _callbacks.append(callback)


def reset() -> None:
    """Forget a received signal and the callbacks (tests; a process that starts over)."""
    _state['signum'] = None
    _callbacks.clear()


def signal_name(signum: int) -> str:
    return signal.Signals(signum).name


def block_in_child() -> None:
    """Block SIGINT and SIGTERM (a ``preexec_fn``): the child's entry point unblocks them."""
    signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)


def entry_point(module: str, prog: str, kind: str = NODE,
                function: str = 'main') -> Callable[[], int]:
    """Return the console-script function of ``module.function``, signals taken first.

    A stop signal during the imports ends it at once: a node exits 0, a command-line tool
    128 + signal, each with one line on stderr and no traceback. A node's ``main`` then
    runs with the signals only noted (``node_main`` checks them between its phases).
    """
    def main() -> int:
        _state['exit_now'] = (prog, (lambda s: 0) if kind == NODE else (lambda s: 128 + s))
        try:
            install(raising=kind == CLI)   # a signal held blocked until now arrives here
            target = getattr(importlib.import_module(module), function)
            _state['exit_now'] = None
            return target()
        except KeyboardInterrupt:
            signum = received() or signal.SIGINT
            print(f'{prog}: interrupted ({signal_name(signum)})', file=sys.stderr,
                  flush=True)
            return 0 if kind == NODE else 128 + signum
    main.__name__ = main.__qualname__ = prog
    return main
