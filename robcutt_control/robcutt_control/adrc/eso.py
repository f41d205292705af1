"""Linear discrete extended state observers, bandwidth-parameterised (ERRATA).

Forward-Euler forms exactly as printed in the paper:

* 2nd order, eq. (15) (surge, plant u' = f + b u_ctrl):
      e = z1(k) - y(k)
      z1(k+1) = z1(k) + h [z2(k) - 2 w_o e + b0 tau]
      z2(k+1) = z2(k) - h w_o^2 e
* 3rd order, eq. (20) (heading, depth, plant y'' = f + b u_ctrl):
      e = z1(k) - y(k)
      z1(k+1) = z1(k) + h [z2(k) - 3 w_o e]
      z2(k+1) = z2(k) + h [z3(k) - 3 w_o^2 e + b0 tau]
      z3(k+1) = z3(k) - h w_o^3 e

``tau`` is the effort that was APPLIED (after saturation) during the period that has just
elapsed, so that the observer never integrates an effort the plant did not receive.
The Euler error dynamics have their poles at z = 1 - w_o h, stable for w_o h < 2.

``predict`` advances the observer through a period whose sample was lost, with the
correction term left out (e = 0): the estimate keeps in step with the plant, which kept
receiving the applied effort.
"""
from __future__ import annotations


class LinearESO2:
    """Second-order linear ESO, eq. (15): z1 -> y, z2 -> total disturbance."""

    def __init__(self, omega_o: float, b0: float, h: float):
        if not (omega_o > 0.0 and h > 0.0 and b0 != 0.0):
            raise ValueError(f'LinearESO2: omega_o={omega_o}, h={h} must be > 0, b0={b0} != 0')
        self.omega_o = float(omega_o)   # observer bandwidth [rad/s]
        self.b0 = float(b0)             # nominal input gain [unit of y' per unit effort]
        self.h = float(h)               # sample period [s]
        self.beta1 = 2.0 * self.omega_o          # 2 w_o
        self.beta2 = self.omega_o ** 2           # w_o^2
        self.z1 = 0.0
        self.z2 = 0.0

    def reset(self, y: float) -> None:
        self.z1, self.z2 = float(y), 0.0

    def update(self, y: float, tau_applied: float) -> tuple[float, float]:
        """Advance one period with measurement ``y`` and the applied effort."""
        e = self.z1 - y
        z1 = self.z1 + self.h * (self.z2 - self.beta1 * e + self.b0 * tau_applied)
        z2 = self.z2 - self.h * self.beta2 * e
        self.z1, self.z2 = z1, z2
        return z1, z2

    def predict(self, tau_applied: float) -> None:
        """Advance one period without a measurement (a lost sample): the model alone."""
        self.z1 += self.h * (self.z2 + self.b0 * tau_applied)


class LinearESO3:
    """Third-order linear ESO, eq. (20): z1 -> y, z2 -> y', z3 -> total disturbance."""

    def __init__(self, omega_o: float, b0: float, h: float):
        if not (omega_o > 0.0 and h > 0.0 and b0 != 0.0):
            raise ValueError(f'LinearESO3: omega_o={omega_o}, h={h} must be > 0, b0={b0} != 0')
        self.omega_o = float(omega_o)   # observer bandwidth [rad/s]
        self.b0 = float(b0)             # nominal input gain
        self.h = float(h)               # sample period [s]
        self.beta1 = 3.0 * self.omega_o          # 3 w_o
        self.beta2 = 3.0 * self.omega_o ** 2     # 3 w_o^2
        self.beta3 = self.omega_o ** 3           # w_o^3
        self.z1 = 0.0
        self.z2 = 0.0
        self.z3 = 0.0

    def reset(self, y: float) -> None:
        self.z1, self.z2, self.z3 = float(y), 0.0, 0.0

    def update(self, y: float, tau_applied: float) -> tuple[float, float, float]:
        """Advance one period with measurement ``y`` and the applied effort."""
        e = self.z1 - y
        z1 = self.z1 + self.h * (self.z2 - self.beta1 * e)
        z2 = self.z2 + self.h * (self.z3 - self.beta2 * e + self.b0 * tau_applied)
        z3 = self.z3 - self.h * self.beta3 * e
        self.z1, self.z2, self.z3 = z1, z2, z3
        return z1, z2, z3

    def predict(self, tau_applied: float) -> None:
        """Advance one period without a measurement (a lost sample): the model alone."""
        z1 = self.z1 + self.h * self.z2
        self.z2 += self.h * (self.z3 + self.b0 * tau_applied)
        self.z1 = z1

    def shift(self, offset: float) -> None:
        """Add ``offset`` to the position estimate (used to re-centre an unwrapped angle)."""
        self.z1 += offset
