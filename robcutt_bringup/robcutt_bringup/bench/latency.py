"""``ros2 run robcutt_bringup bench_latency``: control latency and 20 Hz jitter, real time.

    bench_latency [--cycles 2000] [--scenario paper_n2] [--executor events|single]
                  [--compose] [--fin-only] [--micro] [--baseline DIR] [--json]

Starts the graph in real time with a probe node subscribed to every message of the control
chain and prints, from the DDS source and reception timestamps, the pose-to-``fin_command``
latency (p50, p99, max), the time of each hop and the jitter of the 20 Hz beat; ``--micro``
splits a node's time into serialisation, compute and executor. ``--baseline DIR`` measures
another built work tree first (:mod:`.compare`). The table goes to
``doc/results/bench_latency[_compose].md``.

Details: doc/performance.md#control-latency-latency
"""
from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import time

import numpy as np

from robcutt_bringup.bench.resources import add_graph_options
from robcutt_bringup.run import cli_options as cli
from robcutt_common.control_rate import CONTROL_PERIOD
from robcutt_common.conversions import seconds_to_ns

PERIOD_NS = seconds_to_ns(CONTROL_PERIOD)   # [ns] the control period
HOPS = ('pose', 'setpoint', 'surge', 'heading', 'depth', 'fin')


def percentiles(values_ms) -> dict:
    a = np.asarray(values_ms, dtype=float)
    if a.size == 0:
        return {'n': 0, 'p50_ms': math.nan, 'p99_ms': math.nan, 'max_ms': math.nan,
                'mean_ms': math.nan}
    return {'n': int(a.size), 'p50_ms': float(np.percentile(a, 50)),
            'p99_ms': float(np.percentile(a, 99)), 'max_ms': float(a.max()),
            'mean_ms': float(a.mean())}


def analyse(records: dict, skip: int = 40) -> dict:
    """Latency, per-hop times and jitter from the probe's records.

    ``records``: stamp [ns] -> {hop: (source_ns, received_ns)}; ``skip``: the first
    stamps with a fin command (start-up) left out.
    """
    stamps = sorted(s for s, r in records.items() if 'fin' in r)[skip:]
    lat, lat_pub = [], []
    hop_times = {k: [] for k in ('vehicle timer lateness', 'DDS pose', 'guidance',
                                 'DDS setpoint', 'controllers (slowest)', 'DDS efforts',
                                 'fin_allocation', 'DDS fin_command')}
    for s in stamps:
        r = records[s]
        fin_src, fin_rcv = r['fin']
        lat.append((fin_rcv - s) * 1e-6)
        if not all(k in r for k in HOPS):
            continue
        pose_src, pose_rcv = r['pose']
        sp_src, sp_rcv = r['setpoint']
        eff_src = max(r[k][0] for k in ('surge', 'heading', 'depth'))
        eff_rcv = max(r[k][1] for k in ('surge', 'heading', 'depth'))
        lat_pub.append((fin_rcv - pose_src) * 1e-6)
        for key, value in (('vehicle timer lateness', pose_src - s),
                           ('DDS pose', pose_rcv - pose_src),
                           ('guidance', sp_src - pose_rcv),
                           ('DDS setpoint', sp_rcv - sp_src),
                           ('controllers (slowest)', eff_src - sp_rcv),
                           ('DDS efforts', eff_rcv - eff_src),
                           ('fin_allocation', fin_src - eff_rcv),
                           ('DDS fin_command', fin_rcv - fin_src)):
            hop_times[key].append(value * 1e-6)
    # Jitter: inter-arrival of the fin commands of consecutive poses (poses stamped with
    # the wall time of the vehicle's tick; a gap of 1.5 periods or more is a lost pose).
    dt, gaps = [], 0
    for a, b in zip(stamps, stamps[1:]):
        if b - a < 1.5 * PERIOD_NS:
            dt.append((records[b]['fin'][1] - records[a]['fin'][1]) * 1e-6)
        else:
            gaps += 1
    dev = [abs(d - PERIOD_NS * 1e-6) for d in dt]
    jitter = {'n': len(dt), 'mean_ms': statistics.fmean(dt) if dt else math.nan,
              'std_ms': statistics.pstdev(dt) if dt else math.nan,
              'max_dev_ms': max(dev) if dev else math.nan, 'gaps': gaps}
    return {'cycles': len(stamps), 'latency': percentiles(lat),
            'latency_from_publish': percentiles(lat_pub),
            'hops': {k: percentiles(v) for k, v in hop_times.items()}, 'jitter': jitter}


