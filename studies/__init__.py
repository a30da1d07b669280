"""The study command lines (this folder's top level, ``chasebench <command>``; the diagnostics in
``studies.tools``), and the libraries they stand on: ``studies.harness`` (specs, episodes,
executors, journals, results), ``studies.figures`` (plots and videos) and ``studies.training`` (PPO
and detector training).

``run_study(spec)`` runs paired episodes of several controllers and writes the results. It and
``StudySpec``, ``Results`` load on first use, so a command's ``--help`` imports none of the heavy
libraries.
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
    raise AttributeError(f"module 'studies' has no attribute {name!r}")
