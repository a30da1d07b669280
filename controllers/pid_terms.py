"""A discrete PID term with a filtered derivative and conditional-integration anti-windup."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class PidTerm:
    """``u = kp e + ki integral(e) + kd de/dt``, saturated at ``+-limit``.

    Anti-windup: the integrator is clamped to what alone would saturate the output, and does
    not integrate while the output is saturated in the direction of the error. The derivative
    acts on the error through a first-order filter of time constant ``tau`` (s).
    """

    kp: float
    ki: float
    kd: float
    limit: float
    tau: float = 0.2

    def __post_init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self.integral = 0.0
        self._prev: float | None = None
        self.derivative = 0.0

    def update(self, error: float, dt: float) -> float:
        if self._prev is not None:
            raw = (error - self._prev) / dt
            a = dt / (self.tau + dt)
            self.derivative += a * (raw - self.derivative)
        self._prev = error
        candidate = self.integral + error * dt
        u_unsat = self.kp * error + self.ki * candidate + self.kd * self.derivative
        saturated = abs(u_unsat) > self.limit and u_unsat * error > 0
        if self.ki > 0 and not saturated:
            bound = self.limit / self.ki
            self.integral = min(max(candidate, -bound), bound)
        u = self.kp * error + self.ki * self.integral + self.kd * self.derivative
        return min(max(u, -self.limit), self.limit)

    def freeze(self) -> None:
        """Forget the derivative history (a gap in the measurements), keep the integral."""
        self._prev = None
        self.derivative = 0.0
