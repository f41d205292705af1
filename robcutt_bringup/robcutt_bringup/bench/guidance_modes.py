"""``bench_guidance_modes``: guidance mode 'paper' against 'integral', under currents.

Runs every (case, control law, guidance mode, seed) in-process with the default tracking
noise and disturbances and prints one Markdown table; ``--sweep`` runs the integral mode over
adaptation gains (the measured side of the gain choice argued in
:mod:`robcutt_guidance.integral_los`). ``DESCRIPTION`` below is its ``--help`` text (usage,
cases).

Details: doc/paper-experiments.md#guidance-modes-under-currents-guidance_modes
"""
from __future__ import annotations

import argparse
import math
import sys

from robcutt_bringup.bench import results_page, runner
from robcutt_bringup.bench.runner import (algorithm_overrides, default_jobs, LANDING_COLUMNS,
                                          LANDING_FIGURES, max_of, mean_of)
from robcutt_bringup.run import cli_options as cli
from robcutt_guidance.helix import generate_helix, RIGHT_HANDED


# The --help text.
DESCRIPTION = """\
``bench_guidance_modes``: guidance mode 'paper' against 'integral', under currents.

    bench_guidance_modes [--seeds 1 2 3 4 5] [--laws adrc pid] [--cases ...] [--jobs 2]
                         [--json PATH]
    bench_guidance_modes --page [--cases n1_w0.02 ...]  (also doc/results/guidance_modes.md)
    bench_guidance_modes --sweep [--gains 0 0.003 0.006 0.012 0.024] [--seeds 1 2 3]

Runs every (case, control law, guidance mode, seed) in-process with the default
tracking noise and disturbances (vehicle.yaml) and prints one Markdown table, with the
machine, the date and the command. Cases (vehicle.* / path_generator.* overrides of a
scenario):

* n1_none / n2_none: paper_n1 / paper_n2 with the current off
  (current_speed=0; the other disturbances stay);
* n1_0.02 ... n2_0.04: a constant cross current of 0.02 or 0.04 m/s toward +y
  (current_direction=pi/2, current_direction_sigma=0), across the vehicle's
  initial heading;
* n1_w0.02 ... r3_w0.02: the same currents with the default wander of their direction
  (vehicle.yaml: Gauss-Markov about +y, 0.3 rad, 60 s);
* r3_0.02: a right-handed helix of N = 3 turns around the axis (2.5, 2.0) m, radius
  1.2 m, from (2.5, 0.8, 0.25) m to the target (2.5, 3.2, 0.85) m, the vehicle starting
  on the helix' start heading along its tangent, with the 0.02 m/s current; time
  limit 700 s.

--sweep runs the integral mode with the adaptation gain guidance.integral.gain set
to each of --gains on n1_0.02, n2_0.02 and n2_0.04 (ADRC) and prints, per
gain, the worst max error after landing and the mean RMS error: the measured side of
the gain choice argued in robcutt_guidance.integral_los.
"""

MODES = ('paper', 'integral')
LAWS = ('adrc', 'pid')

R3_AXIS, R3_RADIUS, R3_START, R3_TARGET = (2.5, 2.0), 1.2, (2.5, 0.8, 0.25), (2.5, 3.2, 0.85)
R3_TIME_LIMIT = 700.0   # [s] simulated; the helix is about 25 m long at 0.08 m/s


def current(speed: float, wander: bool = False) -> list:
    """Return overrides for a current of ``speed`` [m/s] flowing toward +y.

    Its direction is constant, or with ``wander`` wanders as vehicle.yaml's default.
    """
    out = [f'vehicle.disturbances.current_speed={speed!r}',
           f'vehicle.disturbances.current_direction={math.pi / 2!r}']
    return out if wander else out + ['vehicle.disturbances.current_direction_sigma=0.0']


def right_n3() -> list:
    """Return overrides of paper_n1 for the right-handed N = 3 helix (start heading derived)."""
    h = generate_helix(R3_START, R3_TARGET, R3_AXIS, R3_RADIUS, 3, RIGHT_HANDED).helix
    tx, ty, _ = h.tangent(0.0)
    psi0 = math.atan2(ty, tx) % (2.0 * math.pi)
    return [f'path_generator.axis={list(R3_AXIS)}', f'path_generator.radius={R3_RADIUS}',
            'path_generator.turns=3', f'path_generator.handedness={RIGHT_HANDED}',
            f'path_generator.start={list(R3_START)}', f'path_generator.target={list(R3_TARGET)}',
            f'vehicle.initial_pose={[*R3_START, psi0]}']


# case -> (scenario, overrides, time limit or None for the scenario's)
CASES = {
    'n1_none': ('paper_n1', ['vehicle.disturbances.current_speed=0.0'], None),
    'n1_0.02': ('paper_n1', current(0.02), None),
    'n1_0.04': ('paper_n1', current(0.04), None),
    'n2_none': ('paper_n2', ['vehicle.disturbances.current_speed=0.0'], None),
    'n2_0.02': ('paper_n2', current(0.02), None),
    'n2_0.04': ('paper_n2', current(0.04), None),
    'r3_0.02': ('paper_n1', None, R3_TIME_LIMIT),   # overrides built in case_overrides
    'n1_w0.02': ('paper_n1', current(0.02, wander=True), None),
    'n1_w0.04': ('paper_n1', current(0.04, wander=True), None),
    'n2_w0.02': ('paper_n2', current(0.02, wander=True), None),
    'n2_w0.04': ('paper_n2', current(0.04, wander=True), None),
    'r3_w0.02': ('paper_n1', right_n3() + current(0.02, wander=True), R3_TIME_LIMIT),
}
SWEEP_CASES = ('n1_0.02', 'n2_0.02', 'n2_0.04')