def make_probe(namespace: str):
    """Return a node recording (source, received) DDS timestamps of the control chain."""
    from geometry_msgs.msg import PoseStamped, WrenchStamped
    from rclpy.node import Node

    from robcutt_common import topics
    from robcutt_msgs.msg import FinCommand, GuidanceSetpoint
    from robcutt_ros import qos

    class Probe(Node):
        def __init__(self):
            super().__init__('latency_probe', namespace=namespace)
            self.records: dict = {}
            for hop, msg_type, topic in (
                    ('pose', PoseStamped, topics.POSE),
                    ('setpoint', GuidanceSetpoint, topics.SETPOINT),
                    ('surge', WrenchStamped, topics.SURGE_EFFORT),
                    ('heading', WrenchStamped, topics.HEADING_EFFORT),
                    ('depth', WrenchStamped, topics.DEPTH_EFFORT),
                    ('fin', FinCommand, topics.FIN_COMMAND)):
                if self.fin_only and hop not in ('fin',):
                    continue
                self.create_subscription(msg_type, topic,
                                         lambda m, info, h=hop: self._on(h, m, info),
                                         qos.CONTROL)

        fin_only = False

        def _on(self, hop, msg, info) -> None:
            st = msg.header.stamp
            stamp = st.sec * 1_000_000_000 + st.nanosec
            self.records.setdefault(stamp, {}).setdefault(
                hop, (info['source_timestamp'], info['received_timestamp']))

    return Probe


def run_graph(args, baseline: str | None = None) -> tuple[dict, dict | None, str]:
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    from robcutt_bringup.bench.resources import Launch, apply_executor

    executor_note = apply_executor(args)
    warmup = 5.0
    limit = args.cycles * PERIOD_NS * 1e-9 + warmup + 5.0
    launch = Launch(['--scenario', args.scenario, '--clock', 'realtime',
                     '--time-limit', f'{limit:.1f}', *(['--compose'] if args.compose else [])],
                    baseline=baseline)
    os.environ['ROS_DOMAIN_ID'] = str(launch.domain_id)
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    rclpy.init(args=[])
    Probe = make_probe('/robcutt')
    Probe.fin_only = args.fin_only
    probe = Probe()
    executor = SingleThreadedExecutor()
    executor.add_node(probe)
    print(f'command: {" ".join(launch.cmd)}{executor_note}', flush=True)
    launch.start()
    try:
        deadline = time.monotonic() + limit + 60.0
        while launch.process.poll() is None and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.1)
            done = sum(1 for r in probe.records.values() if 'fin' in r)
            if done >= args.cycles + 60:
                break
    finally:
        launch.stop()
        for _ in range(10):
            executor.spin_once(timeout_sec=0.01)
        records = probe.records
        probe.destroy_node()
        rclpy.try_shutdown()
    return records, None, ' '.join(launch.cmd)


# -- micro-benchmarks -----------------------------------------------------------------
def _timeit(fn, n: int) -> float:
    """Median of 5 batches, [us] per call."""
    batches = []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        batches.append((time.perf_counter() - t0) / n * 1e6)
    return statistics.median(batches)


