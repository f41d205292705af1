"""The one-sample allocation path (floats) against the vectorised one (numpy).

``FinAllocator.allocate`` and ``MamdaniEngine.evaluate`` work on floats and visit only
the rules of the fired terms; ``allocate_batch`` and ``evaluate_batch`` evaluate every
rule with numpy. Both must give the same fin command for every input.
"""
import itertools

import numpy as np
import pytest

from robcutt_control.allocation.allocator import FinAllocator
from robcutt_control.defaults import allocation_defaults

PARAMS = (allocation_defaults(),
          allocation_defaults(surge_force_max=0.6, yaw_moment_max=0.35, heave_force_max=0.3))


def _demands(alloc, n, seed):
    """Random demands over 1.3x the input ranges, plus every term centre and the edges."""
    p = alloc.params
    scale = np.array([p.surge_force_max, p.yaw_moment_max, p.heave_force_max])
    rng = np.random.default_rng(seed)
    random = rng.uniform(-1.3, 1.3, size=(n, 3)) * scale
    centres = [v.centre for v in alloc.engine.inputs]
    nodes = np.array(list(itertools.product(*centres))) * scale
    special = np.array([[np.inf, 0.0, 0.0], [-np.inf, 0.1, -0.1], [0.0, np.inf, -np.inf],
                        [1e300, -1e300, 0.0], [0.0, 0.0, 0.0]])
    return np.concatenate([random, nodes, special])


@pytest.mark.parametrize('params', PARAMS)
def test_scalar_allocation_equals_batch(params):
    alloc = FinAllocator(params)
    tau = _demands(alloc, 4000, 1)
    batch = alloc.allocate_batch(tau[:, 0], tau[:, 1], tau[:, 2])
    scalar = np.array([alloc.allocate(*t).as_tuple() for t in tau])
    np.testing.assert_allclose(scalar, batch, rtol=1e-12, atol=1e-12)
    # the comparison covers commands that differ (it is not all neutral)
    assert np.ptp(batch[:, 0]) > 1.0 and np.ptp(batch[:, 4]) > 0.5


def test_scalar_engine_equals_batch_and_no_rule_fires_on_nan():
    engine = FinAllocator(PARAMS[0]).engine
    x = np.random.default_rng(2).uniform(-1.2, 1.2, size=(2000, 3))
    y_batch, fired_batch = engine.evaluate_batch(x)
    for row, yb, fb in zip(x, y_batch, fired_batch):
        y, fired = engine.evaluate(row)
        assert fired == fb
        np.testing.assert_allclose(y, yb, rtol=1e-12, atol=1e-12)
    y, fired = engine.evaluate([np.nan, 0.2, 0.1])
    assert not fired and np.all(np.isnan(y))
    cmd = FinAllocator(PARAMS[0]).allocate(np.nan, 0.01, 0.1)
    assert cmd == FinAllocator(PARAMS[0]).params.neutral()
