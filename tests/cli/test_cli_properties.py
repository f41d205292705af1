"""Property test of every command-line entry point with generated bad inputs (issue 22).

Hypothesis generates bad inputs of the kinds the issue found: non-finite, mistyped,
unknown and out-of-range parameters, malformed overrides, scenario files nested too
deep, anchor bombs, duplicate keys, empty files, bad flags and output paths; bad
namespaces, domain ids and sweep limits; damaged bags; malformed ``--ros-args``, remaps
and parameter files for each node. Every one must give the documented exit code 2, no
traceback and one line under 1 kB on stderr, and start nothing.

Most cases run in this process through each command's ``main(argv)`` (stderr captured;
a node stops before ``rclpy.init``), derandomized, so the suite stays fast and the same
every run; a fixed sample runs through the real executables, and checks that no node
process is left behind.
"""
from __future__ import annotations

import contextlib
import dataclasses
import io
import os
import shutil
import signal
import string
import subprocess

from hypothesis import given, HealthCheck, settings, strategies as st
import pytest

from robcutt_bringup.graph_nodes import GRAPH
from robcutt_bringup.launch.processes import executable_path
from robcutt_common import stop_signals
from robcutt_common.spec import flatten, nested_type

pytestmark = pytest.mark.slow

MESSAGE_LIMIT = 1000       # [bytes] of stderr
SETTINGS = {'deadline': None, 'derandomize': True, 'database': None,
            'suppress_health_check': [HealthCheck.too_slow, HealthCheck.data_too_large]}
COUNTS: dict = {}           # entry point -> generated cases checked


# --- what the parameters are ------------------------------------------------------------

def _fields(cls, prefix: str = '') -> dict:
    """Dotted name -> dataclasses.Field of every leaf parameter of ``cls``."""
    out = {}
    for f in dataclasses.fields(cls):
        nested = nested_type(cls, f)
        out.update(_fields(nested, f'{prefix}{f.name}.') if nested is not None
                   else {f'{prefix}{f.name}': f})
    return out


def _parameters() -> list:
    """(node, dotted key, default value, field metadata or {}) of every scenario parameter."""
    from robcutt_bringup.scenario import load_scenario
    scenario = load_scenario('paper_n1')
    out = []
    for node in GRAPH:
        meta = {k: f.metadata for k, f in _fields(node.parameter_class()).items()}
        meta.update({f'node.{k}': f.metadata
                     for k, f in _fields(node.settings_class()).items()})
        for key, value in flatten(scenario.parameters[node.name]).items():
            out.append((node.name, key, value, meta.get(key, {})))
    return out


PARAMETERS = _parameters()
NUMBERS = [p for p in PARAMETERS if isinstance(p[2], float)]
INTEGERS = [p for p in PARAMETERS if isinstance(p[2], int) and not isinstance(p[2], bool)]
LISTS = [p for p in PARAMETERS if isinstance(p[2], list) and p[2]]
BOOLS = [p for p in PARAMETERS if isinstance(p[2], bool)]
CHOICES = [p for p in PARAMETERS if p[3].get('choices')]
BOUNDED = [p for p in NUMBERS + INTEGERS if p[3].get('max') is not None]
KNOWN = {(n, k) for n, k, _, _ in PARAMETERS}
NODES = sorted({n for n, _, _, _ in PARAMETERS})

NON_FINITE = st.sampled_from(['.nan', '.inf', '-.inf', '.NaN', '.Inf'])
WORD = st.text(string.ascii_lowercase + '_ ', min_size=1, max_size=12).filter(
    lambda w: w.strip() and w.strip() not in ('y', 'n', 'yes', 'no', 'on', 'off', 'true',
                                              'false', 'null', 'nan', 'inf'))
IDENT = st.from_regex(r'\A[a-z][a-z0-9_]{0,14}\Z')
BROKEN_YAML = st.sampled_from(['[', '{', '[1, 2', '{a: 1', 'a: b: c', '"unclosed',
                               '- a\nb: c', '&x [*y]', '*undefined', '? [\n', '\t- 1',
                               'a: 1\na: 2', '!!python/object:os.system ls'])


