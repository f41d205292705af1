"""Time series of one run, read from a bag (rosbag2 folder with an MCAP file).

Topics are matched by their name's suffix (``/robcutt/ground_truth`` matches
``ground_truth``) and checked against their type. Every time is the message's
``header.stamp`` (the stamp of the pose behind it, carried through guidance and
control; sim time in simulation; the receive time for a message without a header); ``t``
is in seconds from the first position sample.

Samples of the metrics are the position samples; the efforts and fin parameters at
each sample are the last ones published at or before it (zero-order hold, NaN before
the first), as in the closed-loop log of :mod:`robcutt_bringup.closed_loop`.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from robcutt_bringup.recording.reader import bag_topics, read_messages
from robcutt_common import topics as names
from robcutt_common.conversions import ns_to_seconds
from robcutt_guidance import helix_msg
from robcutt_guidance.helix import Helix

ODOMETRY_TYPE = 'nav_msgs/msg/Odometry'
POSE_TYPE = 'geometry_msgs/msg/PoseStamped'
WRENCH_TYPE = 'geometry_msgs/msg/WrenchStamped'

# role -> (default topic name, type); the report looks each up by suffix
ROLES = {
    'helical_path': (names.HELICAL_PATH, 'robcutt_msgs/msg/HelicalPath'),
    'ground_truth': (names.GROUND_TRUTH, ODOMETRY_TYPE),
    'odometry': (names.ODOMETRY, ODOMETRY_TYPE),
    'pose': (names.POSE, POSE_TYPE),
    'setpoint': (names.SETPOINT, 'robcutt_msgs/msg/GuidanceSetpoint'),
    'fin_command': (names.FIN_COMMAND, 'robcutt_msgs/msg/FinCommand'),
    'wrench': (names.WRENCH, WRENCH_TYPE),
    'surge_effort': (names.SURGE_EFFORT, WRENCH_TYPE),
    'heading_effort': (names.HEADING_EFFORT, WRENCH_TYPE),
    'depth_effort': (names.DEPTH_EFFORT, WRENCH_TYPE),
}


class ReportError(ValueError):
    """The bag lacks what the report needs."""


@dataclasses.dataclass(frozen=True)
class Series:
    t: np.ndarray        # (n,) [s] from the run's start
    values: np.ndarray   # (n, k)

    def __len__(self) -> int:
        return len(self.t)

    def hold(self, at: np.ndarray) -> np.ndarray:
        """Zero-order hold at times ``at``: the last sample at or before each (NaN before)."""
        idx = np.searchsorted(self.t, at, side='right') - 1
        out = np.full((len(at), self.values.shape[1]), np.nan)
        ok = idx >= 0
        out[ok] = self.values[idx[ok]]
        return out


@dataclasses.dataclass(frozen=True)
class RunSeries:
    """What the figures and metrics are made of."""

    helix: Helix
    sources: dict              # role -> topic it was read from
    position: Series           # x, y, z [m] (ground truth, else the tracked pose)
    velocity: Series | None    # u, v, w [m/s] body frame
    setpoint: Series | None    # u_d [m/s], path_error [m], target_reached (0/1)
    fins: Series | None        # F_L, F_R [Hz], A, phi, theta_B [rad]
    efforts: np.ndarray        # (n, 3) tau_u [N], tau_r [N m], tau_w [N] at position.t
    t0_ns: int                 # time of the first position sample

    @property
    def reached(self) -> bool:
        return self.setpoint is not None and bool(np.any(self.setpoint.values[:, 2] > 0.5))

    def fins_at_samples(self) -> np.ndarray:
        if self.fins is None:
            return np.full((len(self.position), 5), np.nan)
        return self.fins.hold(self.position.t)


def find_topic(available: dict, suffix: str, type_name: str) -> str | None:
    """Return the topic of ``type_name`` named ``suffix`` in any namespace (shortest wins)."""
    suffix = suffix.strip('/')
    found = [t for t, ty in available.items() if ty == type_name
             and (t.strip('/') == suffix or t.endswith('/' + suffix))]
    return min(found, key=lambda t: (len(t), t)) if found else None


def helix_from_msg(msg) -> Helix:
    """Rebuild the :class:`Helix` of a robcutt_msgs/HelicalPath message."""
    try:
        return helix_msg.helix_from_msg(msg)
    except ValueError as exc:
        raise ReportError(f'helical_path: {exc}') from None


def _stamp_ns(m) -> int:
    header = getattr(m.msg, 'header', None)
    if header is not None:
        return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec
    return m.log_time_ns


def _series(messages, values_of, t0_ns: int) -> Series:
    """Return the samples in stamp order; a re-sent stamp (lockstep start) counts once."""
    unique = {}
    for m in messages:
        unique.setdefault(_stamp_ns(m), m)
    messages = [unique[k] for k in sorted(unique)]
    t = np.array([ns_to_seconds(_stamp_ns(m) - t0_ns) for m in messages])
    values = np.array([values_of(m.msg) for m in messages], dtype=float).reshape(len(t), -1)
    return Series(t, values)


def _odom_xyz(msg):
    p = msg.pose.pose.position
    return p.x, p.y, p.z


def _odom_uvw(msg):
    v = msg.twist.twist.linear
    return v.x, v.y, v.z


def _select_sources(bag: str, available) -> tuple:
    """Return (role -> topic, the position role, the velocity role or None).

    The roles are those the report reads; ReportError without a helix or a position
    topic.
    """
    sources = {role: topic for role, (suffix, ty) in ROLES.items()
               if (topic := find_topic(available, suffix, ty)) is not None}
    if 'helical_path' not in sources:
        raise ReportError(f'{bag}: no robcutt_msgs/msg/HelicalPath topic named '
                          f'*{names.HELICAL_PATH}; topics: {sorted(available)}')
    position_role = 'ground_truth' if 'ground_truth' in sources else 'pose'
    if position_role not in sources:
        raise ReportError(f'{bag}: neither *{names.GROUND_TRUTH} (nav_msgs/msg/Odometry) '
                          f'nor *{names.POSE} (PoseStamped); topics: {sorted(available)}')
    velocity_role = next((r for r in ('ground_truth', 'odometry') if r in sources), None)
    effort_roles = ({'wrench'} if 'wrench' in sources
                    else {'surge_effort', 'heading_effort', 'depth_effort'})
    needed = {'helical_path', position_role, velocity_role, 'setpoint', 'fin_command'}
    sources = {r: t for r, t in sources.items() if r in needed | effort_roles}
    return sources, position_role, velocity_role


def _messages_by_role(bag: str, sources: dict) -> dict:
    """Return role -> the bag's messages on its topic (a topic may serve several roles)."""
    by_role = {role: [] for role in sources}
    role_of = {}
    for role, topic in sources.items():
        role_of.setdefault(topic, []).append(role)
    for m in read_messages(bag, topics=sorted(role_of)):
        for role in role_of[m.topic]:
            by_role[role].append(m)
    return by_role


