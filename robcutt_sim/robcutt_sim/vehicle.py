"""The simulated RobCutt-II: fins, disturbances, eq. (1) dynamics and the tracking system.

One call of :meth:`SimulatedVehicle.step` advances one control period h (Sec. VI: 20 Hz),
holding the fin command, in this order:

1. the fin driver applies the limits and the thrust lag and gives tau = (X, 0, Z, N); the slip
   uses the surge speed through the water at the start of the period (current of the previous
   period, which varies over tens of seconds);
2. the disturbances give tau_d and the current, held over the period;
3. ``substeps`` fixed RK4 steps of eq. (1) (:mod:`robcutt_sim.dynamics`); every sub-step state
   is recorded for the tracking latency;
4. the work volume (:mod:`robcutt_sim.work_volume`): once the true position is more than the
   margin outside the pool, :attr:`SimulatedVehicle.outside_work_volume` holds the reason and
   every later period applies the safe command (zero frequency, neutral deflection) whatever
   the setpoint.

Randomness: ``np.random.SeedSequence(seed).spawn(3)`` gives independent streams to the
disturbances, the tracking system and the injected faults (:mod:`robcutt_sim.faults`, only
drawn when a fault is on), so the same seed gives the same run bit for bit, and a run with
faults off is the run of a vehicle without fault injection.
"""
from __future__ import annotations

import dataclasses
import math
import os

import numpy as np
from robcutt_common.control_rate import CONTROL_PERIOD, STALE_PERIODS, STALE_TIMEOUT
from robcutt_common.fin import FinSetpoint
from robcutt_common.param_files import node_parameters
from robcutt_common.spec import (algorithm_parameters, from_mapping, nested, param, required,
                                 validate)
from robcutt_sim.disturbances import DisturbanceParams, Disturbances
from robcutt_sim.dynamics import PlantParams, scalar_plant
from robcutt_sim.faults import any_active, FaultInjector, FaultParams
from robcutt_sim.fins import FinDriver, FinParams
from robcutt_sim.tracking import Measurement, TrackingParams, TrackingSystem
from robcutt_sim.work_volume import violation, WorkVolumeParams

_TWO_PI = 2.0 * math.pi


@dataclasses.dataclass(frozen=True)
class VehicleParams:
    """Everything the simulated vehicle needs; ``config/vehicle.yaml`` holds the defaults."""

    plant: PlantParams = nested(PlantParams)
    fins: FinParams = nested(FinParams)
    disturbances: DisturbanceParams = nested(DisturbanceParams)
    tracking: TrackingParams = nested(TrackingParams)
    faults: FaultParams = nested(FaultParams)
    work_volume: WorkVolumeParams = nested(WorkVolumeParams)
    period: float = param(CONTROL_PERIOD, "control period h (Sec. VI; the scenario's, fixed "
                          'at start)', 's', min=0.0, min_exclusive=True, read_only=True)
    substeps: int = required('fixed RK4 sub-steps per period', '', min=1, kind=int)
    initial_pose: tuple = required('initial (x, y, z, psi) (Sec. VI, experiment 1)',
                                   'm, m, m, rad', kind=tuple, length=4)
    initial_velocity: tuple = required('initial body velocity (u, v, w, r)',
                                       'm/s, m/s, m/s, rad/s', kind=tuple, length=4)
    command_timeout: float = param(STALE_TIMEOUT, 'a fin command older than this '
                                   f'({STALE_PERIODS} periods) is '
                                   'replaced by the safe command (robcutt_sim.watchdog)', 's',
                                   min=0.0, min_exclusive=True)

    def __post_init__(self):
        validate(self)
        age = self.tracking.latency + self.faults.extra_latency
        if self.tracking.history_length <= age:
            raise ValueError(f'VehicleParams: tracking.history_length = '
                             f'{self.tracking.history_length} s must exceed tracking.latency + '
                             f'faults.extra_latency = {age} s')

    @classmethod
    def from_file(cls, path: str | os.PathLike, node_name: str = '/**') -> 'VehicleParams':
        """Read a ROS 2 parameter file (``node_name: ros__parameters: ...``)."""
        return from_mapping(cls, algorithm_parameters(node_parameters(path, node_name)))


