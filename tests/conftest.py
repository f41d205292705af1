"""Test-run isolation: one DDS domain per run, discovery on localhost only.

This runs before any test imports rclpy, so every rclpy context of the test process
and every node process a test starts (they inherit the environment) share one
claimed ``ROS_DOMAIN_ID`` that no other run on this machine holds. Generated result
pages go to a folder of the run's own (``$ROBCUTT_RESULTS_DIR``), never into ``doc/``.
"""
import os
import tempfile

import pytest

from robcutt_common.isolation import isolate_environment


def pytest_configure(config):
    env = isolate_environment()
    config.stash_domain_id = env['ROS_DOMAIN_ID']
    os.environ['ROBCUTT_RESULTS_DIR'] = tempfile.mkdtemp(prefix='robcutt-results-')


def pytest_report_header(config):
    return f'robcutt: ROS_DOMAIN_ID={config.stash_domain_id}, discovery LOCALHOST'


@pytest.fixture
def context():
    """Give the test an rclpy context of its own (on the run's domain), shut down after it."""
    import rclpy
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.try_shutdown(context=ctx)
