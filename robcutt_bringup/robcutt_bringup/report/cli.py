"""``ros2 run robcutt_bringup report BAG [--out DIR]``: figures and metrics of a run.

Writes into DIR (default ``<BAG>_report`` beside the bag):

* ``path_3d.png``, ``path_error.png``, ``body_velocity.png``, ``fin_parameters.png``
  (the paper's Figs. 9-12 / 14-17, see :mod:`.figures`);
* ``metrics.json`` and ``metrics.md``: :func:`robcutt_bringup.analysis.metrics.summarize` of the
  ground truth (else the tracked pose) against the helix of the ``helical_path``
  message, the same code as ``simulate`` and ``bringup``.
"""
from __future__ import annotations

import json
import os
import struct
import sys

from robcutt_bringup.analysis.metrics import fin_limits_of, FIN_NAMES, path_error_series, summarize
from robcutt_bringup.report.extract import load_run, ReportError, RunSeries
from robcutt_bringup.run import cli_options as cli
from robcutt_bringup.scenario import MetricsParams

_DEFAULT_METRICS = MetricsParams()


def default_fin_limits() -> dict:
    """Return the fin driver's limits of the installed vehicle file.

    That is ``robcutt_sim``'s ``config/vehicle.yaml``: a bag does not carry the vehicle's
    parameters.
    """
    from robcutt_sim.defaults import vehicle_section
    return fin_limits_of(vehicle_section('fins'))


def compute_metrics(run: RunSeries, threshold: float, dwell: float) -> dict:
    """Return the run's metrics: ``summarize`` at the position samples."""
    return summarize(run.helix, run.position.t, run.position.values, run.efforts,
                     run.fins_at_samples(), run.reached, threshold, dwell,
                     default_fin_limits(), _DEFAULT_METRICS.approach_within)


def helix_dict(run: RunSeries) -> dict:
    h = run.helix
    return {'axis': list(h.axis), 'radius': h.radius, 'start': list(h.start),
            'alpha': h.alpha, 'turns': h.turns, 'handedness': h.handedness,
            'height': h.height, 'total_angle': h.total_angle, 'end': list(h.end_point)}


def markdown(report: dict) -> str:
    m = report['metrics']

    def fmt(value, unit=''):
        if value is None:
            return '-'
        if isinstance(value, bool):
            return 'yes' if value else 'no'
        return f'{value:.4g}{unit}'

    rows = [
        ('landed', fmt(m['landed'])),
        ('landing time', fmt(m['landing_time_s'], ' s')),
        ('max error after landing', fmt(m['max_error_after_landing_m'], ' m')),
        ('RMS error after landing', fmt(m['rms_error_after_landing_m'], ' m')),
        ('initial error', fmt(m['initial_error_m'], ' m')),
        ('final distance to the target', fmt(m['final_distance_m'], ' m')),
        ('target reached', fmt(m['reached'])),
        ('landing rule', f"error < {m['landing_threshold_m']:g} m for "
                         f"{m['landing_dwell_s']:g} s"),
        ('surge force RMS', fmt(m['effort']['surge_force_N']['rms'], ' N')),
        ('yaw moment RMS', fmt(m['effort']['yaw_moment_Nm']['rms'], ' N m')),
        ('heave force RMS', fmt(m['effort']['heave_force_N']['rms'], ' N')),
        ('left fin frequency mean', fmt(m['fins']['freq_left_hz']['mean'], ' Hz')),
        ('right fin frequency mean', fmt(m['fins']['freq_right_hz']['mean'], ' Hz')),
        ('fin deflection, largest magnitude', fmt(m['fins']['deflection_rad']['max_abs'], ' rad')),
        (f"largest error after first within {m['approach']['within_m']:g} m",
         fmt(m['approach']['max_error_after_first_within_m'], ' m')),
    ]
    activity = m.get('fin_activity') or {}
    for part, label in (('whole_run', 'run'), ('after_landing', 'after landing')):
        for name in FIN_NAMES:
            a = (activity.get(part) or {}).get(name)
            if a is None:
                continue
            frac = a['at_limit_fraction']
            rows.append((f'{name}: time at a limit, {label}',
                         '-' if frac is None else f'{100.0 * frac:.1f} %'))
            unit = ' Hz/s' if name.startswith('freq') else ' rad/s'
            rows.append((f'{name}: total variation per second, {label}',
                         fmt(a['tv_per_s'], unit)))
    lines = [f"# Path-following report: {os.path.basename(report['bag'])}", '',
             f"{report['samples']} samples over {report['duration_s']:.2f} s; "
             + ', '.join(f'{role} from `{topic}`'
                         for role, topic in sorted(report['sources'].items())), '',
             '| metric | value |', '|---|---|']
    lines += [f'| {k} | {v} |' for k, v in rows]
    lines += ['', 'Figures: ' + ', '.join(f'`{f}`' for f in report['figures']), '']
    return '\n'.join(lines)


