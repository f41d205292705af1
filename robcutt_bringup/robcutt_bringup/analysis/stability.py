"""Linear stability of the three ADRC channels on the simulated plant (Table I).

Each channel of Fig. 6 is linearised about a steady operating point and closed as a
discrete loop at the control period h, in the order the code runs it:

* **Plant** (eq. 1 decoupled as eqs. 11, 16 and 21): surge ``m11 u' = -d11 u + X``,
  yaw ``m44 r' = -d44 r + N``, heave ``m33 w' = -d33 w + Z``; the fin force follows the
  demanded force through the first-order thrust lag ``T_lag`` of ``robcutt_sim.fins``
  and a zero-order hold over h (the allocation is taken as its static inverse, gain 1).
* **Tracking**: the pose is ``latency`` old when delivered (a fractional delay, exact in
  the discretisation). Surge sees u through the velocity pipeline of
  ``robcutt_sim.tracking``: backward difference of the delayed position, then the
  first-order low-pass of time constant ``velocity_filter_time_constant``.
* **Controller**: the ESO of eq. (15) (surge) or eq. (20) (heading, depth), fed with the
  effort applied in the elapsed period, and the laws (12)/(14), (17)/(19), the TD held at
  the operating point (it only shapes the reference). The effort convention is that of
  ``robcutt_control.adrc.controllers``: b0 is the rate of the channel per unit of the
  normalised effort tau / effort_max, so the loop's nominal gain ratio is
  b / b0 = (effort_max / m) / b0.

Margins are those of the loop broken at the plant input: the gain margins are the
lowest and highest factor on the plant gain (the fin force per demanded force, i.e. on
b / b0) that keep every closed-loop eigenvalue inside the unit circle, found from the
eigenvalues themselves; the phase margin and its crossover come from the loop's
frequency response L(e^{j w h}) = -C P. The delay margin is PM / w_c.

Saturation, the fins' rate limits and the fuzzy allocation's interpolation are left
out (they are nonlinear); a margin here is therefore necessary for the closed loop of
the simulation to behave, not sufficient.

The noise figure is the RMS of the normalised effort that the tracking noise alone
causes in the closed loop (sigma_xy along track for surge, sigma_psi, sigma_z), from the
discrete Lyapunov equation.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.linalg import expm, solve_discrete_lyapunov

CHANNELS = ('surge', 'heading', 'depth')


@dataclasses.dataclass(frozen=True)
class ChannelPlant:
    """The linear plant of one channel: inertia, damping, lag, latency, filter."""

    mass: float          # m11 [kg], m44 [kg m^2] or m33 [kg]
    damping: float       # d11 [kg/s], d44 [N m s] or d33 [kg/s]
    thrust_lag: float    # [s] first-order fin thrust lag (0 = none)
    latency: float       # [s] age of the tracked pose
    velocity_filter: float | None  # [s] surge only: low-pass of the differenced u; None: y = pose
    noise_sigma: float   # [m] or [rad] tracking noise on the measured pose coordinate
    velocity_filter_order: int = 1  # surge only: number of cascaded first-order sections


@dataclasses.dataclass(frozen=True)
class ChannelController:
    """The ADRC of one channel (Table I row, the effort limit and the period)."""

    order: int           # 2 (surge ESO) or 3 (heading, depth ESO)
    omega_o: float       # [rad/s]
    b0: float            # per unit normalised effort
    kp: float
    kd: float
    effort_max: float    # [N] or [N m]: the effort that normalises to 1
    period: float        # [s]


@dataclasses.dataclass(frozen=True)
class Margins:
    stable: bool
    spectral_radius: float
    gain_ratio: float           # nominal b / b0 (plant gain seen by the ESO)
    gain_margin_low: float      # lowest stable factor on the plant gain (<= 1 if stable)
    gain_margin_high: float     # highest stable factor (inf if none found below 1e3)
    phase_margin_deg: float     # nan where |L| never crosses 1
    crossover_rad_s: float
    delay_margin_s: float
    effort_noise_rms: float     # RMS normalised effort from tracking noise alone

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)

    @property
    def gain_margin_low_db(self) -> float:
        return 20.0 * math.log10(self.gain_margin_low) if self.gain_margin_low > 0 else -math.inf

    @property
    def gain_margin_high_db(self) -> float:
        return 20.0 * math.log10(self.gain_margin_high)


def _continuous_plant(p: ChannelPlant, position_output: bool):
    """States [pos, vel, force] (or [vel, force] without a position), input demanded force."""
    lag = p.thrust_lag
    if position_output:
        a = np.array([[0.0, 1.0, 0.0],
                      [0.0, -p.damping / p.mass, 1.0 / p.mass],
                      [0.0, 0.0, 0.0]])
        b = np.array([[0.0], [0.0], [0.0]])
        c = np.array([[1.0, 0.0, 0.0]])
        idx = 2
    else:
        a = np.array([[-p.damping / p.mass, 1.0 / p.mass], [0.0, 0.0]])
        b = np.array([[0.0], [0.0]])
        c = np.array([[1.0, 0.0]])
        idx = 1
    if lag > 0.0:
        a[idx, idx] = -1.0 / lag
        b[idx, 0] = 1.0 / lag
        return a, b, c
    # no lag: the force is the input itself; drop the force state
    keep = [i for i in range(a.shape[0]) if i != idx]
    b2 = a[np.ix_(keep, [idx])]
    return a[np.ix_(keep, keep)], b2, c[:, keep]


def _zoh(a, b, t):
    """Phi = e^{A t}, Gamma = int_0^t e^{A s} ds B (exact, one matrix exponential)."""
    n, m = a.shape[0], b.shape[1]
    big = np.zeros((n + m, n + m))
    big[:n, :n], big[:n, n:] = a, b
    e = expm(big * t)
    return e[:n, :n], e[:n, n:]


def discrete_plant(p: ChannelPlant, h: float):
    """Return (A, B, C) with y_k the measurement delivered at step k, u_k held over [t_k, t_k + h].

    The delay L = d h - theta (d = ceil(L / h)): y_k = C e^{A theta} x_{k-d} +
    C Gamma(theta) u_{k-d}; the state is [x_{k-d}, u_{k-1}, ..., u_{k-d}]. Surge appends
    the velocity pipeline, state [y_raw_{k-1}, f_{k-1}], output f_k.
    """
    surge = p.velocity_filter is not None
    a, b, c = _continuous_plant(p, position_output=True)
    phi, gam = _zoh(a, b, h)
    n = a.shape[0]
    d = int(math.ceil(p.latency / h - 1e-12))
    theta = d * h - p.latency
    if d == 0:
        A, B, C = phi, gam, c
    else:
        ph_t, ga_t = _zoh(a, b, theta) if theta > 0.0 else (np.eye(n), np.zeros((n, 1)))
        size = n + d
        A = np.zeros((size, size))
        B = np.zeros((size, 1))
        A[:n, :n] = phi
        A[:n, n + d - 1] = gam[:, 0]              # x_{k-d+1} = Phi x_{k-d} + Gamma u_{k-d}
        B[n, 0] = 1.0                             # u_{k} enters the register as u_{k-1} next
        for i in range(1, d):
            A[n + i, n + i - 1] = 1.0
        C = np.zeros((1, size))
        C[0, :n] = (c @ ph_t)[0]
        C[0, n + d - 1] = (c @ ga_t)[0, 0]
    if not surge:
        return A, B, C
    return _velocity_pipeline(A, B, C, p.velocity_filter, h, p.velocity_filter_order)[:3]


def _velocity_pipeline(A, B, C, tc, h, order=1):
    """Append raw_k = (y_k - y_{k-1}) / h and ``order`` cascaded first-order low-passes.

    f1_{k+1} = (1 - a) f1_k + a raw_{k+1}, f_{i+1} likewise on f_i (a = 1 - e^{-h/tc}).

    State [x_k, q_k, f1_k .. fn_k]: q_k holds the noise of y_k (zero without noise), fn_k is
    the measured u at step k. Returns (A, B, C, E) with E the input of the noise n_{k+1}.
    """
    alpha = 1.0 - math.exp(-h / tc) if tc > 0.0 else 1.0
    if tc <= 0.0:
        order = 1
    size = A.shape[0]
    n = size + 1 + order
    A2 = np.zeros((n, n))
    A2[:size, :size] = A
    B2 = np.zeros((n, 1))
    B2[:size] = B
    E = np.zeros((n, 1))
    q = size
    E[q, 0] = 1.0
    # section i input row (as a function of the state at k and u_k, n_{k+1})
    in_x = (C[0] @ A - C[0]) / h
    in_q = -1.0 / h
    in_u = (C[0] @ B)[0] / h
    in_e = 1.0 / h
    in_f = np.zeros(n)
    for i in range(order):
        f = size + 1 + i
        row = np.zeros(n)
        row[:size] = alpha * in_x
        row[q] += alpha * in_q
        row += alpha * in_f
        row[f] += 1.0 - alpha
        A2[f] = row
        B2[f, 0] = alpha * in_u
        E[f, 0] = alpha * in_e
        in_x, in_q, in_u, in_e, in_f = (row[:size], row[q], B2[f, 0], E[f, 0],
                                        np.where(np.arange(n) >= size + 1, row, 0.0))
        in_x = row[:size]
    C2 = np.zeros((1, n))
    C2[0, n - 1] = 1.0
    # the position (state 0) now feeds nothing but itself: drop the unobservable integrator
    assert np.all(np.abs(A2[size:, 0]) < 1e-9) and not A2[1:size, 0].any()
    keep = np.arange(1, n)
    return A2[np.ix_(keep, keep)], B2[keep], C2[:, keep], E[keep]


def discrete_plant_with_noise(p: ChannelPlant, h: float):
    """As :func:`discrete_plant`, plus the noise input.

    (A, B, C, E, en) with y_k = C x_k + en n_k and x_{k+1} = A x_k + B u_k + E n_{k+1}.
    """
    if p.velocity_filter is None:
        A, B, C = discrete_plant(p, h)
        return A, B, C, np.zeros((A.shape[0], 1)), 1.0
    surge_free = dataclasses.replace(p, velocity_filter=None)
    A, B, C = discrete_plant(surge_free, h)
    A2, B2, C2, E = _velocity_pipeline(A, B, C, p.velocity_filter, h, p.velocity_filter_order)
    return A2, B2, C2, E, 0.0


def discrete_controller(c: ChannelController):
    """(Ac, Bc, Cc, Dc): u_k from y_k, state [zeta_{k-1}, u_{k-1}] (u in the effort unit)."""
    h, w = c.period, c.omega_o
    b0 = c.b0 / c.effort_max           # per unit of effort [N or N m]
    if c.order == 2:
        beta = np.array([2.0 * w, w * w])
        M = np.eye(2) + h * np.array([[-beta[0], 1.0], [-beta[1], 0.0]])
        N = h * beta.reshape(2, 1)
        P = h * np.array([[b0], [0.0]])
        K = np.array([[-c.kp, -1.0]]) / b0
    else:
        beta = np.array([3.0 * w, 3.0 * w * w, w ** 3])
        M = np.eye(3) + h * np.array([[-beta[0], 1.0, 0.0],
                                      [-beta[1], 0.0, 1.0],
                                      [-beta[2], 0.0, 0.0]])
        N = h * beta.reshape(3, 1)
        P = h * np.array([[0.0], [b0], [0.0]])
        K = np.array([[-c.kp, -c.kd, -1.0]]) / b0
    n = M.shape[0]
    Ac = np.zeros((n + 1, n + 1))
    Ac[:n, :n], Ac[:n, n:] = M, P
    Ac[n:, :n], Ac[n:, n:] = K @ M, K @ P
    Bc = np.vstack([N, K @ N])
    Cc = np.hstack([K @ M, K @ P])
    Dc = K @ N
    return Ac, Bc, Cc, Dc


def closed_loop_matrix(plant, ctrl, gain: float = 1.0) -> np.ndarray:
    A, B, C = plant
    Ac, Bc, Cc, Dc = ctrl
    top = np.hstack([A + gain * B @ Dc @ C, gain * B @ Cc])
    bottom = np.hstack([Bc @ C, Ac])
    return np.vstack([top, bottom])


def _radius(plant, ctrl, gain):
    return float(np.max(np.abs(np.linalg.eigvals(closed_loop_matrix(plant, ctrl, gain)))))


def _edge(plant, ctrl, lo, hi, stable_at_lo):
    """Bisect the stability boundary between gains lo and hi (log scale)."""
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        if (_radius(plant, ctrl, mid) < 1.0) == stable_at_lo:
            lo = mid
        else:
            hi = mid
    return math.sqrt(lo * hi)


def loop_response(plant, ctrl, omega: np.ndarray, h: float) -> np.ndarray:
    """L(e^{j w h}) = -C(z) P(z) at the frequencies ``omega`` [rad/s]."""
    A, B, C = plant
    Ac, Bc, Cc, Dc = ctrl
    out = np.empty(omega.size, dtype=complex)
    eye_p, eye_c = np.eye(A.shape[0]), np.eye(Ac.shape[0])
    for i, w in enumerate(omega):
        z = np.exp(1j * w * h)
        p = (C @ np.linalg.solve(z * eye_p - A, B))[0, 0]
        k = (Cc @ np.linalg.solve(z * eye_c - Ac, Bc))[0, 0] + Dc[0, 0]
        out[i] = -k * p
    return out


def margins(plant_model: ChannelPlant, controller: ChannelController) -> Margins:
    h = controller.period
    plant = discrete_plant(plant_model, h)
    ctrl = discrete_controller(controller)
    rho = _radius(plant, ctrl, 1.0)
    stable = rho < 1.0
    gain_ratio = (controller.effort_max / plant_model.mass) / controller.b0
    gm_lo = gm_hi = math.nan
    if stable:
        gm_lo = 0.0
        grid = np.geomspace(1.0, 1e-3, 61)[1:]
        prev = 1.0
        for g in grid:
            if _radius(plant, ctrl, g) >= 1.0:
                gm_lo = _edge(plant, ctrl, prev, g, True)
                break
            prev = g
        gm_hi = math.inf
        prev = 1.0
        for g in np.geomspace(1.0, 1e3, 61)[1:]:
            if _radius(plant, ctrl, g) >= 1.0:
                gm_hi = _edge(plant, ctrl, prev, g, True)
                break
            prev = g
    omega = np.geomspace(1e-3, math.pi / h, 4000)
    resp = loop_response(plant, ctrl, omega, h)
    mag = np.abs(resp)
    pm, wc = math.nan, math.nan
    cross = np.nonzero(np.diff(np.sign(mag - 1.0)) != 0)[0]
    for i in cross:
        # interpolate on log magnitude
        f = (0.0 - math.log(mag[i])) / (math.log(mag[i + 1]) - math.log(mag[i]))
        w = omega[i] * (omega[i + 1] / omega[i]) ** f
        phase = math.degrees(np.angle(loop_response(plant, ctrl, np.array([w]), h)[0]))
        m = 180.0 + phase
        m = (m + 180.0) % 360.0 - 180.0
        if math.isnan(pm) or m < pm:
            pm, wc = m, w
    delay = math.radians(pm) / wc if not math.isnan(pm) and pm > 0 else 0.0
    noise = _effort_noise(plant_model, controller) if stable else math.inf
    return Margins(stable, rho, gain_ratio, gm_lo, gm_hi, pm, wc, delay, noise)


def _effort_noise(plant_model: ChannelPlant, controller: ChannelController) -> float:
    """RMS of tau / effort_max from white tracking noise of std ``noise_sigma``."""
    A, B, C, E, en = discrete_plant_with_noise(plant_model, controller.period)
    Ac, Bc, Cc, Dc = discrete_controller(controller)
    # y = C x + en n ; u = Cc s + Dc y ; x+ = A x + B u + E n ; s+ = Ac s + Bc y
    acl = closed_loop_matrix((A, B, C), (Ac, Bc, Cc, Dc))
    bn = np.vstack([B @ Dc * en + E, Bc * en])
    cu = np.hstack([Dc @ C, Cc])
    du = Dc[0, 0] * en
    x = solve_discrete_lyapunov(acl, bn @ bn.T)
    var = float((cu @ x @ cu.T)[0, 0]) + du * du
    return plant_model.noise_sigma * math.sqrt(max(var, 0.0)) / controller.effort_max


# ------------------------------------------------------------------ from the parameter files
CHANNEL_NODES = {'surge': 'surge_controller', 'heading': 'heading_controller',
                 'depth': 'depth_controller'}


def table_i_as_printed() -> dict:
    """Return Table I as printed (Sec. VI), channel -> omega_o, b0, kp, kd.

    These are the package's config files (robcutt_control.defaults), but the depth b0 as
    the paper prints it, a copy of the heading row's b_psi0 (doc/errata.md).
    """
    from robcutt_control.defaults import controller_defaults
    rows = {c: {k: getattr(controller_defaults(c), k) for k in ('omega_o', 'b0', 'kp', 'kd')}
            for c in CHANNELS}
    rows['depth']['b0'] = rows['heading']['b0']
    return rows


#: Plausible ranges of the plant terms that move a channel's margins (vehicle.yaml).
PLAUSIBLE = {'m33': (40.0, 65.0), 'd33': (6.0, 20.0), 'thrust_lag': (0.02, 0.3),
             'latency': (0.03, 0.1), 'heave_force_max': (0.6, 2.3)}


def channel_plant(channel: str, vehicle: dict) -> ChannelPlant:
    """Return the linear plant of ``channel`` from the vehicle's merged parameters."""
    plant, fins, trk = vehicle['plant'], vehicle['fins'], vehicle['tracking']
    mass, damping, sigma = {'surge': ('m11', 'd11', 'sigma_xy'),
                            'heading': ('m44', 'd44', 'sigma_psi'),
                            'depth': ('m33', 'd33', 'sigma_z')}[channel]
    return ChannelPlant(
        mass=float(plant[mass]), damping=float(plant[damping]),
        thrust_lag=float(fins['thrust_lag']), latency=float(trk['latency']),
        velocity_filter=(float(trk['velocity_filter_time_constant'])
                         if channel == 'surge' else None),
        noise_sigma=float(trk[sigma]))


