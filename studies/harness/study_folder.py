"""A finished study folder read back, and studies flown separately on the same episodes merged.

A controller added later (a new policy, say) can be flown on the same seeds as an earlier study and
merged with it, so its comparisons are paired as if they had run together; a controller flown again
(a retrained policy) replaces its old episodes by dropping them first. Merging is refused
unless the two studies flew exactly the same episodes: every field of the study but its controllers
and how it was run, the whole env config, and the same content for every file both read.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from controllers.typed_config import ConfigError, load_yaml
from studies.harness.content_hash import sha256_file
from studies.harness.journal import FINGERPRINT
from studies.harness.results import read_episodes
from studies.harness.results_files import ResultsFileError, key, read_json_file, typed
from studies.harness.rollout import EpisodeResult

HOW_RUN = ("controllers", "controller_config", "workers", "executor", "ray_address", "save_episodes")
# what readers of a study folder take from its config.yaml (summarize, merge, the figures)
READ_KEYS: dict[str, type | tuple[type, ...]] = {
    "study.controllers": list, "study.seed": int, "study.episodes": int, "study.distribution": str,
    "study.perception": str, "env.scenario.desired_distance": (int, float), "env.scenario.dt": (int, float),
    "controllers": dict}


def load_study(folder: Path) -> tuple[dict[str, Any], list[EpisodeResult]]:
    """``config.yaml`` and the episodes of ``episodes.csv``, in the study's controller order."""
    for name in ("config.yaml", "episodes.csv"):
        if not (folder / name).is_file():
            raise ConfigError(f"{folder} is not a study folder: {name} is missing")
    path = folder / "config.yaml"
    config = load_yaml(path)
    if not isinstance(config, dict) or not {"study", "env", "controllers"} <= set(config):
        raise ResultsFileError(f"{path} is not a study's config: it needs study, env and controllers")
    for dotted, kind in READ_KEYS.items():
        typed(key(config, path, *dotted.split(".")), kind, path, dotted)
    if not all(isinstance(c, str) for c in config["study"]["controllers"]):
        raise ResultsFileError(f"{path}: study.controllers is {config['study']['controllers']!r}, not a list of names")
    episodes = read_episodes(folder / "episodes.csv")
    controllers = list(config["study"]["controllers"])
    unknown = sorted({r.controller for r in episodes} - set(controllers))
    if unknown:
        raise ConfigError(f"{folder}/episodes.csv has controller {unknown[0]!r}, not in config.yaml's {controllers}")
    order = {c: i for i, c in enumerate(controllers)}
    return config, sorted(episodes, key=lambda r: (order[r.controller], r.episode))


def drop(config: dict[str, Any], episodes: list[EpisodeResult], names: Sequence[str], source: Path
         ) -> tuple[dict[str, Any], list[EpisodeResult]]:
    """The study without controllers ``names`` (each must be in it) and their episodes."""
    study = config["study"]
    missing = [n for n in names if n not in study["controllers"]]
    if missing:
        raise ConfigError(f"--drop {missing[0]}: {source} has no controller {missing[0]!r} "
                          f"(it has {', '.join(study['controllers'])})")
    kept = copy.deepcopy(config)
    kept["study"]["controllers"] = [c for c in study["controllers"] if c not in names]
    kept["study"]["controller_config"] = {k: v for k, v in study.get("controller_config", {}).items()
                                          if k not in names}
    kept["controllers"] = {k: v for k, v in config["controllers"].items() if k not in names}
    return kept, [r for r in episodes if r.controller not in names]


# fields a study's record gained after studies were written, at the value every study without one flew
ADDED_FIELDS: dict[str, Any] = {"metrics": []}


def _episodes_flown(study: dict[str, Any]) -> dict[str, Any]:
    """What decides the episodes (not how they ran); a field older records lack counts at its value then."""
    return {k: v for k, v in {**ADDED_FIELDS, **study}.items() if k not in HOW_RUN}


def _first_difference(a: Any, b: Any, key: str) -> tuple[str, Any, Any]:
    """The dotted path of the first differing leaf, and its two values."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if a.get(k) != b.get(k):
                return _first_difference(a.get(k), b.get(k), f"{key}.{k}")
    return key, a, b


def merge(studies: Sequence[tuple[Path, dict[str, Any], list[EpisodeResult]]]) -> tuple[dict[str, Any],
                                                                                         list[EpisodeResult]]:
    """One study of every source's controllers; the sources' own study sections are kept in ``merged``."""
    (first_path, first, _), rest = studies[0], studies[1:]
    config = copy.deepcopy(first)
    episodes = list(studies[0][2])
    for path, other, more in rest:
        for section, a, b in (("study", _episodes_flown(first["study"]), _episodes_flown(other["study"])),
                              ("env", first["env"], other["env"])):
            if a != b:
                key, here, there = _first_difference(a, b, section)
                raise ConfigError(f"{path} flew other episodes than {first_path}: {key} is "
                                  f"{there!r} there, {here!r} here; only the controllers may differ")
        twice = sorted(set(config["controllers"]) & set(other["controllers"]))
        if twice:
            raise ConfigError(f"{path} and {first_path} both hold controller {twice[0]!r}: merge each once")
        for file, digest in other.get("files", {}).items():
            if config.setdefault("files", {}).setdefault(file, digest) != digest:
                raise ConfigError(f"{path} read another {file} than {first_path} (content hash differs)")
        config["study"]["controllers"] = list(config["study"]["controllers"]) + list(other["study"]["controllers"])
        config["study"]["controller_config"] = {**config["study"].get("controller_config", {}),
                                                **other["study"].get("controller_config", {})}
        config["controllers"].update(other["controllers"])
        episodes += more
    config["merged"] = [s[1]["study"] for s in studies] if rest else first.get("merged", [])
    if not config["merged"]:
        config.pop("merged")
    return config, episodes


def study_flew(study: Path, path: Path) -> bool:
    """Whether the study in folder ``study`` read a file with ``path``'s name and its contents now
    (its fingerprint's sha256 of each file it depended on)."""
    fingerprint = study / FINGERPRINT
    if not fingerprint.is_file():
        raise ConfigError(f"{study} has no {FINGERPRINT}: allowed only a study folder that case_study.py wrote")
    digest = sha256_file(path)
    files = typed(key(read_json_file(fingerprint, "study fingerprint"), fingerprint, "files"), dict, fingerprint,
                  "files")
    return any(Path(f).name == path.name and sha == digest for f, sha in files.items())
