"""``bench_adrc_pid_range``: the paper's "wider adaptive range" of ADRC than PID, measured.

Sec. VI: "compared with the PID controller, the parameters of the ADRC controller have a
wider adaptive range". For each law (ADRC, PID) and gain set (``GAIN_SETS``: Table I with
the package PID blocks; ``config/unsaturated_gains.yaml``, whose efforts stay off their
limits), paper_n1 runs on seeds 1-3 with one value scaled at a time: a controller
parameter of the law on all three channels (ADRC b0, omega_o, k_p; PID k_p, k_i, k_d;
x0.25-4) or a plant value with the controllers unchanged (m11, m33, m44, d11, d44, the fin
thrust coefficient, the thrust lag; x0.5-2). A cell's figure is the fraction of the seeds
that land, reach the target within ``TIME_LIMIT`` and keep the paper's 0.10 m after
landing. Output: heat maps and ``doc/results/adrc_pid_range.md``, opened by a verdict
computed from the cells (``verdict``). Runs are cached (``bench.case_cache``): a rerun
resumes, and the engines of ``bench.runner.run_many`` (processes, dask) spread it. Method:
``doc/adrc-vs-pid.md``.
"""
from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np
from robcutt_bringup.bench import case_cache, results_page
from robcutt_bringup.bench.runner import algorithm_overrides, command_header, CONTROLLER_NODES
from robcutt_bringup.run import cli_options as cli

SCENARIO, BOUND = 'paper_n1', 0.10      # [m] the paper's max error after landing, N = 1
SEEDS = (1, 2, 3)
TIME_LIMIT = 250.0      # [s] simulated; the nominal runs reach the target near 130 s
LAWS = ('adrc', 'pid')
GAIN_SETS = {'table_i': None, 'unsaturated': 'unsaturated_gains'}   # name -> tuning file
GAIN_SET_TITLES = {'table_i': 'Table I (package defaults)',
                   'unsaturated': 'unsaturated set (config/unsaturated_gains.yaml)'}
CONTROLLER = {'adrc': ('b0', 'omega_o', 'kp'), 'pid': ('pid.kp', 'pid.ki', 'pid.kd')}
CONTROLLER_FACTORS = (0.25, 0.5, 1.0, 2.0, 4.0)
PLANT = {'m11': 'plant.m11', 'm33': 'plant.m33', 'm44': 'plant.m44', 'd11': 'plant.d11',
         'd44': 'plant.d44', 'K_T': 'fins.thrust_coefficient', 'lag': 'fins.thrust_lag'}
PLANT_FACTORS = (0.5, 2.0 ** -0.5, 1.0, 2.0 ** 0.5, 2.0)


def _get(mapping: dict, dotted: str):
    for part in dotted.split('.'):
        mapping = mapping[part]
    return mapping


def base_parameters(gain_set: str, law: str) -> dict:
    """Return the merged parameters a gain set runs with (load_scenario of SCENARIO)."""
    from robcutt_bringup.scenario import load_scenario
    return load_scenario(SCENARIO, algorithm_overrides(law),
                         tuning=GAIN_SETS[gain_set]).parameters


def cell_overrides(params: dict, kind: str, name: str, factor: float) -> list:
    """Return the overrides of one cell: ``name`` (a CONTROLLER or PLANT key) x ``factor``.

    A controller parameter is scaled on the three channels (a zero stays zero: the surge
    PI has no k_d); factor 1 is the gain set as it is.
    """
    if factor == 1.0:
        return []
    if kind == 'plant':
        key = PLANT[name]
        return [f'vehicle.{key}={_get(params["vehicle"], key) * factor!r}']
    out = []
    for node in CONTROLLER_NODES:
        value = _get(params[node], name)
        if value != 0.0:
            out.append(f'{node}.{name}={value * factor!r}')
    return out


def cells(gain_set: str, law: str) -> list:
    """Return (kind, name, factor, overrides) for every cell of a law on a gain set."""
    params = base_parameters(gain_set, law)
    out = []
    for kind, names, factors in (('controller', CONTROLLER[law], CONTROLLER_FACTORS),
                                 ('plant', tuple(PLANT), PLANT_FACTORS)):
        for name in names:
            for factor in factors:
                out.append((kind, name, factor, cell_overrides(params, kind, name, factor)))
    return out


