"""The launcher's summary and report writer: what a run ends with.

From the monitor's per-step table (graph_monitor) the same summary object as
``simulate --json`` (run_log), plus what only a graph run has: the clock, the outcome,
the deadlines (late steps, safe outputs from stale input: ``robcutt_sim.deadlines``),
the records the monitor missed and the messages of unexpected publishers. Then the
warnings, the printed summary, the trajectory CSV and the exit code.
"""
from __future__ import annotations

import json
import os
import sys

from robcutt_bringup.launch.lifecycle_driver import TransitionFailed
from robcutt_bringup.run import cli_options as cli
from robcutt_bringup.run.run_log import COL, format_summary, log_metrics, summary_object
from robcutt_bringup.run.trajectory import trajectory_columns, write_csv
from robcutt_common import topics
from robcutt_common.fin import FinSetpoint
from robcutt_guidance.helix import HelixResult
from robcutt_sim.deadlines import deadline_summary


def summarize(monitor, scenario, seed: int, wall: float, clock: str, outcome: str):
    """Return (summary, per-step log) of the run, or (None, None) without data (said why)."""
    monitor.resolve_pending(final=True)
    helix = monitor.helix
    if helix is None or not monitor.steps.rows:
        print(f'bringup: no data to summarise ({outcome})', file=sys.stderr)
        return None, None
    vehicle = scenario.algorithm_parameters('vehicle')
    fins = vehicle.get('fins', {})
    safe = FinSetpoint.safe(fins.get('amplitude_min', 0.0), fins.get('phase_initial', 0.0))
    log = monitor.log(vehicle['command_timeout'], safe, monitor.reached_stamp)
    metrics = log_metrics(helix, log, monitor.reached_stamp is not None, scenario)
    msg = monitor.helix_msg
    result = HelixResult(helix=helix, target_on_circle=msg.target_on_circle,
                         end_point=(msg.end.x, msg.end.y, msg.end.z), message='')
    summary = summary_object(scenario.name, seed, result, metrics,
                             float(log[-1, COL['t']]), wall)
    summary['clock'] = clock
    summary['outcome'] = outcome
    summary['missed_messages'] = monitor.missed()
    # messages from publishers of other nodes than the expected one, not used; on
    # fin_command they are the commands the vehicle's fin driver dropped
    summary['foreign_messages'] = monitor.foreign_messages()
    summary['foreign_publishers'] = monitor.foreign_publishers()
    summary['missing_steps'] = monitor.missing_steps(vehicle['period'], monitor.reached_stamp)
    summary['deadlines'] = deadline_summary(*monitor.deadlines(), vehicle['period'])
    return summary, log


def warn_missing(summary: dict) -> bool:
    """Warn loudly of every message the monitor missed; True if any."""
    missed = summary['missed_messages']
    steps = summary.get('missing_steps', 0)
    if not missed and not steps:
        return False
    parts = [f'{topic}: {n}' for topic, n in sorted(missed.items())]
    if steps:
        parts.append(f'{steps} steps without a record')
    print(f'bringup: WARNING: the monitor missed {sum(missed.values())} messages '
          f'({", ".join(parts)}); the summary and the trajectory lack them',
          file=sys.stderr, flush=True)
    return True


def warn_foreign(summary: dict) -> None:
    for topic, by_node in summary['foreign_messages'].items():
        for path, n in by_node.items():
            what = ('dropped by the fin driver' if topic.endswith(topics.FIN_COMMAND)
                    else 'not used')
            print(f'bringup: ERROR: {n} messages on {topic} from {path}, {what}',
                  file=sys.stderr, flush=True)


def recover_bag(path: str | None, code) -> str | None:
    """Make the bag of a recorder that did not finish it readable again, and say so.

    ``code``: the recorder's exit code (a SIGKILL: -9). A bag the recorder finished is
    left alone. Returns the line printed, or None.
    """
    from robcutt_bringup.recording.bag_writer import recover
    if not path or code == 0 or not os.path.isdir(path):
        return None
    try:
        found = recover(path)
    except (OSError, ValueError) as exc:
        line = (f'bringup: the recorder exited with code {code}; its bag {path} cannot be '
                f'recovered: {exc}')
    else:
        if found.complete:
            return None
        line = (f'bringup: the recorder exited with code {code} before finishing {path}: '
                f'recovered {sum(found.counts.values())} messages (every chunk closed '
                f'before; {found.dropped_bytes} bytes of its unfinished chunk lost)')
    print(line, file=sys.stderr, flush=True)
    return line


def report_failure(failed: tuple, codes: dict, started: list) -> None:
    """Print the failed node (or transition), the others' exit codes, its last log lines."""
    name, code = failed
    what = (f'{code}' if isinstance(code, TransitionFailed) else
            f'node {name} exited with code {code}')
    print(f'bringup: {what}; stopped the others '
          f'({", ".join(f"{k}: {v}" for k, v in codes.items() if k != name)})',
          file=sys.stderr)
    tail = next(p for p in started if p.name == name).log_tail()
    if tail:
        print(f'bringup: last lines of {name}:\n{tail}', file=sys.stderr)


def write_outputs(summary: dict | None, log, as_json: bool, trajectory: str | None) -> bool:
    """Warn, print the summary, write the trajectory CSV; True if messages were missed."""
    if summary is None:
        return False
    incomplete = warn_missing(summary)
    warn_foreign(summary)
    if as_json:
        print(json.dumps(summary, indent=2))
    else:
        print(format_summary(summary))          # says the outcome
    if trajectory:
        write_csv(trajectory, trajectory_columns(log))
    return incomplete


def exit_code(outcome: str, failed, interrupted: int | None, incomplete: bool,
              strict: bool) -> int:
    """Return the launcher's exit code for the run.

    1 for a failed node, 128 + signal when interrupted, 5 with ``strict`` and missed
    messages, else 0 if the target was reached and 3 if not.
    """
    if failed:
        return cli.EXIT_FAILED
    if interrupted is not None:
        return 128 + interrupted
    if incomplete and strict:
        return cli.EXIT_INCOMPLETE
    return cli.EXIT_OK if outcome == 'target reached' else cli.EXIT_NOT_REACHED
