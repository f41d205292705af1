"""``bench_adrc_vs_pid``: ADRC against the PID baseline, under the same seeds.

    bench_adrc_vs_pid [--scenarios paper_n1 paper_n2] [--seeds 1 2 3] [--jobs 2]
                      [--conditions none default current mass_damping+30 ...]
                      [--json PATH] [--time-limit S] [--guidance-mode paper|integral]
                      [--tuning NAME]

Runs every (scenario, condition, seed) twice in-process, once with ``algorithm: adrc``
(the default) and once with ``algorithm: pid`` on all three channels, and prints one
Markdown table. Gains: the package defaults (Table I, and the ``pid:`` blocks of each
controller's ``config/<node>.yaml``), or with ``--tuning NAME`` those of
``robcutt_bringup/config/NAME.yaml`` over them (``simulated_vehicle_gains``,
``unsaturated_gains``). Fixed gains only; ``bench_adrc_pid_range`` scales them.
Conditions (``vehicle.*`` overrides; the controllers are never changed):

* ``none``: ``disturbances.enabled=false`` (no forces, no current; noise stays);
* ``default``: the scenario as it is (vehicle.yaml's disturbances: biases,
  Gauss-Markov forces, reflected waves, a 0.005 m/s wandering current);
* ``current``: the default disturbances plus a constant 0.02 m/s current flowing
  toward +y (``current_speed=0.02``, ``current_direction=pi/2``,
  ``current_direction_sigma=0``): across the vehicle's initial heading (6.172 rad,
  about +x), and across the helix's track twice a turn;
* ``mass_damping+30`` / ``mass_damping-30``: every entry of the plant's M and D
  (``plant.m11 ... plant.d44``) scaled by 1.3 / 0.7, default disturbances.

``--guidance-mode`` sets ``guidance.mode`` for every run (default ``paper``,
Algorithm 2; ``integral``: with drift compensation, robcutt_guidance.integral_los).

Columns, over the seeds of a row: how many landed and reached the target; landing
time (mean of the landed runs); max error after landing (worst seed) and RMS error
after landing (mean); RMS of each applied effort (tau_u [N], tau_r [N m], tau_w [N],
mean) and the summed total variation of the three efforts per second (mean), a
measure of how busy the fins are.
"""
from __future__ import annotations

import argparse
import math
import sys

from robcutt_bringup.bench import runner
from robcutt_bringup.bench.runner import (algorithm_overrides, default_jobs, LANDING_COLUMNS,
                                          LANDING_FIGURES, mean_of)
from robcutt_bringup.run import cli_options as cli
from robcutt_bringup.scenario import load_scenario
from robcutt_guidance.integral_los import MODES

ALGORITHMS = ('adrc', 'pid')
PLANT_KEYS = ('m11', 'm22', 'm24', 'm33', 'm44', 'd11', 'd22', 'd24', 'd42', 'd33', 'd44')
CURRENT = ('vehicle.disturbances.current_speed=0.02',
           f'vehicle.disturbances.current_direction={math.pi / 2!r}',
           'vehicle.disturbances.current_direction_sigma=0.0')


def plant_scaled(scenario: str, factor: float) -> list:
    """Return overrides scaling every M and D entry of the scenario's plant by ``factor``."""
    plant = load_scenario(scenario).parameters['vehicle']['plant']
    return [f'vehicle.plant.{k}={plant[k] * factor!r}' for k in PLANT_KEYS]


def condition_overrides(scenario: str, condition: str) -> list:
    if condition == 'none':
        return ['vehicle.disturbances.enabled=false']
    if condition == 'default':
        return []
    if condition == 'current':
        return list(CURRENT)
    if condition.startswith('mass_damping'):
        pct = float(condition[len('mass_damping'):])
        return plant_scaled(scenario, 1.0 + pct / 100.0)
    raise ValueError(f'condition {condition!r}: one of {list(CONDITIONS)}')


CONDITIONS = ('none', 'default', 'current', 'mass_damping+30', 'mass_damping-30')


