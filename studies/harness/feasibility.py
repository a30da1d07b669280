"""Which episodes were winnable: those the privileged reference kept to the end, and each
controller's share of them ("kept of feasible"), with its Wilson interval.

The reference (``controllers.registry.REFERENCE``, ``studies.reference.oracle``) flies the same
seeds as the controllers; an episode it keeps is feasible for a chaser with these limits. It is a
strong controller, not an optimal one: kept of feasible is a controller's rate on the episodes the
reference showed winnable, and an episode the reference lost may still have been winnable (a
controller that keeps it counts in its kept to the end, not here).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from controllers.registry import REFERENCE
from studies.harness.intervals import proportion
from studies.harness.rollout import EpisodeResult
from studies.harness.survival import kept_to_end


def feasible_seeds(results: Sequence[EpisodeResult], reference: str = REFERENCE) -> list[int]:
    """The seeds the reference kept to the end, ascending (a failed reference episode labels none)."""
    return sorted(r.seed for r in results if r.controller == reference and kept_to_end(r))


def kept_of_feasible(results: Sequence[EpisodeResult], controller: str,
                     feasible: Sequence[int]) -> dict[str, Any] | None:
    """The controller's episodes kept to the end among the feasible seeds it flew (None when it flew none)."""
    wanted = set(feasible)
    mine = [r for r in results if r.controller == controller and r.seed in wanted]
    if not mine:
        return None
    return proportion(sum(kept_to_end(r) for r in mine), len(mine))