def micro(scenario_name: str) -> dict:
    from geometry_msgs.msg import PoseStamped, WrenchStamped
    from nav_msgs.msg import Odometry
    from rclpy.serialization import deserialize_message, serialize_message

    from robcutt_bringup import closed_loop
    from robcutt_bringup.scenario import load_scenario
    from robcutt_msgs.msg import ControllerState, FinCommand, GuidanceSetpoint

    out = {'serialize_deserialize_us': {}, 'compute_us': {}}
    for msg_type in (PoseStamped, Odometry, GuidanceSetpoint, WrenchStamped,
                     ControllerState, FinCommand):
        msg = msg_type()
        data = serialize_message(msg)
        out['serialize_deserialize_us'][msg_type.__name__] = {
            'serialize': _timeit(lambda: serialize_message(msg), 2000),
            'deserialize': _timeit(lambda: deserialize_message(data, msg_type), 2000),
            'bytes': len(data)}
    scenario = load_scenario(scenario_name, [])
    vehicle = closed_loop.make_vehicle(scenario, scenario.seed)
    meas = vehicle.measure()
    helix = closed_loop.make_helix(scenario, meas).helix
    stack = closed_loop.ControlStack.from_scenario(scenario, helix)
    g = stack.guidance.update(meas.x, meas.y, meas.z)
    out['compute_us'] = {
        'guidance (LOS)': _timeit(lambda: stack.guidance.update(meas.x, meas.y, meas.z), 500),
        'surge ADRC': _timeit(lambda: stack.surge.controller.update(g.surge_speed, meas.u),
                              2000),
        'heading ADRC': _timeit(lambda: stack.heading.controller.update(g.psi_d, meas.psi),
                                2000),
        'depth ADRC': _timeit(lambda: stack.depth.controller.update(g.z_d, meas.z), 2000),
        'fin allocation (fuzzy)': _timeit(
            lambda: stack.allocation.allocator.allocate(0.01, 0.001, 0.01), 500),
    }
    out['executor_dispatch_us'] = executor_dispatch()
    return out


def executor_dispatch(n: int = 2000) -> dict:
    """Executor cost per message: a publisher and a subscriber in one process.

    Times ``publish`` + ``spin_once`` until the callback ran, per message, for the
    SingleThreadedExecutor and the EventsExecutor (DDS delivery within one process
    included in both, so the difference is the executor's).
    """
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.experimental import EventsExecutor
    from geometry_msgs.msg import WrenchStamped

    from robcutt_ros import qos

    result = {}
    for name, make in (('SingleThreadedExecutor', SingleThreadedExecutor),
                       ('EventsExecutor', EventsExecutor)):
        context = Context()
        rclpy.init(args=[], context=context)
        try:
            node = rclpy.create_node(f'dispatch_{name.lower()}', context=context)
            executor = make(context=context)
            executor.add_node(node)
            got = []
            pub = node.create_publisher(WrenchStamped, f'bench_dispatch_{os.getpid()}',
                                        qos.CONTROL)
            node.create_subscription(WrenchStamped, f'bench_dispatch_{os.getpid()}',
                                     got.append, qos.CONTROL)
            # Timers that never fire, as in a node with a watchdog and a time source.
            node.create_timer(100.0, lambda: None)
            msg = WrenchStamped()
            for _ in range(50):
                pub.publish(msg)
                executor.spin_once(timeout_sec=0.1)
            got.clear()
            t0 = time.perf_counter()
            for i in range(n):
                pub.publish(msg)
                while len(got) <= i:
                    executor.spin_once(timeout_sec=0.1)
            result[name] = (time.perf_counter() - t0) / n * 1e6
            executor.shutdown()
            node.destroy_node()
        finally:
            rclpy.try_shutdown(context=context)
    return result


# -- output ---------------------------------------------------------------------------
def format_result(res: dict) -> str:
    lat, jit = res['latency'], res['jitter']
    lines = [f"control latency, pose stamp -> fin_command received, {res['cycles']} cycles:",
             f"  p50 {lat['p50_ms']:.2f} ms  p99 {lat['p99_ms']:.2f} ms  "
             f"max {lat['max_ms']:.2f} ms  (mean {lat['mean_ms']:.2f} ms)",
             f"  target p99 <= {res['target_p99_ms']} ms: "
             f"{'met' if lat['p99_ms'] <= res['target_p99_ms'] else 'MISSED'}"]
    lp = res['latency_from_publish']
    if lp['n']:
        lines.append(f"  from the pose's publication (without the vehicle timer's lateness):"
                     f" p50 {lp['p50_ms']:.2f}  p99 {lp['p99_ms']:.2f}  "
                     f"max {lp['max_ms']:.2f} ms")
        lines.append('per hop [ms]:          p50     p99     max    mean')
        for name, h in res['hops'].items():
            lines.append(f"  {name:<22}{h['p50_ms']:6.2f}  {h['p99_ms']:6.2f}  "
                         f"{h['max_ms']:6.2f}  {h['mean_ms']:6.2f}")
    lines.append(f"jitter of the 20 Hz beat at fin_command ({jit['n']} intervals, "
                 f"{jit['gaps']} gaps from dropped samples): mean {jit['mean_ms']:.3f} ms, "
                 f"std {jit['std_ms']:.3f} ms, max deviation {jit['max_dev_ms']:.3f} ms")
    return '\n'.join(lines)


