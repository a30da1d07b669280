"""The study harness: a spec, episodes run on an executor, journaled, measured and written out.

Headless: nothing here draws (the command lines do, with ``studies.figures``) or parses a command
line beyond the shared kit in ``studies.harness.cli``.
"""

from studies.harness.run import Results, run_study
from studies.harness.spec import StudySpec

__all__ = ["Results", "StudySpec", "run_study"]
