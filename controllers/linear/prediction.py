"""Predicted tracking limits for sine maneuvers: where a linear loop says the target leaves the view.

For a target velocity ``A sin(2 pi f t)`` across the line of sight, the loop's response gives the
peak bearing error and the peak commands per unit ``A``; all scale linearly with ``A``. The target
leaves the field of view when the peak bearing exceeds the half field of view; the linear model
stops holding when a peak command exceeds its limit (saturation). Both give a boundary ``A(f)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controllers.linear.loops import TrackingLoop


@dataclass(frozen=True)
class Boundary:
    frequency_hz: np.ndarray
    bearing_gain: np.ndarray  # peak bearing error (rad) per m/s of maneuver amplitude
    fov_amplitude: np.ndarray  # A at which the peak bearing reaches the half FOV (m/s)
    saturation_amplitude: np.ndarray  # A at which the first command reaches its limit (m/s)
    saturating_command: list[str]

    def predicted_in_view(self, amplitude: float, index: int) -> bool:
        return amplitude < self.fov_amplitude[index]

    def linear_valid(self, amplitude: float, index: int) -> bool:
        return amplitude < self.saturation_amplitude[index]


def command_limits(loop: TrackingLoop) -> dict[str, float]:
    lim = loop.setup.limits
    lateral = lim.vy if loop.axis == "horizontal" else lim.vz
    return {"v_cmd": lateral, "r_cmd": lim.yaw_rate}


def boundary(loop: TrackingLoop, frequency_hz: np.ndarray, half_fov: float) -> Boundary:
    gains = loop.response(frequency_hz)
    limits = command_limits(loop)
    fov = half_fov / gains["beta"]
    sat = np.full(len(frequency_hz), math.inf)
    which = ["none"] * len(frequency_hz)
    for name, gain in gains.items():
        if name == "beta":
            continue
        a = limits[name] / gain
        for i in range(len(frequency_hz)):
            if a[i] < sat[i]:
                sat[i], which[i] = a[i], name
    return Boundary(np.asarray(frequency_hz, dtype=float), gains["beta"], fov, sat, which)