def cell_cases(gain_set: str, law: str, overrides: list, seeds=SEEDS) -> list:
    """Return the ``run_case`` argument tuples of one cell (``seeds``, default SEEDS)."""
    return [(SCENARIO, seed, tuple(algorithm_overrides(law) + overrides), TIME_LIMIT,
             GAIN_SETS[gain_set]) for seed in seeds]


def passes(run: dict) -> bool:
    """Landed, reached the target within the time limit, max error after landing <= BOUND."""
    return bool(run['landed'] and run['reached']
                and run['max_error_after_landing_m'] <= BOUND)


def fraction(runs: list) -> float:
    return sum(passes(r) for r in runs) / len(runs)


def factor_label(factor: float) -> str:
    return f'x{factor:.2g}'


def widest_range(row: dict, factors: tuple) -> str:
    """Return the widest run of factors around 1 where every seed passes (or 'none')."""
    i = factors.index(1.0)
    if row[1.0] < 1.0:
        return 'none'
    lo = hi = i
    while lo > 0 and row[factors[lo - 1]] == 1.0:
        lo -= 1
    while hi < len(factors) - 1 and row[factors[hi + 1]] == 1.0:
        hi += 1
    return f'{factor_label(factors[lo])}-{factor_label(factors[hi])}'


class Study:
    """Every cell's runs, by (gain set, law) -> [(kind, name, factor, runs)]."""

    def __init__(self, gain_sets: list, laws: list, seeds=SEEDS):
        self.gain_sets, self.laws, self.seeds = gain_sets, laws, tuple(seeds)
        self.cells = {(g, law): cells(g, law) for g in gain_sets for law in laws}
        self.results: dict = {}

    def cases(self) -> list:
        return [c for (g, law), cs in self.cells.items() for _, _, _, over in cs
                for c in cell_cases(g, law, over, self.seeds)]

    def fill(self, results: list) -> None:
        k = 0
        for key, cs in self.cells.items():
            rows = []
            for kind, name, factor, _ in cs:
                rows.append((kind, name, factor, results[k:k + len(self.seeds)]))
                k += len(self.seeds)
            self.results[key] = rows

    def matrix(self, gain_set: str, law: str, kind: str) -> tuple:
        """(row names, factors, {name: {factor: fraction}}, {name: {factor: runs}})."""
        rows = [r for r in self.results[(gain_set, law)] if r[0] == kind]
        names = list(dict.fromkeys(r[1] for r in rows))
        factors = CONTROLLER_FACTORS if kind == 'controller' else PLANT_FACTORS
        frac = {n: {} for n in names}
        runs = {n: {} for n in names}
        for _, name, factor, rr in rows:
            frac[name][factor] = fraction(rr)
            runs[name][factor] = rr
        return names, factors, frac, runs

    def tally(self, gain_set: str, law: str, kind: str) -> tuple:
        """(cells with every seed within the bound, cells, {name: widest range})."""
        names, factors, frac, _ = self.matrix(gain_set, law, kind)
        full = sum(frac[n][f] == 1.0 for n in names for f in factors)
        return full, len(names) * len(factors), {n: widest_range(frac[n], factors)
                                                 for n in names}


def _symbol(name: str) -> str:
    return {'b0': 'b0', 'omega_o': 'omega_o', 'kp': 'k_p', 'pid.kp': 'k_p', 'pid.ki': 'k_i',
            'pid.kd': 'k_d'}.get(name, name)


def _ranges_text(ranges: dict) -> str:
    return ', '.join(f'{_symbol(n)} {r}' for n, r in ranges.items())


def _seeds_text(seeds: tuple) -> str:
    return 'its seed' if len(seeds) == 1 else f'all {len(seeds)} seeds'


def _seeds_range(seeds: tuple) -> str:
    return ', '.join(map(str, seeds))


def verdict(study: Study) -> str:
    """Return the one-paragraph verdict, computed from the cells (no number by hand)."""
    parts, compare = [], {}
    for g in study.gain_sets:
        t = {law: {k: study.tally(g, law, k) for k in ('controller', 'plant')}
             for law in study.laws}
        compare[g] = {law: t[law]['controller'][0] for law in study.laws}
        text = (f'On {GAIN_SET_TITLES[g]}, ' + '; '.join(
            f'{law.upper()} keeps {_seeds_text(study.seeds)} within {BOUND:g} m in '
            f"{t[law]['controller'][0]} of its {t[law]['controller'][1]} controller-parameter "
            f"cells (ranges: {_ranges_text(t[law]['controller'][2])}) and in "
            f"{t[law]['plant'][0]} of {t[law]['plant'][1]} plant-mismatch cells"
            for law in study.laws) + '.')
        parts.append(text)
    if set(study.laws) != {'adrc', 'pid'}:
        return ' '.join(parts)
    return _conclusion(compare) + ' ' + ' '.join(parts) + (
        f' Each parameter is scaled alone, on {SCENARIO} (bound {BOUND:g} m), seeds '
        f'{", ".join(map(str, study.seeds))}; a range is '
        "a range of each law's own parameters around its own design, so it compares how "
        'forgiving each law is of a mistuned value, not the laws at their best.')


