"""Choosing ADRC or PID for one channel: the parameter set of a controller node.

A controller node (and the in-process ControlStack) reads one
:class:`ControllerParams`: the ADRC parameters as before, flat (``kp``, ``omega_o``,
``effort_max``, ...), plus

* ``algorithm``: ``adrc`` (default) or ``pid``;
* ``pid.*``: the PID gains (:class:`~robcutt_control.pid.controllers.PidGains`).

The channel's ``period``, ``effort_min`` and ``effort_max`` serve both algorithms, so
the PID saturates exactly where the ADRC does. Both sets are always declared; only the
selected one is used, so adding the ``pid`` block changes no ADRC run.
"""
from __future__ import annotations

import dataclasses

from robcutt_common.spec import nested, required

from robcutt_control.adrc.controllers import AdrcParams, DepthADRC, HeadingADRC, SurgeADRC
from robcutt_control.pid.controllers import DepthPID, HeadingPID, PidGains, PidParams, SurgePID

ALGORITHMS = ('adrc', 'pid')

# channel -> (ADRC class, PID class)
CONTROLLER_CLASSES = {
    'surge': (SurgeADRC, SurgePID),
    'heading': (HeadingADRC, HeadingPID),
    'depth': (DepthADRC, DepthPID),
}


@dataclasses.dataclass(frozen=True)
class ControllerParams(AdrcParams):
    """Parameters of one controller node: the ADRC set, the choice, and the PID gains."""

    algorithm: str = required('control law of this channel', choices=ALGORITHMS, kind=str)
    pid: PidGains = nested(PidGains)

    def __post_init__(self):
        super().__post_init__()
        self.pid_params()           # the PID set must be valid with the shared limits too

    def adrc_params(self) -> AdrcParams:
        return AdrcParams(**{f.name: getattr(self, f.name)
                             for f in dataclasses.fields(AdrcParams)})

    def pid_params(self) -> PidParams:
        return PidParams.from_gains(self.pid, self.period, self.effort_min, self.effort_max)

    @classmethod
    def combine(cls, adrc: AdrcParams, pid: PidGains, algorithm: str = 'adrc'):
        values = {f.name: getattr(adrc, f.name) for f in dataclasses.fields(AdrcParams)}
        return cls(algorithm=algorithm, pid=pid, **values)


def make_controller(channel: str, params: ControllerParams):
    """Return the controller ``params.algorithm`` selects for ``channel`` (surge/heading/depth)."""
    try:
        adrc_cls, pid_cls = CONTROLLER_CLASSES[channel]
    except KeyError:
        raise ValueError(f'make_controller: channel {channel!r} must be one of '
                         f'{sorted(CONTROLLER_CLASSES)}') from None
    if params.algorithm == 'pid':
        return pid_cls(params.pid_params())
    return adrc_cls(params.adrc_params())
