"""Keep every robcutt run on its own DDS domain, discoverable on localhost only.

Two runs on one machine must never hear each other (a test run and a launcher run,
or two launcher runs). Each run claims a ``ROS_DOMAIN_ID`` by holding an exclusive
``flock`` on ``$TMPDIR/robcutt-ros-domain-<id>.lock`` for its lifetime; the kernel
releases the lock when the process dies, so a crashed run frees its domain.
Discovery is limited with ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` (Jazzy's
replacement of ``ROS_LOCALHOST_ONLY``).

ROS-free: the environment must be set before ``rclpy.init``.
"""
from __future__ import annotations

import fcntl
import os
import random
import tempfile

# Domain IDs 1..100: inside the range whose DDS ports stay clear of Linux's ephemeral
# ports with the default port mapping; 0 (the default domain) is left to users.
DOMAIN_MIN = 1
DOMAIN_MAX = 100

_held: list = []  # open lock files; closing one releases its domain


def claim_domain_id(lo: int = DOMAIN_MIN, hi: int = DOMAIN_MAX) -> int:
    """Claim a free domain ID in ``[lo, hi]`` for the life of this process."""
    ids = list(range(lo, hi + 1))
    random.Random(os.getpid()).shuffle(ids)
    for domain in ids:
        path = os.path.join(tempfile.gettempdir(), f'robcutt-ros-domain-{domain}.lock')
        handle = open(path, 'a+')
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        _held.append(handle)
        return domain
    raise RuntimeError(f'no free ROS domain ID in [{lo}, {hi}]: every one is held by '
                       'another robcutt run on this machine')


def isolate_environment(env: dict | None = None, *, domain_id: int | None = None,
                        across_hosts: bool = False) -> dict:
    """Set ``ROS_DOMAIN_ID`` (claimed unless given) and the discovery range in ``env``.

    ``env`` defaults to ``os.environ``. ``across_hosts=True`` widens discovery to the
    subnet, for a run that must reach another machine (an explicit choice).
    """
    env = os.environ if env is None else env
    env['ROS_DOMAIN_ID'] = str(claim_domain_id() if domain_id is None else domain_id)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'SUBNET' if across_hosts else 'LOCALHOST'
    env.pop('ROS_LOCALHOST_ONLY', None)
    return env