def channel_controller(channel: str, params: dict, **changes) -> ChannelController:
    """Return the ADRC of ``channel`` from a controller node's merged parameters."""
    values = {'omega_o': float(params['omega_o']), 'b0': float(params['b0']),
              'kp': float(params['kp']), 'kd': float(params['kd']),
              'effort_max': float(params['effort_max']), 'period': float(params['period'])}
    values.update(changes)
    return ChannelController(order=2 if channel == 'surge' else 3, **values)


def analyse(scenario) -> list:
    """Return rows (case, channel, Margins) for the scenario's parameters.

    And for the cases that explain them: Table I as printed, the defaults, and the old
    0.5 s thrust lag.
    """
    vehicle = scenario.parameters['vehicle']
    rows = []
    for channel in CHANNELS:
        node = scenario.parameters[CHANNEL_NODES[channel]]
        plant = channel_plant(channel, vehicle)
        printed = channel_controller(channel, node, **table_i_as_printed()[channel])
        used = channel_controller(channel, node)
        rows.append(('Table I as printed', channel, margins(plant, printed)))
        if used != printed:
            rows.append(('defaults (erratum)', channel, margins(plant, used)))
        rows.append(('defaults, thrust lag 0.5 s', channel,
                     margins(dataclasses.replace(plant, thrust_lag=0.5), used)))
    return rows


