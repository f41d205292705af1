"""``calibrate``: fit the free plant, fin and tracking parameters to the paper's experiments.

The paper reports behaviour, not plant numbers (Sec. VI, Figs. 9-17). The targets:

* initial path error about 1.2 m (experiment 1; for experiment 2 it follows from its start);
* the vehicle lands on the helix and reaches the target (gamma_g 0.1 m);
* maximum error after landing 0.10 m (N = 1) and 0.16 m (N = 2);
* after first coming within 0.1 m the error stays below 0.15 m (a smooth landing);
* mean surge speed after landing close to u_d (0.08 and 0.06 m/s);
* fin deflection within +-30 deg (the fin driver clips it; checked, not scored).

Printed beside the score, not scored: the share of the steps with the yaw moment at its
limit and the worst share of the time after landing with the deflection at a limit. The
paper's Sec. VI reports the deflection "fluctuated between -30 deg and 30 deg" under
Table I, so time at the deflection limit is not a departure from the experiments to fit.

The free parameters are those the paper's text does not fix and the open-model scaling
cannot pin down within a factor of a few (each range is in ``config/vehicle.yaml``): the
fin thrust lag, the fin frequency and deflection rate limits (the allocation's limiter
follows them), and the tracking system's noise level. The inertia, damping and fin
geometry stay at their scaled estimates. Each candidate runs Table I (the package
defaults, no tuning file) on paper_n1 and paper_n2 with the default noise and
disturbances on the given seeds, in parallel processes; the residuals are relative:

    r_err   = (max error after landing - paper) / paper        (per experiment, worst seed)
    r_speed = (mean u after landing - u_d) / u_d                (per experiment, mean)
    r_init  = (initial error - 1.2 m) / 1.2 m                   (experiment 1)

and the score is sum(r^2), plus 10 per run that does not land, reach the target or keep the
paper's maximum error after landing (the bounds are hard), plus 1 per run that exceeds
0.15 m after first coming within 0.1 m (the smoothness of the approach, which the guidance
decides more than the plant), plus 10 per failing cell of the approach grid
(``robcutt_bringup.analysis.approach_grid``: N = 0..5, both handednesses, seeds 1-3, the check
``tests/bringup/test_approach.py`` holds the defaults to; ``--no-approach`` skips it).
The best candidate and every candidate's residuals are printed; the chosen values are
written into ``config/vehicle.yaml`` by hand (one fact, one place) and recorded in
``doc/calibration.md``.
"""
from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor
import itertools
import json
import math
import os
import sys
import time

import numpy as np
from robcutt_bringup.run import cli_options as cli

PAPER = {'paper_n1': {'max_error': 0.10, 'u_d': 0.08},
         'paper_n2': {'max_error': 0.16, 'u_d': 0.06}}
INITIAL_ERROR = 1.2          # [m] Sec. VI, both experiments ("about 1.2 m")
REENTRY_BOUND = 0.15         # [m] no excursion beyond this after first within ...
REENTRY_START = 0.10         # [m] ... this
PENALTY = 10.0               # per run that misses a paper bound (lands, reaches, max error)
ROUGH_PENALTY = 1.0          # per run whose landing is not smooth (re-entry beyond 0.15 m)
APPROACH_PENALTY = 10.0      # per failing cell of the approach grid (a hard bound)

#: The free parameters and the candidate values of the grid (within vehicle.yaml's ranges).
GRID = {
    'vehicle.fins.thrust_lag': (0.05, 0.1),
    'vehicle.fins.freq_rate_max': (2.5, 5.0, 10.0, 20.0),
    'vehicle.fins.deflection_rate_max': (math.radians(60.0), math.radians(120.0)),
    'noise': ('low', 'mid'),
}
#: Tracking noise levels: (sigma_xy [m], sigma_z [m], sigma_psi [rad], latency [s]).
NOISE = {'low': (0.001, 0.001, math.radians(0.25), 0.05),
         'mid': (0.002, 0.002, math.radians(0.5), 0.05)}


def candidate_overrides(candidate: dict) -> list:
    out = []
    for key, value in candidate.items():
        if key == 'noise':
            sxy, sz, spsi, lat = NOISE[value]
            out += [f'vehicle.tracking.sigma_xy={sxy}', f'vehicle.tracking.sigma_z={sz}',
                    f'vehicle.tracking.sigma_psi={spsi}', f'vehicle.tracking.latency={lat}']
        else:
            out.append(f'{key}={value}')      # the allocation's rate limits follow the fins
    return out


