"""Bad scenario files, overrides and flags.

Exit 2, one line naming the problem, no traceback, no output file (simulate, then bringup, which
validates the same way).
"""
import os

from cli_tools import assert_rejected, BRINGUP, error_line, interrupt, run, write
import pytest

# Each case starts an executable (a Python process importing rclpy): the slow tier.
pytestmark = pytest.mark.slow

BAD_FILES = {
    'malformed': ('scenario: {name: x\n', ['malformed.yaml', 'not valid YAML', 'line 2']),
    'tabs': ('scenario:\n\tseed: 1\n', ['tabs.yaml', 'not valid YAML']),
    'vehicle-int': ('parameters: {vehicle: 5}\n',
                    ['vehicle-int.yaml', 'parameters.vehicle must be a mapping', 'got 5']),
    'metrics-list': ('scenario: {metrics: [1]}\n',
                     ['metrics-list.yaml', 'scenario.metrics must be a mapping', '[1]']),
    'metrics-key': ('scenario: {metrics: {landing_treshold: 0.1}}\n',
                    ['metrics-key.yaml', 'scenario.metrics', 'landing_treshold']),
    'seed-abc': ('scenario: {seed: abc}\n', ['seed-abc.yaml', 'scenario.seed', "'abc'"]),
    'seed-negative': ('scenario: {seed: -1}\n', ['scenario.seed = -1']),
    'time-limit-negative': ('scenario: {time_limit: -5}\n', ['scenario.time_limit', '-5']),
    'time-limit-nan': ('scenario: {time_limit: .nan}\n', ['scenario.time_limit', 'nan']),
    'top-list': ('- 1\n- 2\n', ['top-list.yaml', 'must be a mapping']),
    'scenario-str': ('scenario: hello\n', ['scenario must be a mapping', "'hello'"]),
    'group-scalar': ('parameters: {vehicle: {fins: 3}}\n',
                     ['vehicle.fins is a group of parameters', 'not 3']),
    'unknown-node': ('parameters: {vehicel: {}}\n', ["unknown node(s) ['vehicel']"]),
    'name-list': ('scenario: {name: [1]}\n', ['scenario.name', 'must be a string']),
    'tuning-int': ('scenario: {tuning: 3}\n', ['scenario.tuning = 3']),
    'bad-value': ('parameters: {guidance: {lookahead: abc}}\n',
                  ['guidance', 'lookahead', "'abc'", 'must be a number']),
}


@pytest.mark.parametrize('name', sorted(BAD_FILES))
def test_simulate_bad_scenario_file(tmp_path, name):
    text, needles = BAD_FILES[name]
    path = write(tmp_path, f'{name}.yaml', text)
    traj = os.path.join(tmp_path, 't.csv')
    proc = run(BRINGUP, 'simulate', '--scenario', path, '--trajectory', traj)
    assert_rejected(proc, *needles)
    error_line(proc, 'simulate')
    assert not os.path.exists(traj)
    assert proc.stdout == ''


BAD_ARGS = {
    'set-yaml': (['--set', 'guidance.lookahead=['], ["'guidance.lookahead=['",
                                                     'not valid YAML']),
    'set-gamma-2R': (['--set', 'guidance.lookahead=2.5'],
                     ['lookahead (gamma) = 2.5 m must be < 2*R_h = 2.2 m',
                      'path_generator.radius']),
    'set-gamma-2R-other-radius': (['--set', 'path_generator.radius=0.1'],
                                  ['lookahead (gamma) = 0.3 m must be < 2*R_h = 0.2 m']),
    'set-symbol-name': (['--set', 'guidance.gamma=0.3'],
                        ["unknown parameter guidance.gamma (the paper's gamma is "
                         'guidance.lookahead)']),
    'set-no-node': (['--set', 'lookahead=0.3'], ['NODE.PARAM=VALUE', 'guidance.lookahead']),
    'set-no-equals': (['--set', 'guidance.lookahead'], ['expected NODE.PARAM=VALUE']),
    'time-limit-negative': (['--time-limit', '-5'], ['argument --time-limit', '-5.0 s']),
    'time-limit-nan': (['--time-limit', 'nan'], ['argument --time-limit', 'nan']),
    'time-limit-inf': (['--time-limit', 'inf'], ['argument --time-limit', 'inf']),
    'time-limit-zero': (['--time-limit', '0'], ['argument --time-limit']),
    'time-limit-text': (['--time-limit', 'ten'], ['argument --time-limit', "'ten'"]),
    'seed-text': (['--seed', 'abc'], ['argument --seed', "'abc'"]),
    'seed-negative': (['--seed', '-3'], ['argument --seed', '-3']),
    'trajectory-no-folder': (['--trajectory', '/nonexistent/dir/t.csv'],
                             ['--trajectory /nonexistent/dir/t.csv',
                              'folder /nonexistent/dir does not exist']),
    'trajectory-is-folder': (['--trajectory', '/tmp'], ['--trajectory /tmp', 'is a folder']),
    'scenario-missing': (['--scenario', 'no_such_scenario'],
                         ["'no_such_scenario'", 'paper_n1']),
    'target-on-axis': (['--set', 'path_generator.target=[2.3,2.0,0.6]'],
                       ['path_generator: target = (2.3, 2.0, 0.6)', 'on the helix axis']),
    'start-on-axis': (['--set', 'path_generator.use_first_pose=true', '--set',
                       'vehicle.initial_pose=[2.3,2.0,0.3,0.0]'],
                      ['path_generator: start = (2.3, 2.0, 0.3)', 'on the helix axis']),
    'fixed-start-on-axis': (['--set', 'path_generator.use_first_pose=false', '--set',
                             'path_generator.start=[2.3,2.0,0.3]'],
                            ['path_generator: start = (2.3, 2.0, 0.3)']),
    'initial-pose-outside': (['--set', 'vehicle.initial_pose=[9,9,0.5,0]'],
                             ['vehicle: initial_pose is outside the work volume', 'x = 9.000']),
    'bad-flag': (['--bogus'], ['unrecognized arguments: --bogus', 'usage: simulate']),
}


