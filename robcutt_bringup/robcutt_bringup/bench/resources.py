"""``ros2 run robcutt_bringup bench_resources``: CPU and memory per node at 20 Hz, real time.

    bench_resources [--scenario paper_n2] [--window 60] [--warmup 10] [--clock realtime]
                    [--record] [--compose] [--baseline DIR]

Starts the graph with the launcher and samples each process's CPU time and resident set from
``/proc`` over ``--window`` s; prints one row per node, the totals and the machine.
``--baseline DIR`` first measures another built work tree (:mod:`.compare`). The table goes
to ``doc/results/bench_resources.md``. The helpers here (``machine()``, ``Launch``) are
shared by the other benchmarks.

Details: doc/performance.md#cpu-and-memory-resources
"""
from __future__ import annotations

import argparse
from importlib import metadata
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

from ament_index_python.packages import get_package_prefix
from robcutt_bringup.run import cli_options as cli
from robcutt_common.isolation import claim_domain_id

CLK_TCK = os.sysconf('SC_CLK_TCK')
NODE_NAMES = ('path_generator', 'guidance', 'surge_controller', 'heading_controller',
              'depth_controller', 'fin_allocation', 'vehicle')


# -- the options of a benchmark that starts the graph -------------------------------------
def add_graph_options(parser: argparse.ArgumentParser, executor: bool = True) -> None:
    """``--compose``, and (``executor``) ``--executor``: see :func:`apply_executor`."""
    if executor:
        from robcutt_ros.node_main import EXECUTORS
        parser.add_argument('--executor', choices=EXECUTORS, default=None,
                            help="nodes' executor (default: robcutt_ros.node_main's)")
    parser.add_argument('--compose', action='store_true',
                        help='bringup --compose: the nodes in one container process')


def apply_executor(args) -> str:
    """Give the nodes ``--executor``; return the note for the printed command.

    The executor goes through ``$ROBCUTT_EXECUTOR``, which the launched nodes inherit; the
    note is '' for the default.
    """
    from robcutt_ros.node_main import EXECUTOR_ENV
    if not args.executor:
        return ''
    os.environ[EXECUTOR_ENV] = args.executor
    return f'  ({EXECUTOR_ENV}={args.executor})'


# -- the machine ------------------------------------------------------------------------
def machine() -> dict:
    model = platform.processor() or 'unknown'
    try:
        with open('/proc/cpuinfo') as f:
            for line in f:
                if line.startswith('model name'):
                    model = line.split(':', 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        rclpy_version = metadata.version('rclpy')
    except metadata.PackageNotFoundError:
        rclpy_version = 'unknown'
    return {'cpu': model, 'cores': os.cpu_count(), 'python': platform.python_version(),
            'rclpy': rclpy_version,
            'rmw': os.environ.get('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp (default)'),
            'kernel': platform.release(),
            'date_utc': time.strftime('%Y-%m-%d %H:%M:%S', time.gmtime()),
            'command': ' '.join([os.path.basename(sys.argv[0]), *sys.argv[1:]]),
            'load_average': list(os.getloadavg())}


def machine_line() -> str:
    """Machine, date, command and load average: the header of every benchmark."""
    m = machine()
    load = m['load_average']
    shared = (' - the machine is busy with other work, so the figures below are '
              'measured under that load' if load[0] > 0.5 * (m['cores'] or 1) else '')
    return (f"machine: {m['cpu']}, {m['cores']} cores, Python {m['python']}, rclpy "
            f"{m['rclpy']}, {m['rmw']}, Linux {m['kernel']}\n"
            f"date: {m['date_utc']} UTC\n"
            f"command: {m['command']}\n"
            f'load average: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} (1, 5, 15 min) on '
            f"{m['cores']} cores{shared}")


# -- /proc ------------------------------------------------------------------------------
def cpu_seconds(pid: int) -> tuple[float, float]:
    """(user, system) CPU seconds of process ``pid`` so far, all its threads."""
    with open(f'/proc/{pid}/stat') as f:
        # The command name (field 2) may hold spaces; it ends at the last ')'.
        fields = f.read().rsplit(')', 1)[1].split()
    return int(fields[11]) / CLK_TCK, int(fields[12]) / CLK_TCK


def memory_kib(pid: int) -> dict:
    out = {}
    with open(f'/proc/{pid}/status') as f:
        for line in f:
            key, _, value = line.partition(':')
            if key in ('VmRSS', 'VmHWM'):
                out[key] = int(value.split()[0])
    return out


# -- a launcher run ---------------------------------------------------------------------
class Launch:
    """``bringup`` as a child process on a domain this benchmark holds.

    The domain is claimed here (``robcutt_common.isolation``) and passed with
    ``--domain-id``, so a probe in this process can join the same graph.
    """

    def __init__(self, args: list, run_dir: str | None = None, baseline: str | None = None):
        self.domain_id = claim_domain_id()
        self.baseline = baseline
        self.run_dir = run_dir or tempfile.mkdtemp(prefix='robcutt-bench-')
        exe = os.path.join(get_package_prefix('robcutt_bringup'), 'lib', 'robcutt_bringup',
                           'bringup')
        self.cmd = [exe, *args, '--run-dir', self.run_dir, '--domain-id',
                    str(self.domain_id), '--quiet', '--json']
        self.process: subprocess.Popen | None = None
        self.wall0 = None

    def env(self) -> dict:
        env = dict(os.environ)
        env['ROS_DOMAIN_ID'] = str(self.domain_id)
        env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
        env.pop('ROS_LOCALHOST_ONLY', None)
        return env

    def start(self) -> None:
        self.wall0 = time.monotonic()
        cmd = self.cmd
        if self.baseline:         # that tree's bringup, in its own environment
            from robcutt_bringup.bench.compare import baseline_command
            cmd = baseline_command(self.baseline, 'bringup', self.cmd[1:], self.env())
        self.process = subprocess.Popen(cmd, env=self.env(), stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE, text=True)

    def pids(self, timeout: float = 60.0) -> dict:
        """Node name -> pid, once every node (the vehicle last) was started."""
        path = os.path.join(self.run_dir, 'pids.json')
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f'bringup exited early ({self.process.returncode}):\n'
                                   f'{self.process.stderr.read()}')
            try:
                with open(path) as f:
                    pids = json.load(f)
            except (OSError, ValueError):
                pids = {}
            if 'vehicle' in pids or 'container' in pids:
                return pids
            time.sleep(0.1)
        raise RuntimeError(f'no vehicle (or container) in {path} within {timeout} s')

    def wait(self, timeout: float | None = None) -> dict | None:
        """Wait for the end of the run; its JSON summary (None if it printed none)."""
        out, err = self.process.communicate(timeout=timeout)
        self.stderr = err
        try:
            return json.loads(out)
        except ValueError:
            return None

    def stop(self) -> None:
        if self.process is not None and self.process.poll() is None:
            self.process.send_signal(2)
            try:
                self.process.communicate(timeout=15)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.communicate()


