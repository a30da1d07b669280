"""Where the command lines are: every CLI test finds its script here, not through a path of its own."""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STUDIES = ROOT / "studies"


def script(name: str) -> Path:
    """``studies/<name>``; a missing script is the test's error, not a silent skip."""
    path = STUDIES / name
    if not path.is_file():
        raise FileNotFoundError(f"no command line {path}")
    return path


def command(name: str, *args: str) -> list[str]:
    """The argv that runs ``studies/<name>`` with this interpreter."""
    return [sys.executable, str(script(name)), *args]