@st.composite
def bad_override(draw) -> str:
    """One ``NODE.KEY=VALUE`` that every check must refuse."""
    kind = draw(st.sampled_from(['non-finite', 'text', 'list-length', 'list-element', 'bool',
                                 'choice', 'beyond', 'unknown-key', 'unknown-node', 'syntax',
                                 'yaml', 'group']))
    if kind == 'non-finite':
        node, key, _, _ = draw(st.sampled_from(NUMBERS))
        return f'{node}.{key}={draw(NON_FINITE)}'
    if kind == 'text':
        node, key, _, _ = draw(st.sampled_from(NUMBERS + INTEGERS + LISTS))
        return f'{node}.{key}={draw(WORD)}'
    if kind == 'list-length':
        node, key, value, _ = draw(st.sampled_from(LISTS))
        n = draw(st.integers(0, 12).filter(lambda n: n != len(value)))
        return f'{node}.{key}=[{", ".join(["0.5"] * n)}]'
    if kind == 'list-element':
        node, key, value, _ = draw(st.sampled_from(LISTS))
        bad = draw(st.one_of(NON_FINITE, WORD, st.just('[1]'), st.just('{a: 1}')))
        items = ['0.5'] * len(value)
        items[draw(st.integers(0, len(value) - 1))] = bad
        return f'{node}.{key}=[{", ".join(items)}]'
    if kind == 'bool':
        node, key, _, _ = draw(st.sampled_from(BOOLS))
        return f'{node}.{key}={draw(st.sampled_from(["2", "0.5", "[true]", "maybe"]))}'
    if kind == 'choice':
        node, key, _, meta = draw(st.sampled_from(CHOICES))
        return f'{node}.{key}={draw(IDENT.filter(lambda w: w not in meta["choices"]))}'
    if kind == 'beyond':
        node, key, value, meta = draw(st.sampled_from(BOUNDED))
        top = meta['max'] + abs(meta['max']) * draw(st.sampled_from([0.5, 10.0, 1e6, 1e300])) + 1
        return f'{node}.{key}={int(top) if isinstance(value, int) else repr(float(top))}'
    if kind == 'unknown-key':
        node = draw(st.sampled_from(NODES))
        key = draw(IDENT.filter(lambda k: (node, k) not in KNOWN and k != 'node'))
        return f'{node}.{key}=1'
    if kind == 'unknown-node':
        return f'{draw(IDENT.filter(lambda n: n not in NODES))}.lookahead=0.3'
    if kind == 'syntax':
        return draw(st.sampled_from(['guidance.lookahead', '=0.3', 'guidance=0.3',
                                     'guidance..lookahead=1', '.lookahead=1', 'lookahead=1']))
    if kind == 'group':
        return draw(st.sampled_from(['vehicle.fins=3', 'vehicle.plant=[1, 2]',
                                     'vehicle.disturbances=abc']))
    node, key, _, _ = draw(st.sampled_from(PARAMETERS))
    return f'{node}.{key}={draw(BROKEN_YAML)}'


HEAD_KEYS = ('name', 'description', 'seed', 'time_limit', 'period', 'metrics', 'tuning')


def _nested(depth: int) -> str:
    return 'scenario: ' + '[' * depth + ']' * depth + '\n'


def _bomb(fan: int, levels: int) -> str:
    names = [f'a{i}' for i in range(levels + 1)]
    text = f'{names[0]}: &{names[0]} [' + ', '.join(['x'] * fan) + ']\n'
    for prev, name in zip(names, names[1:]):
        text += f'{name}: &{name} [' + ', '.join([f'*{prev}'] * fan) + ']\n'
    return text + f'scenario: {{name: *{names[-1]}}}\n'


