"""The ``chasebench`` console command: one entry point for the studies, training, the report,
shipping a policy and the diagnostics (``chasebench --help`` lists them).

The libraries are the packages beside it: ``controllers``, ``perception``, ``sim`` and ``studies``.
"""

from __future__ import annotations

import re
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"


def _version() -> str:
    """The installed distribution's version; in a source tree that is not installed, pyproject.toml's."""
    try:
        return version("chasebench")
    except PackageNotFoundError:
        pass
    try:
        text = PYPROJECT.read_text(encoding="utf-8")
    except OSError:
        return "0+unknown"
    found = re.search(r'^\[project\][^\[]*?^version\s*=\s*"([^"]+)"', text, re.M | re.S)
    return found.group(1) if found else "0+unknown"


__version__ = _version()

__all__ = ["__version__"]
