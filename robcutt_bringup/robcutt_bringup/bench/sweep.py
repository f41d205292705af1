"""``sweep``: one scenario over many seeds and parameter draws, in-process, in parallel.

    sweep --scenario paper_n1 --runs 200 --jobs 2 [--first-seed 1] [--draw-seed 0]
          [--draw NODE.PARAM=uniform(LO,HI) | normal(MU,SIGMA) | choice(A,B,...) ...]
          [--set NODE.PARAM=VALUE ...] [--time-limit S] [--json PATH]
          [--engine processes | dask] [--scheduler tcp://HOST:8786] [--no-progress]

Run i uses seed ``first_seed + i`` and draws from ``numpy.random.default_rng([draw_seed, i])``,
so a run can be repeated alone; the table gives per metric the runs with a value, median,
95th percentile and worst. ``--engine processes`` (default) uses local worker processes,
``--engine dask`` a ``dask.distributed`` cluster; the per-run function
``bench.runner.run_case`` is pure, so every engine gives the same results.

Details: doc/sweeps.md#the-sweep-command-sweep
"""
from __future__ import annotations

import argparse
import json
import os
import re
import sys
import time

import numpy as np
from robcutt_bringup.bench.runner import CaseError, default_jobs, ENGINES, run_many
from robcutt_bringup.run import cli_options as cli
from robcutt_bringup.scenario import parse_override, SEED_MAX
from robcutt_common.help_text import one_line
from robcutt_common.param_files import parse_yaml

# Metrics summarised (keys of run_case's dict); landed and reached are counted.
METRICS = ('landing_time_s', 'max_error_after_landing_m', 'rms_error_after_landing_m',
           'final_distance_m', 'surge_force_N_rms', 'yaw_moment_Nm_rms', 'heave_force_N_rms',
           'surge_force_N_tv_per_s', 'yaw_moment_Nm_tv_per_s', 'heave_force_N_tv_per_s',
           'first_within_s', 'max_error_after_first_within_m',
           'freq_left_hz_at_limit_after_landing', 'freq_right_hz_at_limit_after_landing',
           'deflection_rad_at_limit_after_landing', 'wall_time_s')
COUNTS = ('landed', 'reached')
RUNS_MAX = 100_000   # [-] runs of one sweep (each is checked before the first starts)
JOBS_MAX = 256       # [-] local worker processes at most (and never more than the runs)
# a Dask scheduler address: SCHEME://HOST:PORT (the schemes of dask.distributed's comms)
_SCHEDULER = re.compile(r'^(tcp|tls|ws|wss|ucx)://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+):'
                        r'(\d{1,5})$')
_DRAW = re.compile(r'^\s*([A-Za-z_][\w.]*)\s*=\s*(uniform|normal|choice)\s*\((.*)\)\s*$')


class Draw:
    """One ``NODE.PARAM=dist(args)`` draw specification."""

    def __init__(self, text: str):
        m = _DRAW.match(text)
        if not m:
            raise ValueError(f'draw {text!r}: expected NODE.PARAM=uniform(LO,HI), '
                             'normal(MU,SIGMA) or choice(A,B,...)')
        self.name, self.dist = m.group(1), m.group(2)
        self.args = [parse_yaml(a, f'draw {text!r}: an argument is') for a in m.group(3).split(',')
                     if a.strip()]
        parse_override(f'{self.name}=0')          # the node must exist
        numeric = all(isinstance(a, (int, float)) and not isinstance(a, bool)
                      for a in self.args)
        if self.dist in ('uniform', 'normal') and (len(self.args) != 2 or not numeric):
            raise ValueError(f'draw {text!r}: {self.dist} takes two numbers')
        if self.dist == 'uniform' and not self.args[0] <= self.args[1]:
            raise ValueError(f'draw {text!r}: uniform(LO, HI) needs LO <= HI')
        if self.dist == 'normal' and not self.args[1] >= 0:
            raise ValueError(f'draw {text!r}: normal(MU, SIGMA) needs SIGMA >= 0')
        if self.dist == 'choice' and not self.args:
            raise ValueError(f'draw {text!r}: choice needs at least one value')

    def sample(self, rng: np.random.Generator):
        if self.dist == 'uniform':
            return float(rng.uniform(*self.args))
        if self.dist == 'normal':
            return float(rng.normal(*self.args))
        return self.args[int(rng.integers(len(self.args)))]

    def override(self, value) -> str:
        return f'{self.name}={value!r}' if isinstance(value, float) else \
            f'{self.name}={json.dumps(value)}'