@st.composite
def bad_scenario_text(draw) -> str:
    kind = draw(st.sampled_from(['deep', 'bomb', 'duplicate', 'empty', 'not-mapping',
                                 'unknown-top', 'unknown-node', 'block-type', 'broken',
                                 'head-key', 'seed', 'time-limit']))
    if kind == 'deep':
        return _nested(draw(st.integers(33, 20_000)))
    if kind == 'bomb':
        fan = draw(st.integers(10, 30))
        levels = draw(st.integers(4, 6))
        return _bomb(fan, levels)
    if kind == 'duplicate':
        key = draw(st.sampled_from(['scenario', 'parameters']))
        return f'{key}: {{}}\nscenario: {{seed: 1}}\n{key}: {{}}\n'
    if kind == 'empty':
        return draw(st.sampled_from(['', '\n', '# only a comment\n', '---\n', '{}\n']))
    if kind == 'not-mapping':
        return draw(st.sampled_from(['- 1\n- 2\n', '42\n', '"text"\n', '[a, b]\n']))
    if kind == 'unknown-top':
        return f'{draw(IDENT.filter(lambda k: k not in ("scenario", "parameters")))}: 1\n'
    if kind == 'unknown-node':
        return f'parameters: {{{draw(IDENT.filter(lambda n: n not in NODES))}: {{}}}}\n'
    if kind == 'block-type':
        return draw(st.sampled_from(['scenario: [1]\n', 'parameters: 5\n',
                                     'parameters: {guidance: [1]}\n', 'scenario: abc\n']))
    if kind == 'head-key':
        key = draw(IDENT.filter(lambda k: k not in HEAD_KEYS))
        return f'scenario: {{{key}: 1}}\n'
    if kind == 'seed':
        seed = draw(st.sampled_from(['-1', '4294967296', '1.5', 'abc']))
        return f'scenario: {{seed: {seed}}}\n'
    if kind == 'time-limit':
        limit = draw(st.sampled_from(['0', '-1', '.nan', '86401', 'x']))
        return f'scenario: {{time_limit: {limit}}}\n'
    return draw(BROKEN_YAML) + '\n'


BAD_RUN_FLAGS = st.one_of(
    st.tuples(st.just('--time-limit'), st.sampled_from(['0', '-1', 'nan', 'inf', '86401',
                                                        '1e9', 'abc', ''])),
    st.tuples(st.just('--seed'), st.sampled_from(['-1', '4294967296', '1.5', 'x', '1e3'])),
    st.tuples(st.just('--trajectory'), st.sampled_from(['/proc/t.csv', '/nonexistent/t.csv',
                                                        '/proc'])),
    st.tuples(st.just('--tuning'), IDENT.map(lambda w: 'no_such_' + w)),
    st.tuples(st.just('--scenario'), IDENT.map(lambda w: 'no_such_' + w)),
    st.tuples(IDENT.map(lambda w: '--no-such-' + w), st.just('1')),   # no real flag's prefix
)


# --- running a main in this process -------------------------------------------------------

@contextlib.contextmanager
def _restored():
    """Put back SIGINT/SIGTERM, stop_signals and ROS_DOMAIN_ID after a node's main."""
    saved = {s: signal.getsignal(s) for s in stop_signals.STOP_SIGNALS}
    domain = os.environ.get('ROS_DOMAIN_ID')
    try:
        yield
    finally:
        for s, h in saved.items():
            signal.signal(s, h)
        stop_signals.reset()
        stop_signals.set_raising(False)
        if domain is not None:
            os.environ['ROS_DOMAIN_ID'] = domain


def refused(name: str, main, argv) -> str:
    """Run ``main(argv)``; assert exit 2, no traceback, one stderr line under 1 kB."""
    out, err = io.StringIO(), io.StringIO()
    with _restored(), contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code
    text = err.getvalue()
    lines = [ln for ln in text.splitlines() if ln.strip()]
    assert code == 2, (argv, code, text[-1500:], out.getvalue()[-500:])
    assert 'Traceback' not in text + out.getvalue(), (argv, text[-1500:])
    assert len(text.encode()) < MESSAGE_LIMIT and len(lines) == 1, (argv, text[:1500])
    COUNTS[name] = COUNTS.get(name, 0) + 1
    return lines[0]


def _children() -> set:
    """Process ids whose parent is this process."""
    me, out = os.getpid(), set()
    for pid in filter(str.isdigit, os.listdir('/proc')):
        try:
            with open(f'/proc/{pid}/stat') as f:
                if int(f.read().rsplit(')', 1)[1].split()[1]) == me:
                    out.add(int(pid))
        except (OSError, IndexError, ValueError):
            pass
    return out


@pytest.fixture(scope='module')
def work(tmp_path_factory):
    """Give a folder for the generated files, and the processes alive before the tests."""
    before = _children()
    path = tmp_path_factory.mktemp('properties')
    yield path
    assert _children() <= before, 'a bad input left a process running'


def _file(folder, text: str, name: str = 'case.yaml') -> str:
    path = folder / name
    path.write_text(text)
    return str(path)


# --- simulate, bringup ----------------------------------------------------------------------

@st.composite
def run_case(draw, folder) -> list:
    kind = draw(st.sampled_from(['set', 'set', 'set', 'scenario', 'flag']))
    if kind == 'set':
        return ['--set', draw(bad_override())]
    if kind == 'scenario':
        return ['--scenario', _file(folder, draw(bad_scenario_text()))]
    return list(draw(BAD_RUN_FLAGS))


