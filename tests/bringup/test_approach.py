"""A smooth approach with the package defaults on the approach grid.

The ``tangent`` approach of the LOS guidance on the grid of
``robcutt_bringup.analysis.approach_grid``: paper_n1's start, helices of N = 0..5 turns of either
handedness, seeds 1-3, the default noise and disturbances, each run cut at 80 s. After the path
error first falls below 0.1 m it never exceeds 0.15 m again, the vehicle lands, and the landing
time varies by less than 5 s across the seeds (the whole runs are in the README).
"""
import pytest

from robcutt_bringup.analysis import approach_grid as grid


@pytest.mark.slow
@pytest.mark.parametrize('hand', grid.HANDS)
@pytest.mark.parametrize('turns', grid.TURNS)
def test_approach_lands_without_overshoot(turns, hand):
    runs = [grid.run(turns, hand, seed) for seed in grid.SEEDS]
    assert grid.cell_failures(runs) == [], [m['approach'] for m in runs]


def test_a_cell_fails_on_overshoot_no_landing_or_a_wide_landing_spread():
    def m(first, after, landed, t):
        return {'approach': {'within_m': 0.1, 'first_within_s': first,
                             'max_error_after_first_within_m': after},
                'landed': landed, 'landing_time_s': t if landed else None}
    good = [m(22.0, 0.10, True, 27.0), m(23.0, 0.12, True, 29.0), m(21.0, 0.09, True, 26.0)]
    assert grid.cell_failures(good) == []
    assert len(grid.cell_failures([*good[:2], m(21.0, 0.16, True, 26.0)])) == 1
    assert len(grid.cell_failures([*good[:2], m(None, None, False, None)])) == 2
    assert len(grid.cell_failures([*good[:2], m(45.0, 0.05, True, 50.0)])) == 2
    wide = grid.cell_failures([*good[:2], m(21.0, 0.09, True, 33.0)])
    assert len(wide) == 1 and 'spread 6.00 s' in wide[0]
