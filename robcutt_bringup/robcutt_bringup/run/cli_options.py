"""Command-line conventions shared by ``simulate``, ``bringup``, ``report`` and ``sweep``.

* Exit codes: one table (:data:`EXIT_CODES`), printed at the end of every ``--help``.
* ``--help`` texts are plain text with the defaults (:class:`HelpFormatter`,
  :func:`plain`): no reStructuredText markup.
* Argument types that reject a bad value with argparse's usage and exit 2, naming the
  flag: :func:`time_limit`, :func:`non_negative_int`, :func:`domain_id`, :func:`seed`.
* Output paths are checked before a run starts (:func:`check_output_file`,
  :func:`check_new_folder`, by creating and removing a probe file): a run must not end
  in a ``FileNotFoundError``.

ROS-free.
"""
from __future__ import annotations

import argparse
import math
import signal
import sys

from robcutt_common import isolation, output_paths
from robcutt_common.help_text import exit_codes_block, OneLineParser, plain

# Exit codes of simulate / bringup / report / sweep (and, for 0 and 2, of every node).
EXIT_OK = 0                  # done; for a run: the target was reached
EXIT_FAILED = 1              # a node failed (bringup), or an unexpected error
EXIT_USAGE = 2               # bad flag, file, parameter or scenario (one line on stderr)
EXIT_NOT_REACHED = 3         # the run ended (time limit, work volume) without the target
EXIT_INCOMPLETE = 5          # bringup --strict: the monitor missed messages the summary needs
EXIT_SIGINT = 128 + signal.SIGINT     # 130: interrupted by Ctrl-C
EXIT_SIGTERM = 128 + signal.SIGTERM   # 143: interrupted by SIGTERM

EXIT_CODES = {
    EXIT_OK: 'target reached (report, benchmarks, sweep: done)',
    EXIT_FAILED: 'a node failed (a benchmark: no figures), or an unexpected error',
    EXIT_USAGE: 'bad flag, file, parameter or scenario (the reason on one line)',
    EXIT_NOT_REACHED: 'time limit (or work volume left) without reaching the target',
    EXIT_INCOMPLETE: 'with --strict: the run missed messages its summary needs (counted)',
    EXIT_SIGINT: 'interrupted by SIGINT (Ctrl-C)',
    EXIT_SIGTERM: 'interrupted by SIGTERM',
}


# Benchmarks and sweeps: they print figures; they do not judge a run.
BENCH_EXIT_CODES = (EXIT_OK, EXIT_FAILED, EXIT_USAGE)
REPORT_EXIT_CODES = (EXIT_OK, EXIT_USAGE)


def exit_codes_text(codes=None) -> str:
    """Return the ``exit codes:`` block of an epilog, for the codes ``codes`` (default: all)."""
    codes = sorted(EXIT_CODES) if codes is None else codes
    return exit_codes_block({c: EXIT_CODES[c] for c in codes})


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Keep the description's line breaks; append ``(default: X)`` to option helps.

    Only to each option with a default worth showing.
    """

    def _get_help_string(self, action):
        text = action.help or ''
        if '%(default)' in text or action.default in (None, False, argparse.SUPPRESS, []):
            return text
        if action.option_strings or action.nargs in (argparse.OPTIONAL,
                                                     argparse.ZERO_OR_MORE):
            text += ' (default: %(default)s)'
        return text


class ArgumentParser(OneLineParser):
    """An option without a help text still shows its default in ``--help``.

    An error is one line naming the flag (``OneLineParser``).
    """

    def add_argument(self, *args, **kwargs):
        action = super().add_argument(*args, **kwargs)
        if action.help is None and action.default not in (None, False, [],
                                                          argparse.SUPPRESS):
            action.help = '(default: %(default)s)'
        return action


def parser(prog: str, doc: str, exit_codes=None, epilog: str = '') -> argparse.ArgumentParser:
    """Return an ``ArgumentParser`` with the plain ``doc`` as description and the exit codes."""
    tail = (epilog.rstrip() + '\n\n' if epilog else '') + exit_codes_text(exit_codes)
    return ArgumentParser(prog=prog, description=plain(doc).strip(), epilog=tail,
                          formatter_class=HelpFormatter)


# --- argument types: argparse turns ArgumentTypeError into "argument --x: <reason>" ---

def time_limit(text: str) -> float:
    """``--time-limit``: finite seconds in (0, scenario.TIME_LIMIT_MAX]."""
    from robcutt_bringup.scenario import check_time_limit
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r} is not a number of seconds') from None
    try:
        return check_time_limit(value, 'time limit')
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def seed(text: str) -> int:
    """``--seed``: an integer in [0, 2^32 - 1]."""
    from robcutt_bringup.scenario import check_seed
    try:
        return check_seed(int(text), 'seed')
    except ValueError as exc:
        msg = str(exc) if text.strip().lstrip('-').isdigit() else f'{text!r} is not an integer'
        raise argparse.ArgumentTypeError(msg) from None


def integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r} is not an integer') from None


def finite_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r} is not a number') from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f'{text}: must be finite')
    return value


# The RTPS port formula and the domain-ID range: robcutt_common.isolation (shared with
# every node's start-up check of ROS_DOMAIN_ID).
PARTICIPANTS = isolation.PARTICIPANTS
PORT_MAX = isolation.PORT_MAX
max_domain_id = isolation.max_domain_id
ephemeral_overlap = isolation.ephemeral_overlap


def domain_id(text: str) -> int:
    """Parse ``--domain-id``: an integer from 0 to :func:`max_domain_id`."""
    try:
        return isolation.check_domain_id(text, 'domain id')
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix('domain id = ')) from None


# --- output paths: checked before the run (robcutt_common.output_paths) ---

check_output_file = output_paths.check_output_file
check_new_folder = output_paths.check_new_folder


def output_file_ok(path: str | None, flag: str, prog: str) -> bool:
    """Check an optional output file (:func:`check_output_file`; None passes).

    A bad path prints ``prog: reason`` on stderr and returns False (the caller exits with
    EXIT_USAGE).
    """
    try:
        if path is not None:
            check_output_file(path, flag)
    except ValueError as exc:
        print(f'{prog}: {exc}', file=sys.stderr)
        return False
    return True


def _bounded(parse, rule: str, low, name: str):
    """Make an argument type: ``parse(text)``, then ``value <rule> low`` or an error."""
    holds = (lambda v: v > low) if rule == '>' else (lambda v: v >= low)

    def check(text: str):
        value = parse(text)
        if not holds(value):
            raise argparse.ArgumentTypeError(f'{text}: must be {rule} {low}')
        return value
    check.__name__ = check.__qualname__ = name
    return check


non_negative_int = _bounded(integer, '>=', 0, 'non_negative_int')
positive_int = _bounded(integer, '>=', 1, 'positive_int')
positive_float = _bounded(finite_float, '>', 0, 'positive_float')
non_negative_float = _bounded(finite_float, '>=', 0, 'non_negative_float')