def _conclusion(compare: dict) -> str:
    def word(c):
        a, p = c['adrc'], c['pid']
        return 'wider' if a > p else ('narrower' if a < p else 'as wide')
    words = {g: word(c) for g, c in compare.items()}
    if 'unsaturated' in words:
        w = words['unsaturated']
        head = {'wider': 'The twin supports the claim where saturation does not decide it: '
                         "on the unsaturated set ADRC's parameters have the wider range.",
                'narrower': 'The twin does not support the claim: on the unsaturated set, '
                            "where saturation does not decide it, PID's parameters have "
                            'the wider range.',
                'as wide': 'The twin does not separate the laws: on the unsaturated set, '
                           "where saturation does not decide it, both laws' parameter "
                           'ranges are as wide.'}[w]
    else:
        head = ''
    if 'table_i' in words:
        head += (f" On Table I, ADRC's range is {words['table_i']} than PID's"
                 if words['table_i'] != 'as wide' else
                 ' On Table I the two ranges are as wide')
        head += ' (both laws run their efforts at the limits there).'
    return head.strip()


def heat_map_panels(study: Study, gain_set: str) -> list:
    panels = []
    for kind in ('controller', 'plant'):
        for law in study.laws:
            names, factors, frac, runs = study.matrix(gain_set, law, kind)
            notes = [[_note(runs[n][f]) for f in factors] for n in names]
            panels.append({'title': f'{law.upper()}: {kind} x factor',
                           'rows': [_symbol(n) for n in names],
                           'cols': [factor_label(f) for f in factors],
                           'values': [[frac[n][f] for f in factors] for n in names],
                           'notes': notes})
    return panels


def _note(runs: list) -> str:
    errs = [r['max_error_after_landing_m'] for r in runs
            if r['max_error_after_landing_m'] is not None and r['reached']]
    worst = f'{max(errs):.2f}' if len(errs) == len(runs) else 'x'
    return f'{sum(passes(r) for r in runs)}/{len(runs)}\n{worst}'


def cell_table(study: Study, gain_set: str, law: str, kind: str) -> str:
    """Return one heat map as a Markdown table: seeds within, worst max error [m]."""
    names, factors, _, runs = study.matrix(gain_set, law, kind)
    head = [f'{law.upper()} {kind}'] + [factor_label(f) for f in factors]
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for n in names:
        lines.append('| ' + ' | '.join([_symbol(n)] + [
            _note(runs[n][f]).replace('\n', ', ') for f in factors]) + ' |')
    return '\n'.join(lines)


def nominal_table(study: Study) -> str:
    """Return each gain set and law at its design point: saturation, landing figures."""
    head = ['gain set', 'law', 'within the bound', 'worst max err after landing [m]',
            'mean landing time [s]', 'tau_u at limit', 'tau_r at limit', 'tau_w at limit']
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for (g, law), rows in study.results.items():
        runs = next(rr for kind, _, f, rr in rows if kind == 'controller' and f == 1.0)
        errs = [r['max_error_after_landing_m'] for r in runs
                if r['max_error_after_landing_m'] is not None]
        land = [r['landing_time_s'] for r in runs if r['landing_time_s'] is not None]
        sat = [np.mean([r[f'{e}_saturated'] for r in runs])
               for e in ('surge_force_N', 'yaw_moment_Nm', 'heave_force_N')]
        lines.append('| ' + ' | '.join(
            [g, law.upper(), f'{sum(passes(r) for r in runs)}/{len(runs)}',
             f'{max(errs):.3f}' if errs else 'n/a',
             f'{np.mean(land):.1f}' if land else 'n/a'] + [f'{s:.3f}' for s in sat]) + ' |')
    return '\n'.join(lines)


