"""Trajectory replay: the target flies a recorded path, given as a CSV file, through its autopilot.

The file (UTF-8, comma-separated) has the header ``t,x,y,z`` or ``t,x,y,z,yaw`` and one row per sample:
time in seconds, strictly increasing; world position in metres (ENU, z up); yaw in radians (checked,
not flown: the target keeps its heading). The path is shifted in time and space so that the sample
at the drawn start time ``t0`` lies where the target starts (in view, ahead of the chaser); the target
then follows ``p(t0 + t) - p(t0) + start``: the path's velocity fed forward plus ``gain`` times its
position error, its speed capped at ``max_speed``. After the last sample it holds the end point.
A bare file name is looked up among the shipped trajectories (``sim/data/trajectories``) first,
then as a path from the current folder.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import ClassVar

import numpy as np

from controllers.typed_config import ConfigError, check_floats, read_text_file
from sim.targets.base import BodyState, Target, TargetError, Vector3, non_negative, positive

TRAJECTORY_DIR = Path(__file__).resolve().parents[1] / "data" / "trajectories"
HEADERS = (("t", "x", "y", "z"), ("t", "x", "y", "z", "yaw"))


def trajectory_path(name: str) -> Path:
    """Where the trajectory ``name`` is: a shipped file of that name, else ``name`` as a path."""
    shipped = TRAJECTORY_DIR / name
    if "/" not in name and "\\" not in name and shipped.is_file():
        return shipped
    return Path(name).expanduser()


def read_trajectory(path: Path) -> np.ndarray:
    """The samples of a trajectory file as an (n, 4 or 5) array, checked row by row."""
    text = read_text_file(path, "trajectory file", TargetError)
    rows = list(csv.reader(io.StringIO(text)))
    header = tuple(c.strip() for c in rows[0]) if rows else ()
    if header not in HEADERS:
        raise TargetError(f"trajectory file {path}: header {','.join(header)!r} is invalid: allowed t,x,y,z or "
                          f"t,x,y,z,yaw")
    data: list[list[float]] = []
    for line, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            raise TargetError(f"trajectory file {path} line {line}: {len(row)} cells, allowed {len(header)}")
        try:
            values = [float(c) for c in row]
        except ValueError:
            raise TargetError(f"trajectory file {path} line {line}: {','.join(row)!r} is invalid: allowed "
                              f"numbers") from None
        bad = [name for name, v in zip(header, values, strict=True) if not math.isfinite(v)]
        if bad:
            raise TargetError(f"trajectory file {path} line {line}: {bad[0]}={values[header.index(bad[0])]} is "
                              f"invalid: allowed a finite number")
        if data and values[0] <= data[-1][0]:
            raise TargetError(f"trajectory file {path} line {line}: t={values[0]} is invalid: allowed a time "
                              f"after the previous row's ({data[-1][0]}): times strictly increase")
        data.append(values)
    if len(data) < 2:
        raise TargetError(f"trajectory file {path} holds {len(data)} samples: allowed at least 2")
    return np.asarray(data, dtype=np.float64)


@lru_cache(maxsize=16)
def _cached(path: str, mtime_ns: int) -> np.ndarray:
    return read_trajectory(Path(path))


def load_trajectory(name: str) -> np.ndarray:
    path = trajectory_path(name)
    if not path.is_file():
        raise TargetError(f"parameters.path={name!r} is invalid: no such trajectory file (allowed a shipped one, "
                          f"{', '.join(sorted(p.name for p in TRAJECTORY_DIR.glob('*.csv')))}, or a path)")
    resolved = path.resolve()
    return _cached(str(resolved), resolved.stat().st_mtime_ns)


@dataclass(frozen=True)
class ReplayDistribution:
    """The trajectory file, the start time ~ U[start_min, start_max] s into it, the tracking gain (1/s)
    and the speed cap (m/s)."""

    path: str = "weave.csv"
    start_min: float = 0.0
    start_max: float = 0.0
    gain: float = 1.0
    max_speed: float = 6.0

    def __post_init__(self) -> None:
        check_floats(self)
        non_negative(self.start_min, "parameters.start_min", "s")
        if not self.start_max >= self.start_min:
            raise TargetError(f"parameters.start_max={self.start_max} is invalid: allowed >= start_min "
                              f"({self.start_min} s)")
        non_negative(self.gain, "parameters.gain", "1/s")
        positive(self.max_speed, "parameters.max_speed", "m/s")


@dataclass
class Replay(Target):
    name: ClassVar[str] = "replay"
    Config: ClassVar[type[ReplayDistribution]] = ReplayDistribution

    samples: np.ndarray = field(repr=False)
    start_time: float
    gain: float
    top_speed: float
    origin: np.ndarray = field(default_factory=lambda: np.zeros(3), repr=False)  # start minus p(t0)

    @classmethod
    def files(cls, config: ReplayDistribution) -> list[Path]:
        samples = load_trajectory(config.path)
        if config.start_max >= samples[-1, 0] - samples[0, 0]:
            raise ConfigError(f"parameters.start_max={config.start_max} is invalid: allowed less than the "
                              f"trajectory's length ({samples[-1, 0] - samples[0, 0]:g} s)")
        return [trajectory_path(config.path).resolve()]

    @classmethod
    def draw(cls, config: ReplayDistribution, rng: np.random.Generator) -> Replay:
        samples = load_trajectory(config.path)
        start = samples[0, 0] + float(rng.uniform(config.start_min, config.start_max))
        return cls(samples, start, config.gain, config.max_speed)

    def reference(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """The shifted path's position and velocity at episode time ``t``."""
        s, ts = self.start_time + t, self.samples[:, 0]
        pos = np.array([np.interp(s, ts, self.samples[:, i]) for i in (1, 2, 3)]) + self.origin
        k = int(np.clip(np.searchsorted(ts, s, side="right") - 1, 0, len(ts) - 2))
        if s >= ts[-1]:
            return pos, np.zeros(3)
        vel = (self.samples[k + 1, 1:4] - self.samples[k, 1:4]) / (ts[k + 1] - ts[k])
        return pos, vel

    def reset(self, own: BodyState, chaser: BodyState) -> None:
        ts = self.samples[:, 0]
        at_start = np.array([np.interp(self.start_time, ts, self.samples[:, i]) for i in (1, 2, 3)])
        self.origin = np.asarray(own.position, dtype=np.float64) - at_start

    def command(self, t: float, own: BodyState, chaser: BodyState) -> Vector3:
        pos, vel = self.reference(t)
        v = vel + self.gain * (pos - np.asarray(own.position, dtype=np.float64))
        speed = float(np.linalg.norm(v))
        if speed > self.top_speed:
            v *= self.top_speed / speed
        return (float(v[0]), float(v[1]), float(v[2]))

    @property
    def max_speed(self) -> float:
        return self.top_speed

    def describe(self) -> dict[str, float | str]:
        return {"start_time": self.start_time, "gain": self.gain, "max_speed": self.top_speed}
