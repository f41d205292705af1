"""The launcher's view of a running graph: the vehicle's step records, and the helix.

The vehicle publishes one ``step_record`` (robcutt_msgs/StepRecord) per step: the row of
the run's log (``run_log.LOG_COLUMNS``) with the fin command it applied, and the
deadline counts. The monitor subscribes to that and to the latched helical path, and
to nothing else: the recorder is the only node that takes every topic. Each record is
appended to a file in the run folder as it arrives (:class:`.step_file.StepFile`), so the
launcher's memory stays the same over a run of any length; ``log()`` reads the table
back for the summary and the trajectory, the same table as the in-process run's.

Nothing the summary depends on may be lost silently:

* the subscription is reliable and keep-all (``qos.OBSERVER``);
* every record's publication sequence number is checked (``missed()``), and so is its
  step index: ``missing_steps()`` counts the steps without a record between the first
  and the last one received, in real time and in lockstep alike.

Who sent what (:mod:`robcutt_bringup.launch.publisher_check`): ``check_graph()`` names
each publisher of another node on every topic with an expected publisher once, from the
graph; a record from another node than the vehicle is not used, and counted; the fin
commands the vehicle's fin driver dropped come in the records, per publisher
(``foreign_messages()``).
"""
from __future__ import annotations

import time

from rclpy.node import Node
from robcutt_bringup.launch.publisher_check import ExpectedPublishers
from robcutt_bringup.launch.sequence_gaps import SequenceGaps
from robcutt_bringup.launch.step_file import record_row, StepFile
from robcutt_common import topics
from robcutt_common.conversions import stamp_to_ns
from robcutt_guidance.helix_msg import helix_from_msg
from robcutt_msgs.msg import HelicalPath, StepRecord
from robcutt_ros import qos
from robcutt_ros.message_source import SourcedSubscription


MONITOR = 'bringup_monitor'     # the node name
# the topics the summary's per-step table is made of
SUMMARY_TOPICS = (topics.STEP_RECORD,)


class GraphMonitor(Node):
    """The launcher's monitor: the vehicle's records of the run.

    ``expected``: topic (relative) -> the node name (in this namespace) that alone should
    publish on it; ``path``: the file the records go to.
    """

    def __init__(self, expected: dict | None = None, path: str | None = None):
        super().__init__(MONITOR)
        self.publisher_check = ExpectedPublishers(self, expected or {})
        self.steps = StepFile(path)
        self.helix_msg: HelicalPath | None = None
        self.latest: StepRecord | None = None    # the newest record (progress, counts)
        self.reached_stamp: int | None = None
        self.first_truth: int | None = None      # stamps [ns] of the first and newest step
        self.last_truth: int | None = None
        self.last_truth_wall = time.monotonic()  # when the newest step arrived
        self._first_step: int | None = None
        self._last_step: int | None = None
        self.received_steps = 0
        self.gaps = {topics.STEP_RECORD: SequenceGaps()}
        route = self.publisher_check.router(topics.STEP_RECORD, self._on_record)

        def on_message(msg, source) -> None:
            self.gaps[topics.STEP_RECORD].add(source.sequence, source.gid)
            route(msg, source)
        self._watched = [SourcedSubscription(self, StepRecord, topics.STEP_RECORD,
                                             qos.OBSERVER, on_message)]
        self.create_subscription(HelicalPath, topics.HELICAL_PATH, self._on_helix, qos.LATCHED)

    def resolve_pending(self, final: bool = False) -> None:
        self.publisher_check.resolve_pending(final)

    def check_graph(self) -> list:
        return self.publisher_check.check_graph()

    def foreign_publishers(self) -> dict:
        out = self.publisher_check.foreign_publishers()
        fin = self.resolve_topic_name(topics.FIN_COMMAND)
        for path in self._dropped():
            out[fin] = sorted(set(out.get(fin, [])) | {path})
        return dict(sorted(out.items()))

    def foreign_messages(self) -> dict:
        """Return topic -> {'/ns/node': messages from that node, not used}.

        On ``fin_command``: the commands the vehicle's fin driver dropped.
        """
        out = self.publisher_check.foreign_messages()
        dropped = self._dropped()
        if dropped:
            out[self.resolve_topic_name(topics.FIN_COMMAND)] = dropped
        return dict(sorted(out.items()))

    def _dropped(self) -> dict:
        m = self.latest
        return {} if m is None else dict(zip(m.dropped_from, (int(n) for n in
                                                              m.dropped_counts)))

    def destroy_node(self):
        for sub in self._watched:
            sub.destroy()
        self._watched = []
        self.steps.close()
        return super().destroy_node()

    def _on_record(self, msg: StepRecord) -> None:
        stamp = stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)
        step = int(msg.step)
        if self._last_step is not None and step <= self._last_step:
            return                      # one writer, reliable: in order; never a repeat
        self.steps.append(stamp, step, record_row(msg))
        self.received_steps += 1
        if self._first_step is None or step < self._first_step:
            self._first_step, self.first_truth = step, stamp
        if self._last_step is None or step > self._last_step:
            self._last_step, self.last_truth = step, stamp
            self.last_truth_wall = time.monotonic()
            self.latest = msg
        if msg.target_reached and self.reached_stamp is None:
            self.reached_stamp = stamp

    def _on_helix(self, msg: HelicalPath) -> None:
        self.helix_msg = msg

    @property
    def helix(self):
        return None if self.helix_msg is None else helix_from_msg(self.helix_msg)

    def has(self, stamp: int) -> bool:
        """Return True once the record stamped ``stamp`` [ns] (or a later one) arrived."""
        return self.last_truth is not None and self.last_truth >= stamp

    def sim_time(self) -> float:
        """Seconds of steps received so far (first to newest stamp)."""
        if self.first_truth is None:
            return 0.0
        return (self.last_truth - self.first_truth) * 1e-9

    def missed(self) -> dict:
        """Topic (relative name) -> messages its publishers sent that never arrived here."""
        return {topic: g.missed for topic, g in self.gaps.items() if g.missed}

    def missing_steps(self, period: float | None = None, until_stamp: int | None = None) -> int:
        """Count the steps without a record, from the first one received to the newest.

        (``period`` is not needed: every record carries its step index; ``until_stamp``:
        the records after that stamp are not asked for.)
        """
        if self._first_step is None:
            return 0
        rows = self.steps.count(until_stamp)
        last = self.steps.last_step(until_stamp)
        return max(0, last - self._first_step + 1 - rows)

    def received(self) -> int:
        """Messages received so far on the watched topics."""
        return sum(g.received for g in self.gaps.values())

    def matched(self) -> bool:
        """Every watched subscription is matched with every publisher the graph shows."""
        for sub in self._watched:
            if sub.get_publisher_count() < self.count_publishers(sub.topic_name):
                return False
        return True

    def deadlines(self) -> tuple:
        """Return (steps, late steps, safe outputs from stale input): the run's totals."""
        m = self.latest
        return (0, 0, 0) if m is None else (int(m.steps), int(m.late_steps),
                                            int(m.stale_safe_steps))

    def log(self, command_timeout: float = 0.0, safe=None, until_stamp: int | None = None):
        """Return the per-step table (``run_log.LOG_COLUMNS``) up to ``until_stamp``.

        (``command_timeout`` and ``safe`` are not needed: the fin columns are what the
        vehicle applied.)
        """
        return self.steps.table(until_stamp)
