"""Linear ESOs (eqs. 15 and 20, bandwidth parameterisation) on integrator plants."""
import pytest

from robcutt_control.adrc.eso import LinearESO2, LinearESO3

H = 0.05


def test_gains_follow_bandwidth_parameterisation():
    e2, e3 = LinearESO2(3.5, 0.02, H), LinearESO3(4.0, 0.28, H)
    assert (e2.beta1, e2.beta2) == pytest.approx((7.0, 12.25))
    assert (e3.beta1, e3.beta2, e3.beta3) == pytest.approx((12.0, 48.0, 64.0))


def test_eso2_one_step_as_printed():
    eso = LinearESO2(2.0, 0.5, 0.1)
    eso.reset(0.0)
    eso.z2 = 0.3
    # e = 0 - 1 = -1; z1 = 0 + 0.1 (0.3 + 4*1 + 0.5*2) = 0.53; z2 = 0.3 + 0.1*4*1 = 0.7
    assert eso.update(1.0, 2.0) == pytest.approx((0.53, 0.7))


def test_eso3_one_step_as_printed():
    eso = LinearESO3(2.0, 0.5, 0.1)
    eso.reset(0.0)
    # e = -1; z1 = 0.1*(0 + 6) = 0.6; z2 = 0.1*(0 + 12 + 0.5*1) = 1.25; z3 = 0.1*8 = 0.8
    assert eso.update(1.0, 1.0) == pytest.approx((0.6, 1.25, 0.8))


@pytest.mark.parametrize('f', [0.3, -0.5])
def test_eso2_estimates_constant_disturbance(f):
    """With y' = b0 tau + f and a known input tau, z2 -> f within 5 %."""
    b0, tau, y = 0.02, 5.0, 0.0
    eso = LinearESO2(3.5, b0, H)
    eso.reset(y)
    for _ in range(int(10 / H)):
        eso.update(y, tau)
        y += H * (b0 * tau + f)
    assert eso.z2 == pytest.approx(f, rel=0.05)
    assert eso.z1 == pytest.approx(y, abs=0.05 * abs(f))


@pytest.mark.parametrize('f', [0.2, -0.05])
def test_eso3_estimates_constant_disturbance(f):
    """With y'' = b0 tau + f (10 substeps, zero-order hold), z3 -> f within 5 %."""
    b0, tau, y, v = 0.28, 0.1, 0.0, 0.0
    eso = LinearESO3(4.0, b0, H)
    eso.reset(y)
    for _ in range(int(10 / H)):
        eso.update(y, tau)
        for _ in range(10):
            v += H / 10 * (b0 * tau + f)
            y += H / 10 * v
    assert eso.z3 == pytest.approx(f, rel=0.05)
    assert eso.z2 == pytest.approx(v, rel=0.05)


def test_eso_rejects_bad_arguments():
    with pytest.raises(ValueError, match='omega_o'):
        LinearESO3(0.0, 0.28, H)