def _efforts(by_role: dict, position: Series, t0: int) -> np.ndarray:
    """Return (tau_u, tau_r, tau_w) held at the position samples; NaN where none was."""
    efforts = np.full((len(position), 3), np.nan)
    if by_role.get('wrench'):
        return _series(by_role['wrench'], lambda m: (
            m.wrench.force.x, m.wrench.torque.z, m.wrench.force.z), t0).hold(position.t)
    for col, (role, get) in enumerate((
            ('surge_effort', lambda m: (m.wrench.force.x,)),
            ('heading_effort', lambda m: (m.wrench.torque.z,)),
            ('depth_effort', lambda m: (m.wrench.force.z,)))):
        if by_role.get(role):
            efforts[:, col] = _series(by_role[role], get, t0).hold(position.t)[:, 0]
    return efforts


def load_run(bag: str) -> RunSeries:
    """Read the series of the report from ``bag``."""
    sources, position_role, velocity_role = _select_sources(bag, bag_topics(bag))
    by_role = _messages_by_role(bag, sources)
    if not by_role[position_role]:
        raise ReportError(f'{bag}: {sources[position_role]} holds no message')
    if not by_role['helical_path']:
        raise ReportError(f'{bag}: {sources["helical_path"]} holds no message')
    helix = helix_from_msg(by_role['helical_path'][-1].msg)   # the path being followed last
    t0 = min(_stamp_ns(m) for m in by_role[position_role])

    if position_role == 'ground_truth':
        position = _series(by_role['ground_truth'], _odom_xyz, t0)
    else:
        position = _series(by_role['pose'], lambda m: (m.pose.position.x, m.pose.position.y,
                                                       m.pose.position.z), t0)
    velocity = None
    if velocity_role is not None and by_role.get(velocity_role):
        velocity = _series(by_role[velocity_role], _odom_uvw, t0)
    setpoint = None
    if by_role.get('setpoint'):
        setpoint = _series(by_role['setpoint'], lambda m: (
            m.surge_speed, m.path_error, 1.0 if m.target_reached else 0.0), t0)
    fins = None
    if by_role.get('fin_command'):
        fins = _series(by_role['fin_command'], lambda m: (
            m.freq_left, m.freq_right, m.amplitude, m.phase, m.deflection), t0)
    efforts = _efforts(by_role, position, t0)
    sources = {r: t for r, t in sources.items() if by_role.get(r)}   # what was used
    return RunSeries(helix, sources, position, velocity, setpoint, fins, efforts, t0)


STEP_RECORD_TYPE = 'robcutt_msgs/msg/StepRecord'


def deadlines_of(bag: str) -> dict | None:
    """Return the run's deadline figures from the vehicle's last ``step_record``, or None.

    (steps, late steps and safe outputs from stale input, as the launcher's summary;
    None when the bag has no step record: a run without ``node.step_record``.)
    """
    from robcutt_sim.deadlines import deadline_summary
    topic = find_topic(bag_topics(bag), names.STEP_RECORD, STEP_RECORD_TYPE)
    if topic is None:
        return None
    last, period = None, None
    for m in read_messages(bag, [topic]):
        if last is not None and period is None:
            period = (_stamp_ns(m) - _stamp_ns(last)) * 1e-9
        last = m
    if last is None:
        return None
    r = last.msg
    return dict(deadline_summary(r.steps, r.late_steps, r.stale_safe_steps, period or 0.0),
                topic=topic)
