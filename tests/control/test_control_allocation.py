"""Fuzzy fin allocation (Sec. III-B): engine, rule base, and the four principles."""
import dataclasses
import itertools
import math
from pathlib import Path
import time

import numpy as np
import pytest
from robcutt_common.control_rate import CONTROL_PERIOD
from robcutt_common.fin import FinSetpoint
from robcutt_common.spec import algorithm_parameters, from_mapping, ros_parameters
from robcutt_control.allocation import AllocationParams, FinAllocator
from robcutt_control.allocation.fuzzy import (MamdaniEngine, OutputVariable, Rule,
                                              triangular_partition)
from robcutt_control.allocation.rules import format_rule_table, IN_TERMS, model_forces
from robcutt_control.defaults import (allocation_defaults, config_path, controller_defaults,
                                      INPUT_SCALES, RATE_LIMITS)
from robcutt_sim.defaults import vehicle_defaults
import yaml

# The input scales these tests were written on (not the package's, which derive from the
# controllers' effort limits: 'config-file' below)
TEST_SCALES = {'surge_force_max': 1.0, 'yaw_moment_max': 0.3, 'heave_force_max': 0.6}
P = allocation_defaults(**TEST_SCALES)
FL, FR, A, PHI, TH = range(5)


@pytest.fixture(scope='module')
def alloc():
    return FinAllocator(P)


@pytest.fixture(scope='module')
def grid(alloc):
    """21^3 demands from -1.5 to +1.5 times the input scales (out of range included)."""
    g = np.linspace(-1.5, 1.5, 21)
    u, r, w = (a.ravel() for a in np.meshgrid(g * P.surge_force_max, g * P.yaw_moment_max,
                                              g * P.heave_force_max, indexing='ij'))
    return u, r, w, alloc.allocate_batch(u, r, w)


# ---------------------------------------------------------------- engine
def test_triangular_membership_by_hand():
    var = triangular_partition('x', ('N', 'Z', 'P'), (-1.0, 0.0, 2.0))
    mu = var.membership(np.array([-3.0, -0.25, 0.5, 2.0, 9.0, np.inf, np.nan]))
    np.testing.assert_allclose(mu, [
        [1, 0, 0],            # left shoulder beyond its centre
        [0.25, 0.75, 0],      # between -1 and 0
        [0, 0.75, 0.25],      # between 0 and 2: Z falls over 2 units
        [0, 0, 1],
        [0, 0, 1],            # right shoulder
        [0, 0, 1],
        [0, 0, 0]])           # NaN fires nothing


def test_max_min_and_weighted_average_by_hand():
    a = triangular_partition('a', ('L', 'H'), (0.0, 1.0))
    b = triangular_partition('b', ('L', 'H'), (0.0, 1.0))
    out = OutputVariable('y', ('S', 'B'), (10.0, 20.0))
    rules = [Rule(('L', 'L'), ('S',)), Rule(('L', 'H'), ('B',)),
             Rule(('H', 'L'), ('B',)), Rule(('H', 'H'), ('B',))]
    eng = MamdaniEngine([a, b], [out], rules)
    # a = 0.3: L 0.7, H 0.3; b = 0.6: L 0.4, H 0.6
    # firing (min): LL 0.4, LH 0.6, HL 0.3, HH 0.3 -> S: 0.4, B: max(0.6, 0.3, 0.3) = 0.6
    # y = (0.4*10 + 0.6*20) / (0.4 + 0.6) = 16
    y, fired = eng.evaluate([0.3, 0.6])
    assert fired and y[0] == pytest.approx(16.0)
    y, fired = eng.evaluate([np.nan, 0.6])
    assert not fired and np.isnan(y[0])


def test_engine_rejects_unknown_terms():
    a = triangular_partition('a', ('L', 'H'), (0.0, 1.0))
    with pytest.raises(ValueError, match='unknown term'):
        MamdaniEngine([a], [OutputVariable('y', ('S',), (0.0,))], [Rule(('X',), ('S',))])


