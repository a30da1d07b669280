"""Reading a study's files back (``summary.json``, ``study.json``, ``config.yaml``, a model card): a
missing, truncated or malformed file is one ``ResultsFileError`` that names the file and the key,
never a traceback from deep inside a reader.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from controllers.typed_config import ConfigError, read_text_file


class ResultsFileError(ConfigError):
    """A results file that is missing, truncated or not what its reader needs; the message names the
    file and the row or key."""


def read_json_file(path: Path, what: str = "results file") -> Any:
    """The JSON in ``path``; a missing, unreadable or cut-short file names the file and the position."""
    text = read_text_file(Path(path), what, ResultsFileError)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        short = exc.pos >= len(text.rstrip()) or exc.msg.startswith("Unterminated string")
        cut = " (the file is cut short)" if short else ""
        raise ResultsFileError(f"{what} {path} is not valid JSON at line {exc.lineno}, column {exc.colno}{cut}: "
                               f"{exc.msg}") from None


def key(data: Any, path: Path, *keys: str | int) -> Any:
    """``data[k1][k2]...``; a missing key, or a level that is not a mapping or list, names the file and
    the dotted key."""
    node = data
    for depth, k in enumerate(keys):
        try:
            node = node[k]
        except (KeyError, IndexError, TypeError):
            dotted = ".".join(str(x) for x in keys[: depth + 1])
            raise ResultsFileError(f"{path} has no {dotted}: the file is truncated, damaged or not one this "
                                   f"reader knows") from None
    return node


def typed(value: Any, kind: type | tuple[type, ...], path: Path, dotted: str) -> Any:
    """``value`` if it is a ``kind``; else an error naming the file, the key and what was there."""
    if isinstance(value, kind) and not (isinstance(value, bool) and kind in (int, float, (int, float))):
        return value
    names = kind.__name__ if isinstance(kind, type) else " or ".join(k.__name__ for k in kind)
    raise ResultsFileError(f"{path}: {dotted} is {value!r}, not a {names}")
