"""One in-process run as a pure function, and a process pool to map it over many runs.

:func:`run_case` maps ``(scenario, seed, overrides)`` to a flat, JSON-ready dict of
metrics. It depends on nothing else (no globals, no files written), so any engine that
can map a Python function over arguments can run it: :func:`run_many` does so with a
local ``multiprocessing`` pool (engine ``processes``) or on a ``dask.distributed``
cluster (engine ``dask``: a ``LocalCluster``, or a real cluster's scheduler).
"""
from __future__ import annotations

import datetime
import json
import multiprocessing
import os
import platform
import sys
import time
from typing import Callable, Iterable, Iterator, Sequence

import numpy as np

from robcutt_bringup import closed_loop
from robcutt_bringup.scenario import load_scenario

CONTROLLER_NODES = ('surge_controller', 'heading_controller', 'depth_controller')
# (column of RunResult.log, key of metrics['effort'], its total-variation key, the node
# whose effort limits apply)
EFFORTS = (('tau_u', 'surge_force_N', 'surge_force_tv_N_per_s', 'surge_controller'),
           ('tau_r', 'yaw_moment_Nm', 'yaw_moment_tv_Nm_per_s', 'heading_controller'),
           ('tau_w', 'heave_force_N', 'heave_force_tv_N_per_s', 'depth_controller'))


def mean_of(values):
    """Mean of the values that are not None (None if there are none)."""
    values = [v for v in values if v is not None]
    return sum(values) / len(values) if values else None


def max_of(values):
    """Largest of the values that are not None (None if there are none)."""
    values = [v for v in values if v is not None]
    return max(values) if values else None


def fmt(value, spec: str) -> str:
    """``value`` in format ``spec``, 'n/a' for None (a figure no run had)."""
    return 'n/a' if value is None else format(value, spec)


# The landing figures of a table row: (metric, how the runs are summed up).
LANDING_FIGURES = (('landing_time_s', mean_of), ('max_error_after_landing_m', max_of),
                   ('rms_error_after_landing_m', mean_of))


def aggregate(runs: list, figures: Sequence[tuple]) -> dict:
    """Sum up ``runs`` (:func:`run_case` dicts) as a table row.

    The row holds how many ran, landed and reached, then each ``(metric, reduce)`` of
    ``figures`` over the runs (worst seed or mean).
    """
    row = {'runs': len(runs), 'landed': sum(bool(r['landed']) for r in runs),
           'reached': sum(bool(r['reached']) for r in runs)}
    for key, reduce in figures:
        row[key] = reduce([r[key] for r in runs])
    return row


# The landing columns of a table: (header, metric of the aggregate, format).
LANDING_COLUMNS = (('landing time [s]', 'landing_time_s', '.1f'),
                   ('max err after landing [m]', 'max_error_after_landing_m', '.3f'),
                   ('RMS err after landing [m]', 'rms_error_after_landing_m', '.3f'))