# ---------------------------------------------------------------- parameters, rule base
def test_config_file_leaves_the_derived_parameters_to_their_sources():
    """The allocation's input scales and rate limits are derived.

    The file does not hold them, and the package defaults (a node started without a params
    file) take each controller's effort_max and the fin driver's rate limits (vehicle.fins);
    the period and stale timeout come from robcutt_common.control_rate.
    """
    doc = yaml.safe_load(Path(config_path('fin_allocation')).read_text())
    params = ros_parameters(doc)
    assert not (set(INPUT_SCALES) | set(RATE_LIMITS)) & set(params)
    assert 'period' not in params and 'stale_timeout' not in params.get('node', {})
    defaults = allocation_defaults()
    for key, node in INPUT_SCALES.items():
        assert getattr(defaults, key) == controller_defaults(node.split('_')[0]).effort_max
    fins = vehicle_defaults().fins
    assert (defaults.freq_rate_max, defaults.deflection_rate_max) == \
        (fins.freq_rate_max, fins.deflection_rate_max) == (5.0, math.radians(120.0))
    assert defaults.period == CONTROL_PERIOD
    derived = {k: getattr(defaults, k) for k in (*INPUT_SCALES, *RATE_LIMITS)}
    assert defaults == from_mapping(AllocationParams, {**algorithm_parameters(params),
                                                       **derived})


@pytest.mark.parametrize('kwargs, match', [
    ({'amplitude_min': 0.6}, 'must not exceed'), ({'phase_nominal': 1.2}, 'must not exceed'),
    ({'cruise_frequency': 3.0}, 'freq_max'), ({'freq_max': -1.0}, 'freq_max'),
    ({'surge_force_max': 0.3}, 'cruise force')])
def test_invalid_params_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        FinAllocator(dataclasses.replace(P, **kwargs))


def test_rule_table_complete_and_symmetric(alloc):
    rules = {r.antecedent: r.consequent for r in alloc.engine.rules}
    assert len(alloc.engine.rules) == len(rules) == 7 ** 3
    assert set(rules) == set(itertools.product(IN_TERMS, repeat=3))
    mirror = dict(zip(IN_TERMS, IN_TERMS[::-1]))
    flip = {t: ('N' + t[1:] if t[0] == 'P' else 'P' + t[1:]) if t != 'ZE' else t
            for t in alloc.engine.outputs[1].term_names}
    for (su, sr, sw), (fc, fd, a, ph, th) in rules.items():
        # consequents: F_c, F_d, A, phi, H.  The yaw mirror swaps the fins (F_d changes
        # sign), the heave mirror flips H; F_d has the sign of the yaw term, H is the heave
        # term itself.
        assert rules[(su, mirror[sr], sw)] == (fc, flip[fd], a, ph, th)
        assert rules[(su, sr, mirror[sw])][4] == mirror[th]
        assert fd[0] == {'N': 'N', 'P': 'P', 'Z': 'Z'}[sr[0]]
        assert th == sw
    assert rules[('ZE', 'ZE', 'ZE')] == ('ZE', 'ZE', 'SM', 'SM', 'ZE')
    assert rules[('PS', 'ZE', 'ZE')][:2] == ('P3', 'ZE')           # cruise: F_c = 0.75 Hz
    text = format_rule_table(alloc.engine, 'PM')
    assert 'P5/ZE NO SM PM' in text and len(text.splitlines()) == 9


# ---------------------------------------------------------------- limits, neutral, batch
def test_all_outputs_within_limits_on_dense_grid(grid):
    *_, y = grid
    assert np.all(np.isfinite(y))
    assert np.all(np.abs(y[:, [FL, FR]]) <= P.freq_max)
    assert np.all((y[:, A] >= P.amplitude_min) & (y[:, A] <= P.amplitude_max))
    assert np.all((y[:, PHI] >= P.phase_min) & (y[:, PHI] <= P.phase_max))
    assert np.all(np.abs(y[:, TH]) <= P.deflection_max)


@pytest.mark.parametrize('demand', [(math.nan, 0.0, 0.0), (0.2, math.nan, 0.1),
                                    (0.2, 0.1, math.nan), (math.nan,) * 3])
