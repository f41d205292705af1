"""``calibrate``: fit the free fin and tracking parameters on one experiment, predict the other.

The paper reports behaviour, not plant numbers (Sec. VI, Figs. 9-17). Every candidate of
``GRID`` (thrust lag, fin frequency rate limit, deflection slew, tracking noise) runs
Table I on both experiments. Each fit of ``FITS`` scores the candidates on its fit
experiment alone (relative residuals of the worst max error after landing, of the mean
surge speed after landing and, for experiment 1, of the initial error; hard bounds, met
by the same fin values on the conservative noise too) and on the approach grid
(``analysis.approach_grid``, run for the leading candidates until the best has passed or
failed it); the best candidate's figures on the other experiment are its prediction.
``robcutt_sim/config/vehicle.yaml`` holds the best of the fit on experiment 1
(``ADOPTED``), written there by hand. Runs are cached
(``bench.case_cache``), so an interrupted fit resumes; the tables go to
``doc/results/calibration.md``. Method and score: ``doc/calibration.md``.
"""
from __future__ import annotations

import argparse
import itertools
import math
import sys
import time

import numpy as np
from robcutt_bringup.bench import case_cache, results_page
from robcutt_bringup.bench.runner import command_header
from robcutt_bringup.run import cli_options as cli

PAPER = {'paper_n1': {'max_error': 0.10, 'u_d': 0.08},
         'paper_n2': {'max_error': 0.16, 'u_d': 0.06}}
INITIAL_ERROR = 1.2          # [m] Sec. VI, experiment 1 ("about 1.2 m")
REENTRY_BOUND = 0.15         # [m] no excursion beyond this after first within 0.1 m
PENALTY = 10.0               # per run that misses a paper bound (lands, reaches, max error)
ROUGH_PENALTY = 1.0          # per run whose landing is not smooth (re-entry beyond 0.15 m)
APPROACH_PENALTY = 10.0      # per failing cell of the approach grid (a hard bound)
ROBUST_PENALTY = 10.0        # per fit-experiment run missing a bound on the conservative noise
FITS = (('paper_n1', 'paper_n2'), ('paper_n2', 'paper_n1'))   # (fitted on, predicted)
ADOPTED = 'paper_n1'         # vehicle.yaml holds the best of the fit on this experiment

#: The free parameters and the candidate values of the grid (within vehicle.yaml's ranges).
GRID = {
    'vehicle.fins.thrust_lag': (0.05, 0.1),
    'vehicle.fins.freq_rate_max': (2.5, 5.0, 10.0, 20.0),
    'vehicle.fins.deflection_rate_max': (math.radians(60.0), math.radians(120.0)),
    'noise': ('low', 'mid', 'conservative'),
}
TRACKING_KEYS = ('sigma_xy', 'sigma_z', 'sigma_psi', 'latency',
                 'velocity_filter_time_constant')
#: Tracking noise levels, TRACKING_KEYS [m, m, rad, s, s]; 'conservative' is the tuning
#: file of that name (robcutt_bringup/config/tracking_conservative.yaml).
NOISE = {'low': (0.001, 0.001, math.radians(0.25), 0.05, 0.1),
         'mid': (0.002, 0.002, math.radians(0.5), 0.05, 0.1)}
CONSERVATIVE = 'tracking_conservative'


def noise_values(level: str) -> dict:
    """Return the tracking parameters (TRACKING_KEYS) of a noise level."""
    if level == 'conservative':
        from robcutt_bringup.scenario import load_tuning
        tracking = load_tuning(CONSERVATIVE)['vehicle']['tracking']
        return {k: float(tracking[k]) for k in TRACKING_KEYS}
    return dict(zip(TRACKING_KEYS, NOISE[level]))


def candidate_overrides(candidate: dict) -> list:
    """Return the ``--set`` overrides of a candidate (the allocation's limiter follows)."""
    out = []
    for key, value in candidate.items():
        if key == 'noise':
            out += [f'vehicle.tracking.{k}={v!r}' for k, v in noise_values(value).items()]
            continue
        out.append(f'{key}={value!r}')      # the allocation's rate limits follow the fins
    return out


