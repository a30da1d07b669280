"""Content hashes: what a result depends on is fingerprinted by content, not by path, and a training
run resumes only from checkpoints whose hash it recorded when it wrote them.

A resumed run continues from a checkpoint's tensors (read without unpickling), and they must be the
ones this run saved: a file dropped into the folder, or one changed after it was written, is refused
before anything reads it, so two runs' weights are never spliced into one learning curve.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from controllers.atomic_files import write_text_atomic
from controllers.typed_config import ConfigError

CHUNK = 1 << 20


def sha256_file(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as f:
        while chunk := f.read(CHUNK):
            digest.update(chunk)
    return digest.hexdigest()


class CheckpointLedger:
    """``ledger.json`` in a checkpoint folder: file name -> sha256, written as each checkpoint is saved."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.path = folder / "ledger.json"

    def _read(self) -> dict[str, str]:
        if not self.path.is_file():
            return {}
        try:
            data = json.loads(self.path.read_text(encoding="utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ConfigError(f"{self.path} is corrupt ({type(exc).__name__}): its checkpoints cannot be "
                              f"trusted; start a new run") from None
        if not (isinstance(data, dict) and all(isinstance(v, str) for v in data.values())):
            raise ConfigError(f"{self.path} is not a mapping of file names to hashes")
        return data

    def record(self, *paths: Path) -> None:
        entries = self._read()
        entries.update({p.name: sha256_file(p) for p in paths})
        write_text_atomic(self.path, json.dumps(entries, indent=2, sort_keys=True) + "\n")

    def verify(self, *paths: Path) -> None:
        """Raises unless every file is the one this run recorded."""
        entries = self._read()
        for p in paths:
            expected = entries.get(p.name)
            if expected is None:
                raise ConfigError(f"--resume: {p} was not written by this run (no hash in {self.path}): "
                                  f"refusing to resume from it; remove it or start a new run")
            if sha256_file(p) != expected:
                raise ConfigError(f"--resume: {p} changed since this run wrote it (sha256 differs from "
                                  f"{self.path}): refusing to resume from it")
