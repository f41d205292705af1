"""PID baseline of the three channels, and the ADRC/PID choice of a controller node."""
from robcutt_control.pid.controllers import (
    DEPTH_PID_GAINS, HEADING_PID_GAINS, SURGE_PID_GAINS, DepthPID, HeadingPID, PidGains,
    PidParams, SurgePID, pole_placement)
from robcutt_control.pid.selection import (
    ALGORITHMS, DEPTH_CONTROLLER_DEFAULTS, HEADING_CONTROLLER_DEFAULTS,
    SURGE_CONTROLLER_DEFAULTS, ControllerParams, make_controller)

__all__ = [
    'ALGORITHMS', 'ControllerParams', 'DEPTH_CONTROLLER_DEFAULTS', 'DEPTH_PID_GAINS',
    'DepthPID', 'HEADING_CONTROLLER_DEFAULTS', 'HEADING_PID_GAINS', 'HeadingPID',
    'PidGains', 'PidParams', 'SURGE_CONTROLLER_DEFAULTS', 'SURGE_PID_GAINS', 'SurgePID',
    'make_controller', 'pole_placement',
]
