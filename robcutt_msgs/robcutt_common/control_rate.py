"""The control period: the one default of every node's ``period``, and its timeouts.

The paper's loop runs at the 20 Hz of its global visual tracking system (Sec. VI), so
every periodic module (the controllers' TD and ESO, eqs. 15 and 20; the allocation's
rate limits; the simulated vehicle's step of eq. 1) uses one period h. Its default is
written here once; a scenario may set another (``scenario.period``), which the scenario
loader hands to every node. The stale-input timeouts (an input older than that is
stale, the output safe) are :data:`STALE_PERIODS` periods.

This module imports neither rclpy nor any ROS package.
"""
from __future__ import annotations

CONTROL_PERIOD = 0.05   # [s] h: the 20 Hz beat of the tracking system (Sec. VI)
STALE_PERIODS = 5       # [-] an input older than this many periods is stale
# [s] the longest stale-input timeout a node accepts (a minute without input is no
# control loop any more)
TIMEOUT_MAX = 60.0


def stale_timeout(period: float = CONTROL_PERIOD) -> float:
    """Return the stale-input timeout [s] of a loop with control period ``period`` [s]."""
    return STALE_PERIODS * period


STALE_TIMEOUT = stale_timeout()   # [s] the default stale timeout
