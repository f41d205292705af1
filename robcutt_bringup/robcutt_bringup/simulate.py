"""simulate: run a scenario in-process (no ROS graph) and print its summary.

    ros2 run robcutt_bringup simulate --scenario paper_n1 [--seed N] [--tuning NAME] [--json]
        [--trajectory PATH] [--set NODE.PARAM=VALUE ...] [--time-limit S]

The same pure modules as the node graph (bringup), stepped in one process:
deterministic for a seed. Paper symbols are parameters: gamma is
guidance.lookahead, gamma_g guidance.goal_tolerance, u_d guidance.surge_speed,
R_h path_generator.radius, N path_generator.turns (the table of doc/parameters.md).
"""
from __future__ import annotations

import argparse
import json
import signal
import sys

from robcutt_bringup import closed_loop
from robcutt_bringup.run import cli_options as cli
from robcutt_bringup.run.run_log import format_summary
from robcutt_bringup.run.run_options import add_run_arguments, exit_code, prepare
from robcutt_bringup.run.trajectory import trajectory_columns, write_csv
from robcutt_common import stop_signals
from robcutt_common.help_text import one_line

EXIT_CODES = (cli.EXIT_OK, cli.EXIT_FAILED, cli.EXIT_USAGE, cli.EXIT_NOT_REACHED,
              cli.EXIT_SIGINT, cli.EXIT_SIGTERM)


def build_parser(prog: str = 'simulate') -> argparse.ArgumentParser:
    parser = cli.parser(prog, __doc__, EXIT_CODES)
    add_run_arguments(parser)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        scenario = prepare(args)
    except ValueError as exc:
        print(f'simulate: {one_line(str(exc))}', file=sys.stderr)
        return cli.EXIT_USAGE
    seed = scenario.seed if args.seed is None else args.seed
    try:     # a SIGINT right after the first line is an interrupted run too
        print(f'simulate: {scenario.name}, seed {seed}, time limit {scenario.time_limit:g} s',
              file=sys.stderr, flush=True)
        result = closed_loop.run(scenario, args.seed)
    except ValueError as exc:     # a value the start-up checks cannot see (one line)
        print(f'simulate: {one_line(str(exc))}', file=sys.stderr)
        return cli.EXIT_USAGE
    except ArithmeticError as exc:   # the model overflowed: no traceback, but not a success
        print(f'simulate: the run failed numerically ({type(exc).__name__}: '
              f'{one_line(str(exc), 200)}); the parameters are outside what the model '
              'handles', file=sys.stderr)
        return cli.EXIT_FAILED
    except KeyboardInterrupt:     # SIGINT or SIGTERM (robcutt_common.stop_signals)
        signum = stop_signals.received() or signal.SIGINT
        print(f'simulate: interrupted ({stop_signals.signal_name(signum)}) before the run '
              'ended; no summary, no files', file=sys.stderr)
        return 128 + signum
    summary = result.summary()
    print(json.dumps(summary, indent=2) if args.json else format_summary(summary))
    if args.trajectory:
        try:       # checked before the run; this fails only if the folder went away
            write_csv(args.trajectory, trajectory_columns(result.log))
        except OSError as exc:
            print(f'simulate: --trajectory {args.trajectory}: {exc.strerror or exc}',
                  file=sys.stderr)
            return cli.EXIT_USAGE
    return exit_code(summary)


if __name__ == '__main__':
    sys.exit(main())