class SimulatedVehicle:
    """RobCutt-II in the simulated pool, advanced one control period at a time."""

    def __init__(self, params: VehicleParams, seed: int, initial_pose=None,
                 initial_velocity=None):
        self.params = params
        dist_seq, track_seq, fault_seq = np.random.SeedSequence(seed).spawn(3)
        self._fins = FinDriver(params.fins)
        self._disturbances = Disturbances(params.disturbances, np.random.default_rng(dist_seq))
        self._tracking = TrackingSystem(params.tracking, np.random.default_rng(track_seq))
        self._faults = (FaultInjector(params.faults, np.random.default_rng(fault_seq))
                        if any_active(params.faults) else None)
        self._fault_t = None          # control time of the last fault draw [s]
        self._sample_faults = None
        self.safe_setpoint = FinSetpoint.safe(params.fins.amplitude_min,
                                              params.fins.phase_initial)
        pose = params.initial_pose if initial_pose is None else initial_pose
        vel = params.initial_velocity if initial_velocity is None else initial_velocity
        state = np.concatenate([np.asarray(pose, dtype=float), np.asarray(vel, dtype=float)])
        if state.shape != (8,) or not np.all(np.isfinite(state)):
            raise ValueError(f'SimulatedVehicle: initial pose/velocity must be 4 finite '
                             f'values each, got {pose!r}, {vel!r}')
        self._plant = scalar_plant(params.plant)
        self._state = tuple(float(c) for c in state)     # [x, y, z, psi, u, v, w, r]
        outside = violation(params.work_volume, state[:3])
        if outside is not None:
            raise ValueError(f'SimulatedVehicle: the initial pose is outside the work volume: '
                             f'{outside}')
        self.outside_work_volume: str | None = None   # why the vehicle was stopped
        self._time = 0.0
        self._steps = 0
        self._current = self._disturbances._current_xy()
        self.last_tau = np.zeros(3)
        self.last_disturbance = np.zeros(4)
        self._tracking.record(self._time, self._state)

    @property
    def time(self) -> float:
        """Time of the simulation [s] (an integer number of periods)."""
        return self._time

    @property
    def true_state(self) -> np.ndarray:
        """[x, y, z, psi, u, v, w, r] with psi wrapped into [0, 2 pi)."""
        s = np.array(self._state)
        s[3] = s[3] % _TWO_PI
        return s

    @property
    def last_current(self) -> np.ndarray:
        """Earth-frame current (V_x, V_y) [m/s] held over the last period."""
        return np.array(self._current)

    @property
    def fin_state(self) -> FinSetpoint:
        """Fin parameters actually applied (after limits)."""
        return self._fins.applied

    @property
    def nonfinite_commands(self) -> int:
        """How many non-finite fin commands were replaced by the safe command."""
        return self._fins.nonfinite_count

    @property
    def fault_injector(self) -> FaultInjector | None:
        """Fault injector (its counters), or None when every fault is off."""
        return self._faults

    def measure(self) -> Measurement | None:
        """Return the tracking sample delivered now, or None on a dropout.

        With a frozen tracker in ``hold`` mode this is the last fresh sample again, with its
        old stamp (``Measurement.stamp < time``).
        """
        if self._faults is None:
            return self._tracking.measure(self._time)
        if self._fault_t != self._time:      # one draw per control time, as the tracking
            self._fault_t = self._time
            self._sample_faults = self._faults.sample(self._time)
        return self._tracking.measure(self._time, self._sample_faults)

    def _record(self, k: int, *state: float) -> None:
        """Return the state after sub-step k of the present period, for the tracking latency."""
        self._tracking.record_pose((self._steps + k / self.params.substeps) * self.params.period,
                                   *state)

    def step(self, setpoint: FinSetpoint) -> None:
        """Advance one period h holding ``setpoint``.

        The safe command is held instead once outside the work volume.
        """
        p = self.params
        h = p.period
        if self.outside_work_volume is not None:
            setpoint = self.safe_setpoint
        x, y, z, psi, u, _v, _w, _r = self._state
        vx, vy = self._current
        u_water = u - (math.cos(psi) * vx + math.sin(psi) * vy)   # u - u_c [m/s]
        x_f, z_f, n_f = self._fins.step(setpoint, u_water, h)
        tau_d, current = self._disturbances.step_floats(self._time, h)
        if self._faults is not None:
            current = tuple(float(c) for c in self._faults.current(self._time, current))
        self._current = current
        force = (x_f + tau_d[0], 0.0 + tau_d[1], z_f + tau_d[2], n_f + tau_d[3])
        self._state = self._plant.integrate(self._state, force, current, h / p.substeps,
                                            p.substeps, self._record)
        self._steps += 1
        self._time = self._steps * h
        self.last_tau = np.array([x_f, z_f, n_f])
        self.last_disturbance = np.array(tau_d)
        if self.outside_work_volume is None:
            reason = violation(p.work_volume, self._state[:3])
            if reason is not None:
                self.outside_work_volume = (f'left the work volume: {reason} at '
                                            f't = {self._time:.2f} s')
