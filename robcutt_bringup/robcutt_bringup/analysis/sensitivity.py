"""``sensitivity``: how Table I's figures on the twin move with each estimated plant value.

Runs Table I (the package defaults) on both experiments, seeds 1-3, with one group of
values changed at a time (``variants``): the tracking noise (the calibrated set of
vehicle.yaml, the conservative set of ``config/tracking_conservative.yaml``, the calibrated
standard deviations x0.5), the fin thrust lag, the fin frequency rate limit (the
allocation's limiter follows it), the masses, the damping, and both, each x0.7 and x1.4.
For each value it tabulates the max error after landing and the landing time per seed and
whether every run lands, reaches the target and keeps the paper's max error (0.10 m for
N = 1, 0.16 m for N = 2), and per group says where the answer depends on the value. Runs
are cached (``bench.case_cache``); the page is ``doc/results/sensitivity.md``.
"""
from __future__ import annotations

import argparse
import sys
import time

from robcutt_bringup.bench import case_cache, results_page
from robcutt_bringup.bench.runner import command_header
from robcutt_bringup.run import cli_options as cli

EXPERIMENTS = {'paper_n1': 0.10, 'paper_n2': 0.16}   # [m] the paper's max error (Sec. VI)
SEEDS = (1, 2, 3)
LAGS = (0.02, 0.05, 0.1, 0.2, 0.3, 0.5)              # [s] thrust lag
RATES = (2.5, 5.0, 10.0, 20.0)                       # [Hz/s] frequency rate limit
FACTORS = (0.7, 1.4)                                 # on masses and damping
MASSES = ('m11', 'm22', 'm24', 'm33', 'm44')
DAMPING = ('d11', 'd22', 'd24', 'd42', 'd33', 'd44')
CONSERVATIVE = 'tracking_conservative'
SIGMAS = ('sigma_xy', 'sigma_z', 'sigma_psi')


def _noise_label(tracking: dict) -> str:
    import math
    return (f"sigma_xy {tracking['sigma_xy'] * 1e3:g} mm, sigma_z {tracking['sigma_z'] * 1e3:g}"
            f" mm, sigma_psi {math.degrees(tracking['sigma_psi']):.3g} deg, latency "
            f"{tracking['latency'] * 1e3:g} ms, velocity filter "
            f"{tracking['velocity_filter_time_constant']:g} s")


def variants() -> list:
    """Return (group, label, overrides, tuning) for every case; the defaults' overrides empty.

    A value equal to the installed default is run without an override (so it is one run,
    shared with the calibrated row) and labelled ``(default)``.
    """
    from robcutt_bringup.scenario import load_scenario, load_tuning
    vehicle = load_scenario('paper_n1').parameters['vehicle']
    trk, fins, plant = vehicle['tracking'], vehicle['fins'], vehicle['plant']
    cons = {**trk, **load_tuning(CONSERVATIVE)['vehicle']['tracking']}
    half = {**trk, **{k: trk[k] * 0.5 for k in SIGMAS}}
    out = [('tracking noise', f'calibrated: {_noise_label(trk)}', [], None),
           ('tracking noise', f'conservative: {_noise_label(cons)}', [], CONSERVATIVE),
           ('tracking noise', f'calibrated x0.5: {_noise_label(half)}',
            [f'vehicle.tracking.{k}={half[k]!r}' for k in SIGMAS], None)]

    def value(group, label, key, v):     # the allocation's limiter follows the fins'
        if v == fins[key]:
            return (group, f'{label} (default)', [], None)
        return (group, label, [f'vehicle.fins.{key}={v!r}'], None)
    out += [value('thrust lag', f'{v:g} s', 'thrust_lag', v) for v in LAGS]
    out += [value('frequency rate limit', f'{v:g} Hz/s', 'freq_rate_max', v) for v in RATES]
    for group, keys in (('masses', MASSES), ('damping', DAMPING),
                        ('masses and damping', MASSES + DAMPING)):
        out += [(group, f'x{f:g}', [f'vehicle.plant.{k}={plant[k] * f!r}' for k in keys], None)
                for f in FACTORS]
    return out


