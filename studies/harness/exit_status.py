"""The exit status of a study command: 0 when every episode ran, ``EPISODES_FAILED`` when some failed.

A failed episode is not a lost target but a fault: its controller raised or hung, or its process
died (``os._exit``, a crash in an extension, the OOM killer). The study still finishes and writes
its results; the status, and one line on stderr, tell a script that checks it that they hold
failures. The other statuses: 2 bad input, 3 a study stopped before it finished (a Ray node lost),
130 / 143 Ctrl-C / SIGTERM (``studies.harness.cli``).
"""

from __future__ import annotations

import sys
from collections import Counter
from collections.abc import Sequence
from typing import TYPE_CHECKING

from studies.harness.cli import shown_name

if TYPE_CHECKING:
    from studies.harness.rollout import EpisodeResult

EPISODES_FAILED = 4


def study_exit_status(prog: str, episodes: Sequence[EpisodeResult]) -> int:
    """0, or ``EPISODES_FAILED`` with one line on stderr counting the failures by reason."""
    failed = [r for r in episodes if r.failed]
    if not failed:
        return 0
    reasons = Counter(f"{r.controller}: {r.error.split(':')[0] or 'unknown'}" for r in failed)
    listed = ", ".join(f"{what} x{n}" for what, n in sorted(reasons.items()))
    sys.stderr.write(f"{shown_name(prog)}: {len(failed)} of {len(episodes)} episodes failed ({listed}); "
                     f"episodes.csv says why; rerun with the same --out and --retry-failed to run them again\n")
    return EPISODES_FAILED
