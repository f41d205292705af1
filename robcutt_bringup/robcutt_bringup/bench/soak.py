"""``ros2 run robcutt_bringup bench_soak``: a long real-time run, its deadlines and memory.

    bench_soak [--duration 300] [--busy-loops 2] [--warmup 20] [--sample 10]
               [--scenario paper_n2] [--compose] [--record] [--baseline DIR] [--json]

Runs the graph in real time beside ``--busy-loops`` CPU hogs for ``--duration`` s of wall
time, samples the launcher's resident set and reads the summary's deadlines (late steps,
safe outputs from stale input: ``robcutt_sim.deadlines``). ``--baseline DIR`` first runs
another built work tree. The table goes to ``doc/results/bench_soak.md``.

Details: doc/performance.md#the-soak-soak
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time

from robcutt_bringup.bench.resources import (add_baseline_option, add_graph_options, Launch,
                                             machine, machine_line, memory_kib)
from robcutt_bringup.run import cli_options as cli

SECONDS_PER_TURN = 100.0     # [s] a turn of the paper's helix at its surge speed, at least


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser('bench_soak', __doc__.splitlines()[0], cli.BENCH_EXIT_CODES)
    parser.add_argument('--duration', type=cli.positive_float, default=300.0,
                        help='[s] of wall time the run lasts')
    parser.add_argument('--busy-loops', type=cli.non_negative_int, default=2,
                        help='CPU hogs (yes > /dev/null) beside the run')
    parser.add_argument('--warmup', type=cli.non_negative_float, default=20.0,
                        help='[s] after the vehicle started before the first RSS sample')
    parser.add_argument('--sample', type=cli.positive_float, default=10.0,
                        help='[s] between RSS samples')
    parser.add_argument('--scenario', default='paper_n2')
    parser.add_argument('--record', action='store_true', help='bringup --record too')
    parser.add_argument('--json', action='store_true', help='also print the figures as JSON')
    add_graph_options(parser)
    add_baseline_option(parser)
    return parser


def run_once(args, baseline: str | None) -> dict:
    """One soak run (``baseline``: that work tree's); its figures."""
    import tempfile
    turns = math.ceil((args.duration + args.warmup) / SECONDS_PER_TURN) + 2
    extra = (['--compose'] if args.compose else []) + (
        ['--record', os.path.join(tempfile.mkdtemp(prefix='robcutt-soak-bag-'), 'bag')]
        if args.record else [])
    launch = Launch(['--scenario', args.scenario, '--clock', 'realtime', '--time-limit',
                     f'{args.duration + args.warmup + 600:.0f}', '--set',
                     f'path_generator.turns={turns}', *extra], baseline=baseline)
    note = f'  (baseline {baseline})' if baseline else ''
    print(f'command: {" ".join(launch.cmd)}{note}', flush=True)
    hogs = [subprocess.Popen(['yes'], stdout=subprocess.DEVNULL)
            for _ in range(args.busy_loops)]
    samples, load = [], []
    try:
        launch.start()
        launch.pids()
        time.sleep(args.warmup)
        end = time.monotonic() + args.duration
        while time.monotonic() < end and launch.process.poll() is None:
            samples.append(memory_kib(launch.process.pid).get('VmRSS', 0) / 1024)
            load.append(os.getloadavg()[0])
            time.sleep(min(args.sample, max(0.0, end - time.monotonic())))
        ended_early = launch.process.poll() is not None
        if not ended_early:
            launch.process.send_signal(2)
        summary = launch.wait(timeout=120)
    finally:
        for hog in hogs:
            hog.kill()
            hog.wait()
        launch.stop()
    d = (summary or {}).get('deadlines') or {}
    return {'rss_first_mib': samples[0] if samples else None,
            'rss_last_mib': samples[-1] if samples else None,
            'rss_max_mib': max(samples) if samples else None,
            'rss_drift_mib': samples[-1] - samples[0] if samples else None,
            'samples': len(samples), 'load_mean': sum(load) / len(load) if load else None,
            'steps': d.get('steps'), 'late_steps': d.get('late_steps'),
            'late_pct': None if not d else 100.0 * d['late_fraction'],
            'stale_safe_outputs': d.get('stale_safe_outputs'),
            'ended_early': ended_early, 'outcome': (summary or {}).get('outcome')}


def main(argv=None) -> int:
    from robcutt_bringup.bench.compare import check_baseline, table, write_results
    args = build_parser().parse_args(argv)
    try:
        baseline = check_baseline(args.baseline)
    except ValueError as exc:
        print(f'bench_soak: {exc}', file=sys.stderr)
        return 2
    print(machine_line())
    columns = []
    for label, tree in ([('baseline', baseline)] if baseline else []) + [('this tree', None)]:
        out = run_once(args, tree)
        if out['ended_early']:
            print(f'bench_soak: the {label} run ended before --duration '
                  f"({out['outcome']}); the figures are partial", file=sys.stderr)
        if args.json:
            print(json.dumps({'machine': machine(), 'tree': label, **out}, indent=2))
        columns.append((f"{label} (load {out['load_mean'] or 0:.1f})", out))
    text = (f'{args.duration:g} s real time, {args.scenario}, '
            f"{'composed' if args.compose else 'separate processes'}, beside "
            f'{args.busy_loops} busy loops\n\n' + table(columns, [
                ('launcher RSS first sample [MiB]', 'rss_first_mib', '.1f'),
                ('launcher RSS last sample [MiB]', 'rss_last_mib', '.1f'),
                ('launcher RSS drift, last - first [MiB]', 'rss_drift_mib', '.1f'),
                ('launcher RSS max [MiB]', 'rss_max_mib', '.1f'),
                ('steps', 'steps', 'd'), ('late steps', 'late_steps', 'd'),
                ('late steps [%]', 'late_pct', '.2f'),
                ('safe outputs from stale input', 'stale_safe_outputs', 'd'),
                ('mean load average during the run', 'load_mean', '.1f')]))
    print(text)
    write_results('bench_soak' + ('_compose' if args.compose else ''),
                  "A long real-time run: deadlines and the launcher's memory", text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