def cases(variant: tuple) -> list:
    """Return the ``run_case`` argument tuples of one variant: both experiments, SEEDS."""
    _, _, overrides, tuning = variant
    return [(name, seed, tuple(overrides), None, tuning) for name in EXPERIMENTS
            for seed in SEEDS]


def within(runs: list) -> bool:
    """Every run lands, reaches the target and keeps its experiment's paper bound."""
    return all(r['landed'] and r['reached'] and r['max_error_after_landing_m']
               <= EXPERIMENTS[r['scenario']] for r in runs)


def _seeds(runs: list, name: str, key: str, spec: str) -> str:
    values = [r[key] for r in runs if r['scenario'] == name]
    return ' / '.join('n/a' if v is None else format(v, spec) for v in values)


def group_table(rows: list) -> str:
    """Rows (label, runs) of one group as a Markdown table."""
    head = ['value']
    for name, bound in EXPERIMENTS.items():
        head += [f'{name}: max err after landing [m], seeds 1/2/3 (paper {bound:g})',
                 f'{name}: landing time [s], seeds 1/2/3']
    head.append("every run within the paper's bounds")
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for label, runs in rows:
        cells = [label]
        for name in EXPERIMENTS:
            cells += [_seeds(runs, name, 'max_error_after_landing_m', '.3f'),
                      _seeds(runs, name, 'landing_time_s', '.1f')]
        cells.append('yes' if within(runs) else '**no**')
        lines.append('| ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def verdict(group: str, rows: list) -> str:
    """One sentence: does the group's answer depend on the value, and where."""
    def worst(runs, name):
        values = [r['max_error_after_landing_m'] for r in runs if r['scenario'] == name]
        return None if None in values else max(values)
    spread = []
    for name in EXPERIMENTS:
        ws = [worst(runs, name) for _, runs in rows]
        known = [w for w in ws if w is not None]
        spread.append(f'{name} {min(known):.3f}-{max(known):.3f} m' if known else
                      f'{name} no landing')
    misses = [label for label, runs in rows if not within(runs)]
    text = f'**{group}**: worst max error after landing over the values: {", ".join(spread)}. '
    if not misses:
        return text + "Every value keeps every run within the paper's bounds."
    return text + ("The answer depends on this value: the paper's bounds are missed at "
                   + '; '.join(misses) + '.')


def page_body(table: list) -> str:
    groups: dict = {}
    for (group, label, _, _), runs in table:
        groups.setdefault(group, []).append((label, runs))
    parts = ['Table I (package defaults) on both experiments, seeds 1-3, one group of '
             'values changed at a time; every other value as in vehicle.yaml.', '']
    parts += [verdict(g, rows) for g, rows in groups.items()]
    for group, rows in groups.items():
        parts += ['', f'## {group}', '', group_table(rows)]
    return '\n'.join(parts)


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser('sensitivity', __doc__, cli.BENCH_EXIT_CODES)
    case_cache.add_options(parser, 'sensitivity')
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        cache = case_cache.open_cache(args, 'sensitivity')
    except ValueError as exc:
        print(f'sensitivity: {exc}', file=sys.stderr)
        return cli.EXIT_USAGE
    t0 = time.perf_counter()
    vs = variants()
    all_cases = [c for v in vs for c in cases(v)]
    results = case_cache.run_cached(all_cases, cache, args.jobs, args.engine, args.scheduler,
                                    case_cache.progress_printer('sensitivity'))
    per = len(EXPERIMENTS) * len(SEEDS)
    table = [(v, results[i * per:(i + 1) * per]) for i, v in enumerate(vs)]
    body = page_body(table)
    print(command_header('sensitivity', argv))
    print(body)
    print(f'{len(all_cases)} runs in {time.perf_counter() - t0:.0f} s wall on {args.jobs} '
          'workers (cached runs included)')
    if not args.no_page:
        path = results_page.write_page('sensitivity', "Sensitivity of Table I's figures",
                                       results_page.command_text('sensitivity', argv), body)
        print(f'page: {path}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
