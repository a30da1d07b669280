"""Where the command lines are: every CLI test finds its script here, not through a path of its own.

Command scripts sit in studies/ (``script("case_study.py")``), the diagnostics in studies/tools/
(``script("tools/why_lost.py")``); ``console("case-study", ...)`` is the same command through the
installed ``chasebench`` console script.
"""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STUDIES = ROOT / "studies"
CONSOLE = Path(sys.executable).with_name("chasebench")


def script(name: str) -> Path:
    """``studies/<name>``; a missing script is the test's error, not a silent skip."""
    path = STUDIES / name
    if not path.is_file():
        raise FileNotFoundError(f"no command line {path}")
    return path


def command(name: str, *args: str) -> list[str]:
    """The argv that runs ``studies/<name>`` with this interpreter."""
    return [sys.executable, str(script(name)), *args]


def console(subcommand: str, *args: str) -> list[str]:
    """The argv that runs ``chasebench <subcommand>`` from this interpreter's environment."""
    if not CONSOLE.is_file():
        raise FileNotFoundError(f"no console script {CONSOLE}: pip install -e . puts it there")
    return [str(CONSOLE), subcommand, *args]
