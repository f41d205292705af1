"""The ``main()`` of every robcutt node: init, spin, clean shutdown, clear exit codes.

Ctrl-C, SIGTERM or an external shutdown: exit 0 after destroying the node. An invalid
parameter, argument, remap, domain id or ``--params-file``: one line, exit 2. A stop that
outlasts ``STOP_DEADLINE``: every thread's stack on stderr, exit 1; ``kill -USR1 <pid>``
writes the stacks and the node goes on. ``--help`` prints the node's description, its
parameters and the exit codes. ``ROBCUTT_EXECUTOR`` picks the executor (``events``, the
default, or ``single``); ``ROBCUTT_PROFILE=DIR`` runs the process under cProfile.

Details: doc/failure-behaviour.md#a-nodes-main-node_main,
doc/performance.md#executor-and-profiling-node_main
"""
from __future__ import annotations

import argparse
import contextlib
import cProfile
import faulthandler
import os
import signal
import sys
import time
from typing import Callable, Iterator, Mapping

import rclpy
from rclpy.exceptions import NameValidationException, ParameterException
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import install_signal_handlers, SignalHandlerOptions

from robcutt_common import stop_signals
from robcutt_common.help_text import exit_codes_block, one_line, OneLineParser, plain

EXECUTOR_ENV = 'ROBCUTT_EXECUTOR'
EXECUTORS = ('events', 'single')
DEFAULT_EXECUTOR = 'events'
SPIN_SLICE = 0.02  # [s] longest wait inside one spin_once: the latency of a signal
PROFILE_ENV = 'ROBCUTT_PROFILE'   # a folder: cProfile this process into <folder>/<name>.prof
STOP_DEADLINE = 3.0  # [s] from the start of a node's stop to its exit, else stacks + exit 1
ACK_TIMEOUT = 0.5    # [s] at most, at a stop, for every reader to acknowledge what was sent


EXIT_OK = 0         # stopped by Ctrl-C, SIGTERM or a shutdown
EXIT_FAILED = 1     # unexpected error, or a stop that outlived STOP_DEADLINE
EXIT_USAGE = 2      # bad argument or invalid parameter (the reason on one line)
NODE_EXIT_CODES = {
    EXIT_OK: 'stopped by Ctrl-C, SIGTERM or a shutdown (or --help)',
    EXIT_FAILED: f'unexpected error, or a stop that took over {STOP_DEADLINE:g} s (the '
                 'stacks are in the log)',
    EXIT_USAGE: 'bad argument, malformed --ros-args or invalid parameter',
}
# What a node's construction or start-up raises for a bad input: exit 2 with the reason.
USAGE_ERRORS = (ValueError, ParameterException, NameValidationException)


def _default_parameters(package: str, name: str) -> str:
    """``  name = value`` lines of ``share/<package>/config/<name>.yaml``, or ''."""
    from robcutt_common.param_files import config_path, package_parameters
    from robcutt_common.spec import flatten
    try:
        path = config_path(package, name)
        params = flatten(package_parameters(package, name))
    except (LookupError, ValueError):   # no such package or file: no list (help only)
        return ''
    lines = [f'  {k} = {v!r}' if isinstance(v, str) else f'  {k} = {v}'
             for k, v in params.items()]
    from robcutt_common.control_rate import CONTROL_PERIOD, STALE_PERIODS, STALE_TIMEOUT
    return (f'parameters (ROS 2; values of {path}, which bringup and simulate use;\n'
            f'set with --ros-args -p NAME:=VALUE or --params-file FILE):\n'
            + '\n'.join(lines)
            + '\nnot in the file, the defaults of robcutt_common.control_rate (a scenario '
            'sets its own period):\n'
            f'  period = {CONTROL_PERIOD}  (where the node has one) [s]\n'
            f'  stale timeout = {STALE_TIMEOUT}  ({STALE_PERIODS} periods) [s]')


