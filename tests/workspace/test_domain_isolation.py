"""Each test process (each pytest-xdist worker too) holds its own ROS domain.

``tests/conftest.py`` claims a ``ROS_DOMAIN_ID`` in every process that runs tests: the
claim is an exclusive lock on ``robcutt-ros-domain-<id>.lock`` held for the process's
life, so no other process (another worker, another run) can hold the same domain.
"""
import os
import subprocess
import sys
import tempfile


def test_this_process_holds_the_lock_of_its_domain():
    domain = int(os.environ['ROS_DOMAIN_ID'])
    assert os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    path = os.path.join(tempfile.gettempdir(), f'robcutt-ros-domain-{domain}.lock')
    # another process cannot take it while this one runs
    probe = ('import fcntl, sys\n'
             'f = open(sys.argv[1], "a+")\n'
             'try:\n'
             '    fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)\n'
             'except OSError:\n'
             '    sys.exit(3)\n')
    assert subprocess.run([sys.executable, '-c', probe, path], timeout=30).returncode == 3
    # and a process of its own claims another one
    claim = ('from robcutt_common.isolation import claim_domain_id\n'
             'print(claim_domain_id())\n')
    other = subprocess.run([sys.executable, '-c', claim], capture_output=True, text=True,
                           timeout=60, check=True)
    assert int(other.stdout) != domain
