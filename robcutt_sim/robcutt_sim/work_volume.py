"""The work volume: the pool the vehicle must stay in.

The paper's experiments run in a pool (Sec. VI); ours is 5 x 4 x 1.1 m with its origin corner
at (0, 0, 0), x and y horizontal, z the depth (down). A vehicle more than ``margin`` outside
the box has hit a wall, the bottom or left the water: the simulated vehicle then applies the
safe command (zero frequency, neutral deflection) and the run ends with the reason that
:func:`violation` gives.
"""
from __future__ import annotations

import dataclasses

from robcutt_common.spec import required, validate

_AXES = ('x', 'y', 'z')


@dataclasses.dataclass(frozen=True)
class WorkVolumeParams:
    """Axis-aligned box in the earth frame (``work_volume:`` in ``config/vehicle.yaml``)."""

    enabled: bool = required('stop the vehicle when it leaves the box by more than margin',
                             kind=bool)
    min: tuple = required('lowest corner (x, y, z)', 'm', kind=tuple, length=3)  # noqa: A003
    max: tuple = required('highest corner (x, y, z); z is depth, down',  # noqa: A003
                          'm', kind=tuple, length=3)
    margin: float = required('tolerance outside the box before the vehicle is stopped', 'm',
                             min=0.0)

    def __post_init__(self):
        validate(self)
        for name in ('min', 'max'):
            if len(getattr(self, name)) != 3:
                raise ValueError(f'WorkVolumeParams.{name} = {getattr(self, name)!r}: must be '
                                 f'(x, y, z)')
        for axis, lo, hi in zip(_AXES, self.min, self.max):
            if lo >= hi:
                raise ValueError(f'WorkVolumeParams: min {axis} = {lo} m must be below '
                                 f'max {axis} = {hi} m')


def violation(params: WorkVolumeParams, position) -> str | None:
    """Why ``position`` (x, y, z) [m] is outside the volume by more than the margin, or None."""
    if not params.enabled:
        return None
    for axis, value, lo, hi in zip(_AXES, position, params.min, params.max):
        if value < lo - params.margin:
            return (f'{axis} = {value:.3f} m < min {lo:.3f} m - margin '
                    f'{params.margin:.3f} m')
        if value > hi + params.margin:
            return (f'{axis} = {value:.3f} m > max {hi:.3f} m + margin '
                    f'{params.margin:.3f} m')
    return None
