"""The node-adapter settings (``node.*`` parameters) shared by the control nodes."""
from __future__ import annotations

import dataclasses

from robcutt_common.control_rate import STALE_PERIODS, STALE_TIMEOUT, TIMEOUT_MAX
from robcutt_common.spec import param, validate


@dataclasses.dataclass(frozen=True)
class StaleInputSettings:
    """How old an input may be before a control node makes its output safe."""

    stale_timeout: float = param(STALE_TIMEOUT, f'inputs older than this ({STALE_PERIODS} '
                                 'periods) give the safe '
                                 'output: no effort from a controller, the safe fin '
                                 'command from the allocation', 's', min=0.0,
                                 min_exclusive=True, max=TIMEOUT_MAX)

    def __post_init__(self):
        validate(self)
