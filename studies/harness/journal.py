"""A study folder's journal: finished episodes appended one JSON line each, so a study resumes.

``study.json`` fingerprints what the results depend on (study, env and controller configs, the
content hash of every file they read and of the code, not the worker count or executor); a rerun
into the same folder must match it, and a journal without one is refused (its study is unknown).
``episodes.jsonl`` gets one line per finished episode, flushed and fsynced before the next; a line
cut short by a crash is dropped on reading. Trajectories are not journaled (their ``.npz`` logs are
written on arrival). While a study runs it holds an exclusive lock on the folder's ``.lock``, so a
second study into the same folder stops before it writes anything; the operating system drops the
lock when the process dies, so a crash never leaves the folder locked.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from controllers.atomic_files import write_text_atomic
from controllers.typed_config import ConfigError
from studies.harness.folder_lock import acquire
from studies.harness.results_files import ResultsFileError, read_json_file

if TYPE_CHECKING:  # the episode code (the simulator) loads when a journal is read
    from studies.harness.rollout import EpisodeResult

FINGERPRINT, JOURNAL = "study.json", "episodes.jsonl"


def _as_json(r: EpisodeResult) -> dict[str, Any]:
    return {"controller": r.controller, "episode": r.episode, "seed": r.seed, "maneuver": r.maneuver,
            "metrics": r.metrics, "termination": r.termination, "failed": r.failed, "error": r.error,
            "stats": r.stats}


def _from_json(d: dict[str, Any]) -> EpisodeResult:
    if not isinstance(d, dict):
        raise TypeError("not a JSON object")
    metrics = d["metrics"]
    if not (isinstance(metrics, dict) and metrics and all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in metrics.values())):
        raise TypeError("metrics is not a mapping of numbers")
    if not all(math.isfinite(v) or math.isnan(v) for v in metrics.values()):
        raise TypeError("metrics holds an infinite value")
    kinds = {"controller": str, "episode": int, "seed": int, "maneuver": dict, "termination": str, "failed": bool,
             "error": str, "stats": dict}
    wrong = [k for k, kind in kinds.items()
             if not isinstance(d[k], kind) or (kind is int and isinstance(d[k], bool))]
    if wrong:
        raise TypeError(f"{wrong[0]} is {d[wrong[0]]!r}, not a {kinds[wrong[0]].__name__}")
    from studies.harness.rollout import EpisodeResult

    return EpisodeResult(d["controller"], d["episode"], d["seed"], d["maneuver"], d["metrics"], d["termination"],
                         failed=d["failed"], error=d["error"], stats=d["stats"])


class Journal:
    """Use as a context manager: ``open()`` takes the folder's lock and ``close()`` (or leaving the
    ``with`` block) releases it."""

    def __init__(self, out: Path, fingerprint: dict[str, Any]) -> None:
        self.out = Path(out)
        self.path = self.out / JOURNAL
        self.fingerprint = json.loads(json.dumps(fingerprint))  # normalised (tuples -> lists)
        self._lock: int | None = None

    def __enter__(self) -> Journal:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        if self._lock is not None:
            os.close(self._lock)  # closing the descriptor releases the flock
            self._lock = None

    def _acquire(self) -> None:
        self._lock = acquire(self.out, "another study")

    def open(self) -> dict[tuple[str, int], EpisodeResult]:
        """The episodes already done here (none for a new folder); refuses a different study, an
        orphan journal, and a folder another study holds."""
        self.out.mkdir(parents=True, exist_ok=True)
        self._acquire()
        try:
            return self._read()
        except BaseException:
            self.close()
            raise

    def _read(self) -> dict[tuple[str, int], EpisodeResult]:
        fp = self.out / FINGERPRINT
        if not fp.exists() and self.path.exists():
            raise ConfigError(f"--out {self.out} holds {JOURNAL} without {FINGERPRINT}: the study those "
                              f"episodes belong to is unknown; remove the folder or pick another --out")
        if fp.exists():
            try:
                previous = read_json_file(fp, "study fingerprint")
            except ResultsFileError as exc:
                raise ResultsFileError(f"{exc}: remove the folder or pick another --out") from None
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
                raise ConfigError(f"{self.path} line {n} is corrupt ({type(exc).__name__}: {exc}): remove that line "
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
