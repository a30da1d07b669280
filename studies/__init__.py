"""Study harness (episodes, executors, metrics, results, plots) and the study scripts.

``run_study(spec)`` runs paired episodes of several controllers and writes the results.
"""

from studies.run import Results, run_study
from studies.spec import StudySpec

__all__ = ["Results", "StudySpec", "run_study"]
