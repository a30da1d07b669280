"""Files written whole or not at all: a temporary file beside the target, then a rename.

A crash, a full disk or a Ctrl-C mid-write never leaves a half-written result, card or config. New
files get the permissions the umask gives (``mkstemp`` alone would make them 0600). Used by every
layer that writes (the studies' results, the dataset writer, the autopilot model), so it sits in the
lowest one that writes.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

import yaml

from controllers.typed_config import to_dict


def write_text_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename: never half-written. The file
    gets the permissions the umask gives a new file (``mkstemp`` alone would make it 0600)."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
            os.fchmod(fh.fileno(), 0o666 & ~_umask())
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def dump_yaml(obj: Any, path: str | os.PathLike[str]) -> None:
    """Dump a dataclass (or plain structure) to YAML atomically."""
    write_text_atomic(path, yaml.safe_dump(to_dict(obj), sort_keys=False))
