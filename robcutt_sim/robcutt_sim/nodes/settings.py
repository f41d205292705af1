"""The vehicle node's adapter settings (parameters ``node.*``), ROS-free.

Here, not in the node, so that ``simulate`` and ``bringup`` check a scenario's
``vehicle.node.*`` values before anything starts (``closed_loop.check_parameters``)
without importing rclpy. Their values: the ``node`` block of ``config/vehicle.yaml``.
"""
from __future__ import annotations

import dataclasses

from robcutt_common import topics
from robcutt_common.param_files import package_defaults
from robcutt_common.spec import NODE_KEY, required, validate

REALTIME, LOCKSTEP = 'realtime', 'lockstep'
# the output topics, by the names node.wait_for_subscribers knows them
OUTPUTS = (topics.POSE, topics.ODOMETRY, topics.GROUND_TRUTH, topics.APPLIED_WRENCH,
           topics.STEP_RECORD)


@dataclasses.dataclass(frozen=True)
class VehicleNodeSettings:
    """Adapter settings of the vehicle node (parameters ``node.*``)."""

    seed: int = required('seed of the disturbance and tracking-noise streams', min=0,
                         max=2 ** 32 - 1, kind=int)
    clock_mode: str = required('realtime: wall-clock 20 Hz; lockstep: publish /clock '
                               'and step when the fin command arrives',
                               choices=(REALTIME, LOCKSTEP), kind=str)
    lockstep_timeout: float = required('lockstep: wall time to wait for the fin command of a '
                                       'step before stepping anyway', 's', min=0.0,
                                       min_exclusive=True, max=600.0)
    startup_timeout: float = required('lockstep: wall time to wait for the graph to answer '
                                      'the first pose', 's', min=0.0, min_exclusive=True,
                                      max=3600.0)
    resend_period: float = required('lockstep: wall period of re-sending the first pose',
                                    's', min=0.0, min_exclusive=True, max=10.0)
    max_steps: int = required('stop after this many steps (0: run until shut down)', min=0,
                              kind=int)
    stop_at_target: bool = required('lockstep: wait for the guidance setpoint of each '
                                    'pose too; after the step whose setpoint says target_reached '
                                    'hold (no more steps) until shut down', kind=bool)
    time_limit: float = required('lockstep: the state at this sim time is the last one; '
                                 'hold after its answer (0: no limit)', 's', min=0.0,
                                 max=86400.0)
    fin_command_publishers: str = required('comma-separated names of the '
                                           'nodes whose fin_command the driver applies (in this '
                                           "node's namespace, or /ns/name); '' = any publisher",
                                           kind=str)
    on_foreign_publisher: str = required('while another node publishes fin_command: '
                                         'ignore = drop its commands (by publisher GID) and '
                                         'follow the allowed publisher; safe = apply the safe '
                                         'command', choices=('ignore', 'safe'), kind=str)
    wait_for_subscribers: str = required('comma-separated names of nodes (e.g. a recorder) '
                                         'that must subscribe to every vehicle output before '
                                         'the first step, so they miss nothing; NAME:OUTPUT'
                                         '[+OUTPUT...] waits only for those outputs (pose, '
                                         "odometry, ground_truth, applied_wrench) ('' = none)",
                                         kind=str)
    applied_wrench_decimation: int = required('publish applied_wrench (diagnostics only) at '
                                              'every n-th step, and only while somebody '
                                              'subscribes (1 = every step)', 'steps', min=1,
                                              kind=int)
    step_record: bool = required('publish step_record, one per step (the run log row and '
                                 'the deadline counts); takes guidance/setpoint and wrench '
                                 'too, and lockstep waits for them', kind=bool)

    def __post_init__(self):
        validate(self)
        waited_subscribers(self.wait_for_subscribers, OUTPUTS)


def node_settings_defaults(**changes) -> VehicleNodeSettings:
    """Return the ``node.*`` settings of ``config/vehicle.yaml``, with ``changes``."""
    settings = package_defaults(VehicleNodeSettings, 'robcutt_sim', 'vehicle', NODE_KEY)
    return dataclasses.replace(settings, **changes)


def waited_subscribers(spec: str, outputs) -> list:
    """``node.wait_for_subscribers`` as ``[(node name, outputs or None = all)]``.

    Raises ValueError naming an unknown output (``outputs``: the known names).
    """
    waited = []
    for entry in (e.strip() for e in spec.split(',')):
        if not entry:
            continue
        name, _, wanted = entry.partition(':')
        chosen = [o.strip() for o in wanted.split('+') if o.strip()] if wanted else None
        for o in chosen or ():
            if o not in outputs:
                raise ValueError(f'node.wait_for_subscribers: {entry!r}: unknown output '
                                 f'{o!r} (one of {", ".join(sorted(outputs))})')
        waited.append((name.strip(), chosen))
    return waited