def test_simulate_refuses_generated_bad_inputs(work):
    from robcutt_bringup import simulate

    @settings(max_examples=180, **SETTINGS)
    @given(st.data())
    def check(data):
        argv = data.draw(run_case(work))
        refused('simulate', simulate.main, argv)
    check()
    assert COUNTS['simulate'] >= 150


BAD_LAUNCH_FLAGS = st.one_of(
    st.tuples(st.just('--namespace'), st.one_of(
        st.from_regex(r'\A[a-z]{1,5}[ .\-!@#$%^&*()+=,;][a-z]{0,5}\Z'),
        st.from_regex(r'\A[0-9][a-z0-9_]{0,8}\Z'), st.just('a//b'), st.just('a/'),
        st.integers(256, 400).map(lambda n: 'x' * n))),
    st.tuples(st.just('--domain-id'), st.sampled_from(['233', '999', '-1', 'x', '1.5'])),
    st.tuples(st.just('--record'), st.sampled_from(['/proc/bag', '/nonexistent/bag', '/'])),
    st.tuples(st.just('--run-dir'), st.sampled_from(['/proc/run', '/nonexistent/run'])),
    st.tuples(st.just('--profile'), st.sampled_from(['/proc/prof', '/nonexistent/p'])),
    st.tuples(st.just('--max-restarts'), st.sampled_from(['-1', 'x'])),
    st.tuples(st.just('--clock'), IDENT.filter(lambda w: w not in ('realtime', 'lockstep'))),
    st.tuples(st.just('--goal'), st.sampled_from(['1,2', 'a,b,c', '1,2,nan', ''])),
    st.just(('--peer', 'robot1')), st.just(('--across-hosts',)),
    st.just(('--compose', '--on-node-exit', 'restart')),
)


def test_bringup_refuses_generated_bad_inputs(work):
    from robcutt_bringup.launch import launcher

    @settings(max_examples=120, **SETTINGS)
    @given(st.data())
    def check(data):
        if data.draw(st.booleans()):
            argv = list(data.draw(BAD_LAUNCH_FLAGS))
        else:
            argv = data.draw(run_case(work))
        refused('bringup', launcher.main, ['--run-dir', str(work / 'never'), *argv])
        assert not (work / 'never').exists()
    check()
    assert COUNTS['bringup'] >= 100


# --- report ------------------------------------------------------------------------------------

@pytest.fixture(scope='module')
def bag(work):
    """Write a small finished bag folder (the MCAP file and metadata.yaml)."""
    from nav_msgs.msg import Odometry
    from rclpy.serialization import serialize_message

    from robcutt_bringup.recording.bag_writer import BagWriter
    path = work / 'bag'
    with BagWriter(path) as writer:
        writer.add_topic('/robcutt/ground_truth', 'nav_msgs/msg/Odometry')
        for i in range(300):
            msg = Odometry()
            msg.header.stamp.sec = i
            writer.write('/robcutt/ground_truth', serialize_message(msg), (i + 1) * 10 ** 9)
    return path


def test_report_refuses_generated_bad_bags(work, bag):
    from robcutt_bringup.report import cli
    (mcap,) = bag.glob('*.mcap')
    data = mcap.read_bytes()

    @settings(max_examples=70, **SETTINGS)
    @given(st.data())
    def check(data_):
        kind = data_.draw(st.sampled_from(['bytes', 'truncated', 'metadata', 'no-file',
                                           'flag', 'missing']))
        target = work / 'badbag'
        shutil.rmtree(target, ignore_errors=True)
        target.mkdir()
        argv = [str(target), '--out', str(work / 'out')]
        if kind == 'bytes':
            (target / 'b_0.mcap').write_bytes(data_.draw(st.binary(max_size=2000)))
        elif kind == 'truncated':
            cut = data_.draw(st.integers(0, len(data) - 20))
            (target / mcap.name).write_bytes(data[:cut])
        elif kind == 'metadata':
            shutil.copy(mcap, target / mcap.name)
            (target / 'metadata.yaml').write_text(data_.draw(st.one_of(
                BROKEN_YAML, bad_scenario_text(), st.just('rosbag2_bagfile_information: 1'))))
        elif kind == 'no-file':
            (target / 'notes.txt').write_text('no bag here')
        elif kind == 'flag':
            argv = [str(bag), data_.draw(st.sampled_from(['--landing-threshold',
                                                          '--landing-dwell'])),
                    data_.draw(st.sampled_from(['nan', 'inf', '-1', '0', '1e308', 'x'])),
                    '--out', str(work / 'out')]
        else:
            argv = [str(work / data_.draw(IDENT)), '--out', str(work / 'out')]
        refused('report', cli.main, argv)
    check()
    assert COUNTS['report'] >= 60