def candidates() -> list:
    """Every candidate of the grid, as {parameter: value}."""
    return [dict(zip(GRID, values)) for values in itertools.product(*GRID.values())]


def residuals(runs: list, names=tuple(PAPER)) -> tuple:
    """(residual dict, runs missing a bound, runs landing roughly, score) on ``names``.

    ``runs`` are ``bench.runner.run_case`` results; only those of the experiments
    ``names`` count.
    """
    res, bad, rough = {}, 0, 0
    for name in names:
        paper = PAPER[name]
        mine = [r for r in runs if r['scenario'] == name]
        for r in mine:
            bad += 0 if (r['landed'] and r['reached'] and r['max_error_after_landing_m']
                         <= paper['max_error']) else 1
            after = r['max_error_after_first_within_m']
            rough += 0 if after is not None and after <= REENTRY_BOUND else 1
        errs = [r['max_error_after_landing_m'] for r in mine
                if r['max_error_after_landing_m'] is not None]
        speeds = [r['mean_u_after_landing_mps'] for r in mine
                  if r['mean_u_after_landing_mps'] is not None]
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


def approach_failures(runs: list) -> list:
    """Return the failing cells of a candidate's approach runs: [(cell, what it misses)].

    ``runs`` are dicts with ``cell`` (turns, hand), ``seed`` and the approach metrics of
    ``approach_grid.metrics_of``.
    """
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
    yaw = float(np.mean([r['yaw_moment_Nm_saturated'] for r in runs]))
    defl = [r['deflection_rad_at_limit_after_landing'] for r in runs
            if r['deflection_rad_at_limit_after_landing'] is not None]
    return yaw, (max(defl) if defl else None)


class Experiment:
    """The runs of every candidate, cached, and the approach grid run on demand."""

    def __init__(self, args, cache: case_cache.CaseCache):
        self.args, self.cache = args, cache
        self.cands = candidates()
        self.overrides = [tuple(candidate_overrides(c)) for c in self.cands]
        self.runs: list = []
        self.approach: dict = {}           # candidate index -> failing cells

    def _run(self, cases: list, what: str) -> list:
        return case_cache.run_cached(cases, self.cache, self.args.jobs, self.args.engine,
                                     self.args.scheduler,
                                     case_cache.progress_printer(f'calibrate ({what})'))

    def run_experiments(self) -> None:
        cases = [(name, seed, over) for over in self.overrides for name in PAPER
                 for seed in self.args.seeds]
        results = self._run(cases, 'experiments')
        per = len(PAPER) * len(self.args.seeds)
        self.runs = [results[i * per:(i + 1) * per] for i in range(len(self.cands))]

    def approach_of(self, i: int) -> list:
        """Run (or take from the cache) candidate ``i``'s approach grid; its failing cells."""
        from robcutt_bringup.analysis import approach_grid
        if i not in self.approach:
            cells = [(t, h, s) for t, h in approach_grid.cells() for s in approach_grid.SEEDS]
            results = self._run([approach_grid.case(t, h, s, self.overrides[i])
                                 for t, h, s in cells], f'approach grid, candidate {i}')
            self.approach[i] = approach_failures(
                [{'cell': (t, h), 'seed': s, **approach_grid.metrics_of(r)}
                 for (t, h, s), r in zip(cells, results)])
        return self.approach[i]

    def robust_misses(self, i: int, fit: str) -> int:
        """Return the runs of ``fit`` missing a bound with ``i``'s fin values, conservative noise.

        Those are the runs of the sibling candidate; 0 for a conservative candidate,
        whose own misses count already.
        """
        cand = self.cands[i]
        if cand.get('noise', 'conservative') == 'conservative':
            return 0
        sibling = self.cands.index({**cand, 'noise': 'conservative'})
        return residuals(self.runs[sibling], (fit,))[1]

    def score(self, i: int, fit: str) -> float:
        """Candidate ``i``'s score on ``fit``: residuals, bounds, robustness, approach grid."""
        return (residuals(self.runs[i], (fit,))[3]
                + ROBUST_PENALTY * self.robust_misses(i, fit)
                + APPROACH_PENALTY * len(self.approach.get(i, [])))

    def rank(self, fit: str) -> list:
        """Candidate indices by their score on ``fit``, the best one approach-checked."""
        while True:
            order = sorted(range(len(self.cands)), key=lambda i: self.score(i, fit))
            if self.args.no_approach or order[0] in self.approach:
                return order
            self.approach_of(order[0])