def test_nan_input_gives_neutral_command(alloc, demand):
    assert alloc.allocate(*demand) == P.neutral() == FinSetpoint(0.0, 0.0, P.amplitude_nominal,
                                                                 P.phase_nominal, 0.0)


def test_infinite_inputs_saturate(alloc):
    sp = alloc.allocate(math.inf, -math.inf, math.inf)
    assert sp.is_finite()
    assert sp == alloc.allocate(1e3, -1e3, 1e3)
    assert sp.deflection == pytest.approx(P.deflection_max)


def test_batch_equals_per_sample(alloc):
    rng = np.random.default_rng(7)
    tau = rng.uniform(-1.2, 1.2, (200, 3)) * [1.0, 0.3, 0.6]
    tau[5] = [np.nan, 0.1, 0.1]
    batch = alloc.allocate_batch(tau[:, 0], tau[:, 1], tau[:, 2])
    single = np.array([alloc.allocate(*row).as_tuple() for row in tau])
    np.testing.assert_allclose(batch, single, rtol=1e-12, atol=1e-12)


def test_single_evaluation_is_fast(alloc):
    times = []
    for _ in range(200):
        t0 = time.perf_counter()
        alloc.allocate(0.3, 0.1, 0.2)
        times.append(time.perf_counter() - t0)
    assert np.median(times) < 1e-3


# ---------------------------------------------------------------- principle 1: heave
def _fin_heave(y, speed):
    """Z [N] of the simulator's fin model (robcutt_sim.fins) for allocator outputs y."""
    from robcutt_sim.fins import fin_thrust
    fp = vehicle_defaults().fins
    total = (fin_thrust(y[:, FL], y[:, A], y[:, PHI], speed, fp)
             + fin_thrust(y[:, FR], y[:, A], y[:, PHI], speed, fp))
    return fp.heave_efficiency * total * np.sin(y[:, TH])


OLD_TUNED_SCALES = {'surge_force_max': 0.6, 'yaw_moment_max': 0.35, 'heave_force_max': 0.3}


def _file_params():
    return allocation_defaults()


@pytest.fixture(scope='module', params=list(itertools.product(
    ['test-scales', 'config-file', 'small-heave'], ['reversal', 'forward-only'])),
    ids=lambda v: '-'.join(v))
def heave_grid(request):
    """41^3 demands within the input scales and the allocation, for three sets of scales.

    The scales: the tests', the parameter files', a small heave scale of 0.3 N; with and
    without the reversal of the common wave.
    """
    scales, mode = request.param
    p = {'test-scales': P, 'config-file': _file_params(),
         'small-heave': dataclasses.replace(P, **OLD_TUNED_SCALES)}[scales]
    p = dataclasses.replace(p, wave_reversal=(mode == 'reversal'))
    g = np.linspace(-1.0, 1.0, 41)
    tau = np.meshgrid(g * p.surge_force_max, g * p.yaw_moment_max, g * p.heave_force_max,
                      indexing='ij')
    y = FinAllocator(p).allocate_batch(*(a.ravel() for a in tau))
    return p, g, tau[2], y


@pytest.mark.slow
def test_heave_has_the_demanded_sign_through_the_fin_model(heave_grid):
    """At the design (cruise) speed every nonzero heave demand gives a heave force of its sign.

    With or without wave reversal (sin theta_B has the sign of H S).
    """
    p, _, tw, y = heave_grid
    nz = tw.ravel() != 0.0
    z = _fin_heave(y, p.cruise_speed)
    assert np.all(np.sign(z[nz]) == np.sign(tw.ravel()[nz]))
    assert np.all(z[~nz] == 0.0)


@pytest.mark.slow
def test_forward_only_heave_sign_holds_off_the_design_speed(heave_grid):
    """Without reversal the heave sign holds at 0 and 0.1 m/s too, nearly everywhere.

    The exceptions are frequencies within u/lambda of zero, whose thrust sign depends on the speed:
    fewer than 0.5 % of the points, below 5 mN.  (With reversal the common thrust passes zero
    between forward and backward nodes, at a frequency that depends on the speed; there up to 0.09
    N can take the wrong sign at 0 m/s.)
    """
    p, _, tw, y = heave_grid
    if p.wave_reversal:
        pytest.skip('speed-independent only without reversal')
    nz = tw.ravel() != 0.0
    for speed in (0.0, 0.1):
        z = _fin_heave(y, speed)
        wrong = nz & (np.sign(z) != np.sign(tw.ravel()))
        assert wrong.mean() < 0.005 and np.all(np.abs(z[wrong]) < 0.005)


