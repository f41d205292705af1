"""Resumable sweeps: :func:`bench.runner.run_many` with every finished run kept on disk.

A long experiment (``calibrate``, ``sensitivity``, ``bench_adrc_pid_range``) maps
``run_case`` over hundreds of cases. :func:`run_cached` writes each result, as it
completes, as one JSON line of a cache file; run again, the experiment takes the runs it
finds there and computes only the others, so an interrupted sweep resumes where it
stopped and a finished one re-renders its page at once. A line is used only when its
``code`` fingerprint equals this installation's: a hash of the modules a run loads and
of every config and scenario file, so a change of any algorithm or default invalidates
the cache, and a change of the scripts that only read results does not (the case
itself is the rest of the key).
"""
from __future__ import annotations

import functools
import hashlib
import json
import os
import subprocess
import sys
from typing import Callable, Sequence

from robcutt_bringup.bench.runner import run_many

DEFAULT_DIR = os.path.join('runs', 'cache')     # under the working directory (git-ignored)
# Run a short in-process run in a fresh interpreter and list the robcutt modules it loaded:
# the code a run_case result depends on (not the scripts that read the results).
_MODULES = ('import json, sys\n'
            'from robcutt_bringup.bench.runner import run_case\n'
            "run_case('paper_n1', 1, (), 0.1)\n"
            'print(json.dumps(sorted(m.__file__ for n, m in list(sys.modules.items())\n'
            "                        if n.split('.')[0].startswith('robcutt')\n"
            "                        and getattr(m, '__file__', None))))")


@functools.lru_cache(maxsize=1)
def fingerprint() -> str:
    """Return a short hash of the code a run depends on.

    The modules are those a short ``run_case`` loads in a fresh interpreter, so a change
    of an experiment script (which only reads results) keeps the cache valid. The
    parameter files enter each key through the case's merged parameters (:func:`case_key`).
    """
    out = subprocess.run([sys.executable, '-c', _MODULES], capture_output=True, text=True,
                         check=True, timeout=300)
    paths = json.loads(out.stdout.strip().splitlines()[-1])
    digest = hashlib.sha256()
    for path in paths:
        digest.update(os.path.basename(path).encode())
        with open(path, 'rb') as f:
            digest.update(f.read())
    return digest.hexdigest()[:16]


def case_key(case: Sequence) -> str:
    """Return the cache key of a ``run_case`` argument tuple.

    The arguments (JSON, order kept) and a hash of the parameters the case runs with
    (``load_scenario`` of its scenario, overrides, time limit and tuning file), so a
    change of a config or scenario file that reaches the case invalidates it, and one
    that does not (a value every case overrides) keeps it.
    """
    import dataclasses

    from robcutt_bringup.scenario import load_scenario
    args = [list(c) if isinstance(c, (list, tuple)) else c for c in case]
    overrides = case[2] if len(case) > 2 else ()
    time_limit = case[3] if len(case) > 3 else None
    tuning = case[4] if len(case) > 4 else None
    sc = load_scenario(case[0], list(overrides), time_limit=time_limit, tuning=tuning)
    params = json.dumps([sc.parameters, sc.time_limit, sc.period,
                         dataclasses.asdict(sc.metrics)], sort_keys=True, default=repr)
    return json.dumps([args, hashlib.sha256(params.encode()).hexdigest()[:16]])


class CaseCache:
    """The JSON-lines file of one experiment's finished runs (this code's only)."""

    def __init__(self, path: str | None):
        self.path, self.code, self.runs = path, fingerprint(), {}
        if path and os.path.isfile(path):
            with open(path, encoding='utf-8') as f:
                for line in f:
                    try:
                        entry = json.loads(line)
                    except json.JSONDecodeError:     # a line cut by an interruption
                        continue
                    if isinstance(entry, dict) and entry.get('code') == self.code:
                        self.runs[entry['key']] = entry['result']

    def get(self, key: str):
        """Return the cached result of the case with this :func:`case_key`, or None."""
        return self.runs.get(key)

    def put(self, key: str, result: dict) -> None:
        """Keep ``result`` under ``key`` (in memory and as a line of the file)."""
        self.runs[key] = result
        if not self.path:
            return
        os.makedirs(os.path.dirname(os.path.abspath(self.path)), exist_ok=True)
        with open(self.path, 'a', encoding='utf-8') as f:
            f.write(json.dumps({'code': self.code, 'key': key, 'result': result}) + '\n')


