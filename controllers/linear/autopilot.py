"""The autopilot's closed velocity loops as second-order lags with dead time, one per axis.

``G(s) = K wn^2 / (s^2 + 2 zeta wn s + wn^2) e^(-L s)`` from command to achieved velocity (or
yaw rate). The parameters are fitted to simulated step responses (``chasebench identify-autopilot``
writes ``controllers/data/autopilot_model.yaml``); the dead time enters python-control as a
Padé approximant.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import control
import numpy as np
from scipy.optimize import least_squares

from controllers.atomic_files import dump_yaml
from controllers.typed_config import ConfigError, from_dict, load_yaml, to_dict

AXES = ("vx", "vy", "vz", "yaw_rate")
MODEL_FILE = Path(__file__).resolve().parent.parent / "data" / "autopilot_model.yaml"


@dataclass(frozen=True)
class AxisModel:
    gain: float
    wn: float  # rad/s
    zeta: float
    delay: float  # s

    def __post_init__(self) -> None:
        if not (self.gain > 0 and self.wn > 0 and self.zeta > 0 and self.delay >= 0):
            raise ConfigError(f"autopilot axis model {self} is invalid: need gain, wn, zeta > 0 and delay >= 0")

    def tf(self, pade_order: int = 2) -> control.TransferFunction:
        lag = control.tf([self.gain * self.wn**2], [1.0, 2 * self.zeta * self.wn, self.wn**2])
        if self.delay == 0:
            return lag
        num, den = control.pade(self.delay, pade_order)
        return lag * control.tf(num, den)

    def step(self, t: np.ndarray, step: float = 1.0) -> np.ndarray:
        """The exact response (dead time as a shift) to a step of size ``step`` at t = 0."""
        t = np.asarray(t, dtype=float)
        lag = control.tf([self.gain * self.wn**2], [1.0, 2 * self.zeta * self.wn, self.wn**2])
        grid = np.linspace(0.0, float(t.max()), 2 * len(t) + 1)
        _, y = control.step_response(lag, T=grid)
        return step * np.interp(t - self.delay, grid, y, left=0.0)


@dataclass(frozen=True)
class AutopilotModel:
    vx: AxisModel
    vy: AxisModel
    vz: AxisModel
    yaw_rate: AxisModel

    def axis(self, name: str) -> AxisModel:
        if name not in AXES:
            raise ValueError(f"axis={name!r} is invalid: allowed {', '.join(AXES)}")
        return getattr(self, name)

    def save(self, path: Path = MODEL_FILE) -> Path:
        dump_yaml(to_dict(self), path)
        return path

    @classmethod
    def load(cls, path: Path = MODEL_FILE) -> AutopilotModel:
        return from_dict(cls, load_yaml(path), "autopilot")


def fit_step(t: np.ndarray, y: np.ndarray, step: float) -> tuple[AxisModel, float]:
    """Least-squares fit of (K, wn, zeta, L) to a step response; returns the model and the RMS
    error as a fraction of the step."""
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)

    def model_of(x: np.ndarray) -> AxisModel:
        return AxisModel(math.exp(x[0]), math.exp(x[1]), math.exp(x[2]), float(x[3]))

    def residual(x: np.ndarray) -> np.ndarray:
        return (model_of(x).step(t, step) - y) / step

    lower, upper = [-1.0, -1.0, -3.0, 0.0], [1.0, 5.0, 2.0, 0.5]
    sol = least_squares(residual, [0.0, math.log(5.0), math.log(0.7), 0.02], bounds=(lower, upper))
    fitted = model_of(sol.x)
    model = AxisModel(*(round(v, 5) for v in (fitted.gain, fitted.wn, fitted.zeta, fitted.delay)))
    return model, response_error(model, t, y, step)


def response_error(model: AxisModel, t: np.ndarray, y: np.ndarray, step: float) -> float:
    """RMS difference between the model's and a recorded step response, as a fraction of the step."""
    return float(np.sqrt(np.mean(((model.step(t, step) - np.asarray(y)) / step) ** 2)))