def _fmt(value) -> str:
    if isinstance(value, float) and not math.isfinite(value):
        return 'n/a'
    return f'{value:.4g}' if isinstance(value, float) else str(value)


def candidate_text(cand: dict) -> str:
    return (f"lag {cand['vehicle.fins.thrust_lag']:g} s, "
            f"{cand['vehicle.fins.freq_rate_max']:g} Hz/s, "
            f"{math.degrees(cand['vehicle.fins.deflection_rate_max']):.0f} deg/s, "
            f"noise {cand['noise']}")


def ranking_table(exp: Experiment, fit: str, predicted: str, order: list, top: int) -> str:
    """Return the ``top`` candidates of a fit: score, residuals on both experiments."""
    names = list(residuals([], (fit,))[0])
    pnames = list(residuals([], (predicted,))[0])
    head = (['rank', 'candidate', 'fit score', 'misses', 'rough',
             'misses on the conservative noise', 'approach cells failing']
            + [f'{n} (fit)' for n in names] + [f'{n} (predicted)' for n in pnames]
            + ['predicted misses', 'tau_r at limit', 'theta_B at limit after landing'])
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for rank, i in enumerate(order[:top], start=1):
        res, bad, rough, _ = residuals(exp.runs[i], (fit,))
        pres, pbad, _, _ = residuals(exp.runs[i], (predicted,))
        yaw, defl = activity(exp.runs[i])
        appr = (str(len(exp.approach[i])) if i in exp.approach else 'not run')
        cells = ([str(rank), candidate_text(exp.cands[i]), f'{exp.score(i, fit):.3f}',
                  str(bad), str(rough), str(exp.robust_misses(i, fit)), appr]
                 + [f'{res[n]:+.3f}' for n in names]
                 + [f'{pres[n]:+.3f}' for n in pnames]
                 + [str(pbad), f'{yaw:.2f}', 'n/a' if defl is None else f'{defl:.2f}'])
        lines.append('| ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def holdout_table(exp: Experiment, i: int, fit: str, predicted: str) -> str:
    """Return the best candidate's figures: the fitted experiment beside the predicted."""
    rows = [('max error after landing, worst seed [m]', 'max_error_after_landing_m', max),
            ('mean surge speed after landing [m/s]', 'mean_u_after_landing_mps', np.mean),
            ('landing time, mean [s]', 'landing_time_s', np.mean),
            ('initial error, mean [m]', 'initial_error_m', np.mean)]
    head = ['figure', f'{fit} (fitted)', f'{predicted} (predicted)', 'paper N = 1 / N = 2']
    paper = {'max_error_after_landing_m': '0.10 / 0.16', 'mean_u_after_landing_mps':
             'u_d 0.08 / 0.06', 'landing_time_s': '-', 'initial_error_m': 'about 1.2 / -'}
    lines = ['| ' + ' | '.join(head) + ' |', '|---|---|---|---|']
    for label, key, reduce in rows:
        cells = [label]
        for name in (fit, predicted):
            values = [r[key] for r in exp.runs[i] if r['scenario'] == name and r[key] is not None]
            cells.append(f'{float(reduce(values)):.3f}' if values else 'n/a')
        lines.append('| ' + ' | '.join(cells + [paper[key]]) + ' |')
    for label, name in (('relative residuals (fit)', fit), ('relative residuals (predicted)',
                                                            predicted)):
        res, bad, rough, score = residuals(exp.runs[i], (name,))
        text = ', '.join(f'{k.split(".")[1]} {v:+.3f}' for k, v in res.items())
        lines.append(f'| {label} | {text if name == fit else ""} | '
                     f'{text if name == predicted else ""} | runs missing a bound: {bad}, '
                     f'rough landings: {rough}, score {score:.3f} |')
    return '\n'.join(lines)


def runs_table(exp: Experiment, i: int) -> str:
    """Return every run of candidate ``i``: the per-seed figures."""
    head = ['experiment', 'seed', 'landed', 'landing time [s]', 'max err after landing [m]',
            'max err after first within 0.1 m [m]', 'mean u after landing [m/s]', 'reached']
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for r in exp.runs[i]:
        lines.append('| ' + ' | '.join([
            r['scenario'], str(r['seed']), 'yes' if r['landed'] else 'no',
            _fmt(r['landing_time_s']), _fmt(r['max_error_after_landing_m']),
            _fmt(r['max_error_after_first_within_m']), _fmt(r['mean_u_after_landing_mps']),
            'yes' if r['reached'] else 'no']) + ' |')
    return '\n'.join(lines)


def defaults_text(cand: dict) -> str:
    """Say whether vehicle.yaml (the installed defaults) holds candidate ``cand``."""
    from robcutt_bringup.scenario import load_scenario
    vehicle = load_scenario('paper_n1').parameters['vehicle']
    held = {'vehicle.fins.thrust_lag': vehicle['fins']['thrust_lag'],
            'vehicle.fins.freq_rate_max': vehicle['fins']['freq_rate_max'],
            'vehicle.fins.deflection_rate_max': vehicle['fins']['deflection_rate_max']}
    same = all(math.isclose(held[k], cand[k], rel_tol=1e-9) for k in held)
    noise = noise_values(cand['noise'])
    same = same and all(math.isclose(float(vehicle['tracking'][k]), v, rel_tol=1e-9)
                        for k, v in noise.items())
    return (f'`robcutt_sim/config/vehicle.yaml` {"holds" if same else "does NOT hold"} '
            f'this candidate ({candidate_text(cand)}).')


def page_body(exp: Experiment, orders: dict, top: int) -> str:
    parts = []
    for fit, predicted in FITS:
        order = orders[fit]
        best = order[0]
        parts += [f'## Fitted on {fit}, {predicted} predicted', '',
                  f'Best candidate: {candidate_text(exp.cands[best])}.'
                  + (' ' + defaults_text(exp.cands[best]) if fit == ADOPTED else ''), '',
                  holdout_table(exp, best, fit, predicted), '', runs_table(exp, best), '',
                  f'The {top} best candidates of this fit (residuals relative to the '
                  "paper's figures; tau_r and theta_B at limit are printed, not scored):", '',
                  ranking_table(exp, fit, predicted, order, top), '']
    return '\n'.join(parts)


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser('calibrate', __doc__, cli.BENCH_EXIT_CODES)
    parser.add_argument('--seeds', type=cli.seed, nargs='+', default=[1, 2, 3],
                        metavar='SEED', help='seeds run per experiment and candidate')
    parser.add_argument('--no-approach', action='store_true',
                        help='skip the approach grid (N = 0..5, both handednesses, seeds 1-3)')
    parser.add_argument('--top', type=cli.positive_int, default=10,
                        help='candidates listed per fit')
    case_cache.add_options(parser, 'calibration')
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        cache = case_cache.open_cache(args, 'calibrate')
    except ValueError as exc:
        print(f'calibrate: {exc}', file=sys.stderr)
        return cli.EXIT_USAGE
    t0 = time.perf_counter()
    exp = Experiment(args, cache)
    exp.run_experiments()
    orders = {fit: exp.rank(fit) for fit, _ in FITS}
    body = page_body(exp, orders, args.top)
    wall = time.perf_counter() - t0
    print(command_header('calibrate', argv))
    print(body)
    print(f'{len(exp.cands)} candidates x {len(PAPER)} experiments x seeds {args.seeds}, '
          f'approach grid run for {len(exp.approach)} candidates; {wall:.0f} s wall on '
          f'{args.jobs} workers (cached runs included)')
    if not args.no_page:
        path = results_page.write_page(
            'calibration', 'Calibration: fitted on one experiment, the other predicted',
            results_page.command_text('calibrate', argv), body)
        print(f'page: {path}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