# --- sweep ---------------------------------------------------------------------------------

BAD_SWEEP = st.one_of(
    st.tuples(st.just('--runs'), st.sampled_from(['0', '-1', '100001', '1000000000000', 'x'])),
    st.tuples(st.just('--jobs'), st.sampled_from(['0', '-3', 'many'])),
    st.tuples(st.just('--first-seed'), st.integers(2 ** 32 - 199, 2 ** 32 + 5).map(str)),
    st.tuples(st.just('--draw-seed'), st.sampled_from(['-1', '4294967296'])),
    st.tuples(st.just('--draw'), st.one_of(
        st.sampled_from(['guidance.lookahead=uniform(1)', 'guidance.lookahead=uniform(2,1)',
                         'guidance.lookahead=normal(0,-1)', 'guidance.lookahead=choice()',
                         'guidance.lookahead=beta(1,2)', 'lookahead=uniform(0,1)',
                         'guidance.lookahead=uniform(a,b)',
                         'path_generator.turns=choice(1000,2000)',
                         'guidance.lookahead=uniform(.nan,1)']),
        IDENT.map(lambda w: f'{w}.x=uniform(0,1)'))),
    st.tuples(st.just('--set'), bad_override()),
    st.tuples(st.just('--engine'), st.just('dask'), st.just('--scheduler'),
              st.one_of(st.sampled_from(['notaurl', 'tcp://', 'tcp://host', 'tcp://h:0',
                                         'http://h:80', 'tcp://h:99999', 'tcp://a b:1']),
                        IDENT)),
    st.tuples(st.just('--scheduler'), st.just('tcp://host:8786')),
    st.tuples(st.just('--json'), st.sampled_from(['/proc/s.json', '/nonexistent/s.json'])),
)


def test_sweep_refuses_generated_bad_inputs(work):
    from robcutt_bringup.bench import sweep

    @settings(max_examples=90, **SETTINGS)
    @given(BAD_SWEEP)
    def check(args):
        refused('sweep', sweep.main, [*args, '--no-progress'])
    check()
    assert COUNTS['sweep'] >= 80


# --- each node's --ros-args -------------------------------------------------------------------

NODE_MAINS = {
    'vehicle': 'robcutt_sim.nodes.vehicle_node', 'guidance': 'robcutt_guidance.nodes.'
    'guidance_node', 'path_generator': 'robcutt_guidance.nodes.path_generator_node',
    'markers': 'robcutt_guidance.nodes.markers_node',
    'surge_controller': 'robcutt_control.nodes.surge_controller_node',
    'heading_controller': 'robcutt_control.nodes.heading_controller_node',
    'depth_controller': 'robcutt_control.nodes.depth_controller_node',
    'fin_allocation': 'robcutt_control.nodes.fin_allocation_node',
    'recorder': 'robcutt_bringup.recording.recorder_node',
}
BAD_NAMESPACE = st.one_of(st.from_regex(r'\A/[a-z]{1,4}[ .\-!:;,][a-z]{0,4}\Z'),
                          st.from_regex(r'\A/[0-9][a-z]{0,5}\Z'),
                          st.sampled_from(['/a//b', '/a/', '//', 'relative']),
                          st.integers(256, 300).map(lambda n: '/' + 'x' * n))
BAD_NODE_NAME = st.one_of(st.from_regex(r'\A[a-z]{1,4}[ .\-!/][a-z]{0,4}\Z'),
                          st.from_regex(r'\A[0-9][a-z]{0,5}\Z'),
                          st.integers(256, 300).map(lambda n: 'x' * n))