def plan(scenario: str, runs: int, draws: list, fixed: list | tuple = (),
         first_seed: int = 1, draw_seed: int = 0, time_limit: float | None = None) -> list:
    """Return the argument tuples of ``run_case`` for the whole sweep (deterministic)."""
    cases = []
    for i in range(runs):
        rng = np.random.default_rng([draw_seed, i])
        drawn = [d.override(d.sample(rng)) for d in draws]
        cases.append((scenario, first_seed + i, tuple(list(fixed) + drawn), time_limit))
    return cases


def check_cases(scenario: str, cases: list, fixed, time_limit) -> None:
    """Check every run's parameters before the first starts; ValueError naming the run.

    The scenario is loaded once; each distinct set of drawn values is applied on top of it
    (as ``--set``) and checked as ``simulate`` checks its one run.
    """
    from robcutt_bringup.closed_loop import check_parameters
    from robcutt_bringup.scenario import load_scenario, with_overrides
    base = load_scenario(scenario, list(fixed), time_limit=time_limit)
    check_parameters(base)
    checked = set()
    for i, case in enumerate(cases):
        drawn = tuple(case[2][len(fixed):])
        if not drawn or drawn in checked:
            continue
        checked.add(drawn)
        try:
            check_parameters(with_overrides(base, drawn))
        except ValueError as exc:
            raise ValueError(f'run {i} (seed {case[1]}, {list(drawn)}): {exc}') from None


def check_limits(args) -> int:
    """Check the sweep's size, seeds and engine; return the worker count to use.

    ``--jobs`` is capped at the run count and at ``JOBS_MAX``; the report says so.
    """
    if not 1 <= args.runs <= RUNS_MAX:
        raise ValueError(f'--runs {args.runs}: must be in [1, {RUNS_MAX}]')
    last = args.first_seed + args.runs - 1
    if last > SEED_MAX:
        raise ValueError(f'--first-seed {args.first_seed} with --runs {args.runs}: the last '
                         f'run would have seed {last} > {SEED_MAX} (seeds are 32-bit)')
    if args.scheduler is not None and args.engine != 'dask':
        raise ValueError('--scheduler needs --engine dask')
    if args.scheduler is not None:
        m = _SCHEDULER.match(args.scheduler)
        if not m or not 1 <= int(m.group(3)) <= 65535:
            raise ValueError(f'--scheduler {args.scheduler[:80]!r}: expected SCHEME://HOST:'
                             'PORT with SCHEME tcp, tls, ws, wss or ucx (e.g. '
                             'tcp://10.0.0.5:8786)')
    return min(args.jobs, args.runs, JOBS_MAX)


def statistics(results: list) -> dict:
    """Per metric: n (runs with a value), median, p95, worst (max); counts of COUNTS."""
    out = {}
    for key in COUNTS:
        out[key] = {'n': len(results), 'true': sum(bool(r[key]) for r in results)}
    for key in METRICS:
        values = np.array([r[key] for r in results if r.get(key) is not None], dtype=float)
        if values.size == 0:
            out[key] = {'n': 0, 'median': None, 'p95': None, 'worst': None}
        else:
            out[key] = {'n': int(values.size), 'median': float(np.median(values)),
                        'p95': float(np.percentile(values, 95)),
                        'worst': float(values.max())}
    return out