def default_path(name: str) -> str:
    """Return ``runs/cache/<name>.jsonl`` (relative to the working directory)."""
    return os.path.join(DEFAULT_DIR, f'{name}.jsonl')


def run_cached(cases: Sequence[tuple], cache: CaseCache, jobs: int | None = None,
               engine: str = 'processes', scheduler: str | None = None,
               progress: Callable[[int, int, dict], None] | None = None) -> list:
    """Return ``run_case(*case)`` for every case, from ``cache`` where it has the run.

    The missing runs go to :func:`run_many` (``jobs``, ``engine``, ``scheduler``) and are
    added to the cache as each completes; ``progress(done, todo, result)`` is called then
    (``todo``: the runs this call computes). Results are in the order of ``cases``.
    """
    cases = [tuple(c) for c in cases]
    keys = [case_key(c) for c in cases]
    results = [cache.get(k) for k in keys]
    todo: dict = {}                       # key of a missing run -> its indices in cases
    for i, r in enumerate(results):
        if r is None:
            todo.setdefault(keys[i], []).append(i)
    if not todo:
        return results
    first = [indices[0] for indices in todo.values()]     # each missing run once

    def done(n: int, total: int, index: int, result: dict) -> None:
        key = keys[first[index]]
        cache.put(key, result)
        for i in todo[key]:
            results[i] = result
        if progress is not None:
            progress(n, total, result)

    run_many([cases[i] for i in first], jobs, engine, scheduler, progress=done)
    return results


def progress_printer(name: str, stream=None) -> Callable[[int, int, dict], None]:
    """Return a ``progress`` callback printing ``name: done/todo  scenario seed  wall``."""
    import time
    stream = stream or sys.stderr
    t0 = time.perf_counter()

    def report(done: int, total: int, result: dict) -> None:
        wall = time.perf_counter() - t0
        eta = wall / done * (total - done)
        print(f"{name}: {done}/{total} runs ({result['scenario']} seed {result['seed']}), "
              f'{wall:.0f} s, about {eta:.0f} s to go', file=stream, flush=True)
    return report


def add_options(parser, name: str) -> None:
    """Add the sweep options every cached experiment takes (jobs, engine, cache, page)."""
    from robcutt_bringup.bench.runner import default_jobs, ENGINES
    from robcutt_bringup.run import cli_options as cli
    parser.add_argument('--jobs', '--workers', dest='jobs', type=cli.positive_int,
                        default=default_jobs(), help='parallel worker processes')
    parser.add_argument('--engine', choices=ENGINES, default='processes',
                        help='processes: local worker processes; dask: dask.distributed')
    parser.add_argument('--scheduler', metavar='tcp://HOST:8786',
                        help='with --engine dask: a running scheduler (default: a '
                             'LocalCluster of --jobs workers)')
    parser.add_argument('--cache', metavar='PATH', default=default_path(name),
                        help='JSON-lines file of finished runs; a rerun takes them from there')
    parser.add_argument('--fresh', action='store_true',
                        help='ignore (and overwrite) the cache: run everything again')
    parser.add_argument('--no-page', action='store_true',
                        help=f'print only; do not write doc/results/{name}.md')


def open_cache(args, prog: str) -> CaseCache:
    """Return the cache ``args`` name (empty with ``--fresh``); ValueError naming --cache."""
    from robcutt_bringup.run import cli_options as cli
    path = os.path.abspath(args.cache)
    folder = os.path.dirname(path)
    if os.path.isdir(folder):
        cli.check_output_file(path, '--cache')
    else:                                   # made on the first result, if it can be
        parent = folder
        while not os.path.isdir(parent):
            parent = os.path.dirname(parent)
        if not os.access(parent, os.W_OK | os.X_OK):
            raise ValueError(f'--cache {args.cache}: cannot create folder {folder}')
    if args.scheduler and args.engine != 'dask':
        raise ValueError('--scheduler needs --engine dask')
    if args.fresh and os.path.isfile(args.cache):
        os.remove(args.cache)
    return CaseCache(args.cache)
