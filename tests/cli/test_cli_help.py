"""Every installed executable answers --help and a bad flag without starting anything."""
import os
import re

from cli_tools import assert_rejected, run
import pytest

# Each case starts an executable (a Python process importing rclpy): the slow tier.
pytestmark = pytest.mark.slow

ROOT = os.path.join(os.path.dirname(__file__), '..', '..')
PACKAGES = ('robcutt_msgs', 'robcutt_guidance', 'robcutt_control', 'robcutt_sim',
            'robcutt_bringup')
NODES = {'vehicle', 'recorder', 'guidance', 'path_generator', 'surge_controller',
         'heading_controller', 'depth_controller', 'fin_allocation', 'markers'}
MARKUP = re.compile(r'``|:(class|func|meth|mod|attr|data):`')


def console_scripts():
    """(package, executable) of every console_scripts entry of every setup.py."""
    out = []
    for package in PACKAGES:
        path = os.path.join(ROOT, package, 'setup.py')
        if not os.path.exists(path):
            continue
        text = open(path).read()
        for m in re.finditer(r"'([\w]+)\s*=\s*[\w.]+:main'", text):
            out.append((package, m.group(1)))
    return out


SCRIPTS = console_scripts()


def test_every_package_script_is_listed():
    names = {exe for _, exe in SCRIPTS}
    assert NODES <= names
    assert {'simulate', 'bringup', 'report', 'sweep'} <= names
    assert len(SCRIPTS) >= 18


@pytest.mark.parametrize('package, executable', SCRIPTS, ids=[e for _, e in SCRIPTS])
def test_help_is_plain_with_exit_codes_and_starts_nothing(tmp_path, package, executable):
    proc = run(package, executable, '--help', cwd=tmp_path, timeout=30)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    assert 'Traceback' not in out
    assert out.startswith(f'usage: {executable}'), out[:200]
    assert not MARKUP.search(out), MARKUP.search(out).group(0)
    codes = out[out.index('exit codes:'):]
    assert re.search(r'^\s+0\s', codes, re.M) and re.search(r'^\s+2\s', codes, re.M)
    assert os.listdir(tmp_path) == []            # no bag folder, no run folder, no file
    if executable in NODES:
        assert 'ros-args' in out
        assert ' = ' in out                      # the parameters, with their values
    else:
        assert '(default: ' in out


@pytest.mark.parametrize('package, executable', SCRIPTS, ids=[e for _, e in SCRIPTS])
def test_bad_flag_gives_usage_and_exit_2(tmp_path, package, executable):
    positional = ['some.mcap'] if executable == 'report' else []   # report's BAG
    proc = run(package, executable, '--no-such-flag', *positional, cwd=tmp_path, timeout=30)
    assert_rejected(proc, 'usage:', '--no-such-flag')
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize('args, needle', [
    (['--ros-args', '-p'], '--ros-args: Failed to parse ROS arguments'),
    (['--ros-args', '--params-file', '/nonexistent/p.yaml'], '/nonexistent/p.yaml'),
    (['stray'], 'unrecognized arguments: stray'),
])
@pytest.mark.parametrize('package, executable', [('robcutt_sim', 'vehicle'),
                                                 ('robcutt_bringup', 'recorder'),
                                                 ('robcutt_guidance', 'guidance')])
def test_node_bad_ros_args(tmp_path, package, executable, args, needle):
    proc = run(package, executable, *args, cwd=tmp_path, timeout=30)
    assert_rejected(proc, needle)
    assert os.listdir(tmp_path) == []


def test_vehicle_help_lists_its_own_exit_code(tmp_path):
    proc = run('robcutt_sim', 'vehicle', '--help', cwd=tmp_path, timeout=30)
    assert re.search(r'^\s+4\s+the vehicle left the work volume', proc.stdout, re.M)
    assert 'node.clock_mode = ' in proc.stdout and 'period = 0.05' in proc.stdout


def test_bringup_help_gives_the_domain_range_and_defaults(tmp_path):
    proc = run('robcutt_bringup', 'bringup', '--help', cwd=tmp_path, timeout=30)
    text = ' '.join(proc.stdout.split())
    assert 'ROS domain, 0-232' in text
    assert '(default: lockstep)' in text and '(default: 3)' in text
    assert re.search(r'^\s+3\s+time limit', proc.stdout, re.M)
    assert re.search(r'^\s+130\s+interrupted', proc.stdout, re.M)


@pytest.mark.parametrize('content', [b'hello\n', b'', b'\x89MCAP0\r\n'],
                         ids=['text', 'empty', 'magic-only'])
def test_report_on_a_file_that_is_not_a_bag(tmp_path, content):
    bag = tmp_path / 'notabag.mcap'
    bag.write_bytes(content)
    proc = run('robcutt_bringup', 'report', str(bag), cwd=tmp_path, timeout=60)
    assert_rejected(proc, f'report: {bag}')
    assert sorted(os.listdir(tmp_path)) == ['notabag.mcap']   # no report folder


def test_report_missing_bag_and_bad_options(tmp_path):
    assert_rejected(run('robcutt_bringup', 'report', str(tmp_path / 'nope'), cwd=tmp_path),
                    'nope: no such bag')
    (tmp_path / 'b.mcap').write_bytes(b'x')
    assert_rejected(run('robcutt_bringup', 'report', str(tmp_path / 'b.mcap'),
                        '--landing-threshold', 'nan', cwd=tmp_path),
                    'argument --landing-threshold')
    assert_rejected(run('robcutt_bringup', 'report', str(tmp_path / 'b.mcap'), '--out',
                        '/nonexistent/dir/out', cwd=tmp_path), '--out /nonexistent/dir/out')


@pytest.mark.parametrize('executable, args, needle', [
    ('sweep', ['--runs', '0'], 'argument --runs'),
    ('sweep', ['--jobs', '-2'], 'argument --jobs'),
    ('sweep', ['--time-limit', 'nan'], 'argument --time-limit'),
    ('sweep', ['--json', '/nonexistent/dir/s.json', '--runs', '1'],
     '--json /nonexistent/dir/s.json'),
    ('sweep', ['--set', 'guidance.lookahead=['], 'not valid YAML'),
    ('sweep', ['--runs', '40', '--draw', 'guidance.lookahead=uniform(1.0,2.5)'],
     'must be < 2*R_h'),
    ('bench_adrc_vs_pid', ['--seeds', 'x'], 'argument --seeds'),
    ('bench_inprocess_speed', ['--repeat', '0'], 'argument --repeat'),
    ('bench_lockstep_speed', ['--profile', '/nonexistent/dir/p'],
     '--profile /nonexistent/dir/p'),
    ('bench_fin_activity', ['--noise-scales', '-1'], 'argument --noise-scales'),
    ('bench_fin_activity', ['--freq-rates', '0'], 'argument --freq-rates'),
])
def test_sweep_and_bench_bad_values(tmp_path, executable, args, needle):
    proc = run('robcutt_bringup', executable, *args, cwd=tmp_path, timeout=60)
    assert_rejected(proc, needle)
    assert os.listdir(tmp_path) == []