def best_plausible_depth(scenario, b0: float) -> tuple:
    """Return the most favourable plausible depth plant for ``b0`` (grid over PLAUSIBLE).

    Returns (Margins, description). Favourable = smallest spectral radius.
    """
    vehicle = scenario.parameters['vehicle']
    node = scenario.parameters['depth_controller']
    base = channel_plant('depth', vehicle)
    best = None
    for m33 in np.linspace(*PLAUSIBLE['m33'], 3):
        for d33 in np.linspace(*PLAUSIBLE['d33'], 3):
            for zmax in np.linspace(*PLAUSIBLE['heave_force_max'], 4):
                for lag in (PLAUSIBLE['thrust_lag'][0],):
                    plant = dataclasses.replace(base, mass=m33, damping=d33, thrust_lag=lag,
                                                latency=PLAUSIBLE['latency'][0])
                    ctrl = channel_controller('depth', node, b0=b0, effort_max=zmax)
                    rho = _radius(discrete_plant(plant, ctrl.period),
                                  discrete_controller(ctrl), 1.0)
                    if best is None or rho < best[0]:
                        best = (rho, plant, ctrl,
                                f'm33 {m33:.0f} kg, d33 {d33:.0f} kg/s, Z_max {zmax:.2f} N, '
                                f'lag {lag:.2f} s, latency {plant.latency:.2f} s')
    _, plant, ctrl, text = best
    return margins(plant, ctrl), text


