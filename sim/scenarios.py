"""Scenario distributions: YAML files that say which target class flies and how its episodes are drawn.

A scenario file holds ``target:`` (a built-in target's name, a name registered under the entry-point
group ``chasebench.maneuvers``, or ``module:Class``), ``parameters:`` (the fields of that class's
``Config``, validated) and an optional ``description:``. The shipped files live in
``sim/data/scenarios/``; ``--dist`` takes one's name (the file's stem) or a path to a user's file.
Built-in targets are the ``Target`` subclasses with a ``name`` in the modules of ``sim.targets``,
found by listing that package, so a new target needs only its own module and its scenario file.
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

import sim.targets
from controllers.typed_config import ConfigError, error_line, from_dict, load_yaml
from perception.plugins import UnknownPluginError, resolve_class
from sim.targets.base import Target

SCENARIO_DIR = Path(__file__).resolve().parent / "data" / "scenarios"
ENTRY_POINT_GROUP = "chasebench.maneuvers"
SUFFIXES = (".yaml", ".yml")
KEYS = ("target", "parameters", "description")


class UnknownDistributionError(ConfigError):
    """A ``--dist`` that is neither a shipped scenario's name nor a path to a scenario file."""


class ScenarioFileError(ConfigError):
    """A scenario file that is malformed or holds a bad value; the message names the file and field."""


class UnknownTargetError(ConfigError, UnknownPluginError):
    """A scenario's ``target:`` that is neither built in, registered, nor an importable ``module:Class``."""


@dataclass(frozen=True)
class ScenarioDistribution:
    """One scenario file, loaded: its target class and that class's validated parameters."""

    name: str
    target: type[Target]
    config: Any
    source: Path
    description: str = ""

    def sample(self, rng: np.random.Generator) -> Target:
        """This episode's target behaviour, drawn from ``rng`` only."""
        return self.target.draw(self.config, rng)

    def files(self) -> list[Path]:
        """The scenario file and every file its target reads."""
        return [self.source, *self.target.files(self.config)]


def shipped() -> list[str]:
    """The names ``--dist`` accepts without a path, the paper's first."""
    names = sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))
    paper = [n for n in ("nominal", "low_amp", "high_amp", "design") if n in names]
    return paper + [n for n in names if n not in paper]


@lru_cache(maxsize=1)
def builtin_targets() -> dict[str, str]:
    """Target name -> ``module:Class`` for every named ``Target`` subclass in ``sim.targets``."""
    found: dict[str, str] = {}
    for info in pkgutil.iter_modules(sim.targets.__path__, "sim.targets."):
        module = importlib.import_module(info.name)
        for value in vars(module).values():
            if (isinstance(value, type) and issubclass(value, Target) and value.__module__ == info.name
                    and value.__dict__.get("name")):
                found[value.name] = f"{info.name}:{value.__qualname__}"
    return found


def target_class(name: str) -> type[Target]:
    """The target class behind a scenario's ``target:``."""
    return resolve_class(name, builtin_targets(), ENTRY_POINT_GROUP, Target, "target", UnknownTargetError)


def is_path(dist: str) -> bool:
    """Whether ``--dist`` names a file (a path or a ``.yaml`` name) rather than a shipped scenario."""
    return dist.endswith(SUFFIXES) or "/" in dist or "\\" in dist


def label(dist: str) -> str:
    """A short name for ``dist`` in folder names and titles: a file's stem, or the shipped name."""
    return Path(dist).stem if is_path(dist) else dist


def distribution(dist: str) -> ScenarioDistribution:
    """The scenario distribution ``dist`` names: a shipped name or a scenario file's path."""
    if is_path(dist):
        path = Path(dist).expanduser()
        if not path.is_file():
            raise UnknownDistributionError(f"distribution {dist!r}: no such scenario file (allowed a shipped "
                                           f"name, {', '.join(shipped())}, or a path to a .yaml file)")
        resolved = path.resolve()
        stat = resolved.stat()
        return _load(str(resolved), stat.st_mtime_ns, stat.st_size)
    source = SCENARIO_DIR / f"{dist}.yaml"
    if not dist or not source.is_file():
        raise UnknownDistributionError(f"unknown distribution {dist!r}: allowed {', '.join(shipped())}, "
                                       f"or a path to a scenario file (.yaml)")
    return _load(str(source), 0, 0)


@lru_cache(maxsize=64)
def _load(path: str, mtime_ns: int, size: int) -> ScenarioDistribution:
    """A scenario file read and validated (cached per content version: mtime and size)."""
    source = Path(path)
    where = f"scenario file {source}"
    try:
        data = load_yaml(source)
    except ConfigError as exc:
        raise ScenarioFileError(error_line(exc).replace("config file", "scenario file", 1)) from None
    unknown = sorted(set(data) - set(KEYS))
    if unknown:
        raise ScenarioFileError(f"{where}: unknown key {unknown[0]!r}: allowed {', '.join(KEYS)}")
    name = data.get("target")
    if not isinstance(name, str) or not name:
        raise ScenarioFileError(f"{where}: target={name!r} is invalid: allowed a built-in target "
                                f"({', '.join(sorted(builtin_targets()))}) or module:Class")
    params = data.get("parameters") or {}
    if not isinstance(params, dict):
        raise ScenarioFileError(f"{where}: parameters={params!r} is invalid: allowed a mapping of the target's "
                                f"parameters")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise ScenarioFileError(f"{where}: description={description!r} is invalid: allowed a string")
    try:
        cls = target_class(name)
        config_cls = cls.Config
        if config_cls is None:
            if params:
                raise ScenarioFileError(f"target {name!r} takes no parameters")
            config = None
        else:
            config = from_dict(config_cls, params, "parameters")
            cls.files(config)  # a data file the target reads is checked now, not in the first episode
    except ConfigError as exc:
        raise ScenarioFileError(f"{where}: {error_line(exc)}") from None
    return ScenarioDistribution(source.stem, cls, config, source, description)
