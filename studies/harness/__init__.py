"""The study harness: a spec, episodes run on an executor, journaled, measured and written out.

Headless: nothing here draws (the command lines do, with ``studies.figures``) or parses a command
line beyond the shared kit in ``studies.harness.cli``. ``Results``, ``StudySpec`` and ``run_study``
load on first use, so that a light submodule (``studies.harness.cli``) costs only itself.
"""

from importlib import import_module
from typing import TYPE_CHECKING

_LAZY = {"Results": "studies.harness.run", "run_study": "studies.harness.run", "StudySpec": "studies.harness.spec"}

if TYPE_CHECKING:
    from studies.harness.run import Results, run_study
    from studies.harness.spec import StudySpec

__all__ = ["Results", "StudySpec", "run_study"]


def __getattr__(name: str) -> object:
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'studies.harness' has no attribute {name!r}")
