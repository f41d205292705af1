"""The smooth-approach check: helices of N = 0..5 turns of either handedness, seeds 1-3.

paper_n1's start, helices around its axis, the default noise and disturbances. The target
is the circle point (3.4, 2.0, 0.6) m east of the axis, inside the 5 x 4 x 1.1 m pool: from
the start at polar angle -142 deg it leaves 142 deg (left-handed) or 218 deg (right-handed)
of path even for N = 0. (paper_n1's own target leaves a left-handed N = 0 helix only
52 deg, about 1 m, which ends before a 5 s landing window can.)

A cell (N, handedness) passes when on every seed the path error first falls below 0.1 m
within 40 s and never exceeds 0.15 m again, the vehicle lands (error < 0.05 m for 5 s, or
up to the target on a short helix), and the landing time varies by less than 5 s across
the seeds. Each run is cut at 80 s of simulated time, well after the approach (about
20-25 s). ``tests/bringup/test_approach.py`` asserts it for the package defaults;
``calibrate`` counts the failing cells of every candidate.
"""
from __future__ import annotations

from typing import Sequence

from robcutt_bringup import closed_loop
from robcutt_bringup.scenario import load_scenario

SCENARIO = 'paper_n1'
SEEDS = (1, 2, 3)
TURNS = (0, 1, 2, 3, 4, 5)
HANDS = ('left', 'right')
TIME_LIMIT = 80.0          # [s] simulated
TARGET = (3.4, 2.0, 0.6)   # [m] on the projection circle (axis (2.3, 2.0), R 1.1 m)
FIRST_WITHIN_BY = 40.0     # [s] the error first below the approach threshold by then
REENTRY_BOUND = 0.15       # [m] never above this after first within the threshold
LANDING_SPREAD = 5.0       # [s] largest spread of the landing time over the seeds


def cells() -> list:
    """Every (turns, handedness) cell of the grid."""
    return [(turns, hand) for turns in TURNS for hand in HANDS]


def cell_overrides(turns: int, hand: str) -> list:
    """Return the ``NODE.PARAM=VALUE`` overrides of paper_n1 that make cell (turns, hand)."""
    return [f'path_generator.turns={turns}', f'path_generator.handedness={hand}',
            f'path_generator.target={list(TARGET)}']


def run(turns: int, hand: str, seed: int, overrides: Sequence[str] = ()) -> dict:
    """Run cell (``turns``, ``hand``) once on ``seed``; return its metrics."""
    scenario = load_scenario(SCENARIO, [*cell_overrides(turns, hand), *overrides],
                             time_limit=TIME_LIMIT)
    return closed_loop.run(scenario, seed).metrics


def case(turns: int, hand: str, seed: int, overrides: Sequence[str] = ()) -> tuple:
    """Return the ``bench.runner.run_case`` arguments of one run of cell (turns, hand)."""
    return (SCENARIO, seed, (*cell_overrides(turns, hand), *overrides), TIME_LIMIT)


def metrics_of(result: dict) -> dict:
    """Return the part of a ``run_case`` result that :func:`cell_failures` reads."""
    return {'approach': {'within_m': result['approach_within_m'],
                         'first_within_s': result['first_within_s'],
                         'max_error_after_first_within_m':
                             result['max_error_after_first_within_m']},
            'landed': result['landed'], 'landing_time_s': result['landing_time_s']}


def run_failures(metrics: dict) -> list:
    """Return what one run of a cell misses (empty when it passes)."""
    a = metrics['approach']
    out = []
    if a['first_within_s'] is None or a['first_within_s'] >= FIRST_WITHIN_BY:
        out.append(f"first within {a['within_m']} m at {a['first_within_s']} s, "
                   f'not before {FIRST_WITHIN_BY} s')
    elif a['max_error_after_first_within_m'] > REENTRY_BOUND:
        out.append(f"{a['max_error_after_first_within_m']:.3f} m after first within, "
                   f'bound {REENTRY_BOUND} m')
    if not metrics['landed']:
        out.append('did not land')
    return out


def cell_failures(runs: Sequence[dict]) -> list:
    """Return what a cell's runs (one per seed) miss: run by run, then the landing spread."""
    out = [f'run {i}: {f}' for i, m in enumerate(runs) for f in run_failures(m)]
    landing = [m['landing_time_s'] for m in runs if m['landed']]
    if len(landing) == len(runs) and max(landing) - min(landing) >= LANDING_SPREAD:
        out.append(f'landing times {landing}: spread {max(landing) - min(landing):.2f} s, '
                   f'bound {LANDING_SPREAD} s')
    return out