FIGURES = LANDING_FIGURES + (('surge_force_N_rms', mean_of), ('yaw_moment_Nm_rms', mean_of),
                             ('heave_force_N_rms', mean_of))


def aggregate(runs: list) -> dict:
    """Sum up the runs of one (scenario, condition, algorithm) as a table row."""
    row = runner.aggregate(runs, FIGURES)
    row['effort_tv_per_s'] = mean_of([r['surge_force_N_tv_per_s'] + r['yaw_moment_Nm_tv_per_s']
                                      + r['heave_force_N_tv_per_s'] for r in runs])
    return row


COLUMNS = LANDING_COLUMNS + (('RMS tau_u [N]', 'surge_force_N_rms', '.3f'),
                             ('RMS tau_r [N m]', 'yaw_moment_Nm_rms', '.3f'),
                             ('RMS tau_w [N]', 'heave_force_N_rms', '.3f'),
                             ('effort TV [1/s]', 'effort_tv_per_s', '.2f'))


def markdown_table(rows: list) -> str:
    """Rows ``((scenario, condition, algorithm), aggregate)`` as a Markdown table."""
    return runner.markdown_table(('scenario', 'condition', 'law'), COLUMNS,
                                 (((s, c, alg.upper()), a) for (s, c, alg), a in rows))


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser('bench_adrc_vs_pid', __doc__.splitlines()[0], cli.BENCH_EXIT_CODES)
    parser.add_argument('--scenarios', nargs='+', default=['paper_n1', 'paper_n2'])
    parser.add_argument('--seeds', nargs='+', type=cli.seed, default=[1, 2, 3])
    parser.add_argument('--conditions', nargs='+', default=list(CONDITIONS),
                        choices=CONDITIONS)
    parser.add_argument('--jobs', type=cli.positive_int, default=default_jobs(),
                        help='worker processes (default: 2, or the cores if fewer)')
    parser.add_argument('--time-limit', type=cli.time_limit, default=None, metavar='S',
                        help="simulated-time limit [s] (default: the scenario's)")
    parser.add_argument('--guidance-mode', default='paper', choices=MODES,
                        help='guidance.mode of every run (default: paper)')
    parser.add_argument('--tuning', metavar='NAME', default=None,
                        help='gain file of robcutt_bringup/config/ (default: the package '
                             'defaults, Table I)')
    parser.add_argument('--json', metavar='PATH', help='also write every run and row here')
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    keys, cases = [], []
    try:
        if args.json:
            cli.check_output_file(args.json, '--json')
        for scenario in args.scenarios:
            for condition in args.conditions:
                extra = (condition_overrides(scenario, condition)
                         + [f'guidance.mode={args.guidance_mode}'])
                for algorithm in ALGORITHMS:
                    for seed in args.seeds:
                        keys.append((scenario, condition, algorithm))
                        cases.append((scenario, seed,
                                      tuple(algorithm_overrides(algorithm) + extra),
                                      args.time_limit, args.tuning))
        if args.tuning:
            load_scenario(args.scenarios[0], tuning=args.tuning)    # a bad name: exit 2
    except ValueError as exc:
        print(f'bench_adrc_vs_pid: {exc}', file=sys.stderr)
        return 2
    from robcutt_bringup.bench.resources import machine_line
    print(machine_line(), flush=True)
    results, grouped, wall = runner.run_grouped(keys, cases, args.jobs)
    rows = [(key, aggregate(runs)) for key, runs in grouped.items()]
    print(markdown_table(rows))
    print(f'\n{len(cases)} runs (seeds {args.seeds}) in {wall:.0f} s wall on {args.jobs} '
          f'processes; in-process, default tracking noise in every condition; guidance '
          f"mode {args.guidance_mode}; gains {args.tuning or 'package defaults'}.")
    if args.json:
        runner.write_json(args.json, rows, results, wall,
                          key_names=('scenario', 'condition', 'algorithm'))
    return 0


if __name__ == '__main__':
    sys.exit(main())