@pytest.mark.slow
def test_heave_does_not_fall_as_the_heave_demand_rises(heave_grid):
    """|Z| never falls by more than 3 % of heave_force_max per step along the grid's lines.

    Along every line of the grid from tau_w = 0 outward, |Z| of the fin model at the design speed
    never falls by more than 3 % of heave_force_max per step.  The rule nodes are monotone (|S|
    never falls as |s_w| rises); between nodes, where the deflection is at its limit and |Z| =
    kappa_z |S| sin(deflection_max), the max-min aggregation of F_c and F_d leaves dips (up to 2.8
    % of the scale on these grids).

    With reversal this holds outside the cell between the surge nodes NS and ZE, where
    the common wave turns from backward to forward: there S passes through zero at a
    heave-dependent surge demand, so |Z| dips (to 0 on that surface).  No continuous
    allocation with a backward common wave can avoid it (module docstring of rules.py).
    """
    p, g, tw, y = heave_grid
    z = np.abs(_fin_heave(y, p.cruise_speed)).reshape(tw.shape)
    c = tw.shape[2] // 2
    from robcutt_control.allocation.rules import input_centres
    cell = (g > input_centres(p)['surge'][2]) & (g < 0.0) if p.wave_reversal else g < -2
    for half in (z[~cell, :, c:], z[~cell, :, c::-1]):
        assert np.diff(half, axis=2).min() > -0.03 * p.heave_force_max
        assert np.all(half[:, :, -1] >= half[:, :, 1])
        assert np.mean(half[:, :, -1] > half[:, :, 1]) > 0.9    # the rest: full yaw (P3)
    if p.wave_reversal:      # the dip is real: the test above would fail inside the cell
        inside = np.diff(z[cell, :, c:], axis=2).min()
        assert inside < -0.03 * p.heave_force_max


@pytest.mark.parametrize('reversal', [True, False])
def test_heave_kept_with_a_slightly_negative_surge_demand(reversal):
    """The audit's points: a slightly negative surge with a large heave demand.

    The heave has its sign in both modes; without reversal it is also served in full (the surge
    yields, P3), with reversal the second point sits on the reversal surface.
    """
    p = dataclasses.replace(P, wave_reversal=reversal)
    alloc = FinAllocator(p)
    z1 = _fin_heave(alloc.allocate_batch(-0.05, -0.30, -0.51), p.cruise_speed)[0]
    z2 = _fin_heave(alloc.allocate_batch(-0.115, 0.0, -0.6), p.cruise_speed)[0]
    assert z1 < -0.15 and z2 <= 0.0
    if not reversal:
        assert z1 < -0.45 and z2 < -0.55


@pytest.mark.parametrize('tau_u', [0.0, 0.22, 0.5, 1.0, -0.5, -1.0])
@pytest.mark.parametrize('tau_r', [0.0, 0.1, -0.2])
def test_deflection_has_the_heave_sign_and_serves_the_demand(alloc, tau_u, tau_r):
    for sign in (1.0, -1.0):
        tw = sign * np.linspace(0.0, 0.9, 91)
        y = alloc.allocate_batch(np.full_like(tw, tau_u), np.full_like(tw, tau_r), tw)
        # the deflection, with the sign of the common thrust, has the demanded heave sign;
        # so does the heave force of the design model at the cruise speed
        x, _, z = model_forces(P, y[:, FL], y[:, FR], y[:, PHI], y[:, TH])
        nz = tw != 0
        assert np.all(np.sign(y[nz, TH]) * np.sign(x[nz]) == sign)
        assert np.all(np.sign(z[nz]) == sign)
        # within the deflection limit the design model gives the demanded heave force
        # (from 0.05 N: below, with fins near rest, the common thrust is a few mN and
        # the deflection fades, deflection_fade_thrust)
        free = ((np.abs(tw) >= 0.05) & (np.abs(y[:, TH]) < P.deflection_max - 1e-9)
                & (np.abs(tw) <= 0.6))
        np.testing.assert_allclose(z[free], tw[free], rtol=0.02, atol=0.01)