def markdown_table(keys: Sequence[str], columns: Sequence[tuple], rows: Iterable[tuple]) -> str:
    """Write ``(key, aggregate)`` rows as a Markdown table.

    The columns: the key cells (headers ``keys``), landed/runs, reached/runs, then each
    ``(header, metric, format)`` of ``columns``.
    """
    head = '| ' + ' | '.join([*keys, 'landed', 'reached', *(c[0] for c in columns)]) + ' |'
    lines = [head, '|' + '---|' * (head.count('|') - 1)]
    for key, a in rows:
        cells = [*(str(k) for k in key), f"{a['landed']}/{a['runs']}",
                 f"{a['reached']}/{a['runs']}", *(fmt(a[m], spec) for _, m, spec in columns)]
        lines.append('| ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def algorithm_overrides(algorithm: str) -> list:
    """``NODE.algorithm=...`` for the three controller nodes (``adrc`` or ``pid``)."""
    return [f'{node}.algorithm={algorithm}' for node in CONTROLLER_NODES]


def run_case(scenario: str, seed: int, overrides: Sequence[str] = (),
             time_limit: float | None = None, tuning: str | None = None) -> dict:
    """Run ``scenario`` in-process for ``seed`` with ``NODE.PARAM=VALUE`` overrides.

    ``tuning`` names a file of ``robcutt_bringup/config/`` applied under the scenario
    (``simulate --tuning``); None runs the package defaults.

    Returns the scenario's metrics flattened to one level: landed, landing_time_s,
    max/rms_error_after_landing_m, final_distance_m, reached, initial_error_m, for
    each effort its RMS, total variation per second and saturated fraction of the
    steps, the approach record (approach_within_m, first_within_s,
    max_error_after_first_within_m), the fraction of time after landing each fin
    frequency and the deflection spend at a limit, the mean true surge speed after
    landing (mean_u_after_landing_mps), the largest |deflection| [rad], sim_time_s and
    wall_time_s. Deterministic for its arguments (but the wall time).
    """
    sc = load_scenario(scenario, list(overrides), time_limit=time_limit, tuning=tuning)
    closed_loop.check_parameters(sc)
    result = closed_loop.run(sc, seed)
    m = result.metrics
    out = {'scenario': sc.name, 'seed': int(seed), 'overrides': list(overrides),
           'tuning': tuning}
    for key in ('landed', 'landing_time_s', 'max_error_after_landing_m',
                'rms_error_after_landing_m', 'final_distance_m', 'reached',
                'initial_error_m'):
        out[key] = m[key]
    effort = m['effort']
    for column, name, tv, node in EFFORTS:
        out[f'{name}_rms'] = effort[name]['rms']
        out[f'{name}_tv_per_s'] = effort[tv]
        limit = min(abs(sc.parameters[node]['effort_min']),
                    abs(sc.parameters[node]['effort_max']))
        tau = result.column(column)
        out[f'{name}_saturated'] = float(np.mean(np.abs(tau) >= limit - 1e-12))
    out['approach_within_m'] = m['approach']['within_m']
    out['first_within_s'] = m['approach']['first_within_s']
    out['max_error_after_first_within_m'] = m['approach']['max_error_after_first_within_m']
    after = (m.get('fin_activity') or {}).get('after_landing') or {}
    for name in ('freq_left_hz', 'freq_right_hz', 'deflection_rad'):
        out[f'{name}_at_limit_after_landing'] = (after.get(name) or {}).get(
            'at_limit_fraction')
    out['mean_u_after_landing_mps'] = None
    if m['landed']:
        after_landing = result.column('t') >= m['landing_time_s']
        out['mean_u_after_landing_mps'] = float(np.mean(result.column('u')[after_landing]))
    out['max_abs_deflection_rad'] = float(np.nanmax(np.abs(result.column('deflection'))))
    out['sim_time_s'] = result.sim_time_s
    out['wall_time_s'] = result.wall_time_s
    return out


def command_header(name: str, argv) -> str:
    """Return the benchmark's command line, the machine and the date, as one line."""
    cmd = f'{name} ' + ' '.join(argv if argv is not None else sys.argv[1:])
    now = datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')
    return (f'`{cmd.strip()}` on {platform.node()} ({platform.machine()}, '
            f'{platform.processor() or platform.system()}, Python '
            f'{platform.python_version()}), {now}')


def run_grouped(keys: Sequence, cases: Sequence[tuple], jobs: int) -> tuple:
    """Run the cases (:func:`run_many`) and group the results by their row key.

    Returns (results in the order of ``cases``, {key: [results]} in first-seen order,
    wall time [s]). ``keys[i]`` is the table row of ``cases[i]``.
    """
    wall0 = time.perf_counter()
    results = run_many(cases, jobs)
    wall = time.perf_counter() - wall0
    grouped: dict = {}
    for key, result in zip(keys, results):
        grouped.setdefault(key, []).append(result)
    return results, grouped, wall


def write_json(path: str, rows: Iterable[tuple], runs: list, wall_time_s: float,
               key_names: Sequence[str] | None = None) -> None:
    """Write a benchmark's ``--json`` file: its table rows, every run and the wall time.

    ``rows`` are ``(key, figures)`` pairs (:func:`run_grouped` keys, :func:`aggregate`
    dicts); a row's key is written as ``"key": [...]``, or with ``key_names`` as one field
    per name. ``runs`` are the :func:`run_case` dicts, ``wall_time_s`` [s] the wall time of
    the whole set.
    """
    def key_fields(key) -> dict:
        return {'key': list(key)} if key_names is None else dict(zip(key_names, key))
    with open(path, 'w') as f:
        json.dump({'rows': [{**key_fields(k), **a} for k, a in rows],
                   'runs': runs, 'wall_time_s': wall_time_s}, f, indent=1)


def default_jobs() -> int:
    return max(1, min(2, os.cpu_count() or 1))


ENGINES = ('processes', 'dask')


class CaseError(RuntimeError):
    """A run of a sweep failed; names the run and keeps the original exception."""

    def __init__(self, index: int, case: tuple, exc: BaseException):
        self.index, self.case, self.original = index, case, exc
        super().__init__(f'run {index} (seed {case[1]}, overrides {list(case[2])}) failed: '
                         f'{type(exc).__name__}: {exc}')


def run_many(cases: Iterable[tuple], jobs: int | None = None, engine: str = 'processes',
             scheduler: str | None = None,
             progress: Callable[[int, int, int, dict], None] | None = None) -> list:
    """``run_case(*case)`` for every case; the results in the order of ``cases``.

    ``engine`` ``processes``: ``jobs`` local worker processes (fork). ``dask``: the cases
    are tasks of a ``dask.distributed`` cluster, the one at ``scheduler``
    (``tcp://host:8786``) or else a ``LocalCluster`` of ``jobs`` single-threaded worker
    processes made for this call. ``run_case`` is a pure function of its arguments, so
    every engine gives the same results (but ``wall_time_s``). ``progress(done, total,
    index, result)`` is called in this process as each run completes (in completion
    order). A failed run raises :class:`CaseError`.
    """
    cases = list(cases)
    jobs = default_jobs() if jobs is None else int(jobs)
    if engine not in ENGINES:
        raise ValueError(f'engine {engine!r}: expected one of {", ".join(ENGINES)}')
    if scheduler is not None and engine != 'dask':
        raise ValueError('a scheduler address needs the dask engine')
    results: list = [None] * len(cases)
    if engine == 'dask':
        completed = _dask_completed(cases, jobs, scheduler)
    elif jobs <= 1 or len(cases) <= 1:
        completed = _serial_completed(cases)
    else:
        completed = _pool_completed(cases, jobs)
    for done, (i, result) in enumerate(completed, start=1):
        results[i] = result
        if progress is not None:
            progress(done, len(cases), i, result)
    return results


def _serial_completed(cases: list) -> Iterator[tuple]:
    for i, case in enumerate(cases):
        try:
            yield i, run_case(*case)
        except Exception as exc:        # broad on purpose: re-raised with the run named
            raise CaseError(i, case, exc) from exc


def _pool_completed(cases: list, jobs: int) -> Iterator[tuple]:
    # fork: the workers inherit the imported modules; nothing here holds a thread or
    # a ROS context.
    ctx = multiprocessing.get_context('fork')
    with ctx.Pool(processes=min(jobs, len(cases)), initializer=_worker_signals) as pool:
        results = pool.imap_unordered(_indexed_safe, list(enumerate(cases)), chunksize=1)
        for i, result, exc in results:
            if exc is not None:
                raise CaseError(i, cases[i], exc)
            yield i, result


def _worker_signals() -> None:
    """Leave Ctrl-C to the parent (it ends the pool); SIGTERM ends a worker quietly."""
    import signal
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _indexed_safe(item: tuple) -> tuple:
    i, case = item
    try:
        return i, run_case(*case), None
    except Exception as exc:            # broad on purpose: sent back, raised as CaseError
        return i, None, exc


def _dask_completed(cases: list, jobs: int, scheduler: str | None) -> Iterator[tuple]:
    """Return the cases as dask.distributed tasks, yielded as they complete."""
    import logging

    from dask.distributed import Client, LocalCluster, as_completed

    if scheduler is None:
        cluster = LocalCluster(n_workers=max(1, min(jobs, len(cases))), threads_per_worker=1,
                               processes=True, dashboard_address=None,
                               silence_logs=logging.ERROR)
        address = cluster
    else:
        cluster, address = None, scheduler
    try:
        try:
            client = Client(address, timeout='10s')
        except (OSError, TimeoutError, ValueError) as exc:   # ValueError: a bad address
            raise ConnectionError(f'cannot reach the Dask scheduler {scheduler}: {exc}') \
                from None
        with client:
            futures = client.map(run_case, *zip(*cases), pure=False,
                                 key=[f'robcutt-run-{i}-{c[1]}' for i, c in enumerate(cases)])
            index = {f.key: i for i, f in enumerate(futures)}
            for future in as_completed(futures):
                i = index[future.key]
                try:
                    result = future.result()
                except Exception as exc:    # broad on purpose: re-raised with the run named
                    raise CaseError(i, cases[i], exc) from exc
                yield i, result
    finally:
        if cluster is not None:
            cluster.close()
