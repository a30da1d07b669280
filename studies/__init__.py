"""The study command lines (this folder's top level), and the libraries they stand on:
``studies.harness`` (specs, episodes, executors, journals, results), ``studies.figures`` (plots and
videos) and ``studies.training`` (PPO and detector training).

``run_study(spec)`` runs paired episodes of several controllers and writes the results.
"""

from studies.harness import Results, StudySpec, run_study

__all__ = ["Results", "StudySpec", "run_study"]
