"""``bench_paper_experiments``: the paper's two experiments (Sec. VI) in-process, per seed.

    bench_paper_experiments [--seeds 1 2 3] [--jobs 2] [--json PATH]

Runs paper_n1 and paper_n2 with Table I (the package defaults) and with the optional tuned
set (``--tuning simulated_vehicle_gains``), prints one Markdown table (a row per scenario
and seed, each cell *Table I / tuned set*, the paper's figures below) and writes it to
``doc/results/paper_experiments.md``. Deterministic: the same code gives the same page
body, which ``tests/bringup/test_results_pages.py`` checks against the committed page.
"""
from __future__ import annotations

import argparse
import sys

from robcutt_bringup.analysis.calibrate import PAPER
from robcutt_bringup.bench import results_page, runner
from robcutt_bringup.run import cli_options as cli

NAME = 'paper_experiments'
TUNED = 'simulated_vehicle_gains'
SCENARIOS = ('paper_n1', 'paper_n2')
# (header, run_case key, format)
CELLS = (('landing time [s]', 'landing_time_s', '.1f'),
         ('max error after landing [m]', 'max_error_after_landing_m', '.3f'),
         ('RMS after landing [m]', 'rms_error_after_landing_m', '.3f'),
         ('max error after first within 0.1 m [m]', 'max_error_after_first_within_m', '.3f'),
         ('mean u after landing [m/s]', 'mean_u_after_landing_mps', '.3f'),
         ('final distance to target [m]', 'final_distance_m', '.3f'))


def plan(seeds) -> list:
    """Return the cases for :func:`runner.run_many`: (scenario, seed, overrides, limit, tuning)."""
    return [(scenario, seed, (), None, tuning) for scenario in SCENARIOS for seed in seeds
            for tuning in (None, TUNED)]


def table(cases, results) -> str:
    """Return the Markdown table of the runs (Table I / tuned set per cell) and the paper's row."""
    by_key = {(c[0], c[1], c[4]): r for c, r in zip(cases, results)}
    head = ['scenario', 'seed', *(c[0] for c in CELLS), 'reached']
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for scenario, seed in dict.fromkeys((c[0], c[1]) for c in cases):
        pair = (by_key[(scenario, seed, None)], by_key[(scenario, seed, TUNED)])
        cells = [' / '.join(runner.fmt(r[key], spec) for r in pair) for _, key, spec in CELLS]
        reached = ' / '.join('yes' if r['reached'] else 'no' for r in pair)
        lines.append(f'| {scenario} | {seed} | ' + ' | '.join(cells) + f' | {reached} |')
    for scenario, turns in (('paper_n1', 1), ('paper_n2', 2)):
        paper = PAPER[scenario]
        lines.append(f'| **paper** (Sec. VI) | N = {turns} | - | **{paper["max_error"]:.2f}** '
                     f'| - | - | u_d = {paper["u_d"]:.2f} | within gamma_g = 0.1 | yes |')
    return '\n'.join(lines)


def body(seeds, jobs: int) -> tuple:
    """Run the experiments; return (the page body, runs, wall time [s])."""
    cases = plan(seeds)
    results, _, wall = runner.run_grouped(list(range(len(cases))), cases, jobs)
    text = (f'Each cell: Table I (package defaults) / the tuned set (`--tuning {TUNED}`); '
            f'seeds {", ".join(map(str, seeds))}; in-process, default noise and '
            "disturbances; errors are the paper's 3-step path error on the ground truth; "
            '"landed": below 0.05 m for 5 s.\n\n' + table(cases, results))
    return text, results, wall


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser('bench_paper_experiments', __doc__, cli.BENCH_EXIT_CODES)
    parser.add_argument('--seeds', nargs='+', type=cli.seed, default=[1, 2, 3])
    parser.add_argument('--jobs', type=cli.positive_int, default=runner.default_jobs(),
                        help='worker processes (default: 2, or the cores if fewer)')
    parser.add_argument('--json', metavar='PATH', help='also write every run here')
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    if not cli.output_file_ok(args.json, '--json', 'bench_paper_experiments'):
        return cli.EXIT_USAGE
    text, results, wall = body(args.seeds, args.jobs)
    command = results_page.command_text('bench_paper_experiments', argv)
    print(text)
    print(f'\n{len(results)} runs in {wall:.0f} s wall on {args.jobs} processes; '
          + runner.command_header('bench_paper_experiments', argv))
    path = results_page.write_page(NAME, "The paper's two experiments, in-process", command,
                                   text)
    if path:
        print(f'wrote {path}')
    if args.json:
        runner.write_json(args.json, [], results, wall)
    return 0


if __name__ == '__main__':
    sys.exit(main())
