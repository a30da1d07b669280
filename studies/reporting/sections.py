"""Which generator fills which README block, and from which committed results.

Each entry maps a block name to a function of the repository root. The README's prose around a block
says what the table means; the table itself is only ever written by ``studies/report.py``.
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
from studies.reporting.bar_heldout import HeldOutSet, heldout_bar_table
from studies.reporting.case_tables import (
    ablation_table,
    ablations_table,
    case_table,
    comparison_table,
    plane_table,
    power_table,
)
from studies.reporting.loss_tables import summary_table_from
from studies.reporting.perception_tables import detector_table, perception_table
from studies.reporting.ppo_tables import (
    bar_table,
    confirmation_table,
    recipe_table,
    runs_table,
    seed_full_table,
    seed_rows_table,
    seed_table,
    shipped_recipe,
)
from studies.training.ppo_confirmation import confirmation_seeds
from studies.training.ppo_selection import CASE_STUDY_SEEDS
from studies.training.reconfirmation import reconfirmation_seeds

DISTRIBUTIONS = ("nominal", "low_amp", "high_amp")
FULL = Path("results/full")
PROJECTED = Path("results/projected")
CARD = Path("controllers/data/ppo_policy.json")
THREE_SEED_RECIPES = ("shape2", "dw6", "dw12", "dw6bar", "dw6lin", "dw6mix", "dw6jit", "ft", "ftyz", "ftxy", "ftc",
                      "ftyaw", "dw6yaw", "ftdw12", "ftdw24")
PPO_RECIPES = {name: Path(f"docs/results/ppo/{name}") for name in THREE_SEED_RECIPES}
# the seeds flown on the case-study seeds; ftlr's seeds 1 and 2 chose the start, the shipped tensors (the shipped row)
FLOWN_SEEDS = {name: (0, 1, 2) for name in THREE_SEED_RECIPES} | {"ftlr": (0,)}
CONTROL = Path("results/control_analysis/summary.json")
LATENCY = Path("results/latency")
HELDOUT = Path("results/ablations/camera_motion_heldout")  # both pipelines on the confirmation seeds
# the shipped policy's newest flights of the 100-episode held-out sets, each beside the PID's on the same seeds
BAR_HELDOUT = {"confirmation (took part in choosing it)": HeldOutSet(
                   Path("docs/results/ppo/confirm_ftd6/ppo_ftd6_s0_0/nominal"),
                   Path("docs/results/ppo/confirm_pid_full"), confirmation_seeds()),
               "second look (took part in choosing it)": HeldOutSet(
                   Path("docs/results/ppo/reconfirm_ftlr/shipped"), Path("docs/results/ppo/reconfirm_ftdw12/pid"),
                   reconfirmation_seeds()),
               "fresh (chooses nothing: docs/ppo_bar_fresh.md)": HeldOutSet(
                   Path("docs/results/ppo/bar_fresh"), Path("docs/results/ppo/bar_fresh"), range(10_300, 10_400))}


def per_dist(root: Path, base: Path) -> dict[str, Path]:
    return {d: root / base / d for d in DISTRIBUTIONS}


def ppo_seed_runs(root: Path) -> dict[str, Path]:
    """Every flown training seed of the three-seed recipes: label -> its results folder."""
    return {f"{name} seed {k}": root / "docs/results/ppo" / name / f"s{k}" for name, seeds in FLOWN_SEEDS.items()
            for k in seeds}


SECTIONS: dict[str, Callable[[Path], str]] = {
    "sim_speed": lambda root: benchmark_table(root / "results/benchmarks/sim_speed.txt"),
    "controller_latency": lambda root: benchmark_table(root / "results/benchmarks/controller_latency.txt"),
    "kcf_speed": lambda root: benchmark_table(root / "results/benchmarks/kcf_speed.txt"),
    "detector_speed": lambda root: benchmark_table(root / "results/benchmarks/detector_speed.txt"),
    "case_full": lambda root: case_table(per_dist(root, FULL)),
    "case_projected": lambda root: case_table(per_dist(root, PROJECTED)),
    "flowchart": lambda root: ablation_table(root / "results/ablations/full_flowchart/nominal", root / FULL / "nominal",
                                             "paper's flowchart"),
    "before_camera_motion": lambda root: ablations_table(
        {d: (root / "results/ablations/full_previous" / d, f) for d, f in per_dist(root, FULL).items()},
        "before camera motion"),
    "camera_motion_heldout": lambda root: ablations_table(
        {"nominal": (root / HELDOUT / "previous/nominal",
                     root / HELDOUT / "default/nominal"),
         "high_amp": (root / HELDOUT / "previous/high_amp", root / HELDOUT / "default/high_amp")},
        "before camera motion"),
    "camera_motion_losses": lambda root: summary_table_from(root / "results/ablations/camera_motion_losses/why_lost.json"),
    "planes": lambda root: plane_table({**{f"full {d}": f for d, f in per_dist(root, FULL).items()},
                                        **{f"projected {d}": f for d, f in per_dist(root, PROJECTED).items()}}),
    "compare_full": lambda root: comparison_table(per_dist(root, FULL)),
    "compare_projected": lambda root: comparison_table(per_dist(root, PROJECTED)),
    "power": lambda root: power_table({**{f"full {d}": f for d, f in per_dist(root, FULL).items()},
                                       **{f"projected {d}": f for d, f in per_dist(root, PROJECTED).items()}}),
    "ppo_runs": lambda root: runs_table(root / CARD),
    "ppo_recipes": lambda root: recipe_table(root / CARD),
    "ppo_confirmation": lambda root: confirmation_table(root / CARD, root / "docs/results/ppo/confirm", 0, 1),
    "ppo_finetune": lambda root: confirmation_table(root / CARD, root / "docs/results/ppo/confirm_ft", 1, 1),
    "ppo_finetune_yz": lambda root: confirmation_table(root / CARD, root / "docs/results/ppo/confirm_ftyz", 2, 1),
    "ppo_bar": lambda root: bar_table({"full pipeline": per_dist(root, FULL), "projected": per_dist(root, PROJECTED)},
                                      CASE_STUDY_SEEDS),
    "ppo_bar_heldout": lambda root: heldout_bar_table(
        root, root / "controllers/data/ppo_policy.pt",
        {label: HeldOutSet(root / h.ppo, root / h.pid, h.seeds) for label, h in BAR_HELDOUT.items()}),
    "ppo_seed_rows": lambda root: seed_rows_table(ppo_seed_runs(root), per_dist(root, PROJECTED), root / CARD),
    "ppo_seed_full": lambda root: seed_full_table(ppo_seed_runs(root), per_dist(root, FULL),
                                                  per_dist(root, PROJECTED), root / CARD),
    "ppo_seeds": lambda root: seed_table({f"s{k}": root / PPO_RECIPES[shipped_recipe(root / CARD)] / f"s{k}"
                                          for k in range(3)},
                                         per_dist(root, PROJECTED)),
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


def figure_studies(root: Path) -> list[Path]:
    """The case-study folders whose figures the README shows (``studies/summarize_study.py`` draws them)."""
    return [*per_dist(root, FULL).values(), *per_dist(root, PROJECTED).values()]
