"""The per-step log of a run and its summary, shared by every way of running.

The in-process loop (``closed_loop.run``) and the graph's vehicle (one
robcutt_msgs/StepRecord per step, read back by ``graph_monitor.GraphMonitor.log``) both
fill one table of ``LOG_COLUMNS``, one row per control step (before the vehicle
steps); ``log_metrics`` turns either into the same metrics, ``summary_object`` into
the JSON summary of ``simulate --json`` and ``bringup --json``, and ``format_summary``
into its plain-text form.

ROS-free.
"""
from __future__ import annotations

import numpy as np

from robcutt_bringup.analysis.metrics import fin_limits_of, summarize
from robcutt_common.spec import from_mapping
from robcutt_guidance.helix import HelixResult
from robcutt_sim.vehicle import VehicleParams

# Columns of a run's log, one row per control step (before the vehicle steps).
LOG_COLUMNS = (
    't', 'x', 'y', 'z', 'psi', 'u', 'v', 'w', 'r',            # true state
    'x_meas', 'y_meas', 'z_meas', 'psi_meas',                  # tracking (NaN: dropped)
    'u_meas', 'v_meas', 'w_meas', 'r_meas',
    'psi_d', 'z_d', 'u_d', 'guidance_error',                   # guidance
    'tau_u', 'tau_r', 'tau_w',                                 # applied efforts
    'fin_left_hz', 'fin_right_hz', 'amplitude', 'phase', 'deflection',  # fin command
)
COL = {name: i for i, name in enumerate(LOG_COLUMNS)}


def log_metrics(helix, log: np.ndarray, reached: bool, scenario) -> dict:
    """Return the metrics of a per-step table (in-process or from the graph)."""
    fins = from_mapping(VehicleParams, scenario.algorithm_parameters('vehicle')).fins
    return summarize(helix, log[:, COL['t']], log[:, COL['x']:COL['z'] + 1],
                     log[:, COL['tau_u']:COL['tau_w'] + 1],
                     log[:, COL['fin_left_hz']:COL['deflection'] + 1], reached,
                     scenario.metrics.landing_threshold, scenario.metrics.landing_dwell,
                     fin_limits_of(fins), scenario.metrics.approach_within)


def helix_summary(result: HelixResult) -> dict:
    h = result.helix
    return {
        'axis': list(h.axis), 'radius': h.radius, 'start': list(h.start),
        'alpha': h.alpha, 'total_angle': h.total_angle, 'slope': h.slope,
        'turns': h.turns, 'handedness': h.handedness, 'height': h.height,
        'end': list(result.end_point), 'target_on_circle': result.target_on_circle,
    }


def summary_object(name: str, seed: int, helix_result: HelixResult, metrics: dict,
                   sim_time_s: float, wall_time_s: float) -> dict:
    """Return the JSON summary shared by ``simulate --json`` and ``bringup --json``."""
    out = {'scenario': name, 'seed': seed, 'helix': helix_summary(helix_result)}
    out.update(metrics)
    out['sim_time_s'] = sim_time_s
    out['wall_time_s'] = wall_time_s
    return out


def _measure(v, unit='m', fmt='.3f') -> str:
    return 'n/a' if v is None else f'{v:{fmt}} {unit}'


def _fin_activity_line(act: dict) -> str:
    def pct(name):
        f = act[name]['at_limit_fraction']
        return 'n/a' if f is None else f'{100.0 * f:.1f}%'
    return ('  after landing, time at a limit: F_L ' + pct('freq_left_hz')
            + ', F_R ' + pct('freq_right_hz') + ', theta_B ' + pct('deflection_rad')
            + f"; deflection variation {act['deflection_rad']['tv_per_s']:.3f} rad/s")


def format_summary(summary: dict) -> str:
    """Return the plain-text summary of ``simulate`` and ``bringup`` (keys of ``--json``)."""
    m = _measure
    outcome = summary.get('outcome')
    helix = summary['helix']
    lines = [
        f"scenario {summary['scenario']}  seed {summary['seed']}"
        + (f'  outcome: {outcome}' if outcome else ''),
        f"  helix: axis {helix['axis']}, R {helix['radius']} m, "
        f"N {helix['turns']}, {helix['handedness']}-handed, "
        f"total angle {helix['total_angle']:.3f} rad, "
        f"slope {helix['slope']:.4f} m/rad",
        f"  landed: {summary['landed']}  landing time {m(summary['landing_time_s'], 's', '.1f')}",
        f"  max error after landing {m(summary['max_error_after_landing_m'])}, "
        f"RMS {m(summary['rms_error_after_landing_m'])}",
        f"  final distance to target {m(summary['final_distance_m'])}, "
        f"reached: {summary['reached']}",
        f"  simulated {summary['sim_time_s']:.1f} s in {summary['wall_time_s']:.2f} s wall",
    ]
    a = summary.get('approach')
    if a:
        lines.insert(-1, f"  approach: first within {a['within_m']:g} m at "
                     f"{m(a['first_within_s'], 's', '.1f')}, largest error after "
                     f"{m(a['max_error_after_first_within_m'])}")
    act = (summary.get('fin_activity') or {}).get('after_landing')
    if act:
        lines.insert(-1, _fin_activity_line(act))
    d = summary.get('deadlines')
    if d:
        lines.insert(-1, f"  deadlines: {d['late_steps']} late steps of {d['steps']} "
                     f"({100.0 * d['late_fraction']:.2f}%), {d['stale_safe_outputs']} safe "
                     'outputs from stale input')
    if outcome == 'interrupted':
        lines.append('  interrupted: the run was stopped before its end; the figures cover '
                     'the simulated time above only')
    return '\n'.join(lines)
