"""What the launcher watches while a run goes: its end, its progress, intruders.

The vehicle's step records are the monitor node's (graph_monitor.GraphMonitor);
this decides from them when the run is over ('target reached', 'time limit', or no new
step in lockstep for STALL_TIMEOUT s), prints a progress line every PROGRESS_PERIOD s,
names unexpected publishers, and takes what is still queued before the stop
(:func:`await_command`) and after it (:func:`drain`).
"""
from __future__ import annotations

import sys
import time

from robcutt_bringup.launch.supervisor import spin as stop_checked_spin

GRAPH_CHECK_PERIOD = 1.0  # [s] of wall time between checks for unexpected publishers
PROGRESS_PERIOD = 10.0    # [s] of wall time between progress lines
STALL_TIMEOUT = 60.0      # [s] lockstep: no new step for this long ends the run, loudly
QUIET = 0.5               # [s] without a new message: the monitor has what was sent


def plain_spin(executor, timeout: float) -> None:
    """Spin once, without the stop check (for the drain after the stop)."""
    executor.spin_once(timeout_sec=timeout)


def drain(executor, monitor, quiet: float, limit: float, until=lambda: True,
          spin=stop_checked_spin) -> None:
    """Spin until ``until()`` holds and ``quiet`` s of spinning brought no message.

    At most ``limit`` s. Quiet is counted in spins that found nothing, not in wall time:
    on a loaded machine the launcher may not be scheduled while its queues fill.
    """
    start = time.monotonic()
    received, empty = monitor.received(), 0
    while time.monotonic() - start < limit:
        spin(executor, 0.01)
        monitor.resolve_pending()
        if monitor.received() != received:
            received, empty = monitor.received(), 0
            continue
        empty += 1
        if empty * 0.01 > quiet and until():
            return


def await_command(executor, monitor, stamp: int, lockstep: bool,
                  period: float | None = None) -> None:
    """Let the records up to the last step reach the monitor, before the stop.

    A record carries the fin command the vehicle applied at its step, so in real time
    the record that ended the run is complete: nothing to wait for.

    In lockstep the vehicle holds after that step, so everything is already sent, but
    a monitor that fell behind may still have much of it queued, or not yet have it: a
    reliable reader that was starved (stopped, or a full transport buffer) delivers
    nothing after a lost sample until the writer repairs it, one heartbeat later. So
    wait until that step's record is there, no step up to it lacks its record
    (``missing_steps``) and no message came for ``QUIET`` s; at most 60 s.
    """
    if lockstep:
        def complete() -> bool:
            return monitor.has(stamp) and monitor.missing_steps(period, stamp) == 0
        drain(executor, monitor, QUIET, 60.0, until=complete)


def report_foreign(monitor) -> None:
    for topic, path, expected in monitor.check_graph():
        print(f'bringup: ERROR: unexpected publisher on {topic}: {path} (only {expected} '
              'should publish there)', file=sys.stderr, flush=True)


class RunWatch:
    """The end conditions and the periodic lines of one run, from its monitor.

    ``period`` [s] is the vehicle's; in lockstep the vehicle holds at the step of the
    time limit (k * period), so the limit is taken half a period early.
    """

    def __init__(self, executor, monitor, lockstep: bool, period: float,
                 time_limit: float, say):
        self.executor, self.monitor, self.say = executor, monitor, say
        self.lockstep, self.period = lockstep, period
        self.limit = time_limit - (0.5 * period if lockstep else 0.0)
        self.last_progress = self.last_check = time.monotonic()
        monitor.last_truth_wall = time.monotonic()

    def ended(self) -> str | None:
        """Return the outcome once the run is over, None while it goes on.

        'target reached' or 'time limit', with the last step's messages taken.
        """
        m = self.monitor
        if m.reached_stamp is not None:
            await_command(self.executor, m, m.reached_stamp, self.lockstep, self.period)
            return 'target reached'
        if m.sim_time() >= self.limit:
            await_command(self.executor, m, m.last_truth, self.lockstep, self.period)
            return 'time limit'
        if self.lockstep and time.monotonic() - m.last_truth_wall > STALL_TIMEOUT:
            print(f'bringup: WARNING: no new step for {STALL_TIMEOUT:.0f} s of wall time '
                  f'at t = {m.sim_time():.2f} s; ending the run', file=sys.stderr,
                  flush=True)
            return 'time limit'
        return None

    def tick(self) -> None:
        """Check for unexpected publishers and print the progress line, when due."""
        if time.monotonic() - self.last_check >= GRAPH_CHECK_PERIOD:
            self.last_check = time.monotonic()
            report_foreign(self.monitor)
        if time.monotonic() - self.last_progress >= PROGRESS_PERIOD:
            self.last_progress = time.monotonic()
            m = self.monitor
            r = m.latest
            if r is not None:
                steps, late, stale = m.deadlines()
                self.say(f'  t = {m.sim_time():6.1f} s  helix {100 * r.progress:5.1f}% '
                         f'done  error {r.setpoint[3]:.3f} m  distance to target '
                         f'{r.distance_to_target:.3f} m  late steps {late}/{steps}, '
                         f'stale safe outputs {stale}')
