"""The target-behaviour plug point: ``Target`` and what it sees, ``BodyState``.

A target class carries its distribution's parameters as a ``Config`` dataclass (what a scenario file's
``parameters:`` fill) and draws one behaviour per episode with ``draw(config, rng)``: every random
choice comes from ``rng``, the episode's seeded generator, so the same seed gives the same episode.
``command`` may react to the chaser; an open-loop maneuver (``OpenLoopTarget``) ignores it.
"""

from __future__ import annotations

import dataclasses
import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from controllers.typed_config import ConfigError

Vector3 = tuple[float, float, float]


class TargetError(ConfigError):
    """A target's parameter or data is invalid; the message names it and what is allowed."""


@dataclass(frozen=True, slots=True)
class BodyState:
    """A drone's state at the start of a control step: world frame ENU, metres, m/s, radians."""

    position: Vector3
    velocity: Vector3
    yaw: float

    @classmethod
    def of(cls, position: Any, velocity: Any, yaw: float) -> BodyState:
        return cls((float(position[0]), float(position[1]), float(position[2])),
                   (float(velocity[0]), float(velocity[1]), float(velocity[2])), float(yaw))


class Target(ABC):
    """One episode's target behaviour. ``name`` makes a class in ``sim.targets`` a built-in (the
    name a scenario file's ``target:`` may give); ``Config`` is its parameters' dataclass."""

    name: ClassVar[str] = ""
    Config: ClassVar[type[Any] | None] = None

    @classmethod
    @abstractmethod
    def draw(cls, config: Any, rng: np.random.Generator) -> Target:
        """This episode's behaviour, its random choices drawn from ``rng`` only."""

    @classmethod
    def files(cls, config: Any) -> list[Path]:
        """Files the behaviours drawn from ``config`` read (hashed with the study's other inputs)."""
        return []

    def reset(self, own: BodyState, chaser: BodyState) -> None:  # noqa: B027 (optional hook)
        """Called once when the episode starts, with both drones' start states."""

    @abstractmethod
    def command(self, t: float, own: BodyState, chaser: BodyState) -> Vector3:
        """The target's commanded world velocity (m/s) at time ``t`` (s since the episode start);
        ``own`` and ``chaser`` are the states at the start of the current control step."""

    @property
    def max_speed(self) -> float:
        """An upper bound on the commanded speed (m/s), for checks and plots; inf when unknown."""
        return math.inf

    def describe(self) -> dict[str, float | str]:
        """The drawn numbers a study records per episode (``episodes.csv``'s maneuver columns)."""
        if dataclasses.is_dataclass(self):
            values = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        else:
            values = dict(vars(self))
        return {k: v for k, v in values.items() if isinstance(v, int | float | str) and not isinstance(v, bool)}


class OpenLoopTarget(Target):
    """A maneuver fixed in advance: ``velocity(t)`` only, whatever the drones do."""

    @abstractmethod
    def velocity(self, t: float) -> Vector3:
        """Commanded world velocity at time ``t`` (m/s)."""

    def command(self, t: float, own: BodyState, chaser: BodyState) -> Vector3:
        return self.velocity(t)

    @classmethod
    def draw(cls, config: Any, rng: np.random.Generator) -> Target:
        raise TargetError(f"target {cls.__name__} has no distribution: fly it as a fixed maneuver")


@dataclass(frozen=True)
class VelocityFunction(OpenLoopTarget):
    """Any object with ``velocity(t)`` flown as a target (a maneuver given directly to the env)."""

    maneuver: Any

    def velocity(self, t: float) -> Vector3:
        vx, vy, vz = self.maneuver.velocity(t)
        return (vx, vy, vz)

    def describe(self) -> dict[str, float | str]:
        values = vars(self.maneuver) if hasattr(self.maneuver, "__dict__") else {}
        return {k: v for k, v in values.items() if isinstance(v, int | float | str) and not isinstance(v, bool)}


def as_target(maneuver: Any) -> Target:
    """``maneuver`` as a ``Target``: itself, or an open-loop wrapper of an object with ``velocity(t)``."""
    if isinstance(maneuver, Target):
        return maneuver
    if callable(getattr(maneuver, "velocity", None)):
        return VelocityFunction(maneuver)
    raise TargetError(f"maneuver {maneuver!r} is invalid: allowed a sim.targets.base.Target or an object "
                      f"with velocity(t)")


def positive(value: float, where: str, unit: str) -> None:
    """``TargetError`` unless ``value`` is a finite number > 0."""
    if not (math.isfinite(value) and value > 0):
        raise TargetError(f"{where}={value} is invalid: allowed a finite number > 0 {unit}".rstrip())


def non_negative(value: float, where: str, unit: str) -> None:
    """``TargetError`` unless ``value`` is a finite number >= 0."""
    if not (math.isfinite(value) and value >= 0):
        raise TargetError(f"{where}={value} is invalid: allowed a finite number >= 0 {unit}".rstrip())