def minimum_gain_ratio(scenario, channel: str) -> float:
    """Lowest b / b0 that keeps ``channel`` stable on the scenario's plant (its GM low)."""
    node = scenario.parameters[CHANNEL_NODES[channel]]
    m = margins(channel_plant(channel, scenario.parameters['vehicle']),
                channel_controller(channel, node))
    return m.gain_ratio * m.gain_margin_low


def format_rows(rows) -> str:
    head = (f"{'case':28s} {'channel':8s} {'b/b0':>6s} {'stable':>6s} {'GM low':>7s} "
            f"{'GM high':>8s} {'PM [deg]':>8s} {'w_c':>6s} {'DM [s]':>7s} {'noise':>6s}")
    lines = [head, '-' * len(head)]
    for case, channel, m in rows:
        def f(v, fmt):
            return '   -' if (isinstance(v, float) and math.isnan(v)) else format(v, fmt)
        lines.append(f'{case:28s} {channel:8s} {m.gain_ratio:6.3f} {str(m.stable):>6s} '
                     f'{f(m.gain_margin_low, "7.3f")} {f(m.gain_margin_high, "8.3f")} '
                     f'{f(m.phase_margin_deg, "8.1f")} {f(m.crossover_rad_s, "6.2f")} '
                     f'{m.delay_margin_s:7.3f} {m.effort_noise_rms:6.2f}')
    return '\n'.join(lines)


