"""robcutt_common and the algorithm modules import with ROS unavailable.

Each check runs a fresh interpreter whose ``sys.meta_path`` refuses rclpy, rcl_interfaces,
rosidl and every ``*_msgs`` package, then imports every module
of the packages that claim to be ROS-free: all of robcutt_common, and every module of
robcutt_guidance, robcutt_control and robcutt_sim outside ``nodes/`` except the named
message adapters. The blocker is itself checked: robcutt_ros must fail under it.
ament_index_python stays importable: it only finds a package's installed share folder
(robcutt_control.defaults reads Table I from there), with no middleware.
"""
import subprocess
import sys
import textwrap

import pytest

# ROS adapters that live beside the algorithms, outside nodes/ (message conversions).
ROS_ADAPTERS = {'robcutt_guidance.helix_msg'}

_BLOCKER = textwrap.dedent("""
    import importlib, importlib.abc, json, pkgutil, sys

    BLOCKED = ('rclpy', 'rcl_interfaces', 'rosidl')

    class NoRos(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            top = name.split('.')[0]
            if top in BLOCKED or top.endswith('_msgs'):
                raise ImportError(f'blocked: {name}')
            return None

    sys.meta_path.insert(0, NoRos())
    packages, skip = json.loads(sys.argv[1]), set(json.loads(sys.argv[2]))
    done = []
    for package in packages:
        mod = importlib.import_module(package)
        done.append(package)
        if not hasattr(mod, '__path__'):
            continue
        for info in pkgutil.walk_packages(mod.__path__, package + '.'):
            if '.nodes' in info.name or info.name in skip:
                continue
            importlib.import_module(info.name)
            done.append(info.name)
    leaked = sorted(m for m in sys.modules
                    if m.split('.')[0] in BLOCKED or m.split('.')[0].endswith('_msgs'))
    print(json.dumps({'imported': done, 'leaked': leaked}))
""")


def _import_without_ros(packages, skip=()):
    import json
    return subprocess.run(
        [sys.executable, '-c', _BLOCKER, json.dumps(list(packages)), json.dumps(list(skip))],
        capture_output=True, text=True, timeout=120)


@pytest.mark.timeout(180)
@pytest.mark.parametrize('package', ['robcutt_common', 'robcutt_guidance', 'robcutt_control',
                                     'robcutt_sim'])
def test_pure_modules_import_without_ros(package):
    import json
    proc = _import_without_ros([package], ROS_ADAPTERS)
    assert proc.returncode == 0, proc.stderr[-2000:]
    out = json.loads(proc.stdout.splitlines()[-1])
    assert out['leaked'] == []
    # the walk reached the package's modules, not only its __init__
    assert len(out['imported']) >= 3, out['imported']
    if package == 'robcutt_common':
        assert {'robcutt_common.spec', 'robcutt_common.topics', 'robcutt_common.conversions',
                'robcutt_common.angles'} <= set(out['imported'])


@pytest.mark.timeout(180)
@pytest.mark.parametrize('module', ['robcutt_ros.node_main', 'robcutt_ros.qos',
                                    'robcutt_guidance.helix_msg'])
def test_blocker_refuses_the_ros_half(module):
    proc = _import_without_ros([module])
    assert proc.returncode != 0
    assert 'blocked: ' in proc.stderr
