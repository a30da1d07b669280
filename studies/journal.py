"""A study folder's journal: finished episodes appended one JSON line each, so a study resumes.

``study.json`` fingerprints what the results depend on (study, env and controller configs, not the
worker count or executor); a rerun into the same folder must match it. ``episodes.jsonl`` gets one
line per finished episode, flushed and fsynced before the next; a line cut short by a crash is
dropped on reading. Trajectories are not journaled (their ``.npz`` logs are written on arrival).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from controllers.config import ConfigError, write_text_atomic
from studies.rollout import EpisodeResult

FINGERPRINT, JOURNAL = "study.json", "episodes.jsonl"


def _as_json(r: EpisodeResult) -> dict[str, Any]:
    return {"controller": r.controller, "episode": r.episode, "seed": r.seed, "maneuver": r.maneuver,
            "metrics": r.metrics, "termination": r.termination, "failed": r.failed, "error": r.error,
            "stats": r.stats}


def _from_json(d: dict[str, Any]) -> EpisodeResult:
    return EpisodeResult(d["controller"], d["episode"], d["seed"], d["maneuver"], d["metrics"], d["termination"],
                         failed=d["failed"], error=d["error"], stats=d["stats"])


class Journal:
    def __init__(self, out: Path, fingerprint: dict[str, Any]) -> None:
        self.out = Path(out)
        self.path = self.out / JOURNAL
        self.fingerprint = json.loads(json.dumps(fingerprint))  # normalised (tuples -> lists)

    def open(self) -> dict[tuple[str, int], EpisodeResult]:
        """The episodes already done here (none for a new folder); refuses a different study."""
        self.out.mkdir(parents=True, exist_ok=True)
        fp = self.out / FINGERPRINT
        if fp.exists():
            try:
                previous = json.loads(fp.read_text())
            except json.JSONDecodeError:
                raise ConfigError(f"{fp} is corrupt: remove the folder or pick another --out") from None
            if previous != self.fingerprint:
                diff = _first_difference(previous, self.fingerprint)
                raise ConfigError(f"--out {self.out} holds a different study ({diff}): pick another --out")
        else:
            write_text_atomic(fp, json.dumps(self.fingerprint, indent=2, sort_keys=True) + "\n")
        done: dict[tuple[str, int], EpisodeResult] = {}
        if not self.path.exists():
            return done
        raw = self.path.read_bytes()
        complete = raw[: raw.rfind(b"\n") + 1]
        if len(complete) != len(raw):  # a crash mid-line: drop the fragment so appends stay aligned
            with self.path.open("r+b") as f:
                f.truncate(len(complete))
        for n, line in enumerate(complete.split(b"\n")[:-1], start=1):
            try:
                r = _from_json(json.loads(line.decode()))
            except (UnicodeDecodeError, json.JSONDecodeError, KeyError, TypeError) as exc:
                raise ConfigError(f"{self.path} line {n} is corrupt ({type(exc).__name__}): remove that line "
                                  f"to rerun its episode, or pick another --out") from None
            done[(r.controller, r.episode)] = r
        return done

    def append(self, result: EpisodeResult) -> None:
        line = json.dumps(_as_json(result)) + "\n"
        with self.path.open("a") as f:
            f.write(line)
            f.flush()
            os.fsync(f.fileno())


def _first_difference(a: Any, b: Any, path: str = "") -> str:
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if a.get(key) != b.get(key):
                return _first_difference(a.get(key), b.get(key), f"{path}.{key}" if path else key)
    return f"{path or 'value'}: {a!r} there, {b!r} now"