def noise_table(gain_sets: list) -> str:
    """Return the ADRC's RMS effort from the tracking noise alone, per channel."""
    from robcutt_bringup.analysis import stability
    head = ['gain set'] + [f'{c}: noise RMS effort / limit' for c in stability.CHANNELS]
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for g in gain_sets:
        params = base_parameters(g, 'adrc')
        cells = [g]
        for ch in stability.CHANNELS:
            m = stability.margins(
                stability.channel_plant(ch, params['vehicle']),
                stability.channel_controller(ch, params[stability.CHANNEL_NODES[ch]]))
            cells.append(f'{m.effort_noise_rms:.3f}' if m.stable else 'unstable')
        lines.append('| ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def write_figures(study: Study, directory: str) -> dict:
    """Save one heat-map figure per gain set in ``directory``; {gain set: file name}."""
    from robcutt_bringup.report import figures
    out = {}
    for g in study.gain_sets:
        name = f'adrc_pid_range_{g}.png'
        fig = figures.fraction_heat_maps(
            heat_map_panels(study, g),
            f'{GAIN_SET_TITLES[g]}: share of seeds {_seeds_range(study.seeds)} within '
            f'{BOUND:g} m on {SCENARIO}\n'
            '(cell: seeds within, worst max error after landing [m]; x: a seed did not '
            'reach the target)')
        figures.save_figure(fig, os.path.join(directory, name))
        out[g] = name
    return out


def page_body(study: Study, images: dict) -> str:
    reduced = ([] if study.seeds == SEEDS else [
        f'**Reduced grid**: seeds {_seeds_range(study.seeds)} of the full '
        f'{_seeds_range(SEEDS)} (`--seeds`); a cell is then one run, not a share of three.',
        ''])
    parts = [verdict(study), '',
             f'Scenario {SCENARIO}, seeds {", ".join(map(str, study.seeds))}, time limit '
             f'{TIME_LIMIT:g} s; a seed counts when it lands, reaches the target and keeps '
             f'the max error after landing within {BOUND:g} m. Controller parameters are '
             'scaled on all three channels at once; plant values with the controllers '
             'unchanged.', '',
             '## The design points', '', nominal_table(study), '',
             "The ADRC's RMS effort from the tracking noise alone (linear, `stability`):", '',
             noise_table(study.gain_sets)]
    parts = reduced + parts
    for g in study.gain_sets:
        parts += ['', f'## {GAIN_SET_TITLES[g]}', '']
        if g in images:
            parts += [f'![{g}]({images[g]})', '']
        for kind in ('controller', 'plant'):
            for law in study.laws:
                parts += [cell_table(study, g, law, kind), '']
    return '\n'.join(parts).rstrip()


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser('bench_adrc_pid_range', __doc__, cli.BENCH_EXIT_CODES)
    parser.add_argument('--gain-sets', nargs='+', choices=list(GAIN_SETS),
                        default=list(GAIN_SETS))
    parser.add_argument('--laws', nargs='+', choices=LAWS, default=list(LAWS))
    parser.add_argument('--seeds', nargs='+', type=cli.seed, default=list(SEEDS),
                        metavar='SEED', help='seeds per cell (default 1 2 3; fewer: a '
                        'reduced grid, which the page names in its command)')
    case_cache.add_options(parser, 'adrc_pid_range')
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        cache = case_cache.open_cache(args, 'bench_adrc_pid_range')
    except ValueError as exc:
        print(f'bench_adrc_pid_range: {exc}', file=sys.stderr)
        return cli.EXIT_USAGE
    t0 = time.perf_counter()
    study = Study(args.gain_sets, args.laws, args.seeds)
    cases = study.cases()
    print(f'bench_adrc_pid_range: {len(cases)} runs ({len(cache.runs)} cached lines)',
          file=sys.stderr, flush=True)
    study.fill(case_cache.run_cached(cases, cache, args.jobs, args.engine, args.scheduler,
                                     case_cache.progress_printer('bench_adrc_pid_range')))
    directory = None if args.no_page else results_page.results_dir()
    images = write_figures(study, directory) if directory else {}
    body = page_body(study, images)
    print(command_header('bench_adrc_pid_range', argv))
    print(body)
    print(f'{len(cases)} runs in {time.perf_counter() - t0:.0f} s wall on {args.jobs} '
          'workers (cached runs included)')
    if directory:
        path = results_page.write_page(
            'adrc_pid_range', 'ADRC against PID: the range of parameters that keeps the bound',
            results_page.command_text('bench_adrc_pid_range', argv), body)
        print(f'page: {path}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
