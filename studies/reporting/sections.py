"""Which generator fills which report block, and from which committed results.

Each entry maps a block name to a function of the repository root (where ``results/`` is). The prose
around a block, in README.md or a docs page, says what the table means; the table itself is only ever
written by ``studies/report.py``. What an experiment was (its seeds, rule and numbers) is read from
its file in ``results/experiments``, never written here.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from studies.reporting.analysis_tables import (
    benchmark_table,
    front_end_latency_table,
    latency_check_table,
    latency_kept_table,
    margins_table,
)
from studies.reporting.bar_tables import BAR_KIND, bar_table, heldout_bar_table
from studies.reporting.case_tables import (
    ablations_table,
    case_table,
    comparison_table,
    headline_table,
    plane_table,
    power_table,
    reference_table,
)
from studies.reporting.experiment_blocks import experiment_blocks
from studies.reporting.experiments import experiments_table, of_kind
from studies.reporting.perception_tables import detector_table, perception_table
from studies.reporting.sources import SourceError

DISTRIBUTIONS = ("nominal", "low_amp", "high_amp")
EVASIVE = {"evasive_hard": Path("results/projected/evasive_hard")}
FULL = Path("results/full")
PROJECTED = Path("results/projected")
CONTROL = Path("results/control_analysis/summary.json")
LATENCY = Path("results/latency")
DISTILLED_HELDOUT = Path("results/distilled/projected")  # the student and the MPC on seeds 40000-40099
DISTILLED_FULL = Path("results/distilled/full")


def per_dist(root: Path, base: Path) -> dict[str, Path]:
    return {d: root / base / d for d in DISTRIBUTIONS}


def _bar_heldout(root: Path) -> str:
    from controllers.ppo import SHIPPED_POLICY

    bar = of_kind(root, BAR_KIND)
    return heldout_bar_table(root, SHIPPED_POLICY, bar["heldout_sets"], bar["bar"]["median_avg_distance_m"]["nominal"])


BUILT_IN: dict[str, Callable[[Path], str]] = {
    "sim_speed": lambda root: benchmark_table(root / "results/benchmarks/sim_speed.txt"),
    "compare_commits": lambda root: benchmark_table(root / "results/benchmarks/compare_commits.txt"),
    "controller_latency": lambda root: benchmark_table(root / "results/benchmarks/controller_latency.txt"),
    "kcf_speed": lambda root: benchmark_table(root / "results/benchmarks/kcf_speed.txt"),
    "detector_speed": lambda root: benchmark_table(root / "results/benchmarks/detector_speed.txt"),
    "case_full": lambda root: case_table(per_dist(root, FULL)),
    "case_projected": lambda root: case_table(per_dist(root, PROJECTED)),
    "planes": lambda root: plane_table({**{f"full {d}": f for d, f in per_dist(root, FULL).items()},
                                        **{f"projected {d}": f for d, f in per_dist(root, PROJECTED).items()}}),
    "transfer_gap": lambda root: ablations_table(
        {d: (f, per_dist(root, PROJECTED)[d]) for d, f in per_dist(root, FULL).items()},
        "full pipeline", "projected"),
    "compare_full": lambda root: comparison_table(per_dist(root, FULL)),
    "compare_projected": lambda root: comparison_table(per_dist(root, PROJECTED)),
    "reference_projected": lambda root: reference_table(per_dist(root, PROJECTED)),
    "case_evasive": lambda root: case_table({d: root / f for d, f in EVASIVE.items()}),
    "reference_evasive": lambda root: reference_table({d: root / f for d, f in EVASIVE.items()}),
    "distilled_heldout": lambda root: case_table(per_dist(root, DISTILLED_HELDOUT)),
    "distilled_heldout_compare": lambda root: comparison_table(per_dist(root, DISTILLED_HELDOUT)),
    "distilled_full": lambda root: case_table(per_dist(root, DISTILLED_FULL)),
    "distilled_full_compare": lambda root: comparison_table(per_dist(root, DISTILLED_FULL)),
    "power": lambda root: power_table({**{f"full {d}": f for d, f in per_dist(root, FULL).items()},
                                       **{f"projected {d}": f for d, f in per_dist(root, PROJECTED).items()}}),
    "ppo_bar": lambda root: bar_table({"full pipeline": per_dist(root, FULL), "projected": per_dist(root, PROJECTED)},
                                      of_kind(root, BAR_KIND)["bar"]),
    "ppo_bar_heldout": _bar_heldout,
    "headline": lambda root: headline_table(per_dist(root, FULL)),
    "experiments": experiments_table,
    "margins": lambda root: margins_table(root / CONTROL),
    "latency_check": lambda root: latency_check_table(root / CONTROL),
    "latency_kept": lambda root: latency_kept_table(per_dist(root, LATENCY)),
    "latency_front_ends": lambda root: front_end_latency_table(root / "results/latency_rendered/nominal"
                                                               / "latency_summary.json"),
    "reward_breakdown": lambda root: benchmark_table(root / "results/benchmarks/reward_breakdown.txt"),
    "action_table": lambda root: benchmark_table(root / "results/benchmarks/action_table.txt"),
    "detector": lambda root: detector_table(root / "results/detector/detector_eval.json"),
    "perception": lambda root: perception_table(root / "results/perception"),
}


def sections(root: Path) -> dict[str, Callable[[Path], str]]:
    """Every block the report fills: the built-in ones and those the experiment files declare."""
    declared = experiment_blocks(root)
    clash = sorted(set(declared) & set(BUILT_IN))
    if clash:
        raise SourceError(f"an experiment file declares block {clash[0]!r}, which the report already fills")
    return {**BUILT_IN, **declared}


def figure_studies(root: Path) -> list[Path]:
    """The case-study folders whose figures the README shows (``studies/summarize_study.py`` draws them)."""
    return [*per_dist(root, FULL).values(), *per_dist(root, PROJECTED).values()]
