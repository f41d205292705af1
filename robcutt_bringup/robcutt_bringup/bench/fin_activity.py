"""``bench_fin_activity``: what keeps Table I's efforts and the fins at their limits.

    bench_fin_activity [--seeds 1 2 3] [--scenarios paper_n1 paper_n2]
                       [--noise-scales 1 0.25 0.1 0] [--freq-rates 2.5 20] [--jobs 2]
                       [--json PATH]

Runs Table I (the package defaults) in-process with the default disturbances on a grid of
two factors, and the optional tuned set (``--tuning simulated_vehicle_gains``) on the
defaults, and prints one Markdown table with the machine, the date and the command:

* the tracking noise, scaled: every one of sigma_xy, sigma_z, sigma_psi of
  ``vehicle.tracking`` times the scale (1 = the calibrated 2 mm, 2 mm, 0.5 deg;
  0 = no noise); latency and dropouts stay;
* the fins' frequency rate limit [Hz/s] of the fin driver (``vehicle.fins.freq_rate_max``),
  from which the allocation's command limiter derives its own
  (``fin_allocation.freq_rate_max``), so it never promises a rate the fins lack.

Per row: the share of the control steps with the yaw moment and the heave force at their
limits, and after landing the share of time the deflection and the frequencies spend at a
limit of the fin driver (``metrics.fin_activity``; worst seed), the path figures beside
them. The 10 % bound after landing is the figure to read.
"""
from __future__ import annotations

import argparse
import sys

from robcutt_bringup.bench import results_page, runner
from robcutt_bringup.bench.runner import default_jobs, max_of, mean_of
from robcutt_bringup.run import cli_options as cli
from robcutt_bringup.scenario import load_scenario

NOISE_KEYS = ('sigma_xy', 'sigma_z', 'sigma_psi')
TUNED = 'simulated_vehicle_gains'

FIGURES = (('landing_time_s', mean_of), ('max_error_after_landing_m', max_of),
           ('yaw_moment_Nm_saturated', mean_of), ('heave_force_N_saturated', mean_of),
           ('deflection_rad_at_limit_after_landing', max_of),
           ('freq_left_hz_at_limit_after_landing', max_of),
           ('freq_right_hz_at_limit_after_landing', max_of))

COLUMNS = (('landing time [s]', 'landing_time_s', '.1f'),
           ('max err after landing [m]', 'max_error_after_landing_m', '.3f'),
           ('tau_r at limit [-]', 'yaw_moment_Nm_saturated', '.2f'),
           ('tau_w at limit [-]', 'heave_force_N_saturated', '.2f'),
           ('theta_B at limit after landing [-]', 'deflection_rad_at_limit_after_landing',
            '.2f'),
           ('F_L at limit after landing [-]', 'freq_left_hz_at_limit_after_landing', '.2f'),
           ('F_R at limit after landing [-]', 'freq_right_hz_at_limit_after_landing', '.2f'))


def noise_overrides(scenario: str, scale: float) -> list:
    """Return overrides that scale the scenario's tracking noise (sigma_xy, sigma_z, sigma_psi)."""
    tracking = load_scenario(scenario).parameters['vehicle']['tracking']
    return [f'vehicle.tracking.{k}={float(tracking[k]) * scale!r}' for k in NOISE_KEYS]


def rate_overrides(rate: float) -> list:
    """Return the override of the fins' frequency rate limit [Hz/s] (the allocation's follows)."""
    return [f'vehicle.fins.freq_rate_max={rate!r}']


def nonnegative(text: str) -> float:
    """``--noise-scales``: a finite number >= 0."""
    value = cli.finite_float(text)
    if value < 0.0:
        raise argparse.ArgumentTypeError(f'{value}: must be >= 0')
    return value


def positive(text: str) -> float:
    """``--freq-rates``: a finite number > 0 [Hz/s]."""
    value = cli.finite_float(text)
    if value <= 0.0:
        raise argparse.ArgumentTypeError(f'{value}: must be > 0')
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser('bench_fin_activity', __doc__, cli.BENCH_EXIT_CODES)
    parser.add_argument('--seeds', nargs='+', type=cli.seed, default=[1, 2, 3])
    parser.add_argument('--scenarios', nargs='+', default=['paper_n1', 'paper_n2'],
                        choices=['paper_n1', 'paper_n2'])
    parser.add_argument('--noise-scales', nargs='+', type=nonnegative,
                        default=[1.0, 0.25, 0.1, 0.0], metavar='S',
                        help='factors on the tracking noise (default: 1 0.25 0.1 0)')
    parser.add_argument('--freq-rates', nargs='+', type=positive, default=[2.5, 20.0],
                        metavar='HZ_PER_S',
                        help='frequency rate limits [Hz/s] (default: 2.5 20)')
    parser.add_argument('--jobs', type=cli.positive_int, default=default_jobs(),
                        help='worker processes (default: 2, or the cores if fewer)')
    parser.add_argument('--json', metavar='PATH', help='also write every run and row here')
    return parser


def plan(args) -> tuple:
    """Return (row keys, cases for :func:`runner.run_many`), one key per case."""
    keys, cases = [], []
    for scenario in args.scenarios:
        for rate in args.freq_rates:
            for scale in args.noise_scales:
                extra = tuple(noise_overrides(scenario, scale) + rate_overrides(rate))
                for seed in args.seeds:
                    keys.append((scenario, 'Table I', f'{scale:g}', f'{rate:g}'))
                    cases.append((scenario, seed, extra, None))
        for seed in args.seeds:
            keys.append((scenario, 'tuned set', '1', 'default'))
            cases.append((scenario, seed, (), None, TUNED))
    return keys, cases


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    if not cli.output_file_ok(args.json, '--json', 'bench_fin_activity'):
        return cli.EXIT_USAGE
    keys, cases = plan(args)
    try:
        results, grouped, wall = runner.run_grouped(keys, cases, args.jobs)
    except ValueError as exc:
        print(f'bench_fin_activity: {exc}', file=sys.stderr)
        return 2
    rows = [(key, runner.aggregate(runs, FIGURES)) for key, runs in grouped.items()]
    text = (f'Seeds {", ".join(map(str, args.seeds))}; in-process, default disturbances; at '
            'limit: share of the steps (efforts, whole run) or of the time after landing '
            '(fins, worst seed).\n\n'
            + runner.markdown_table(('scenario', 'gains', 'noise scale', 'F rate [Hz/s]'),
                                    COLUMNS, rows))
    print(text)
    print(f'\n{len(cases)} runs in {wall:.0f} s wall on {args.jobs} processes; '
          + runner.command_header('bench_fin_activity', argv))
    path = results_page.write_page('fin_activity', "What keeps Table I's efforts and fins at "
                                   'their limits',
                                   results_page.command_text('bench_fin_activity', argv), text)
    if path:
        print(f'wrote {path}')
    if args.json:
        runner.write_json(args.json, rows, results, wall)
    return 0


if __name__ == '__main__':
    sys.exit(main())
