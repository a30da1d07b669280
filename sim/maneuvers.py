"""Open-loop target maneuvers, ``velocity(t)`` (world frame, m/s), and the scenario distributions' names.

The classes live in ``sim.targets`` (one file each; the sine draws and their clipping are documented
in ``sim.targets.sine``); the distributions are the scenario files of ``sim.scenarios``. This module
gathers the open-loop ones under the names the simulator's callers use.
"""

from __future__ import annotations

from typing import Protocol

from sim.scenarios import UnknownDistributionError, distribution, shipped
from sim.targets.circle import CircleManeuver
from sim.targets.line import LineManeuver
from sim.targets.sine import FREQ_RANGE, SineDistribution, SineManeuver
from sim.targets.smooth_random import RandomManeuver


class Maneuver(Protocol):
    def velocity(self, t: float) -> tuple[float, float, float]:
        """Commanded target velocity at time t (world frame, m/s)."""
        ...


__all__ = ["FREQ_RANGE", "CircleManeuver", "LineManeuver", "Maneuver", "RandomManeuver", "SineDistribution",
           "SineManeuver", "UnknownDistributionError", "distribution", "shipped"]