# ---------------------------------------------------------------- principle 2 and yaw sign
def test_yaw_sign_sets_frequency_difference_sign(grid, alloc):
    u, r, w, y = grid
    d = y[:, FL] - y[:, FR]
    assert np.all(np.sign(d) == np.sign(r))
    # also for very small yaw demands
    g = np.linspace(-1.2, 1.2, 13)
    uu, ww, rr = (a.ravel() for a in np.meshgrid(g, g * 0.6, [1e-4, 3e-3, -1e-4, -3e-3]))
    y2 = alloc.allocate_batch(uu, rr, ww)
    assert np.all(np.sign(y2[:, FL] - y2[:, FR]) == np.sign(rr))


@pytest.mark.parametrize('tau_r', [0.05, 0.1, -0.1])
def test_small_yaw_large_surge_same_wave_direction(alloc, tau_r):
    sp = alloc.allocate(1.0, tau_r, 0.0)
    assert sp.freq_left > 0.0 and sp.freq_right > 0.0
    assert np.sign(sp.freq_left - sp.freq_right) == np.sign(tau_r)


def test_large_yaw_alone_counter_runs_fins(alloc):
    sp = alloc.allocate(0.0, 0.3, 0.0)
    assert sp.freq_left > 0.0 > sp.freq_right


# ---------------------------------------------------------------- principle 3: priority
@pytest.mark.parametrize('tau_r, tau_w', [(0.3, 0.0), (0.2, 0.0), (0.3, 0.2), (0.2, 0.4),
                                          (0.3, 0.6), (-0.3, -0.6)])
def test_heading_and_depth_have_priority_over_surge(alloc, tau_r, tau_w):
    """Full surge demand on top of large yaw / heave demands.

    The surge contribution to the mean frequency drops below 40 % of its value alone (1.58 Hz),
    while the differential frequency and the deflection of the yaw/heave-only command are kept.
    """
    def mean_f(sp):
        return 0.5 * (sp.freq_left + sp.freq_right)
    alone = mean_f(alloc.allocate(1.0, 0.0, 0.0)) - mean_f(alloc.allocate(0.0, 0.0, 0.0))
    busy_sp = alloc.allocate(1.0, tau_r, tau_w)
    ref_sp = alloc.allocate(0.0, tau_r, tau_w)
    busy = mean_f(busy_sp) - mean_f(ref_sp)
    assert alone > 1.0                          # Hz of common frequency for 1 N surge
    assert busy < 0.4 * alone                   # surge contribution reduced
    assert abs(busy_sp.freq_left - busy_sp.freq_right) >= \
        0.98 * abs(ref_sp.freq_left - ref_sp.freq_right)       # yaw kept

    def heave(sp):
        return model_forces(P, sp.freq_left, sp.freq_right, sp.phase, sp.deflection)[2]
    assert abs(heave(busy_sp)) >= 0.98 * abs(heave(ref_sp))          # heave kept
    if tau_w:
        assert heave(busy_sp) == pytest.approx(tau_w, rel=0.1)   # yaw first at full yaw


# ---------------------------------------------------------------- principle 4: small demands
def test_small_surge_and_yaw_heave_sets_the_rest(alloc):
    tw = np.linspace(0.0, 0.6, 31)
    y = alloc.allocate_batch(np.zeros_like(tw), np.zeros_like(tw), tw)
    assert tuple(y[0]) == (0.0, 0.0, P.amplitude_min, P.phase_min, 0.0)   # at rest
    np.testing.assert_allclose(y[:, PHI], P.phase_min)      # small phase difference
    z = model_forces(P, y[:, FL], y[:, FR], y[:, PHI], y[:, TH])[2]
    for v in (y[:, FL], y[:, A], z):                       # grow with the heave demand
        assert np.all(np.diff(v) >= -1e-12)
    assert np.all(y[1:, TH] > 0.0)
    assert y[-1, FL] > 1.0 and y[-1, A] == pytest.approx(P.amplitude_nominal)
    np.testing.assert_array_equal(y[:, FL], y[:, FR])
    # with surge or yaw demanded the phase difference is nominal
    assert alloc.allocate(0.5, 0.0, 0.0).phase == pytest.approx(P.phase_nominal)
    assert alloc.allocate(0.0, -0.2, 0.0).phase == pytest.approx(P.phase_nominal)