def read_bag(bag: str) -> RunSeries:
    """``load_run`` with every way a file can fail to be a bag turned into ReportError."""
    from mcap.exceptions import McapError
    try:
        return load_run(bag)
    except ReportError:
        raise
    except (McapError, struct.error, EOFError) as exc:
        raise ReportError(f'{bag}: not a readable MCAP bag ({type(exc).__name__}: '
                          f'{str(exc) or "truncated"})') from None
    except OSError as exc:
        raise ReportError(f'{bag}: cannot read ({exc.strerror or exc})') from None


def make_report(bag: str, out_dir: str, threshold: float, dwell: float) -> dict:
    """Write figures, ``metrics.json`` and ``metrics.md``; returns the JSON object."""
    from robcutt_bringup.report.figures import write_figures   # matplotlib only here

    run = read_bag(bag)
    metrics = compute_metrics(run, threshold, dwell)
    errors = path_error_series(run.helix, run.position.values)
    figures = write_figures(run, errors, out_dir, threshold, metrics['landing_time_s'],
                            metrics['fin_activity'])
    report = {
        'bag': os.path.abspath(bag),
        'sources': run.sources,
        'samples': len(run.position),
        'duration_s': float(run.position.t[-1] - run.position.t[0]),
        'helix': helix_dict(run),
        'metrics': metrics,
        'figures': [os.path.basename(f) for f in figures],
    }
    with open(os.path.join(out_dir, 'metrics.json'), 'w', encoding='utf-8') as stream:
        json.dump(report, stream, indent=2)
        stream.write('\n')
    with open(os.path.join(out_dir, 'metrics.md'), 'w', encoding='utf-8') as stream:
        stream.write(markdown(report))
    return report


def parse_args(argv=None):
    parser = cli.parser('report', 'report: figures (paper Figs. 9-12/14-17) and '
                        'path-following metrics of a recorded robcutt bag.\n\n'
                        '    ros2 run robcutt_bringup report BAG [--out DIR]\n\n'
                        'Writes path_3d.png, path_error.png, body_velocity.png, '
                        'fin_parameters.png,\nmetrics.json and metrics.md into DIR.',
                        cli.REPORT_EXIT_CODES)
    parser.add_argument('bag', help='bag folder written by the recorder (or its .mcap file)')
    parser.add_argument('--out', help='output folder (default: <bag>_report)')
    parser.add_argument('--landing-threshold', type=cli.finite_float,
                        default=_DEFAULT_METRICS.landing_threshold,
                        help='path error under which the vehicle counts as landed [m]')
    parser.add_argument('--landing-dwell', type=cli.finite_float,
                        default=_DEFAULT_METRICS.landing_dwell,
                        help='time the error must stay under the threshold [s]')
    args = parser.parse_args(argv)
    if not os.path.exists(args.bag):
        parser.error(f'{args.bag}: no such bag')
    try:
        MetricsParams(landing_threshold=args.landing_threshold, landing_dwell=args.landing_dwell)
    except ValueError as exc:
        parser.error(str(exc))
    if args.out is None:
        args.out = os.path.abspath(args.bag).rstrip(os.sep) + '_report'
    try:
        cli.check_new_folder(args.out, '--out', may_exist=True)
    except ValueError as exc:
        parser.error(str(exc))
    return args


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        report = make_report(args.bag, args.out, args.landing_threshold, args.landing_dwell)
    except (ReportError, ValueError, OSError) as exc:   # missing data, unfinished bag, no file
        print(f'report: {exc}', file=sys.stderr)
        return 2
    print(f"report: {len(report['figures'])} figures, metrics.json and metrics.md in "
          f'{args.out}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