def run_metrics(args: tuple) -> dict:
    """One run (in a worker process): the figures the residuals need."""
    scenario_name, seed, overrides = args
    from robcutt_bringup import closed_loop
    from robcutt_bringup.scenario import load_scenario
    sc = load_scenario(scenario_name, overrides)
    r = closed_loop.run(sc, seed)
    m = r.metrics
    err = r.column('guidance_error')
    t = r.column('t')
    within = np.nonzero(err < REENTRY_START)[0]
    after_first = float(np.nanmax(err[within[0]:])) if within.size else None
    limit = abs(float(sc.parameters['heading_controller']['effort_max']))
    yaw_at_limit = float(np.mean(np.abs(r.column('tau_r')) >= limit - 1e-12))
    after_landing = (m.get('fin_activity') or {}).get('after_landing') or {}
    deflection_at_limit = (after_landing.get('deflection_rad') or {}).get('at_limit_fraction')
    mean_u = None
    if m['landed']:
        after = t >= m['landing_time_s']
        mean_u = float(np.mean(r.column('u')[after]))
    return {'scenario': scenario_name, 'seed': seed, 'landed': m['landed'],
            'reached': m['reached'], 'landing_time_s': m['landing_time_s'],
            'max_error_after_landing_m': m['max_error_after_landing_m'],
            'max_error_after_first_within_m': after_first,
            'initial_error_m': m['initial_error_m'], 'mean_u_after_landing': mean_u,
            'max_deflection_deg': float(np.degrees(np.nanmax(np.abs(r.column('deflection'))))),
            'yaw_at_limit': yaw_at_limit, 'deflection_at_limit_after_landing': deflection_at_limit,
            'sim_time_s': r.sim_time_s}


def residuals(runs: list) -> tuple:
    """(residual dict, runs missing a bound, runs landing roughly, score) of a candidate."""
    res, bad, rough = {}, 0, 0
    for name, paper in PAPER.items():
        mine = [r for r in runs if r['scenario'] == name]
        for r in mine:
            ok = (r['landed'] and r['reached'] and r['max_error_after_landing_m']
                  <= paper['max_error'])
            bad += 0 if ok else 1
            smooth = (r['max_error_after_first_within_m'] is not None
                      and r['max_error_after_first_within_m'] <= REENTRY_BOUND)
            rough += 0 if smooth else 1
        errs = [r['max_error_after_landing_m'] for r in mine
                if r['max_error_after_landing_m'] is not None]
        speeds = [r['mean_u_after_landing'] for r in mine
                  if r['mean_u_after_landing'] is not None]
        res[f'{name}.max_error'] = ((max(errs) - paper['max_error']) / paper['max_error']
                                    if errs else math.nan)
        res[f'{name}.mean_u'] = ((float(np.mean(speeds)) - paper['u_d']) / paper['u_d']
                                 if speeds else math.nan)
        if name == 'paper_n1':        # the paper states it for experiment 1 only
            res[f'{name}.initial_error'] = (float(np.mean([r['initial_error_m'] for r in mine]))
                                            - INITIAL_ERROR) / INITIAL_ERROR
    finite = [v for v in res.values() if math.isfinite(v)]
    score = (sum(v * v for v in finite) + PENALTY * bad + PENALTY * (len(res) - len(finite))
             + ROUGH_PENALTY * rough)
    return res, bad, rough, score


def run_approach(args: tuple) -> dict:
    """One run of the approach grid (in a worker process): its cell, seed and metrics."""
    turns, hand, seed, overrides = args
    from robcutt_bringup.analysis import approach_grid
    m = approach_grid.run(turns, hand, seed, overrides)
    return {'cell': (turns, hand), 'seed': seed, 'approach': m['approach'],
            'landed': m['landed'], 'landing_time_s': m['landing_time_s']}


def approach_failures(runs: list) -> list:
    """Return the failing cells of a candidate's approach runs: [(cell, what it misses)]."""
    from robcutt_bringup.analysis import approach_grid
    by_cell: dict = {}
    for r in runs:
        by_cell.setdefault(tuple(r['cell']), []).append(r)
    out = []
    for cell, cell_runs in sorted(by_cell.items()):
        misses = approach_grid.cell_failures(sorted(cell_runs, key=lambda r: r['seed']))
        if misses:
            out.append((cell, misses))
    return out


def activity(runs: list) -> tuple:
    """Return the fin activity of a candidate's runs (printed, not scored).

    (mean share of the steps with tau_r at its limit, worst share of the time after
    landing with the deflection at a limit, or None).
    """
    yaw = float(np.mean([r['yaw_at_limit'] for r in runs]))
    defl = [r['deflection_at_limit_after_landing'] for r in runs
            if r['deflection_at_limit_after_landing'] is not None]
    return yaw, (max(defl) if defl else None)


