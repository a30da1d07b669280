"""Per-episode metrics: named functions of an episode's record, the built-in ones and a user's.

A metric takes an ``EpisodeRecord`` (one row per control step: states, boxes, commands, flags) and
returns a number (NaN where the episode does not define it, never an infinity). The built-in ones are
registered here under ``METRICS``; a study adds its own by ``module:function`` (``metrics:`` in the
``--config`` file, or ``--metric``), named by the function's ``metric_name`` attribute or its
``__name__``. A ``module:function`` imports that module, which runs its code: name only modules you
trust.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from controllers.typed_config import ConfigError
from perception.plugins import UnknownPluginError, load_path


class UnknownMetricError(ConfigError, UnknownPluginError):
    """A metric that is not an importable ``module:function`` with a usable name."""


class MetricError(ValueError):
    """A metric raised or returned something other than a finite number or NaN (fails its episode)."""


@dataclass
class StepLog:
    """The control steps' columns the built-in metrics read (``studies.harness.step_record`` records them)."""

    distance: list[float]
    in_view: list[bool]
    detected: list[bool]
    centering_px: list[float]  # true box centre to image centre; NaN when not in view
    effort: list[float]  # squared command in units of the limits, summed over axes
    act_ms: list[float]
    age: list[float]  # age of the perception result the controller acted on (s): 0 without latency
    frames: tuple[int, int] = (0, 0)  # frames processed and dropped by the compute model


def _empty(width: int) -> np.ndarray:
    return np.zeros((0, width))


@dataclass
class EpisodeRecord:
    """What a metric reads: the ``StepLog`` columns and per-step arrays (one row per control step,
    world frame ENU, metres, seconds; boxes ``xmin, ymin, xmax, ymax`` in pixels, NaN when none;
    commands ``vx, vy, vz, yaw_rate`` in the chaser's level frame)."""

    log: StepLog
    desired_distance: float
    dt: float
    termination: str = ""
    t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    chaser_position: np.ndarray = field(default_factory=lambda: _empty(3))
    target_position: np.ndarray = field(default_factory=lambda: _empty(3))
    target_velocity: np.ndarray = field(default_factory=lambda: _empty(3))
    box: np.ndarray = field(default_factory=lambda: _empty(4))  # what the controller was given
    true_box: np.ndarray = field(default_factory=lambda: _empty(4))
    command: np.ndarray = field(default_factory=lambda: _empty(4))

    @property
    def steps(self) -> int:
        return len(self.log.distance)

    @property
    def distance(self) -> np.ndarray:
        return np.asarray(self.log.distance, dtype=np.float64)

    @property
    def in_view(self) -> np.ndarray:
        return np.asarray(self.log.in_view, dtype=bool)

    @property
    def detected(self) -> np.ndarray:
        return np.asarray(self.log.detected, dtype=bool)


Metric = Callable[[EpisodeRecord], float]
BUILTIN: dict[str, Metric] = {}


def builtin(name: str) -> Callable[[Metric], Metric]:
    def register(fn: Metric) -> Metric:
        BUILTIN[name] = fn
        return fn
    return register


@builtin("length")
def _length(r: EpisodeRecord) -> float:
    return float(r.steps)


@builtin("avg_distance")
def _avg_distance(r: EpisodeRecord) -> float:
    return float(np.asarray(r.log.distance).mean())


@builtin("mean_range_error")
def _mean_range_error(r: EpisodeRecord) -> float:
    return float(np.abs(np.asarray(r.log.distance) - r.desired_distance).mean())


@builtin("in_view_fraction")
def _in_view_fraction(r: EpisodeRecord) -> float:
    return float(np.mean(r.log.in_view))


@builtin("detection_rate")
def _detection_rate(r: EpisodeRecord) -> float:
    return float(np.mean(r.log.detected))


@builtin("mean_centering_error_px")
def _mean_centering_error_px(r: EpisodeRecord) -> float:
    centering = np.asarray(r.log.centering_px)
    seen = centering[~np.isnan(centering)]
    return float(seen.mean()) if len(seen) else math.nan


