"""``ros2 run robcutt_bringup bench_lockstep_speed``: lockstep speed through the ROS graph.

    bench_lockstep_speed [--scenario paper_n2] [--executor events|single] [--compose]
                         [--profile DIR] [--baseline DIR] [--json]

Runs ``bringup --scenario paper_n2 --clock lockstep --json`` once and prints how many times
faster than real time it went, the wall time per control step and the CPU seconds all
processes used per step. ``--baseline DIR`` first runs another built work tree
(:mod:`.compare`); ``--profile DIR`` prints where each process's time went. The table goes
to ``doc/results/bench_lockstep_speed[_compose].md``.

Details: doc/performance.md#lockstep-speed-lockstep_speed
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import time

from robcutt_bringup.bench.resources import (add_baseline_option, add_graph_options,
                                             apply_executor, Launch, machine, machine_line)
from robcutt_bringup.run import cli_options as cli
from robcutt_bringup.scenario import load_scenario


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser('bench_lockstep_speed', __doc__.splitlines()[0], cli.BENCH_EXIT_CODES)
    parser.add_argument('--scenario', default='paper_n2')
    add_graph_options(parser)
    parser.add_argument('--profile', metavar='DIR',
                        help='profile every process into DIR (bringup --profile) and print '
                        'where the time goes; slows the run')
    parser.add_argument('--json', action='store_true', help='also print the figures as JSON')
    add_baseline_option(parser)
    return parser


def main(argv=None) -> int:
    from robcutt_bringup.bench.compare import check_baseline, table, write_results
    args = build_parser().parse_args(argv)
    executor_note = apply_executor(args)
    try:
        period = load_scenario(args.scenario).period     # [s] one control step
        if args.profile:
            cli.check_new_folder(args.profile, '--profile', may_exist=True)
        baseline = check_baseline(args.baseline)
    except ValueError as exc:
        print(f'bench_lockstep_speed: {exc}', file=sys.stderr)
        return 2
    print(machine_line())
    columns = []
    for label, tree in ([('baseline', baseline)] if baseline else []) + [('this tree', None)]:
        load = os.getloadavg()[0]
        out = run_once(args, period, tree, executor_note)
        if out is None:
            return 1
        columns.append((f'{label} (load {load:.1f})', out))
    text = (f"{args.scenario} lockstep, {'composed' if args.compose else 'separate processes'}"
            f'{executor_note}\n\n' + table(columns, [
                ('times real time', 'times_real_time', '.1f'),
                ('wall time per step [ms]', 'wall_ms_per_step', '.2f'),
                ('CPU per step, all processes [ms]', 'cpu_ms_per_step', '.2f'),
                ('steps', 'steps', 'd')]))
    print(text)
    if not args.profile:
        write_results('bench_lockstep_speed' + ('_compose' if args.compose else ''),
                      'Lockstep speed through the ROS graph', text)
    return 0


def run_once(args, period: float, baseline: str | None, executor_note: str) -> dict | None:
    """One lockstep run (``baseline``: that work tree's); its figures, None on a failure."""
    launch = Launch(['--scenario', args.scenario, '--clock', 'lockstep',
                     *(['--compose'] if args.compose else []),
                     *(['--profile', args.profile] if args.profile else [])],
                    baseline=baseline)
    print(f'command: {" ".join(launch.cmd)}{executor_note}'
          + (f'  (baseline {baseline})' if baseline else ''), flush=True)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    launch.start()
    summary = launch.wait()
    total_wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if summary is None:
        print(f'bench_lockstep_speed: no summary from bringup:\n{launch.stderr}',
              file=sys.stderr)
        return None
    sim, wall = summary['sim_time_s'], summary['wall_time_s']
    steps = round(sim / period)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    out = {'machine': machine(), 'executor': args.executor or 'default',
           'composed': args.compose,
           'scenario': args.scenario, 'outcome': summary.get('outcome'),
           'sim_time_s': sim, 'wall_time_s': wall, 'times_real_time': sim / wall,
           'steps': steps, 'wall_ms_per_step': 1e3 * wall / steps,
           'cpu_s_all_processes': cpu, 'cpu_ms_per_step': 1e3 * cpu / steps,
           'command_wall_s': total_wall}
    print(f'{args.scenario} lockstep through the graph: {sim:.1f} s simulated in {wall:.1f} s '
          f"wall = {sim / wall:.1f}x real time ({out['outcome']})")
    print(f"  {steps} steps: {out['wall_ms_per_step']:.2f} ms wall and "
          f"{out['cpu_ms_per_step']:.2f} ms CPU (all processes, both cores) per step")
    target = 25 if args.compose else 10
    print(f"  target >= {target}x ({'composed' if args.compose else 'separate processes'}): "
          f"{'met' if sim / wall >= target else 'MISSED'}")
    if args.profile:
        from robcutt_bringup.bench.profile_report import report
        print('profiled run (the figures above are slowed by cProfile); where the time '
              'goes:')
        print(report(args.profile))
    if args.json:
        print(json.dumps(out, indent=2))
    return out


if __name__ == '__main__':
    sys.exit(main())
