"""The three ADRC subcontrollers of the path-following controller (Sec. V-B to V-D).

* :class:`SurgeADRC`, eq. (15): tracking differentiator on u_d (Table I gives delta_u and
  h_u0, see ERRATA), 2nd-order ESO, P law ``tau_u0 = k_up (u1 - zeta_u1)``, eq. (12)
  cancellation ``tau_u = (tau_u0 - zeta_u2) / b_u0``.
* :class:`HeadingADRC`, eq. (20): TD on psi_d, 3rd-order ESO, PD law eq. (19), eq. (17).
* :class:`DepthADRC`, Sec. V-D: the same form as heading on z (no angle wrapping).
  Heading and depth share :class:`SecondOrderADRC`, the eq. (20) form; heading adds
  the unwrapping of psi.

Effort convention (doc/conventions.md). Table I's efforts are normalised:
each controller's effort, divided by its limit ``effort_max``, is the fuzzy allocation's
input on its universe of discourse [-1, 1] (Sec. III-B), and b0 is the channel's rate per
unit of that normalised effort, b0 = tau_max / m. On the wire the efforts stay SI: surge
force tau_u [N], yaw moment tau_r [N m] (positive turns towards +psi), heave force tau_w
[N] (positive down, +z); ``effort_max`` is the SI effort that means 1, equal to the
allocation's input scale. The controllers therefore run eqs. (15) and (20) with
b0 / effort_max per SI effort unit (:attr:`AdrcParams.b0_per_effort`).

Effort limits: each channel's ``effort_min`` / ``effort_max`` and b0 are parameters
(``config/<channel>_controller.yaml``); how they follow from the fin capacity of the
thrust model (robcutt_sim.fins), and why the printed depth b0 is an erratum, is in
doc/conventions.md and errata.md.

Every update saturates the raw effort to [effort_min, effort_max] and feeds the
APPLIED effort to the ESO at the next period, so there is no integrator to wind up:
the ESO's disturbance estimate stays that of the real plant.
"""
from __future__ import annotations

import dataclasses
import math

from robcutt_common.angles import TWO_PI, wrap_to_pi
from robcutt_common.control_rate import CONTROL_PERIOD
from robcutt_common.spec import param, require_ordered, required, validate

from robcutt_control.adrc.eso import LinearESO2, LinearESO3
from robcutt_control.adrc.fhan import TrackingDifferentiator


@dataclasses.dataclass(frozen=True)
class ChannelLimits:
    """The control period and effort limits of one channel, shared by ADRC and PID."""

    # read-only on a node: the period is the scenario's, the same in every node
    period: float = param(CONTROL_PERIOD, "control period h (the scenario's, fixed at "
                          'start)', 's', min=0.0, max=1.0, min_exclusive=True, read_only=True)
    effort_min: float = required('lower effort limit', 'N or N m')
    effort_max: float = required('upper effort limit', 'N or N m')

    def __post_init__(self):
        validate(self)
        require_ordered(self, 'effort_min', 'effort_max')


@dataclasses.dataclass(frozen=True)
class AdrcParams(ChannelLimits):
    """Parameters of one ADRC channel (Table I, plus period and effort limits).

    Units depend on the channel: x = u [m/s] for surge, psi [rad] for heading,
    z [m] for depth; the effort is N (surge, depth) or N m (heading).
    """

    # Table I: no defaults here; each channel's row is its config/<channel>_controller.yaml
    # (robcutt_control.defaults loads it).
    delta: float = required('TD acceleration limit r (Table I delta) of the tracked '
                            'reference', 'x/s^2', min=0.0, min_exclusive=True)
    h0: float = required('TD filtering factor (Table I h_0)', 's', min=0.0,
                         min_exclusive=True)
    omega_o: float = required('ESO bandwidth omega_o (gains by bandwidth '
                              'parameterisation)', 'rad/s', min=0.0, min_exclusive=True)
    b0: float = required('nominal control gain b0 (Table I) per unit of the normalised '
                         'effort tau / effort_max, i.e. b0 = tau_max / m of the channel',
                         'x-derivative per normalised effort', min=0.0, min_exclusive=True)
    kp: float = required('proportional gain k_p', '1/s (surge) or 1/s^2', min=0.0)
    kd: float = required('derivative gain k_d (unused by surge)', '1/s', min=0.0)

    def __post_init__(self):
        super().__post_init__()
        if not self.effort_max > 0.0:
            raise ValueError(f'AdrcParams: effort_max = {self.effort_max} must be > 0 (it '
                             'normalises the effort: b0 is per unit of tau / effort_max)')
        if not self.omega_o * self.period < 2.0:
            raise ValueError(f'AdrcParams: omega_o * period = {self.omega_o * self.period} '
                             'must be < 2 (forward-Euler ESO stability)')

    @property
    def b0_per_effort(self) -> float:
        """b0 / effort_max: the nominal gain per unit of the SI effort (N or N m)."""
        return self.b0 / self.effort_max