def format_table(stats: dict) -> str:
    lines = ['| metric | n | median | p95 | worst |', '|---|---|---|---|---|']
    for key in COUNTS:
        s = stats[key]
        lines.append(f"| {key} | {s['n']} | | | {s['true']} of {s['n']} |")
    for key in METRICS:
        s = stats[key]
        cells = ['n/a' if s[k] is None else f'{s[k]:.4f}' for k in ('median', 'p95', 'worst')]
        lines.append(f"| {key} | {s['n']} | " + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser('sweep', __doc__.splitlines()[0], cli.BENCH_EXIT_CODES)
    parser.add_argument('--scenario', default='paper_n1')
    parser.add_argument('--runs', type=cli.positive_int, default=200)
    parser.add_argument('--jobs', type=cli.positive_int, default=default_jobs(),
                        help='worker processes (default: 2, or the cores if fewer)')
    parser.add_argument('--first-seed', type=cli.seed, default=1)
    parser.add_argument('--draw-seed', type=cli.seed, default=0)
    parser.add_argument('--draw', dest='draws', action='append', default=[],
                        metavar='NODE.PARAM=DIST(ARGS)', help='parameter draw (repeatable)')
    parser.add_argument('--set', dest='overrides', action='append', default=[],
                        metavar='NODE.PARAM=VALUE', help='fixed override (repeatable)')
    parser.add_argument('--time-limit', type=cli.time_limit, default=None, metavar='S')
    parser.add_argument('--json', metavar='PATH', help='write every run and the statistics')
    parser.add_argument('--engine', choices=ENGINES, default='processes',
                        help='local worker processes (default) or dask.distributed')
    parser.add_argument('--scheduler', metavar='tcp://HOST:8786',
                        help='with --engine dask: the scheduler of a running Dask cluster '
                             '(default: a LocalCluster of --jobs workers)')
    parser.add_argument('--no-progress', dest='progress', action='store_false',
                        help='no line on stderr per completed run')
    return parser


def _progress_printer(total_wall0: float):
    def report(done: int, total: int, index: int, result: dict) -> None:
        elapsed = time.perf_counter() - total_wall0
        left = elapsed / done * (total - done)
        print(f'sweep: {done}/{total} done (run {index}, seed {result["seed"]}, '
              f'{result["wall_time_s"]:.1f} s), {elapsed:.0f} s elapsed, ~{left:.0f} s left',
              file=sys.stderr, flush=True)
    return report


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        asked, args.jobs = args.jobs, check_limits(args)
        if args.json:
            cli.check_output_file(args.json, '--json')
        draws = [Draw(d) for d in args.draws]
        cases = plan(args.scenario, args.runs, draws, args.overrides, args.first_seed,
                     args.draw_seed, args.time_limit)
        # fail fast on a bad parameter, before starting the pool: every run's draws
        check_cases(args.scenario, cases, args.overrides, args.time_limit)
    except ValueError as exc:
        print(f'sweep: {one_line(str(exc))}', file=sys.stderr)
        return 2
    from robcutt_bringup.bench.resources import machine_line
    print(machine_line(), flush=True)
    wall0 = time.perf_counter()
    try:
        results = run_many(cases, args.jobs, args.engine, args.scheduler,
                           _progress_printer(wall0) if args.progress else None)
    except ConnectionError as exc:
        print(f'sweep: --scheduler {args.scheduler}: {exc}', file=sys.stderr)
        return 2
    except CaseError as exc:
        print(f'sweep: {exc}', file=sys.stderr)
        return 2 if isinstance(exc.original, ValueError) else 1
    wall = time.perf_counter() - wall0
    stats = statistics(results)
    print(f'sweep {args.scenario}: {args.runs} runs, seeds {args.first_seed}-'
          f'{args.first_seed + args.runs - 1}, draws {args.draws or "none"}, '
          f'fixed {args.overrides or "none"}')
    print(format_table(stats))
    capped = f' (--jobs {asked} capped)' if asked != args.jobs else ''
    where = (f'{args.jobs} processes{capped}' if args.engine == 'processes' else
             f'the Dask cluster at {args.scheduler}' if args.scheduler else
             f'a Dask LocalCluster of {args.jobs} workers{capped}')
    print(f'\n{args.runs} runs in {wall:.0f} s wall on {where} '
          f'({wall / args.runs:.2f} s per run); load average at the end '
          f'{os.getloadavg()[0]:.2f}')
    if args.json:
        with open(args.json, 'w') as f:
            json.dump({'scenario': args.scenario, 'engine': args.engine, 'draws': args.draws,
                       'overrides': args.overrides, 'first_seed': args.first_seed,
                       'draw_seed': args.draw_seed, 'stats': stats, 'runs': results,
                       'wall_time_s': wall}, f, indent=1)
    return 0


if __name__ == '__main__':
    sys.exit(main())