@pytest.mark.parametrize('name', sorted(BAD_ARGS))
def test_simulate_bad_arguments(tmp_path, name):
    args, needles = BAD_ARGS[name]
    proc = run(BRINGUP, 'simulate', *args, cwd=tmp_path)
    assert_rejected(proc, *needles)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize('name', ['set-yaml', 'set-gamma-2R', 'trajectory-no-folder',
                                  'time-limit-nan', 'seed-text'])
def test_bringup_rejects_before_starting_anything(tmp_path, name):
    args, needles = BAD_ARGS[name]
    proc = run(BRINGUP, 'bringup', '--run-dir', str(tmp_path / 'run'), *args, cwd=tmp_path)
    out = assert_rejected(proc, *needles)
    assert 'ROS_DOMAIN_ID' not in out          # no node was started
    assert not (tmp_path / 'run').exists()


def test_bringup_bad_scenario_file(tmp_path):
    path = write(tmp_path, 'v.yaml', 'parameters: {vehicle: 5}\n')
    proc = run(BRINGUP, 'bringup', '--scenario', path, cwd=tmp_path)
    assert_rejected(proc, 'v.yaml: parameters.vehicle must be a mapping')
    error_line(proc, 'bringup')


@pytest.mark.parametrize('args, needles', [
    (['--domain-id', '500'], ['argument --domain-id', '500', '[0, 232]']),
    (['--domain-id', '233'], ['argument --domain-id', '[0, 232]']),
    (['--domain-id', '-1'], ['argument --domain-id']),
    (['--max-restarts', '-1'], ['argument --max-restarts', '-1']),
    (['--record', '/nonexistent/dir/bag'], ['--record /nonexistent/dir/bag',
                                            'does not exist']),
    (['--clock', 'fast'], ['argument --clock', "'fast'"]),
    (['--profile', '/nonexistent/dir/prof'], ['--profile /nonexistent/dir/prof',
                                              'does not exist']),
], ids=['domain-500', 'domain-233', 'domain-negative', 'max-restarts-negative',
        'record-no-parent', 'clock', 'profile-no-parent'])
def test_bringup_bad_flags(tmp_path, args, needles):
    proc = run(BRINGUP, 'bringup', '--run-dir', str(tmp_path / 'run'), *args, cwd=tmp_path)
    assert_rejected(proc, *needles)
    assert not (tmp_path / 'run').exists()


def test_bringup_record_exists_is_rejected_before_the_run(tmp_path):
    (tmp_path / 'bag').mkdir()
    proc = run(BRINGUP, 'bringup', '--record', str(tmp_path / 'bag'),
               '--run-dir', str(tmp_path / 'run'))
    assert_rejected(proc, f'--record {tmp_path / "bag"}: exists')
    assert not (tmp_path / 'run').exists()


@pytest.mark.timeout(120)
def test_simulate_ctrl_c_says_interrupted_and_writes_nothing(tmp_path):
    def started(proc):
        first = proc.stderr.readline()          # printed once the run starts (deadline:
        assert first.startswith('simulate: paper_n2, seed'), first   # the test timeout)
    traj = tmp_path / 't.csv'
    done = interrupt(BRINGUP, 'simulate', '--scenario', 'paper_n2', '--time-limit', '86400',
                     '--trajectory', str(traj), started=started)
    assert done.returncode == 130, done.stderr
    assert 'Traceback' not in done.stderr
    assert 'simulate: interrupted' in done.stderr
    assert done.stdout == '' and not traj.exists()


@pytest.mark.graph
@pytest.mark.timeout(180)
def test_bringup_ctrl_c_summary_says_interrupted(tmp_path):
    def started(proc):
        # The first progress line (after 10 s of wall time) means the graph is stepping.
        for line in proc.stderr:
            if line.startswith('  t = '):
                break
    done = interrupt(BRINGUP, 'bringup', '--scenario', 'paper_n1',
                     '--run-dir', str(tmp_path / 'run'), started=started)
    out = done.stdout
    assert done.returncode == 130, done.stderr
    assert 'Traceback' not in out + done.stderr
    first = out.splitlines()[0]
    assert first.startswith('scenario paper_n1  seed 1') and 'outcome: interrupted' in first
    assert 'reached: False' in out