def report_text(scenario, rows, printed_b0, best, plant_text, need) -> str:
    """Return the printed report: the margins table and the two depth-row lines."""
    return '\n'.join([
        f'scenario {scenario.name}: h = {scenario.parameters["vehicle"]["period"]} s; '
        'margins of the loop broken at the plant input',
        'GM low/high: factor on the plant gain b (b/b0) that reaches instability; '
        'DM: delay margin; noise: RMS effort/effort_max from tracking noise',
        format_rows(rows), '',
        f'Table I depth b0 = {printed_b0:g} on the most favourable plausible plant '
        f'({plant_text}): b/b0 = {best.gain_ratio:.3f}, stable {best.stable}, spectral '
        f'radius {best.spectral_radius:.4f}, PM {best.phase_margin_deg:.1f} deg',
        f'depth loop with the defaults needs b/b0 >= {need:.3f} to stay stable'])


def main(argv=None) -> int:
    """``stability [--scenario NAME] [--set NODE.PARAM=VALUE ...] [--json]``."""
    import json
    import sys

    from robcutt_bringup.scenario import load_scenario
    from robcutt_bringup.run import cli_options as cli
    parser = cli.parser(
        'stability', 'stability: phase, gain and delay margins of the linearised surge, '
        'heading and depth loops (Table I on the simulated plant).\n\n'
        '    stability [--scenario NAME] [--set NODE.PARAM=VALUE ...] [--tuning NAME] '
        '[--json]', (cli.EXIT_OK, cli.EXIT_USAGE))
    parser.add_argument('--scenario', default='paper_n1', help='scenario name or YAML path')
    parser.add_argument('--set', dest='overrides', action='append', default=[],
                        metavar='NODE.PARAM=VALUE', help='override one parameter (repeatable)')
    parser.add_argument('--tuning', default=None, metavar='NAME',
                        help='apply robcutt_bringup/config/NAME.yaml')
    parser.add_argument('--json', action='store_true', help='print the rows as JSON')
    args = parser.parse_args(argv)
    try:
        scenario = load_scenario(args.scenario, args.overrides, tuning=args.tuning)
        rows = analyse(scenario)
    except (ValueError, KeyError) as exc:
        print(f'stability: {exc}', file=sys.stderr)
        return 2
    printed_b0 = table_i_as_printed()['depth']['b0']
    best, text = best_plausible_depth(scenario, printed_b0)
    need = minimum_gain_ratio(scenario, 'depth')
    if args.json:
        print(json.dumps({'rows': [dict(case=c, channel=ch, **m.as_dict())
                                   for c, ch, m in rows],
                          'depth_printed_best_plausible': dict(plant=text, **best.as_dict()),
                          'depth_minimum_gain_ratio': need}, indent=2))
        return 0
    text = report_text(scenario, rows, printed_b0, best, text, need)
    print(text)
    if not args.overrides and args.tuning is None:   # the package defaults only
        from robcutt_bringup.bench import results_page
        command = results_page.command_text('stability', argv)
        path = results_page.write_page(f'stability_{scenario.name}',
                                       f'Stability of the three loops ({scenario.name})',
                                       command, f'```text\n{text}\n```')
        if path:
            print(f'wrote {path}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
