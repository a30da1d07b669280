"""One episode's per-step log on disk (``.npz``): what the episode views need, without re-running.

A study keeps them with ``--save-episodes worst|best|all`` (``episodes/<controller>_ep<NNN>.npz``);
``studies/episode.py`` writes one for the episode it replays and plots either.
"""

from __future__ import annotations

import json
import zipfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from controllers.typed_config import ConfigError

SAVE_CHOICES = ("none", "worst", "best", "all")
FORMAT = "chasebench-episode/1"
# every per-step array, with the width of a row (() for a scalar per step)
ARRAY_SHAPES: dict[str, tuple[int, ...]] = {
    "t": (), "chaser_position": (3,), "target_position": (3,), "distance": (), "box": (4,), "true_box": (4,),
    "source": (), "command": (4,), "reward_terms": (3,), "in_view": (), "centering_px": (), "apce": (), "age": ()}
META_KEYS = ("controller", "episode", "seed", "termination", "metrics", "maneuver", "desired_distance", "dt",
             "max_steps", "image_size")


class EpisodeFileError(ConfigError):
    """An episode file that is missing, unreadable, or not one this version wrote."""


@dataclass
class EpisodeLog:
    meta: dict[str, Any]  # controller, episode, seed, termination, metrics, maneuver, scenario facts
    arrays: dict[str, np.ndarray]

    def __getitem__(self, key: str) -> np.ndarray:
        return self.arrays[key]

    @property
    def steps(self) -> int:
        """Control steps flown (the arrays hold one more row: the state at reset)."""
        return len(self.arrays["t"]) - 1


def file_name(controller: str, episode: int) -> str:
    return f"{controller.replace(':', '_').replace('/', '_')}_ep{episode:03d}.npz"


def save(path: Path, log: EpisodeLog) -> Path:
    """Written to a temporary name, then renamed: a crash never leaves a half file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".tmp.npz")
    meta = json.dumps({"format": FORMAT, **log.meta})
    np.savez_compressed(tmp, meta=np.array(meta), **log.arrays)  # type: ignore[arg-type]  # names, not flags
    tmp.replace(path)
    return path


def load(path: str | Path) -> EpisodeLog:
    path = Path(path)
    if not path.is_file():
        raise EpisodeFileError(f"episode file {path} does not exist")
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise EpisodeFileError(f"episode file {path} is unreadable ({type(exc).__name__}: {exc})") from None
    try:
        meta = json.loads(str(arrays.pop("meta")))
    except (KeyError, json.JSONDecodeError):
        raise EpisodeFileError(f"episode file {path} has no readable metadata: not a chasebench episode") from None
    if not isinstance(meta, dict):
        raise EpisodeFileError(f"episode file {path}: its metadata is not a JSON object")
    if meta.get("format") != FORMAT:
        raise EpisodeFileError(f"episode file {path}: format {meta.get('format')!r} is not supported: "
                               f"allowed {FORMAT!r}")
    missing = [k for k in META_KEYS if k not in meta] + [k for k in ARRAY_SHAPES if k not in arrays]
    if missing:
        raise EpisodeFileError(f"episode file {path} lacks {missing[0]!r}: not a whole chasebench episode")
    rows = len(arrays["t"]) if arrays["t"].ndim == 1 else -1
    for key, width in ARRAY_SHAPES.items():
        if arrays[key].shape != (rows, *width) or rows < 1:
            raise EpisodeFileError(f"episode file {path}: array {key!r} has shape {arrays[key].shape}; "
                                   f"allowed (steps, {', '.join(map(str, width))}) with as many rows as 't'"
                                   .replace(", )", ")"))
    return EpisodeLog(meta, arrays)


def select(results: Sequence[Any], which: str) -> list[Any]:
    """The episodes to keep per controller: ``worst``/``best`` by length (then mean centring error)."""
    if which not in SAVE_CHOICES:
        raise ConfigError(f"save_episodes={which!r} is invalid: allowed {', '.join(SAVE_CHOICES)}")
    if which == "none":
        return []
    if which == "all":
        return list(results)
    picked = []
    for name in dict.fromkeys(r.controller for r in results):
        mine = [r for r in results if r.controller == name]

        def key(r: Any) -> tuple[float, float]:
            centring = r.metrics.get("mean_centering_error_px", float("nan"))
            return (r.metrics["length"], -(centring if np.isfinite(centring) else 1e9))

        if mine:
            picked.append(min(mine, key=key) if which == "worst" else max(mine, key=key))
    return picked


def from_result(result: Any, env_config: Any) -> EpisodeLog:
    """The log of a study episode (an ``EpisodeResult`` recorded with its trajectory)."""
    if result.trajectory is None:
        raise ValueError(f"{result.controller} episode {result.episode} was run without its trajectory")
    sc = env_config.scenario
    meta = {"controller": result.controller, "episode": result.episode, "seed": result.seed,
            "termination": result.termination, "error": result.error, "metrics": result.metrics,
            "maneuver": result.maneuver, "distribution": sc.distribution, "perception": env_config.perception,
            "desired_distance": sc.desired_distance, "dt": sc.dt, "max_steps": sc.max_steps,
            "lost_steps": sc.lost_steps, "image_size": [env_config.camera.width, env_config.camera.height]}
    return EpisodeLog(meta, dict(result.trajectory))