@dataclasses.dataclass(frozen=True)
class ControllerStateData:
    """Snapshot of one controller after an update (for logging / diagnostics)."""

    reference: float       # reference as given (u_d, psi_d or z_d)
    td_position: float     # TD output x1 (psi1; for heading in the unwrapped frame)
    td_rate: float         # TD output x2
    zeta1: float           # ESO estimate of the measured output (heading: unwrapped)
    zeta2: float           # surge: total disturbance; heading/depth: output rate
    zeta3: float           # heading/depth: total disturbance; surge: 0.0 (no 3rd state)
    raw_effort: float      # effort before saturation
    applied_effort: float  # effort after saturation (what the ESO is fed)


def _as_finite(owner: str, **values: float) -> tuple:
    """Return the values as Python floats (numpy scalars included); ValueError if not finite."""
    out = []
    for name, v in values.items():
        try:
            if isinstance(v, (str, bytes)):
                raise TypeError
            f = float(v)
        except (TypeError, ValueError):
            raise ValueError(f'{owner}.update: {name} = {v!r} must be a number') from None
        if not math.isfinite(f):
            raise ValueError(f'{owner}.update: {name} = {v!r} must be finite')
        out.append(f)
    return tuple(out)


class _AdrcBase:
    """The part eqs. (15) and (20) share: TD, ESO and the saturation of the effort.

    The TD tracks the reference, the ESO is fed the APPLIED effort of the elapsed period.
    A subclass gives the ESO (``self._eso``), the law :meth:`_law` and, where the
    measurement needs it, :meth:`_tracked` (the heading's unwrapping).
    """

    def __init__(self, params: AdrcParams):
        self.params = params
        self._td = TrackingDifferentiator(params.delta, params.h0, params.period)
        self._initialised = False
        self._applied = 0.0   # effort applied during the elapsed period
        self._raw = 0.0
        self._reference = 0.0

    def _saturate(self, raw: float) -> float:
        self._raw = raw
        self._applied = min(max(raw, self.params.effort_min), self.params.effort_max)
        return self._applied

    @property
    def initialised(self) -> bool:
        return self._initialised

    def reset(self, measurement: float) -> None:
        """ESO and TD start at the measured output; rates, disturbance, effort 0."""
        self._eso.reset(measurement)
        self._td.reset(measurement, 0.0)
        self._applied = self._raw = 0.0
        self._reference = float(measurement)
        self._initialised = True

    def update(self, reference: float, measurement: float, periods: int = 1) -> float:
        """Return the applied effort of one update.

        ``periods`` > 1 when the samples in between were lost: through them the TD tracks
        on and the ESO predicts on its model with the applied effort.
        """
        reference, measurement = _as_finite(type(self).__name__, reference=reference,
                                            measurement=measurement)
        if not self._initialised:
            self.reset(measurement)
        self._reference = reference
        td_reference, y = self._tracked(reference, measurement)
        for _ in range(periods - 1):                            # lost samples: predict
            self._td.update(td_reference)
            self._eso.predict(self._applied)
        return self._saturate(self._law(td_reference, y))

    def _tracked(self, reference: float, measurement: float) -> tuple:
        """Return the TD's reference and the ESO's output for this update (as given)."""
        return reference, measurement

    def _law(self, td_reference: float, y: float) -> float:
        """Return the raw effort of one period from the TD reference and the output."""
        raise NotImplementedError