def _fmt(value) -> str:
    return f'{value:.4g}' if isinstance(value, float) else str(value)


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser('calibrate', __doc__, cli.BENCH_EXIT_CODES)
    parser.add_argument('--seeds', type=cli.seed, nargs='+', default=[1, 2, 3, 4, 5],
                        metavar='SEED', help='seeds run per scenario and candidate')
    parser.add_argument('--workers', type=cli.positive_int, default=2,
                        help='parallel processes')
    parser.add_argument('--no-approach', action='store_true',
                        help='skip the approach grid (N = 0..5, both handednesses, seeds 1-3)')
    parser.add_argument('--json', metavar='PATH', help='also write every run and residual here')
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    if not cli.output_file_ok(args.json, '--json', 'calibrate'):
        return cli.EXIT_USAGE
    keys = list(GRID)
    candidates = [dict(zip(keys, values)) for values in itertools.product(*GRID.values())]
    jobs, owners = [], []
    for i, cand in enumerate(candidates):
        for name in PAPER:
            for seed in args.seeds:
                jobs.append((name, seed, candidate_overrides(cand)))
                owners.append(i)
    approach_jobs, approach_owners = [], []
    if not args.no_approach:
        from robcutt_bringup.analysis import approach_grid
        for i, cand in enumerate(candidates):
            for turns, hand in approach_grid.cells():
                for seed in approach_grid.SEEDS:
                    approach_jobs.append((turns, hand, seed, candidate_overrides(cand)))
                    approach_owners.append(i)
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        results = list(pool.map(run_metrics, jobs, chunksize=4))
        approach = list(pool.map(run_approach, approach_jobs, chunksize=8))
    wall = time.perf_counter() - t0
    table = []
    for i, cand in enumerate(candidates):
        runs = [r for r, o in zip(results, owners) if o == i]
        res, bad, rough, score = residuals(runs)
        failing = approach_failures([r for r, o in zip(approach, approach_owners) if o == i])
        score += APPROACH_PENALTY * len(failing)
        table.append((score, i, cand, res, bad, rough, runs, failing))
    table.sort(key=lambda row: row[0])
    print(f'calibrate: {len(candidates)} candidates x {len(PAPER)} scenarios x seeds '
          f'{args.seeds} = {len(jobs)} runs, + {len(approach_jobs)} approach-grid runs, '
          f'in {wall:.0f} s wall ({args.workers} workers), '
          f'{time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}, {os.uname().nodename}')
    names = list(table[0][3])
    short = {k: k.split('.')[-1] for k in keys}
    print(f"{'score':>7s} {'miss':>4s} {'rough':>5s} {'appr':>4s}  " +
          '  '.join(f'{short[k]:>19s}' for k in keys) + '  ' +
          '  '.join(f'{n:>22s}' for n in names) + f"  {'tau_r@lim':>9s}  {'theta_B@lim':>11s}")
    for score, _, cand, res, bad, rough, runs, failing in table:
        yaw, defl = activity(runs)
        appr = '-' if args.no_approach else str(len(failing))
        print(f'{score:7.3f} {bad:4d} {rough:5d} {appr:>4s}  ' +
              '  '.join(f'{_fmt(cand[k]):>19s}' for k in keys) +
              '  ' + '  '.join(f'{res[n]:+22.3f}' for n in names) +
              f"  {yaw:9.2f}  {'n/a' if defl is None else format(defl, '.2f'):>11s}")
    print("miss: runs that do not land, reach the target or keep the paper's max error; "
          'rough: runs that exceed 0.15 m after first coming within 0.1 m; '
          'appr: failing cells of the approach grid (of 12); '
          'tau_r@lim: share of the steps with the yaw moment at its limit (mean); '
          'theta_B@lim: share of the time after landing with the deflection at a limit '
          '(worst run); both printed, not scored')
    best = table[0]
    print('\nbest candidate: ' + ', '.join(f'{k} = {_fmt(v)}' for k, v in best[2].items()))
    print('its runs:')
    for cell, misses in best[7]:
        print(f'  approach cell N = {cell[0]} {cell[1]}: ' + '; '.join(misses))
    for r in best[6]:
        print(f"  {r['scenario']} seed {r['seed']}: landed {r['landed']} at "
              f"{r['landing_time_s']} s, max error after landing "
              f"{r['max_error_after_landing_m']}, max after first within 0.1 m "
              f"{r['max_error_after_first_within_m']}, mean u {r['mean_u_after_landing']}, "
              f"reached {r['reached']}, max |deflection| {r['max_deflection_deg']:.1f} deg")
    if args.json:
        with open(args.json, 'w') as f:
            json.dump([{'score': s, 'candidate': c, 'residuals': res, 'miss': b,
                        'rough': ro, 'approach_failures': fail, 'runs': runs}
                       for s, _, c, res, b, ro, runs, fail in table], f, indent=2)
    return 0


if __name__ == '__main__':
    sys.exit(main())
