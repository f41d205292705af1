"""rclpy's private API is used in one module, robcutt_ros.rclpy_private, written for rclpy 7.1.

If rclpy changes (a new ROS 2 distribution), these tests say which private name is gone:
check each entry of ``PRIVATE_NAMES`` against the new rclpy, then update ``WRITTEN_FOR``.
"""
import importlib
from importlib.metadata import version
from pathlib import Path
import re

import pytest

from robcutt_ros.rclpy_private import PRIVATE_NAMES, WRITTEN_FOR

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ('robcutt_msgs', 'robcutt_guidance', 'robcutt_control', 'robcutt_sim',
            'robcutt_bringup')
# rclpy's private modules, and the private names robcutt once used elsewhere
PRIVATE_USE = re.compile(r'rclpy\.impl\b|rclpy\._|rclpy_implementation|'
                         r'\._(?:state_machine|service_change_state|parameter_overrides|'
                         r'update_state)\b')


def _resolve(owner: str):
    if owner == 'rclpy_implementation':
        return importlib.import_module('rclpy.impl.implementation_singleton').rclpy_implementation
    if owner.startswith('rclpy_implementation.'):
        return getattr(_resolve('rclpy_implementation'), owner.split('.', 1)[1])
    try:
        return importlib.import_module(owner)
    except ImportError:
        module, name = owner.rsplit('.', 1)
        return getattr(importlib.import_module(module), name)


def test_it_was_written_for_the_installed_rclpy():
    installed = version('rclpy')
    assert tuple(int(x) for x in installed.split('.')[:2]) == WRITTEN_FOR == (7, 1), (
        f'robcutt_ros.rclpy_private was written for rclpy 7.1 (ROS 2 Jazzy), the installed '
        f'rclpy is {installed}')


@pytest.mark.parametrize('owner, name', PRIVATE_NAMES, ids=lambda v: str(v))
def test_each_private_name_it_uses_exists(owner, name):
    assert hasattr(_resolve(owner), name), f'{owner}.{name} is gone from rclpy {version("rclpy")}'


def test_no_other_module_uses_a_private_rclpy_name():
    found = []
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob('*.py')):
            if path.name == 'rclpy_private.py':
                continue
            for n, line in enumerate(path.read_text(encoding='utf-8').splitlines(), 1):
                if PRIVATE_USE.search(line.split('#')[0]):
                    found.append(f'{path.relative_to(ROOT)}:{n}: {line.strip()}')
    assert found == []
    assert len(PRIVATE_NAMES) == 10
