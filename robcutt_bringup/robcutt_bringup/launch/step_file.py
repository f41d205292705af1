"""The launcher's per-step table on disk: one fixed-size binary row per step record.

The launcher's monitor appends every ``StepRecord`` it gets as one row (stamp, step
index, the ``run_log.LOG_COLUMNS`` values, why the fins got what they got, late or not)
to ``<run-dir>/steps.bin`` and keeps only counters in memory, so a run of any length
costs the launcher the same memory; :meth:`StepFile.table` reads the table back once,
for the summary and the trajectory. ROS-free but for :func:`record_row`, which reads a
message's fields.
"""
from __future__ import annotations

import os
import tempfile

import numpy as np

from robcutt_bringup.run.run_log import COL, LOG_COLUMNS

ROW = np.dtype([('stamp', '<i8'), ('step', '<i8'), ('row', '<f8', len(LOG_COLUMNS)),
                ('applied', 'u1'), ('late', '?')])
# StepRecord array field -> the LOG_COLUMNS it fills (t is the stamp's, at read time)
_FIELDS = (('truth', 'x', 'r'), ('measured', 'x_meas', 'r_meas'),
           ('setpoint', 'psi_d', 'guidance_error'), ('effort', 'tau_u', 'tau_w'),
           ('fins', 'fin_left_hz', 'deflection'))


def record_row(msg) -> tuple:
    """Return (the ``LOG_COLUMNS`` row, applied, late) of a robcutt_msgs/StepRecord.

    The row's t is left NaN: the table takes it from the stamps.
    """
    row = np.full(len(LOG_COLUMNS), np.nan)
    for field, first, last in _FIELDS:
        row[COL[first]:COL[last] + 1] = getattr(msg, field)
    return row, int(msg.applied), bool(msg.late)


class StepFile:
    """Rows appended to a file as they come; counters in memory.

    ``path`` None: a temporary file, removed at :meth:`close`.
    """

    def __init__(self, path: str | None = None):
        self._owned = path is None
        if path is None:
            fd, path = tempfile.mkstemp(prefix='robcutt-steps-', suffix='.bin')
            os.close(fd)
        self.path = path
        self._file = open(path, 'wb', buffering=64 * ROW.itemsize)
        self._one = np.zeros(1, ROW)
        self.rows = 0
        self._last_stamp = None
        self._last_step = None

    def append(self, stamp: int, step: int, row) -> None:
        """Append one step: ``row`` is :func:`record_row`'s (values, applied, late)."""
        values, applied, late = row
        one = self._one[0]
        one['stamp'], one['step'], one['row'] = stamp, step, values
        one['applied'], one['late'] = applied, late
        self._file.write(self._one.tobytes())
        self.rows += 1
        self._last_stamp, self._last_step = stamp, step

    def _read(self) -> np.ndarray:
        if not self._file.closed:
            self._file.flush()
        return np.fromfile(self.path, ROW)

    def _until(self, until_stamp: int | None) -> np.ndarray:
        data = self._read()
        return data if until_stamp is None else data[data['stamp'] <= until_stamp]

    def count(self, until_stamp: int | None = None) -> int:
        """Rows stamped up to ``until_stamp`` [ns] (all: None)."""
        if until_stamp is None or (self._last_stamp is not None
                                   and until_stamp >= self._last_stamp):
            return self.rows
        return len(self._until(until_stamp))

    def last_step(self, until_stamp: int | None = None) -> int:
        """Return the largest step index stamped up to ``until_stamp`` (-1: none)."""
        if until_stamp is None or (self._last_stamp is not None
                                   and until_stamp >= self._last_stamp):
            return -1 if self._last_step is None else self._last_step
        data = self._until(until_stamp)
        return int(data['step'].max()) if len(data) else -1

    def table(self, until_stamp: int | None = None) -> np.ndarray:
        """Return the rows as the per-step table of ``LOG_COLUMNS``, in step order.

        Its t is the time from the first row's stamp [s].
        """
        data = self._until(until_stamp)
        data = data[np.argsort(data['step'], kind='stable')]
        table = np.array(data['row'], dtype=float).reshape(-1, len(LOG_COLUMNS))
        if len(data):
            t0 = int(data['stamp'][0])
            table[:, COL['t']] = [(int(s) - t0) / 1e9 for s in data['stamp']]
        return table

    def close(self) -> None:
        if not self._file.closed:
            self._file.close()
        if self._owned:
            try:
                os.remove(self.path)
            except OSError:
                pass