def measure(pids: dict, window: float) -> dict:
    """CPU (share of one core) over ``window`` s of wall time, and memory, per pid."""
    t0 = time.monotonic()
    start = {name: cpu_seconds(pid) for name, pid in pids.items()}
    time.sleep(window)
    t1 = time.monotonic()
    rows = {}
    for name, pid in pids.items():
        user, system = cpu_seconds(pid)
        mem = memory_kib(pid)
        rows[name] = {'user_pct': 100 * (user - start[name][0]) / (t1 - t0),
                      'system_pct': 100 * (system - start[name][1]) / (t1 - t0),
                      'rss_mib': mem.get('VmRSS', 0) / 1024,
                      'peak_rss_mib': mem.get('VmHWM', 0) / 1024}
        rows[name]['cpu_pct'] = rows[name]['user_pct'] + rows[name]['system_pct']
    return {'window_s': t1 - t0, 'nodes': rows}


def format_table(result: dict) -> str:
    lines = [f"{'process':<20}{'user %':>8}{'sys %':>8}{'CPU %':>8}{'RSS MiB':>9}"
             f"{'peak MiB':>10}"]
    total = {'user_pct': 0.0, 'system_pct': 0.0, 'cpu_pct': 0.0, 'rss_mib': 0.0,
             'peak_rss_mib': 0.0}
    nodes = result['nodes']
    for name in [n for n in NODE_NAMES if n in nodes] + [n for n in nodes
                                                         if n not in NODE_NAMES]:
        r = nodes[name]
        label = name if name in NODE_NAMES else f'({name})'
        lines.append(f"{label:<20}{r['user_pct']:8.2f}{r['system_pct']:8.2f}"
                     f"{r['cpu_pct']:8.2f}{r['rss_mib']:9.1f}{r['peak_rss_mib']:10.1f}")
        if name in NODE_NAMES:
            for key in total:
                total[key] += r[key]
    lines.append(f"{'all 7 nodes':<20}{total['user_pct']:8.2f}{total['system_pct']:8.2f}"
                 f"{total['cpu_pct']:8.2f}{total['rss_mib']:9.1f}"
                 f"{total['peak_rss_mib']:10.1f}")
    result['total'] = total
    return '\n'.join(lines)


