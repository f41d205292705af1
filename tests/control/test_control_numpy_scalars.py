"""Numpy scalars give the pure control modules exactly the results of Python floats."""
import math

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
from robcutt_control.adrc.controllers import DepthADRC, HeadingADRC, SurgeADRC
from robcutt_control.adrc.fhan import fhan, TrackingDifferentiator
from robcutt_control.defaults import adrc_defaults

finite = st.floats(-50.0, 50.0, allow_nan=False, allow_infinity=False)


def test_the_reported_calls_return_floats():
    # These three raised TypeError (numpy booleans subtracted in sign()).
    assert fhan(np.float64(0.3), 0, 0.08, 0.1) == fhan(0.3, 0.0, 0.08, 0.1)
    assert fhan(np.float64(0.3), 0, 0.08, 0.1) == pytest.approx(-0.08)   # |y| > d: -r sign
    u = SurgeADRC(adrc_defaults('surge')).update(np.float64(0.08), 0.0)
    z = DepthADRC(adrc_defaults('depth')).update(np.float64(0.6), 0.3)
    assert type(u) is float and type(z) is float
    assert u == SurgeADRC(adrc_defaults('surge')).update(0.08, 0.0)
    assert z == DepthADRC(adrc_defaults('depth')).update(0.6, 0.3)
    # A few more periods: the efforts move off zero, identically for both inputs.
    for cls, channel, ref, y in ((SurgeADRC, 'surge', 0.08, 0.0),
                                 (DepthADRC, 'depth', 0.6, 0.3)):
        a, b = cls(adrc_defaults(channel)), cls(adrc_defaults(channel))
        outs = [(a.update(ref, y), b.update(np.float64(ref), np.float64(y)))
                for _ in range(5)]
        assert all(p == q for p, q in outs)
        assert outs[-1][0] != 0.0


@given(finite, finite, st.floats(0.01, 10.0), st.floats(0.01, 1.0))
def test_fhan_numpy_equals_float(x1, x2, r, h0):
    expected = fhan(x1, x2, r, h0)
    for conv in (np.float64, np.float32):
        if conv is np.float32:
            # float32 rounds the inputs: compare with the float of the rounded input.
            args = [float(conv(v)) for v in (x1, x2, r, h0)]
            assert fhan(*(conv(v) for v in (x1, x2, r, h0))) == fhan(*args)
        else:
            got = fhan(conv(x1), conv(x2), conv(r), conv(h0))
            assert type(got) is float and got == expected
    assert abs(expected) <= r * (1 + 1e-12)


@pytest.mark.parametrize('x1', [0.0, -0.0, np.float64(0.0), np.int64(0)])
def test_fhan_sign_of_zero(x1):
    assert fhan(x1, 0.0, 1.0, 0.1) == 0.0


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(st.floats(-3.0, 3.0), st.floats(-3.0, 3.0)), min_size=1,
                max_size=40))
@pytest.mark.parametrize('cls, channel', [(SurgeADRC, 'surge'), (DepthADRC, 'depth'),
                                          (HeadingADRC, 'heading')])
def test_controllers_numpy_equals_float(cls, channel, samples):
    plain, numpy_fed = cls(adrc_defaults(channel)), cls(adrc_defaults(channel))
    for ref, y in samples:
        a = plain.update(ref, y)
        b = numpy_fed.update(np.float64(ref), np.float64(y))
        assert type(b) is float
        assert a == b                       # bit for bit
    assert plain.state == numpy_fed.state


def test_tracking_differentiator_numpy_equals_float():
    a, b = TrackingDifferentiator(0.08, 0.1, 0.05), TrackingDifferentiator(0.08, 0.1, 0.05)
    for k in range(200):
        v = math.sin(0.05 * k)
        assert a.update(v) == b.update(np.float64(v))


@pytest.mark.parametrize('bad', ['0.3', None, float('nan'), np.float64('inf')])
def test_adrc_rejects_non_numbers(bad):
    with pytest.raises(ValueError, match='reference'):
        SurgeADRC(adrc_defaults('surge')).update(bad, 0.0)