@builtin("control_effort")
def _control_effort(r: EpisodeRecord) -> float:
    return float(np.mean(r.log.effort))


@builtin("perception_age_s")
def _perception_age_s(r: EpisodeRecord) -> float:
    return float(np.mean(r.log.age)) if r.log.age else 0.0


@builtin("frames_dropped")
def _frames_dropped(r: EpisodeRecord) -> float:
    return float(r.log.frames[1] / max(1, sum(r.log.frames)))


def _act(r: EpisodeRecord) -> np.ndarray:
    return np.asarray(r.log.act_ms) if r.log.act_ms else np.array([math.nan])


@builtin("act_median_ms")
def _act_median_ms(r: EpisodeRecord) -> float:
    return float(np.median(_act(r)))


@builtin("act_p95_ms")
def _act_p95_ms(r: EpisodeRecord) -> float:
    return float(np.percentile(_act(r), 95))


METRICS = tuple(BUILTIN)
TIMING_METRICS = ("act_median_ms", "act_p95_ms")
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
# episodes.csv's own columns beside the metrics: a metric of one of these names would repeat a header
RESERVED = frozenset({"controller", "episode", "seed", "amplitude", "frequency", "plane", "termination",
                      "failed", "error"})


@lru_cache(maxsize=64)
def resolve_metric(path: str) -> tuple[str, Metric]:
    """The column name and function behind ``module:function``."""
    if ":" not in path:
        raise UnknownMetricError(f"metric {path!r} is invalid: allowed module:function (the built-in metrics, "
                                 f"{', '.join(METRICS)}, are always computed)")
    fn = load_path(path, "metric", UnknownMetricError)
    if not callable(fn):
        raise UnknownMetricError(f"metric {path!r} resolves to {fn!r}, not a function of an episode's record")
    name = getattr(fn, "metric_name", None) or getattr(fn, "__name__", "")
    if not (isinstance(name, str) and _NAME.match(name)):
        raise UnknownMetricError(f"metric {path!r}: its name {name!r} is invalid: allowed letters, digits and _ "
                                 f"(set the function's metric_name)")
    if name in BUILTIN or name in RESERVED:
        raise UnknownMetricError(f"metric {path!r}: its name {name!r} is a built-in metric's or an episodes.csv "
                                 f"column's: rename it (or set its metric_name)")
    return name, fn


def metric_names(paths: Sequence[str]) -> tuple[str, ...]:
    """The columns a study with the user metrics ``paths`` records: the built-ins, then those."""
    names = [resolve_metric(p)[0] for p in paths]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise UnknownMetricError(f"metrics {', '.join(paths)} give the name {repeated[0]!r} twice: allowed "
                                 f"distinct names")
    return (*METRICS, *names)


def _value(name: str, fn: Metric, record: EpisodeRecord) -> float:
    try:
        value = fn(record)
    except Exception as exc:
        raise MetricError(f"metric {name!r} raised {type(exc).__name__}: {exc}") from exc
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise MetricError(f"metric {name!r} returned {value!r}: need a number")
    value = float(value)
    if math.isinf(value):
        raise MetricError(f"metric {name!r} returned {value}: need a finite number or NaN")
    return value


def episode_metrics(record: EpisodeRecord, extra: Sequence[str] = ()) -> dict[str, float]:
    """Every built-in metric and the user ones (``module:function``) of one episode. An episode with
    no control step has length 0 and NaN elsewhere; a user metric that raises is a ``MetricError``."""
    if record.steps == 0:
        out = {k: (0.0 if k == "length" else math.nan) for k in METRICS}
        return out | {resolve_metric(p)[0]: math.nan for p in extra}
    out = {name: fn(record) for name, fn in BUILTIN.items()}
    for path in extra:
        name, fn = resolve_metric(path)
        out[name] = _value(name, fn, record)
    return out
