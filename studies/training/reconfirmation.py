"""A second look at one candidate policy against the shipped one, on fresh held-out episodes.

The confirmation's key (``ppo_confirmation``) counts kept only up to the PID's share and then
prefers closeness to d*, so it cannot weigh a candidate that keeps more targets than the shipped
policy. The bar the shipped policy is held to is a count with a distance cap: on nominal, at least
as many episodes kept as the PID, at a median average distance <= 10 m. This module applies that
criterion to one candidate picked on other episodes (and so carrying the winner's curse) on
episodes no selection or confirmation has flown: it replaces the shipped policy only if it keeps
more episodes than the shipped policy by a paired exact McNemar test at ``ALPHA``, keeps at least
as many as the PID, and its median average distance is at most ``MAX_MEDIAN_DISTANCE_M``.
"""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from dataclasses import dataclass

from studies.harness.paired_tests import mcnemar_exact

RECONFIRMATION_SEED = 10_200  # disjoint from selection (10000-10019) and confirmation (10100-10199)
RECONFIRMATION_EPISODES = 100
ALPHA = 0.05
MAX_MEDIAN_DISTANCE_M = 10.0  # the nominal bar of the shipped policy's done-when


def reconfirmation_seeds(episodes: int = RECONFIRMATION_EPISODES) -> list[int]:
    return list(range(RECONFIRMATION_SEED, RECONFIRMATION_SEED + episodes))


@dataclass(frozen=True)
class Flown:
    """One controller's episodes, in seed order: kept to the end, and average distance."""

    name: str
    seeds: tuple[int, ...]
    kept: tuple[bool, ...]
    avg_distance: tuple[float, ...]

    @classmethod
    def from_rows(cls, name: str, rows: Sequence[dict[str, str]]) -> Flown:
        ordered = sorted(rows, key=lambda r: int(r["seed"]))
        return cls(name, tuple(int(r["seed"]) for r in ordered),
                   tuple(r["termination"] == "max_steps" for r in ordered),
                   tuple(float(r["avg_distance"]) for r in ordered))

    @property
    def kept_count(self) -> int:
        return sum(self.kept)

    @property
    def median_distance(self) -> float:
        return statistics.median(self.avg_distance)


@dataclass(frozen=True)
class Verdict:
    """The rule's three tests and their outcome."""

    candidate_only: int
    incumbent_only: int
    p: float
    more_than_incumbent: bool
    at_least_pid: bool
    close_enough: bool

    @property
    def replaces(self) -> bool:
        return self.more_than_incumbent and self.at_least_pid and self.close_enough


def reconfirmed(pid: Flown, incumbent: Flown, candidate: Flown) -> Verdict:
    """The rule on three studies of the same episodes (refused unless they are the same seeds)."""
    if not pid.seeds == incumbent.seeds == candidate.seeds:
        raise ValueError("the PID, the incumbent and the candidate flew different episodes: "
                         "allowed only studies of the same seeds")
    test = mcnemar_exact(incumbent.kept, candidate.kept)
    more = candidate.kept_count > incumbent.kept_count and test["p"] < ALPHA
    return Verdict(test["b_only"], test["a_only"], float(test["p"]), more,
                   candidate.kept_count >= pid.kept_count, candidate.median_distance <= MAX_MEDIAN_DISTANCE_M)


def verdict_table(pid: Flown, incumbent: Flown, candidate: Flown, verdict: Verdict) -> str:
    """Markdown: each controller's kept and median average distance, then the three tests."""
    n = len(pid.seeds)
    lines = ["| controller | kept | median avg distance (m) |", "| --- | --- | --- |"]
    lines += [f"| {f.name} | {f.kept_count}/{n} | {f.median_distance:.2f} |" for f in (pid, incumbent, candidate)]
    yes = {True: "yes", False: "no"}
    lines += ["", f"Episodes {pid.seeds[0]}-{pid.seeds[-1]}. Kept by the candidate only / by the incumbent only: "
              f"{verdict.candidate_only} / {verdict.incumbent_only} (exact McNemar p = {verdict.p:.2g}).", "",
              f"1. more kept than the incumbent, p < {ALPHA}: {yes[verdict.more_than_incumbent]}",
              f"2. at least as many kept as the PID: {yes[verdict.at_least_pid]}",
              f"3. median average distance <= {MAX_MEDIAN_DISTANCE_M:g} m: {yes[verdict.close_enough]}", "",
              "The candidate replaces the shipped policy." if verdict.replaces
              else "The candidate does not replace it: the shipped policy stays."]
    return "\n".join(lines) + "\n"
