"""``bench_approach``: Algorithm 2's approach against the tangent approach, on the grid.

    bench_approach [--seeds 1 2 3] [--jobs 2]

Runs the smooth-approach grid of ``analysis/approach_grid.py`` (paper_n1's start, the target
(3.4, 2.0, 0.6) m on the circle, N = 0..5, both handednesses, each run cut at 80 s) with
``guidance.approach`` ``tangent`` (the package default) and ``paper`` (Algorithm 2's
fallback of eqs. 8-9), and writes one row per approach to ``doc/results/approach.md``.
"""
from __future__ import annotations

import sys

from robcutt_bringup.analysis import approach_grid
from robcutt_bringup.bench import results_page, runner
from robcutt_bringup.run import cli_options as cli
from robcutt_bringup.scenario import load_scenario

APPROACHES = ('tangent', 'paper')


def plan(seeds) -> tuple:
    """Return (row keys (approach, turns, hand), cases for :func:`runner.run_many`)."""
    keys, cases = [], []
    for approach in APPROACHES:
        for turns, hand in approach_grid.cells():
            overrides = (*approach_grid.cell_overrides(turns, hand),
                         f'guidance.approach={approach}')
            for seed in seeds:
                keys.append((approach, turns, hand))
                cases.append((approach_grid.SCENARIO, seed, overrides,
                              approach_grid.TIME_LIMIT))
    return keys, cases


def as_metrics(run: dict, within: float) -> dict:
    """Return a :func:`runner.run_case` result in the shape ``approach_grid`` rules read."""
    return {**run, 'approach': {'within_m': within, 'first_within_s': run['first_within_s'],
                                'max_error_after_first_within_m':
                                    run['max_error_after_first_within_m']}}


def rows(keys: list, results: list) -> str:
    """Return the Markdown table: per approach, the worst figures over the grid's cells."""
    head = ('| approach | largest error after first within 0.1 m [m] | landing time [s] | '
            'largest spread of the landing time over the seeds [s] | max error after '
            'landing [m] | landed | cells passing |')
    lines = [head, '|---|---|---|---|---|---|---|']
    within = load_scenario(approach_grid.SCENARIO).metrics.approach_within   # [m]
    for approach in APPROACHES:
        mine = [as_metrics(r, within) for k, r in zip(keys, results) if k[0] == approach]
        cells: dict = {}
        for k, r in zip(keys, results):
            if k[0] == approach:
                cells.setdefault(k[1:], []).append(as_metrics(r, within))
        after = [m['max_error_after_first_within_m'] for m in mine]
        landing = [m['landing_time_s'] for m in mine if m['landed']]
        spread = max((max(t) - min(t) for t in
                      ([m['landing_time_s'] for m in ms] for ms in cells.values())
                      if None not in t), default=None)
        max_after = runner.max_of([m['max_error_after_landing_m'] for m in mine])
        passing = sum(not approach_grid.cell_failures(ms) for ms in cells.values())
        lines.append(
            f'| {approach} | {runner.fmt(runner.max_of(after), ".3f")} | '
            f'{runner.fmt(min(landing, default=None), ".1f")}-'
            f'{runner.fmt(max(landing, default=None), ".1f")} | {runner.fmt(spread, ".1f")} | '
            f'{runner.fmt(max_after, ".3f")} | {len(landing)} of {len(mine)} | '
            f'{passing} of {len(cells)} |')
    return '\n'.join(lines)


def main(argv=None) -> int:
    parser = cli.parser('bench_approach', __doc__, cli.BENCH_EXIT_CODES)
    parser.add_argument('--seeds', nargs='+', type=cli.seed, default=list(approach_grid.SEEDS))
    parser.add_argument('--jobs', type=cli.positive_int, default=runner.default_jobs())
    args = parser.parse_args(argv)
    keys, cases = plan(args.seeds)
    results = runner.run_many(cases, args.jobs)
    text = (f'Seeds {", ".join(map(str, args.seeds))}; N = 0..5, both handednesses; each run '
            f'cut at {approach_grid.TIME_LIMIT:g} s; a cell passes when every seed first comes '
            f'within 0.1 m before {approach_grid.FIRST_WITHIN_BY:g} s, stays under '
            f'{approach_grid.REENTRY_BOUND} m after it, lands, and the landing times spread '
            f'less than {approach_grid.LANDING_SPREAD:g} s.\n\n' + rows(keys, results))
    print(text)
    path = results_page.write_page('approach', 'Approach to the helix: Algorithm 2 and the '
                                   'tangent approach',
                                   results_page.command_text('bench_approach', argv), text)
    if path:
        print(f'wrote {path}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