# ---------------------------------------------------------------- produced vs demanded
def test_cruise_point_reproduces_the_cruise_force(alloc):
    sp = alloc.allocate(0.22, 0.0, 0.0)
    assert sp.freq_left == pytest.approx(P.cruise_frequency, abs=0.01)
    x, n, z = model_forces(P, sp.freq_left, sp.freq_right, sp.phase, sp.deflection)
    assert x == pytest.approx(0.22, rel=0.05) and n == 0.0 and z == 0.0


@pytest.mark.parametrize('axis, values, rel', [
    (0, [0.4, 0.6, 0.8, 1.0, -0.2, -0.6, -1.0], 0.20),
    (1, [0.12, 0.18, 0.24, 0.3, -0.12, -0.3], 0.10),
    (1, [0.06, -0.06], 0.25),
    (2, [0.2, 0.4, 0.6, -0.2, -0.6], 0.20)], ids=['surge', 'yaw', 'small-yaw', 'heave'])
def test_produced_force_near_demand_at_cruise(alloc, axis, values, rel):
    """Demand on one axis on top of the cruise surge force, design model at cruise speed."""
    for v in values:
        tau = [0.22, 0.0, 0.0]
        tau[axis] = v
        sp = alloc.allocate(*tau)
        produced = model_forces(P, sp.freq_left, sp.freq_right, sp.phase, sp.deflection)
        assert produced[axis] == pytest.approx(v, rel=rel)


def test_surge_map_is_monotone(alloc):
    tu = np.linspace(-1.5, 1.5, 301)
    y = alloc.allocate_batch(tu, 0.0 * tu, 0.0 * tu)
    assert np.all(np.diff(y[:, FL]) >= -1e-12)
    x0 = model_forces(P, y[:, FL], y[:, FR], y[:, PHI], y[:, TH], speed=0.0)[0]
    assert np.all(np.diff(x0) >= -1e-9) and np.all(np.sign(x0) == np.sign(tu))
    # at cruise speed too, apart from |tau_u| < 0.1 N where waves slower than the
    # water (F < u/lambda = 0.12 Hz) drag
    x = model_forces(P, y[:, FL], y[:, FR], y[:, PHI], y[:, TH])[0]
    big = np.abs(tu) >= 0.1
    assert np.all(np.diff(x[big]) >= -1e-9) and np.all(np.sign(x[big]) == np.sign(tu[big]))


def test_forward_only_surge_stops_the_fins_for_a_negative_demand():
    """wave_reversal false.

    A negative surge demand stops the common wave (the drag brakes); a positive one gets the same
    command as with reversal.
    """
    fwd = FinAllocator(dataclasses.replace(P, wave_reversal=False))
    tu = np.linspace(-1.5, 1.5, 301)
    y = fwd.allocate_batch(tu, 0.0 * tu, 0.0 * tu)
    assert np.all(y[tu <= 0.0, FL] == 0.0) and np.all(y[tu <= 0.0, FR] == 0.0)
    x0 = model_forces(P, y[:, FL], y[:, FR], y[:, PHI], y[:, TH], speed=0.0)[0]
    assert np.all(np.diff(x0) >= -1e-9)
    assert np.all(np.sign(x0) == np.where(tu > 0.0, 1.0, 0.0))
    pos = tu > 0.0
    rev = FinAllocator(P).allocate_batch(tu[pos], 0.0 * tu[pos], 0.0 * tu[pos])
    np.testing.assert_allclose(y[pos], rev)