class SurgeADRC(_AdrcBase):
    """Surge speed ADRC, eqs. (12)-(15), with a TD on u_d (Table I delta_u, h_u0).

    ``update(u_d, u)`` [m/s] -> tau_u [N].
    """

    def __init__(self, params: AdrcParams):
        super().__init__(params)
        self._eso = LinearESO2(params.omega_o, params.b0_per_effort, params.period)

    def _law(self, td_reference: float, y: float) -> float:
        p = self.params
        u1, _ = self._td.update(td_reference)                  # TD on u_d
        z1, z2 = self._eso.update(y, self._applied)            # eq. (15) lines 1-3
        tau0 = p.kp * (u1 - z1)                                # eq. (15) line 4, eq. (14)
        return (tau0 - z2) / p.b0_per_effort                   # eq. (15) line 5, eq. (12)

    @property
    def state(self) -> ControllerStateData:
        return ControllerStateData(self._reference, self._td.x1, self._td.x2, self._eso.z1,
                                   self._eso.z2, 0.0, self._raw, self._applied)


class SecondOrderADRC(_AdrcBase):
    """The ADRC of a second-order channel, eqs. (16)-(20): fhan TD, 3rd-order ESO, PD law.

    Heading (eq. 20 on psi) and depth (Sec. V-D, the same form on z) both derive from it.
    """

    def __init__(self, params: AdrcParams):
        super().__init__(params)
        self._eso = LinearESO3(params.omega_o, params.b0_per_effort, params.period)

    def _law(self, td_reference: float, y: float) -> float:
        """Eq. (20) with the TD driven by ``td_reference`` and the ESO by ``y``."""
        p = self.params
        x1, x2 = self._td.update(td_reference)                  # eq. (20) lines 1-2
        z1, z2, z3 = self._eso.update(y, self._applied)         # eq. (20) lines 3-6
        tau0 = p.kp * (x1 - z1) + p.kd * (x2 - z2)              # eq. (20) lines 7-9, (19)
        return (tau0 - z3) / p.b0_per_effort                    # eq. (20) line 10, (17)

    @property
    def state(self) -> ControllerStateData:
        e = self._eso
        return ControllerStateData(self._reference, self._td.x1, self._td.x2, e.z1, e.z2,
                                   e.z3, self._raw, self._applied)


class DepthADRC(SecondOrderADRC):
    """Depth ADRC (Sec. V-D): the eq. (20) form applied to z.

    ``update(z_d, z)`` [m] -> tau_w [N], positive down.
    """

    def __init__(self, params: AdrcParams):
        super().__init__(params)


class HeadingADRC(SecondOrderADRC):
    """Heading ADRC, eqs. (16)-(20), robust to the 0/2pi wrap of psi and psi_d.

    ``update(psi_d, psi)`` [rad, any branch] -> tau_r [N m].

    Wrapping choice: the controller keeps an unwrapped heading ``psi_u`` that advances by
    ``wrap_to_pi(psi - psi_prev)`` each period, and runs the ESO on it.  The TD reference is
    ``psi_u + wrap_to_pi(psi_d - psi)``: the reference taken on the branch nearest the
    current heading.  A step of psi_d (or of psi) across 0/2pi therefore moves the TD
    reference by the short way only, and nothing spins.  To keep numbers small, when
    ``|psi_u| > 2 pi`` the unwrapped heading, the ESO position and the TD position are
    shifted together by a multiple of 2 pi (the errors, hence the effort, are unchanged).
    """

    def __init__(self, params: AdrcParams):
        super().__init__(params)
        self._psi_u = 0.0      # unwrapped measured heading [rad]
        self._psi_prev = 0.0   # last measured heading as given [rad]

    def reset(self, measurement: float) -> None:
        self._psi_u = wrap_to_pi(measurement)
        self._psi_prev = float(measurement)
        super().reset(self._psi_u)
        self._reference = float(measurement)

    def _tracked(self, reference: float, measurement: float) -> tuple:
        """Return the TD reference on the branch nearest psi, and the unwrapped psi_u."""
        self._psi_u += wrap_to_pi(measurement - self._psi_prev)
        self._psi_prev = float(measurement)
        if abs(self._psi_u) > TWO_PI:
            shift = -TWO_PI * round(self._psi_u / TWO_PI)
            self._psi_u += shift
            self._eso.shift(shift)
            self._td.x1 += shift
        return self._psi_u + wrap_to_pi(reference - measurement), self._psi_u
