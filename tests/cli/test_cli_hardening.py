"""The bad inputs of issue 22, in-process: each ``main(argv)`` answers one line, exit 2.

Every case is refused before anything starts (no run, no node, no file), with one line
on stderr that names the input and stays under 1 kB, and no traceback. The numbers are
the issue's defects. The node cases run the node's ``main`` in this process: it stops
before ``rclpy.init``.
"""
import os
import signal

import pytest

from robcutt_bringup import simulate
from robcutt_bringup.bench import sweep
from robcutt_bringup.launch import launcher
from robcutt_common import stop_signals
from robcutt_common.param_files import MAX_DEPTH, MAX_VALUES


@pytest.fixture
def handlers():
    """Restore SIGINT/SIGTERM and robcutt_common.stop_signals after a node's ``main``."""
    saved = {s: signal.getsignal(s) for s in stop_signals.STOP_SIGNALS}
    yield
    for s, h in saved.items():
        signal.signal(s, h)
    stop_signals.reset()
    stop_signals.set_raising(False)


def call(main, argv, capsys) -> tuple:
    """(exit code, stdout, the one stderr line) of ``main(argv)``; asserts the line's form."""
    try:
        code = main(argv)
    except SystemExit as exc:           # argparse
        code = exc.code
    out, err = capsys.readouterr()
    assert 'Traceback' not in out + err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err[-2000:]
    assert len(err.encode()) < 1000, err[:300]
    return code, out, lines[0]


def refused(main, argv, capsys, *needles) -> str:
    code, out, line = call(main, argv, capsys)
    assert code == 2, line
    for needle in needles:
        assert needle in line, line
    return line