def case_overrides(case: str) -> tuple:
    scenario, extra, limit = CASES[case]
    if extra is None:
        extra = right_n3() + current(0.02)
    return scenario, list(extra), limit


FIGURES = LANDING_FIGURES + (('final_distance_m', max_of), ('yaw_moment_Nm_rms', mean_of))


def aggregate(runs: list) -> dict:
    """Sum up the runs of one case (and law, mode or gain) as a table row."""
    return runner.aggregate(runs, FIGURES)


COLUMNS = LANDING_COLUMNS + (('final distance [m]', 'final_distance_m', '.3f'),
                             ('RMS tau_r [N m]', 'yaw_moment_Nm_rms', '.3f'))


def markdown_table(rows: list) -> str:
    """Rows ``((case, law, mode), aggregate)`` as a Markdown table."""
    return runner.markdown_table(('case', 'law', 'mode'), COLUMNS,
                                 (((c, law.upper(), mode), a) for (c, law, mode), a in rows))


def sweep_table(rows: list) -> str:
    """Rows ``((gain, case), aggregate)`` of ``--sweep`` as a Markdown table."""
    return runner.markdown_table(('gain k [1/s^2]', 'case'), LANDING_COLUMNS[1:],
                                 (((f'{g:g}', c), a) for (g, c), a in rows))


def gain(text: str) -> float:
    """``--gains``: a finite adaptation gain >= 0 [1/s^2]."""
    value = cli.finite_float(text)
    if value < 0.0:
        raise argparse.ArgumentTypeError(f'{value}: must be >= 0')
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser('bench_guidance_modes', DESCRIPTION, cli.BENCH_EXIT_CODES)
    parser.add_argument('--seeds', nargs='+', type=cli.seed, default=None,
                        help='seeds (default: 1-5; with --sweep 1-3)')
    parser.add_argument('--cases', nargs='+', default=list(CASES), choices=list(CASES))
    parser.add_argument('--laws', nargs='+', default=list(LAWS), choices=LAWS)
    parser.add_argument('--modes', nargs='+', default=list(MODES), choices=MODES)
    parser.add_argument('--sweep', action='store_true',
                        help='sweep the integral gain instead (ADRC, n1/n2 currents)')
    parser.add_argument('--gains', nargs='+', type=gain,
                        default=[0.0, 0.003, 0.006, 0.012, 0.024], metavar='K',
                        help='adaptation gains of --sweep [1/s^2]')
    parser.add_argument('--jobs', type=cli.positive_int, default=default_jobs(),
                        help='worker processes (default: 2, or the cores if fewer)')
    parser.add_argument('--json', metavar='PATH', help='also write every run and row here')
    parser.add_argument('--page', action='store_true',
                        help='also write the table to doc/results/guidance_modes.md')
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    if not cli.output_file_ok(args.json, '--json', 'bench_guidance_modes'):
        return cli.EXIT_USAGE
    keys, cases = [], []
    if args.sweep:
        seeds = args.seeds or [1, 2, 3]
        for gain in args.gains:
            for case in SWEEP_CASES:
                scenario, extra, limit = case_overrides(case)
                for seed in seeds:
                    keys.append((gain, case))
                    cases.append((scenario, seed, tuple(
                        algorithm_overrides('adrc') + extra
                        + ['guidance.mode=integral', f'guidance.integral.gain={gain!r}']),
                        limit))
    else:
        seeds = args.seeds or [1, 2, 3, 4, 5]
        for case in args.cases:
            scenario, extra, limit = case_overrides(case)
            for law in args.laws:
                for mode in args.modes:
                    for seed in seeds:
                        keys.append((case, law, mode))
                        cases.append((scenario, seed, tuple(
                            algorithm_overrides(law) + extra + [f'guidance.mode={mode}']),
                            limit))
    try:
        results, grouped, wall = runner.run_grouped(keys, cases, args.jobs)
    except ValueError as exc:
        print(f'bench_guidance_modes: {exc}', file=sys.stderr)
        return 2
    rows = [(key, aggregate(runs)) for key, runs in grouped.items()]
    print(sweep_table(rows) if args.sweep else markdown_table(rows))
    print(f'\n{len(cases)} runs (seeds {seeds}) in {wall:.0f} s wall on {args.jobs} '
          f'processes; in-process, default tracking noise and disturbances.')
    print(runner.command_header('bench_guidance_modes', argv))
    if args.json:
        runner.write_json(args.json, rows, results, wall)
    if args.page and not args.sweep:
        body = (f'{markdown_table(rows)}\n\n{len(cases)} runs, seeds {seeds}, in-process, '
                'default tracking noise and disturbances; cases: the module docstring of '
                '`robcutt_bringup.bench.guidance_modes`.')
        path = results_page.write_page(
            'guidance_modes', "Guidance modes 'paper' and 'integral' under currents",
            results_page.command_text('bench_guidance_modes', argv), body)
        print(f'page: {path}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