@st.composite
def bad_ros_args(draw, folder) -> tuple:
    """(argv after the program name, ROS_DOMAIN_ID or None)."""
    kind = draw(st.sampled_from(['ns', 'node', 'malformed', 'params-file', 'domain',
                                 'stray']))
    if kind == 'ns':
        return ['--ros-args', '-r', f'__ns:={draw(BAD_NAMESPACE)}'], None
    if kind == 'node':
        return ['--ros-args', '-r', f'__node:={draw(BAD_NODE_NAME)}'], None
    if kind == 'malformed':
        return ['--ros-args', *draw(st.sampled_from([['-p'], ['-r'], ['-p', 'x'],
                                                     ['-r', 'a'], ['--params-file'],
                                                     ['-e'], ['--log-level']]))], None
    if kind == 'params-file':
        text = draw(st.one_of(BROKEN_YAML, st.sampled_from([
            '/**:\n  ros__parameters: {a: 1, a: 2}\n', _nested(40), _bomb(20, 5)])))
        return ['--ros-args', '--params-file', _file(folder, text, 'p.yaml')], None
    if kind == 'domain':
        return [], draw(st.sampled_from(['233', '999', '-1', 'abc', '1e3', '0x10']))
    return [draw(IDENT.map(lambda w: '--no-such-' + w))], None


def test_each_node_refuses_generated_bad_ros_args(work):
    import importlib
    from robcutt_bringup.launch import compose
    mains = {name: importlib.import_module(module).main for name, module in
             NODE_MAINS.items()}
    # the container takes its argv without the program name, and its NODEs first
    mains['container'] = lambda argv: compose.main(['guidance', *argv[1:]])

    @settings(max_examples=130, **SETTINGS)
    @given(st.sampled_from(sorted(mains)), st.data())
    def check(name, data):
        argv, domain = data.draw(bad_ros_args(work))
        with _restored():
            if domain is not None:
                os.environ['ROS_DOMAIN_ID'] = domain
            refused('nodes', mains[name], [name, *argv])
    check()
    assert COUNTS['nodes'] >= 120


# --- a sample through the real executables ------------------------------------------------

SAMPLE = [
    ('robcutt_bringup', 'simulate', ['--set', 'vehicle.initial_pose=[.nan,0,0,0]'], {}),
    ('robcutt_bringup', 'simulate', ['--set', 'path_generator.turns=10000000'], {}),
    ('robcutt_bringup', 'bringup', ['--namespace', 'a b'], {}),
    ('robcutt_bringup', 'bringup', ['--record', '/proc/bag'], {}),
    ('robcutt_bringup', 'report', ['/nonexistent/bag'], {}),
    ('robcutt_bringup', 'sweep', ['--engine', 'dask', '--scheduler', 'notaurl'], {}),
    ('robcutt_bringup', 'sweep', ['--runs', '1000000000000'], {}),
    ('robcutt_bringup', 'container', ['guidance', '--ros-args', '-r', '__ns:=/bad//ns'], {}),
    ('robcutt_sim', 'vehicle', ['--ros-args', '-r', '__ns:=/a b'], {}),
    ('robcutt_control', 'heading_controller', [], {'ROS_DOMAIN_ID': '999'}),
    ('robcutt_guidance', 'guidance', ['--ros-args', '-p', 'lookahead:=-1.0'], {}),
    ('robcutt_guidance', 'path_generator', ['--ros-args', '-p', 'turns:=10000000'], {}),
    ('robcutt_control', 'fin_allocation', ['--ros-args', '-p', 'node.stale_timeout:=1e9'],
     {}),
    ('robcutt_bringup', 'recorder', ['--ros-args', '-p', 'output:=/proc/bag'], {}),
]


@pytest.mark.parametrize('package, executable, argv, env', SAMPLE,
                         ids=[f'{e}-{i}' for i, (_, e, _, _) in enumerate(SAMPLE)])
def test_a_sample_through_the_real_executables(tmp_path, package, executable, argv, env):
    proc = subprocess.run([executable_path(package, executable), *argv], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120,
                          env={**os.environ, **env}, stdin=subprocess.DEVNULL)
    text = proc.stdout + proc.stderr
    assert proc.returncode == 2, text[-1500:]
    assert 'Traceback' not in text
    assert len(proc.stderr.encode()) < MESSAGE_LIMIT, proc.stderr[:1500]
    assert os.listdir(tmp_path) == []                      # nothing written


def test_at_least_500_generated_bad_inputs_were_checked():
    """The in-process tests of this module ran (they fill COUNTS) and met the issue's 500."""
    if len(COUNTS) < 5:
        pytest.skip('runs with the whole module only')
    assert sum(COUNTS.values()) >= 500, COUNTS
