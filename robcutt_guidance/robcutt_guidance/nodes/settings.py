"""The node-adapter settings (``node.*`` parameters) shared by the guidance nodes."""
from __future__ import annotations

import dataclasses

from robcutt_common.control_rate import STALE_TIMEOUT, TIMEOUT_MAX
from robcutt_common.spec import param, validate


@dataclasses.dataclass(frozen=True)
class PoseInputSettings:
    """How old a pose may be before a guidance node reports stale input."""

    stale_timeout: float = param(STALE_TIMEOUT, 'poses older than this are reported as '
                                 'stale input on /diagnostics', 's', min=0.0, min_exclusive=True,
                                 max=TIMEOUT_MAX)

    def __post_init__(self):
        validate(self)