def command_line(name: str, doc: str | None, args=None, *, package: str | None = None,
                 exit_codes: Mapping[int, str] | None = None,
                 parameters: str | None = None) -> int | None:
    """Answer ``--help`` and reject bad arguments before ``rclpy.init``.

    Returns an exit code to exit with (0 after ``--help``, 2 for a bad argument), or
    ``None`` to go on and start the node. ``args`` is the full argv (``sys.argv`` if
    None), as for ``rclpy.init``.
    """
    argv = list(sys.argv if args is None else args)
    codes = dict(NODE_EXIT_CODES)
    codes.update(exit_codes or {})
    if parameters is None and package is not None:
        parameters = _default_parameters(package, name)
    epilog = ((parameters + '\n\n') if parameters else '') + exit_codes_block(codes)
    description = plain(doc or '').strip()
    parser = OneLineParser(
        prog=name, usage=f'{name} [-h] [--ros-args ROS_ARGS ... [--]]',
        description=description, epilog=epilog,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    try:
        check_ros_inputs(argv)
    except ValueError as exc:
        print(f'{name}: error: {one_line(str(exc))}', file=sys.stderr)
        return EXIT_USAGE
    try:
        from rclpy.utilities import remove_ros_args
        user = remove_ros_args(argv)[1:]
    except Exception as exc:        # RCLInvalidROSArgsError: malformed --ros-args section
        reason = str(exc).split(', at ')[0]
        print(f'{name}: error: --ros-args: {one_line(reason)} (usage: {name} '
              '[-h] [--ros-args ROS_ARGS ... [--]])', file=sys.stderr)
        return EXIT_USAGE
    try:
        parser.parse_args(user)
    except SystemExit as exc:       # --help (0) or a bad flag (2, usage printed)
        return EXIT_OK if exc.code in (0, None) else EXIT_USAGE
    return None


def check_ros_inputs(argv, environ=None) -> None:
    """Check what rcl would refuse late or unclearly; ValueError naming the input.

    ``ROS_DOMAIN_ID`` (0-232: above, Fast DDS cannot compute its ports and the process
    dies with exit 1 and no word), the ``__ns`` / ``__node`` remaps (ROS's own rules,
    :mod:`robcutt_ros.ros_names`) and each ``--params-file`` (our YAML reader's limits:
    size, depth, anchors, duplicate keys; :mod:`robcutt_common.param_files`).
    """
    from robcutt_common.isolation import check_domain_id
    from robcutt_common.param_files import load_yaml
    from robcutt_ros.ros_names import check_remaps
    environ = os.environ if environ is None else environ
    if environ.get('ROS_DOMAIN_ID', '').strip():
        check_domain_id(environ['ROS_DOMAIN_ID'])
    check_remaps(argv)
    args = list(argv)
    for i, arg in enumerate(args[:-1]):
        if arg == '--params-file':
            load_yaml(args[i + 1], '--params-file')


def make_executor(kind: str | None = None, context=None) -> Executor:
    """Make the executor named by ``kind`` (default: ``$ROBCUTT_EXECUTOR``, else single)."""
    kind = kind or os.environ.get(EXECUTOR_ENV) or DEFAULT_EXECUTOR
    if kind not in EXECUTORS:
        raise ValueError(f'{EXECUTOR_ENV}={kind!r}: expected one of {EXECUTORS}')
    if kind == 'events':
        from rclpy.experimental import EventsExecutor
        return EventsExecutor(context=context)
    return SingleThreadedExecutor(context=context)


def profile_folder(folder: str | None = None) -> str | None:
    """Return the profile folder (``folder``, else ``$ROBCUTT_PROFILE``), created; or None.

    Raises ValueError naming it if it cannot be created or written.
    """
    folder = folder if folder is not None else os.environ.get(PROFILE_ENV)
    if not folder:
        return None
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as exc:
        raise ValueError(f'{PROFILE_ENV}={folder}: cannot create the folder: '
                         f'{exc.strerror}') from None
    from robcutt_common.output_paths import probe_folder
    probe_folder(folder, f'{PROFILE_ENV}=', folder)
    return folder


def profile_path(folder: str, name: str) -> str:
    """``<folder>/<name>.prof``, or ``<folder>/<name>.<pid>.prof`` if that one exists."""
    path = os.path.join(folder, f'{name}.prof')
    if os.path.exists(path):
        path = os.path.join(folder, f'{name}.{os.getpid()}.prof')
    return path


@contextlib.contextmanager
def profiled(name: str, folder: str | None = None) -> Iterator[cProfile.Profile | None]:
    """Run the block under cProfile if profiling is on; write the profile when it ends.

    ``folder``: where (default ``$ROBCUTT_PROFILE``; neither: no profiler, yields None).
    The profile is written when the block is left, by a return or any exception (Ctrl-C
    included), so the caller's shutdown path runs after it and a stop that ends in a
    SIGKILL still leaves the file.
    """
    folder = profile_folder(folder)
    if folder is None:
        yield None
        return
    profiler = cProfile.Profile()
    profiler.enable()
    try:
        yield profiler
    finally:
        profiler.disable()
        path = profile_path(folder, name)
        try:
            profiler.dump_stats(path + '.tmp')
            os.replace(path + '.tmp', path)
        except OSError as exc:
            print(f'{name}: cannot write the profile {path}: {exc.strerror}',
                  file=sys.stderr)


_stop_armed = False


def arm_stop_deadline(seconds: float | None = STOP_DEADLINE) -> None:
    """Start the stop's deadline (once; later calls keep the first one).

    If the process has not ended ``seconds`` after the first call, faulthandler writes
    every thread's stack to stderr and exits 1; it covers the interpreter's exit too (up to
    faulthandler's own teardown). ``None``: no deadline. For a process's ``main`` only: the
    deadline is never cancelled.
    """
    global _stop_armed
    if seconds is None or _stop_armed:
        return
    _stop_armed = True
    faulthandler.dump_traceback_later(seconds, exit=True)


def dump_stacks_on_sigusr1() -> None:
    """``kill -USR1 <pid>``: every thread's stack to stderr; the process goes on."""
    faulthandler.register(signal.SIGUSR1, all_threads=True)


def wait_for_acks(publishers, timeout: float = ACK_TIMEOUT) -> bool:
    """Wait until every reader acknowledged every sample of these reliable publishers.

    At most ``timeout`` s in all; True if they all did. A reliable sample that a slow
    reader has not received yet (its transport buffer was full) is repaired later by
    its writer, so a process that exits right after publishing can take it along:
    call this before destroying the node (a best-effort publisher returns at once).
    """
    from rclpy.duration import Duration
    deadline = time.monotonic() + timeout
    done = True
    for pub in publishers:
        left = max(0.0, deadline - time.monotonic())
        try:
            done = pub.wait_for_all_acked(Duration(seconds=left)) and done
        except Exception:        # the context or the publisher is already gone
            return False
    return done


def spin_until_shutdown(executor: Executor, context=None) -> None:
    """``executor.spin()`` that returns when the context shuts down (signal included)."""
    if isinstance(executor, SingleThreadedExecutor):
        executor.spin()
        return
    while rclpy.ok(context=context):
        executor.spin_once(timeout_sec=SPIN_SLICE)


def run_node(name: str, factory: Callable[[], object], args=None,
             spin: Callable[[object, Executor], None] | None = None, *,
             exit_codes: Mapping[int, str] | None = None) -> int:
    """Run node ``name`` built by ``factory``; returns the process exit code.

    ``--help`` and bad arguments are answered first (:func:`command_line`), from the
    docstring of the factory's module and the package's ``config/<name>.yaml``.
    """
    stop_signals.install()        # the entry point did it first; a direct call does it here
    module = sys.modules.get(getattr(factory, '__module__', ''), None)
    code = command_line(name, getattr(module, '__doc__', None), args,
                        package=(getattr(factory, '__module__', '') or '').split('.')[0],
                        exit_codes=exit_codes)
    if code is not None:
        return code
    if stopped_before_start(name):
        return EXIT_OK
    dump_stacks_on_sigusr1()
    # SIGINT/SIGTERM stay noted (stop_signals) through the start-up; rclpy's handlers
    # (a shutdown that wakes the executor) come with the spin (start_and_spin).
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except Exception as exc:      # e.g. a --params-file that does not exist or parse
        print(f'{name}: cannot start: {one_line(str(exc).splitlines()[0])}',
              file=sys.stderr)
        return EXIT_USAGE
    if stopped_before_start(name):
        rclpy.try_shutdown()
        return EXIT_OK

    def start_and_spin(node, executor) -> None:
        if stopped_before_start(name):     # during the node's construction
            return
        if hasattr(node, 'autostart'):     # a managed node: configure + activate unless
            node.autostart()               # autostart:=false (then ros2 lifecycle set)
        if spin is None:
            if begin_spin(name):
                spin_until_shutdown(executor)
        elif not stopped_before_start(name):
            spin(node, executor)           # its own signal handling (the vehicle's)
    return run_session(name, factory, start_and_spin)


def stopped_before_start(name: str) -> bool:
    """Return True (and say so) if SIGINT/SIGTERM came before the node began to spin."""
    signum = stop_signals.received()
    if signum is None:
        return False
    print(f'{name}: {stop_signals.signal_name(signum)} before the spin: stopping',
          file=sys.stderr, flush=True)
    return True


def begin_spin(name: str) -> bool:
    """Install rclpy's SIGINT/SIGTERM handlers for the spin; False if a stop came first.

    rclpy's handler calls the one it replaces (the noting one), so the check after the
    install also sees a signal that came during it.
    """
    if stopped_before_start(name):
        return False
    install_signal_handlers(SignalHandlerOptions.ALL)
    return not stopped_before_start(name)


def run_session(name: str, factory: Callable[[], object],
                spin: Callable[[object, Executor], None],
                executor_factory: Callable[[], Executor] = make_executor,
                usage_errors: tuple = USAGE_ERRORS,
                stop_deadline: float | None = STOP_DEADLINE) -> int:
    """Build the node and its executor, spin, destroy the node; return the exit code.

    Called after ``rclpy.init``: ``spin(node, executor)`` runs, then the node is destroyed
    and rclpy shut down, whatever happened.

    Ctrl-C, SIGTERM or an external shutdown: 0. One of ``usage_errors`` (an invalid
    parameter, a bad ``$ROBCUTT_EXECUTOR`` or ``$ROBCUTT_PROFILE``): logged as fatal with
    its reason, 2. With ``$ROBCUTT_PROFILE`` the build and the spin run under cProfile
    (:func:`profiled`). From the end of the spin to the process's exit, ``stop_deadline``
    holds (:func:`arm_stop_deadline`): call this from a process's ``main`` only.
    """
    node = None
    code = EXIT_OK
    try:
        with profiled(name):        # written before the node is destroyed
            node = factory()
            executor = executor_factory()
            executor.add_node(node)
            spin(node, executor)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except usage_errors as exc:
        rclpy.logging.get_logger(name).fatal(f'cannot start: {one_line(str(exc))}')
        code = EXIT_USAGE
    except RuntimeError:
        if rclpy.ok():
            raise
    finally:
        arm_stop_deadline(stop_deadline)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return code