def format_micro(m: dict) -> str:
    lines = ['serialisation in rclpy [us per message]:  serialize  deserialize  bytes']
    for name, v in m['serialize_deserialize_us'].items():
        lines.append(f"  {name:<24}{v['serialize']:10.1f}{v['deserialize']:12.1f}"
                     f"{v['bytes']:8d}")
    lines.append('pure algorithm per call [us]:')
    for name, v in m['compute_us'].items():
        lines.append(f'  {name:<28}{v:10.1f}')
    lines.append('executor: publish + dispatch of one message in-process [us]:')
    for name, v in m['executor_dispatch_us'].items():
        lines.append(f'  {name:<28}{v:10.1f}')
    return '\n'.join(lines)


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser('bench_latency', __doc__.splitlines()[0], cli.BENCH_EXIT_CODES)
    parser.add_argument('--cycles', type=cli.positive_int, default=2000,
                        help='control cycles to measure')
    parser.add_argument('--scenario', default='paper_n2',
                        help='scenario (paper_n2 lasts ~260 s, long enough for 2000 cycles)')
    add_graph_options(parser)
    parser.add_argument('--fin-only', action='store_true',
                        help='probe fin_command only (no per-hop breakdown)')
    parser.add_argument('--micro', action='store_true',
                        help='also run the in-process micro-benchmarks')
    parser.add_argument('--json', action='store_true', help='also print the figures as JSON')
    from robcutt_bringup.bench.resources import add_baseline_option
    add_baseline_option(parser)
    return parser


def main(argv=None) -> int:
    from robcutt_bringup.bench.resources import machine, machine_line

    from robcutt_bringup.bench.compare import check_baseline, table, write_results
    args = build_parser().parse_args(argv)
    try:
        baseline = check_baseline(args.baseline)
    except ValueError as exc:
        print(f'bench_latency: {exc}', file=sys.stderr)
        return 2
    print(machine_line(), flush=True)
    columns, res = [], None
    for label, tree in ([('baseline', baseline)] if baseline else []) + [('this tree', None)]:
        load = os.getloadavg()[0]
        res = measure(args, tree)
        if res['cycles'] == 0:
            return 1
        lat, jit = res['latency'], res['jitter']
        columns.append((f'{label} (load {load:.1f})', {
            'p50': lat['p50_ms'], 'p99': lat['p99_ms'], 'max': lat['max_ms'],
            'jitter': jit['std_ms'], 'cycles': res['cycles']}))
    text = (f"pose stamp -> fin_command, {'composed' if args.compose else 'separate processes'}"
            ', real time\n\n' + table(columns, [
                ('p50 [ms]', 'p50', '.2f'), ('p99 [ms]', 'p99', '.2f'),
                ('max [ms]', 'max', '.2f'), ('jitter std at fin_command [ms]', 'jitter', '.2f'),
                ('cycles', 'cycles', 'd')]))
    print(text)
    write_results('bench_latency' + ('_compose' if args.compose else ''),
                  'Control latency in real time', text)
    out = {'machine': machine(), 'executor': args.executor or 'default', **res}
    if args.micro:
        out['micro'] = micro(args.scenario)
        print(format_micro(out['micro']))
    if args.json:
        print(json.dumps(out, indent=2))
    return 0


def measure(args, baseline: str | None) -> dict:
    """One real-time run (``baseline``: that work tree's graph); its figures, printed."""
    records, _, _ = run_graph(args, baseline)
    res = analyse(records)
    res['composed'] = args.compose
    res['target_p99_ms'] = 2.0 if args.compose else 8.0
    if res['cycles'] < args.cycles:
        print(f'bench_latency: only {res["cycles"]} cycles measured', file=sys.stderr)
    print(format_result(res))
    return res


if __name__ == '__main__':
    sys.exit(main())