def write(tmp_path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


# 6: a scenario nested 50,000 deep (RecursionError before)
def test_6_a_deeply_nested_scenario_is_refused_with_its_depth(tmp_path, capsys):
    path = write(tmp_path, 'deep.yaml', 'scenario: ' + '[' * 50_000 + ']' * 50_000 + '\n')
    refused(simulate.main, ['--scenario', path], capsys, 'deep.yaml',
            f'nested deeper than {MAX_DEPTH} levels', 'line 1')


# 7: a NaN in a list parameter (a string for YAML; accepted, then a traceback before)
@pytest.mark.parametrize('key, value', [('vehicle.initial_pose', '[nan,0,0,0]'),
                                        ('vehicle.disturbances.gm_sigma', '[.nan,0,0,0]'),
                                        ('vehicle.initial_pose', '[.inf,0,0,0]')])
def test_7_a_non_finite_list_element_is_named(tmp_path, capsys, key, value):
    line = refused(simulate.main, ['--set', f'{key}={value}'], capsys, 'must be finite')
    assert key.split('.')[-1] + '[0]' in line
    refused(launcher.main, ['--set', f'{key}={value}', '--run-dir', str(tmp_path / 'r')],
            capsys, 'must be finite')
    assert not (tmp_path / 'r').exists()


# 8, 16, 21: upper bounds (OverflowError, an activation without reason, 1e308 before)
@pytest.mark.parametrize('override, needle', [
    ('path_generator.radius=1e308', 'radius = 1e+308 m: must be <= 100.0 m'),
    ('path_generator.turns=10000000', 'turns = 10000000: must be <= 100'),
    ('path_generator.turns=1000000000', 'turns = 1000000000: must be <= 100'),
    ('guidance.surge_speed=1e308', 'surge_speed = 1e+308 m/s: must be <= 2.0 m/s'),
    ('guidance.goal_tolerance=1e308', 'goal_tolerance = 1e+308 m: must be <= 10.0 m'),
    ('vehicle.command_timeout=1e9', 'command_timeout = 1000000000.0 s: must be <= 60.0 s'),
    ('vehicle.substeps=1000000000', 'substeps = 1000000000: must be <= 1000'),
    ('path_generator.sample_spacing=1e-300', 'sample_spacing = 1e-300 m: must be >= 0.001'),
])
def test_8_16_21_values_have_upper_bounds(capsys, override, needle):
    refused(simulate.main, ['--set', override], capsys, needle)


# 15: a node setting the in-process run does not use (accepted silently before)
@pytest.mark.parametrize('override, needle', [
    ('guidance.node.stale_timeout=-1', 'guidance: node settings: '),
    ('heading_controller.node.stale_timeout=1e9', 'must be <= 60.0 s'),
    ('vehicle.node.lockstep_timeout=0', 'lockstep_timeout = 0.0 s: must be > 0.0 s'),
    ('vehicle.node.on_foreign_publisher=maybe', "must be one of ['ignore', 'safe']"),
])
def test_15_node_settings_are_checked_before_the_run(tmp_path, capsys, override, needle):
    refused(simulate.main, ['--set', override, '--time-limit', '1'], capsys, needle)
    refused(launcher.main, ['--set', override, '--run-dir', str(tmp_path / 'r')], capsys,
            needle)


# 19: strings in a number list (refused only after the run, unnamed, before)
def test_19_a_string_in_a_number_list_is_named(capsys):
    refused(simulate.main, ['--set', 'vehicle.disturbances.bias=[a,b,c,d]'], capsys,
            "bias[0] = 'a': must be a number")


# 14: 329 bytes of anchors (a 140 MB error line after 12.7 s before)
def test_14_an_anchor_bomb_gives_a_short_line(tmp_path, capsys):
    text = 'a: &a [x, x, x, x, x, x, x, x, x]\n' + ''.join(
        f'{chr(98 + i)}: &{chr(98 + i)} [' + ', '.join([f'*{chr(97 + i)}'] * 9) + ']\n'
        for i in range(8)) + 'scenario: *i\n'
    assert len(text.encode()) < 600
    path = write(tmp_path, 'bomb.yaml', text)
    refused(simulate.main, ['--scenario', path], capsys, 'bomb.yaml',
            f'more than {MAX_VALUES} values once its anchors and aliases are expanded')


def test_14_a_long_value_is_cut_in_the_message(tmp_path, capsys):
    path = write(tmp_path, 'wide.yaml', 'scenario: {name: [' + ', '.join(['x'] * 5000) + ']}\n')
    refused(simulate.main, ['--scenario', path], capsys, 'scenario.name', 'must be a string',
            '...')


# 21: an empty scenario (ran on the defaults) and a key given twice (the last one won)
@pytest.mark.parametrize('text, needle', [
    ('', 'is empty'), ('# nothing\n', 'is empty'),
    ('scenario: {seed: 1}\nscenario: {seed: 2}\n', "duplicate key 'scenario' at line 2"),
    ('parameters:\n  guidance: {lookahead: 0.3, lookahead: 0.4}\n',
     "duplicate key 'lookahead' at line 2"),
], ids=['empty', 'comment-only', 'duplicate-top', 'duplicate-nested'])
def test_21_empty_scenarios_and_duplicate_keys_are_refused(tmp_path, capsys, text, needle):
    path = write(tmp_path, 's.yaml', text)
    refused(simulate.main, ['--scenario', path], capsys, 's.yaml', needle)


def test_21_a_duplicate_key_in_a_set_value_is_refused(capsys):
    refused(simulate.main, ['--set', 'vehicle.fins={freq_max: 2, freq_max: 3}'], capsys,
            "duplicate key 'freq_max'")


# 10, 15: output folders that os.access calls writable for root (a lost run before)
@pytest.mark.parametrize('flag', ['--run-dir', '--record', '--trajectory', '--profile'])
def test_10_15_an_output_folder_is_probed_before_the_start(tmp_path, capsys, flag):
    target = {'--trajectory': '/proc/a.csv'}.get(flag, '/proc/robcutt_probe')
    refused(launcher.main, [flag, target], capsys, f'{flag} {target}:', 'not writable')
    assert not os.path.exists(target)


def test_10_simulate_probes_its_trajectory_folder(capsys):
    refused(simulate.main, ['--trajectory', '/proc/a.csv'], capsys,
            '--trajectory /proc/a.csv: folder /proc is not writable')


def test_10_a_read_only_folder_is_refused(tmp_path, capsys):
    folder = tmp_path / 'ro'
    folder.mkdir()
    folder.chmod(0o500)
    try:
        probe = folder / 'x'
        try:
            probe.write_text('')
            pytest.skip('this user writes into a 0500 folder (a file system without modes)')
        except OSError:
            pass
        refused(simulate.main, ['--trajectory', str(folder / 't.csv')], capsys,
                'is not writable')
    finally:
        folder.chmod(0o700)


# 9: namespaces by ROS's own rules (RCLError tracebacks before)
@pytest.mark.parametrize('namespace, needle', [
    ('a b', "must not contain characters other than alphanumerics, '_', or '/' "
            '(at character 2)'),
    ('/bad//ns', "must not contain repeated '/'"),
    ('x' * 300, "should not exceed 'RMW_NAMESPACE_MAX_NAME_LENGTH'"),
    ('x' * 240, 'is not a ROS topic name'),
    ('9abc', 'must not have a token that starts with a number'),
    ('', 'must name a namespace'),
    ('ok/', "must not end with a '/'"),
], ids=['space', 'double-slash', '300-characters', 'topics-too-long', 'digit', 'empty',
        'trailing-slash'])
def test_9_the_bringup_namespace_follows_ros_rules(tmp_path, capsys, namespace, needle):
    line = refused(launcher.main, ['--namespace', namespace, '--run-dir',
                                   str(tmp_path / 'r')], capsys, '--namespace', needle)
    assert len(line) < 300
    assert not (tmp_path / 'r').exists()


@pytest.mark.parametrize('remap, needle', [
    ('__ns:=/a b', 'not a ROS namespace'), ('__ns:=/bad//ns', "repeated '/'"),
    ('__ns:=/' + 'x' * 300, 'RMW_NAMESPACE_MAX_NAME_LENGTH'),
    ('__ns:=relative', 'must be absolute'), ('__node:=9x', 'not a ROS node name'),
    ('guidance:__node:=a-b', 'not a ROS node name'),
])
def test_9_a_node_remap_follows_ros_rules(handlers, capsys, remap, needle):
    from robcutt_guidance.nodes import guidance_node
    line = refused(guidance_node.main, ['guidance', '--ros-args', '-r', remap], capsys,
                   'guidance: error: -r ', needle)
    assert 'lexeme' not in line


# 18: ROS_DOMAIN_ID beyond the RTPS ports (exit 1, empty stderr, before)
@pytest.mark.parametrize('value, needle', [('999', 'ROS_DOMAIN_ID = 999: must be in [0, 232]'),
                                           ('233', '[0, 232]'), ('-1', '[0, 232]'),
                                           ('abc', "ROS_DOMAIN_ID = 'abc': must be an integer")])
def test_18_a_node_checks_its_domain_id(handlers, capsys, monkeypatch, value, needle):
    from robcutt_control.nodes import heading_controller_node
    monkeypatch.setenv('ROS_DOMAIN_ID', value)
    refused(heading_controller_node.main, ['heading_controller'], capsys,
            'heading_controller: error: ', needle)


def test_a_node_params_file_goes_through_the_yaml_reader(handlers, tmp_path, capsys):
    path = write(tmp_path, 'p.yaml', '/**:\n  ros__parameters: {lookahead: 0.3, '
                 'lookahead: 0.4}\n')
    from robcutt_guidance.nodes import guidance_node
    refused(guidance_node.main, ['guidance', '--ros-args', '--params-file', path], capsys,
            f'--params-file {path}', "duplicate key 'lookahead'")


# 12, 13, 20: sweep's limits
@pytest.mark.parametrize('argv, needle', [
    (['--engine', 'dask', '--scheduler', 'notaurl'], "--scheduler 'notaurl': expected "
                                                     'SCHEME://HOST:PORT'),
    (['--engine', 'dask', '--scheduler', 'tcp://host:99999'], 'SCHEME://HOST:PORT'),
    (['--scheduler', 'tcp://host:8786'], '--scheduler needs --engine dask'),
    (['--runs', '1000000000000'], '--runs 1000000000000: must be in [1, 100000]'),
    (['--first-seed', '4294967295'], 'the last run would have seed 4294967494 > 4294967295'),
    (['--runs', '3', '--first-seed', '4294967294'], 'seed 4294967296'),
    (['--draw', 'path_generator.turns=choice(1,1000)'], 'run '),
], ids=['scheduler-not-a-url', 'scheduler-port', 'scheduler-without-dask', 'runs-huge',
        'first-seed-top', 'seeds-past-the-top', 'a-draw-out-of-range'])
def test_12_13_20_sweep_limits(capsys, argv, needle):
    refused(sweep.main, argv + ['--no-progress'], capsys, 'sweep: ', needle)


def test_20_jobs_are_capped_at_the_runs_and_reported_so(capsys):
    code = sweep.main(['--runs', '1', '--jobs', '1000', '--time-limit', '1', '--no-progress'])
    out = capsys.readouterr().out
    assert code == 0
    assert 'wall on 1 processes (--jobs 1000 capped)' in out, out[-400:]