def build_parser() -> argparse.ArgumentParser:
    parser = cli.parser('bench_resources', __doc__.splitlines()[0], cli.BENCH_EXIT_CODES)
    parser.add_argument('--scenario', default='paper_n2')
    parser.add_argument('--clock', choices=('realtime', 'lockstep'), default='realtime')
    parser.add_argument('--window', type=cli.positive_float, default=60.0, help='[s] of wall time')
    parser.add_argument('--warmup', type=cli.non_negative_float, default=10.0,
                        help='[s] after the vehicle started, before sampling')
    parser.add_argument('--run-dir', help='launcher run folder (default: a temporary one)')
    add_graph_options(parser, executor=False)
    parser.add_argument('--record', action='store_true',
                        help='bringup --record (into a temporary folder), the recorder '
                             'counted in the total')
    parser.add_argument('--json', action='store_true', help='also print the figures as JSON')
    add_baseline_option(parser)
    return parser


def add_baseline_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--baseline', metavar='DIR',
                        help='first measure the same on this built robcutt work tree (old '
                        'beside new, in one run)')


def main(argv=None) -> int:
    from robcutt_bringup.bench.compare import check_baseline, table, write_results
    args = build_parser().parse_args(argv)
    try:
        baseline = check_baseline(args.baseline)
    except ValueError as exc:
        print(f'bench_resources: {exc}', file=sys.stderr)
        return 2
    print(machine_line())
    columns = []
    for label, tree in ([('baseline', baseline)] if baseline else []) + [('this tree', None)]:
        load = os.getloadavg()[0]
        result = run_once(args, tree)
        if args.json:
            print(json.dumps({'machine': machine(), 'tree': label, **result}, indent=2))
        nodes = result['nodes']
        figures = {'tree': result['process_tree_cpu_pct'], 'load': load,
                   'nodes': result['total']['cpu_pct'] or nodes.get('container', {}).get(
                       'cpu_pct'),
                   **{name: nodes[name]['cpu_pct'] for name in nodes},
                   'launcher_rss': nodes['launcher']['rss_mib']}
        columns.append((f'{label} (load {load:.1f})', figures))
    rows = [('whole process tree, % of a core', 'tree', '.1f'),
            ('the seven nodes (or the container)', 'nodes', '.1f'),
            ('container', 'container', '.1f'), ('recorder', 'recorder', '.1f'),
            ('launcher', 'launcher', '.1f'), ('launcher RSS [MiB]', 'launcher_rss', '.1f')]
    text = (f"{'composed' if args.compose else 'separate processes'}, {args.clock}, "
            f"{args.scenario}{', recorded' if args.record else ''}: CPU over "
            f'{args.window:g} s of wall time after {args.warmup:g} s\n\n'
            + table(columns, rows))
    print(text)
    write_results('bench_resources' + ('_compose' if args.compose else ''),
                  'CPU and memory of the graph at 20 Hz', text)
    return 0


def run_once(args, baseline: str | None) -> dict:
    """Run the graph once (``baseline``: that work tree's) and measure it."""
    # The run must outlast warm-up + window (+ start-up): its time limit is simulated
    # time, wall time in real time.
    limit = args.warmup + args.window + 20.0
    extra = ['--compose'] if args.compose else []
    if args.record:
        extra += ['--record', os.path.join(tempfile.mkdtemp(prefix='robcutt-bench-bag-'),
                                           'bag')]
    launch = Launch(['--scenario', args.scenario, '--clock', args.clock,
                     '--time-limit', f'{limit:.1f}', *extra],
                    args.run_dir and os.path.join(args.run_dir, 'baseline' if baseline
                                                  else 'this_tree'), baseline)
    note = f'  (baseline {baseline})' if baseline else ''
    print(f'command: {" ".join(launch.cmd)}{note}', flush=True)
    launch.start()
    try:
        pids = launch.pids()
        pids['launcher'] = launch.process.pid
        time.sleep(args.warmup)
        alive = launch.process.poll() is None
        result = measure(pids, args.window)
        if not alive or launch.process.poll() is not None:
            print('bench_resources: the run ended inside the window (target reached?); '
                  'the figures are partial', file=sys.stderr)
    finally:
        launch.stop()
    print(f"CPU over {result['window_s']:.1f} s of wall time ({args.clock}, "
          f'{args.scenario}); % of one core')
    print(format_table(result))
    tree = sum(r['cpu_pct'] for r in result['nodes'].values())
    result['process_tree_cpu_pct'] = tree
    target = 12.0 if args.compose else 25.0
    print(f"whole process tree (nodes{', recorder' if args.record else ''}, launcher): "
          f'{tree:.1f} % of one core; target <= {target:.0f} % '
          f"({'composed' if args.compose else 'separate processes'}): "
          f"{'met' if tree <= target else 'MISSED'}")
    return result


if __name__ == '__main__':
    sys.exit(main())
