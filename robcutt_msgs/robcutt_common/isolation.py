"""Keep every robcutt run on its own DDS domain, discoverable on localhost only.

Two runs on one machine must never hear each other (a test run and a launcher run, or two launcher
runs). Each run claims a ``ROS_DOMAIN_ID`` by holding an exclusive ``flock`` on
``$TMPDIR/robcutt-ros-domain-<id>.lock`` for its lifetime; the kernel releases the lock when the
process dies, so a crashed run frees its domain. Discovery is limited with
``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` (Jazzy's replacement of ``ROS_LOCALHOST_ONLY``).

A run across hosts names its peers: discovery stays on localhost plus the listed hosts
(``ROS_STATIC_PEERS``, Jazzy's improved dynamic discovery; one side listing the other is enough).
Opening discovery to the whole subnet (``SUBNET``: anyone who can reach the multicast group and
knows the domain ID) is a separate, explicit choice.

ROS-free: the environment must be set before ``rclpy.init``.
"""
from __future__ import annotations

import fcntl
import os
import random
import re
import tempfile

# Domain IDs 1..100: inside the range whose DDS ports stay clear of Linux's ephemeral
# ports with the default port mapping; 0 (the default domain) is left to users.
DOMAIN_MIN = 1
DOMAIN_MAX = 100

_held: list = []  # open lock files; closing one releases its domain

# The RTPS well-known ports (DDS-RTPS 2.2, sec. 9.6.1.1, Fast DDS's defaults):
#   port = PB + DG * domain + offset (+ PG * participant for the unicast ports)
# with PB = 7400, DG = 250, PG = 2 and offsets d0 = 0, d1 = 10, d2 = 1, d3 = 11. The
# highest port of a domain is its user unicast port of the last participant,
# PB + DG*domain + d3 + PG*(participants - 1); it must fit in 16 bits (65535).
RTPS_PB, RTPS_DG, RTPS_PG, RTPS_D3 = 7400, 250, 2, 11
PORT_MAX = 65535
# Participants one run needs on its domain: 7 nodes, recorder, launcher monitor, and room
# for restarts, ros2 CLI tools and test probes.
PARTICIPANTS = 32


def max_domain_id(participants: int = PARTICIPANTS) -> int:
    """Return the largest domain ID whose ports fit for ``participants`` participants.

    232 for up to 63 participants (PB + 250*232 + 11 + 2*62 = 65535).
    """
    return (PORT_MAX - RTPS_PB - RTPS_D3 - RTPS_PG * (participants - 1)) // RTPS_DG


def check_domain_id(text, where: str = 'ROS_DOMAIN_ID') -> int:
    """Return a domain ID, an integer in [0, :func:`max_domain_id`]; ValueError naming ``where``.

    The same range for ``bringup --domain-id`` and a node's inherited ``ROS_DOMAIN_ID``
    (above it Fast DDS cannot compute its ports and the node dies without a word).
    """
    hi = max_domain_id()
    try:
        value = int(str(text).strip())
    except ValueError:
        raise ValueError(f'{where} = {str(text)[:40]!r}: must be an integer in [0, {hi}]') \
            from None
    if not 0 <= value <= hi:
        raise ValueError(f'{where} = {value}: must be in [0, {hi}] (RTPS ports 7400 + '
                         f'250*ID + 11 + 2*participant must stay <= {PORT_MAX} for '
                         f'{PARTICIPANTS} participants)')
    return value


def ephemeral_overlap(domain: int, participants: int = PARTICIPANTS) -> tuple | None:
    """Return the kernel's ephemeral port range if the domain's ports fall inside it, else None.

    A DDS port inside ``/proc/sys/net/ipv4/ip_local_port_range`` can be taken by any
    outgoing connection; ROS 2 advises IDs 0-101 and 215-232 on Linux for that reason.
    """
    try:
        with open('/proc/sys/net/ipv4/ip_local_port_range') as f:
            lo, hi = (int(v) for v in f.read().split())
    except (OSError, ValueError):
        return None
    first = RTPS_PB + RTPS_DG * domain
    last = first + RTPS_D3 + RTPS_PG * (participants - 1)
    return (lo, hi) if first <= hi and last >= lo else None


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


_HOST = re.compile(r'^[A-Za-z0-9._:-]+$')    # a host name, IPv4 or IPv6 address


def check_peers(peers) -> tuple:
    """Return the peer hosts, checked: each a host name or address (no ';', no spaces)."""
    out = []
    for peer in peers:
        if not isinstance(peer, str) or not _HOST.match(peer):
            raise ValueError(f'peer {peer!r}: expected a host name or an IP address')
        out.append(peer)
    return tuple(out)


def isolate_environment(env: dict | None = None, *, domain_id: int | None = None,
                        peers=(), whole_subnet: bool = False) -> dict:
    """Set ``ROS_DOMAIN_ID`` (claimed unless given) and the discovery range in ``env``.

    ``env`` defaults to ``os.environ``. Discovery: localhost only; plus the hosts in
    ``peers`` (``ROS_STATIC_PEERS``); or, with ``whole_subnet``, every host on the
    subnet (an explicit choice). An inherited ``ROS_STATIC_PEERS`` is removed unless
    peers are given, so a local run never reaches another host by accident.
    """
    env = os.environ if env is None else env
    peers = check_peers(peers)
    env['ROS_DOMAIN_ID'] = str(claim_domain_id() if domain_id is None else domain_id)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'SUBNET' if whole_subnet else 'LOCALHOST'
    if peers:
        env['ROS_STATIC_PEERS'] = ';'.join(peers)
    else:
        env.pop('ROS_STATIC_PEERS', None)
    env.pop('ROS_LOCALHOST_ONLY', None)
    return env
