"""Learning curves of one or several PPO runs: training episodes and the selection evaluations.

Four panels over environment steps: the training episodes' return under the paper's reward
(binned means of the stochastic policy PPO optimises), the policy's entropy as a fraction of the
uniform policy's (SB3's update log: a policy near 1 is still choosing between near-ties), and the
deterministic policy's selection evaluations (``studies/training/ppo_selection.py``): episodes kept to the
end and mean |d - d*|. The selected checkpoint of each run is circled.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from studies.training.selection_protocol import SELECTION_BAR, selection_key

LEGEND_COLUMN_CHARS = 90  # at fontsize 7 two such labels fill the 18-inch figure's width


def read_rows(path: Path) -> list[dict[str, float]]:
    if not path.exists():
        return []
    with path.open() as f:
        return sorted(({k: float(v) for k, v in r.items()} for r in csv.DictReader(f)),
                      key=lambda r: r["timesteps"])


def smoothed(steps: np.ndarray, values: np.ndarray, bins: int = 60) -> tuple[np.ndarray, np.ndarray]:
    """Means over equal step bins: episodes end at uneven steps, so a rolling window would skew."""
    if len(steps) == 0:
        return steps, values
    edges = np.linspace(0, steps.max(), bins + 1)
    idx = np.clip(np.digitize(steps, edges) - 1, 0, bins - 1)
    centres, means = [], []
    for b in range(bins):
        sel = idx == b
        if sel.any():
            centres.append(steps[sel].mean())
            means.append(values[sel].mean())
    return np.array(centres), np.array(means)


def entropy_fraction(folder: Path, actions: int = 13) -> tuple[list[float], list[float]]:
    """(steps, entropy / log(actions)) from every ``progress_*/progress.csv`` of a run (one per segment)."""
    points: dict[float, float] = {}
    for path in sorted(Path(folder).glob("progress_*/progress.csv")):
        with path.open() as f:
            for r in csv.DictReader(f):
                if r.get("train/entropy_loss"):
                    points[float(r["time/total_timesteps"])] = -float(r["train/entropy_loss"]) / math.log(actions)
    steps = sorted(points)
    return steps, [points[s] for s in steps]


def run_bar(folder: Path) -> float:
    """The selection bar a run shipped with: its card's, 1 (most kept first) for a card written
    before runs had a bar, the default for a run that has not shipped yet."""
    card = folder / "policy.json"
    if not card.exists():
        return SELECTION_BAR
    return float(json.loads(card.read_text())["training"]["selection"].get("bar", 1.0))


def selected(evaluations: list[dict[str, float]], bar: float = SELECTION_BAR) -> dict[str, float] | None:
    """The row ``train_ppo`` ships: most kept up to ``bar``, then lowest mean |d - d*|, the earliest of ties."""
    if not evaluations:
        return None
    return max(evaluations, key=lambda r: (*selection_key(int(r["kept"]), int(r["episodes"]), r["mean_abs_error"], bar),
                                           -r["timesteps"]))


def learning_curves(runs: Sequence[tuple[str, Path]], out: Path) -> Path:
    """One line per run (label, run folder) in each panel."""
    fig, axes = plt.subplots(1, 4, figsize=(18, 3.8))
    for i, (label, folder) in enumerate(runs):
        color = f"C{i}"
        train, evals = read_rows(Path(folder) / "episodes.csv"), read_rows(Path(folder) / "evaluations.csv")
        if train:
            x, y = smoothed(np.array([r["timesteps"] for r in train]), np.array([r["reward"] for r in train]))
            axes[0].plot(x, y, color=color, label=label)
        axes[1].plot(*entropy_fraction(Path(folder)), color=color, label=label)
        if evals:
            steps = [r["timesteps"] for r in evals]
            axes[2].plot(steps, [r["kept"] / r["episodes"] for r in evals], "o-", ms=3, color=color, label=label)
            axes[3].plot(steps, [r["mean_abs_error"] for r in evals], "o-", ms=3, color=color, label=label)
            best = selected(evals, run_bar(Path(folder)))
            if best is not None:
                axes[2].plot(best["timesteps"], best["kept"] / best["episodes"], "o", ms=10, mfc="none", color=color)
                axes[3].plot(best["timesteps"], best["mean_abs_error"], "o", ms=10, mfc="none", color=color)
    titles = ("training episode return (paper's reward, binned mean)", "policy entropy / log 13",
              "evaluation: fraction kept to the end", "evaluation: mean |d - d*| (m)")
    for ax, title in zip(axes, titles, strict=True):
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("environment steps")
        ax.ticklabel_format(axis="x", style="sci", scilimits=(0, 0))
        ax.grid(alpha=0.3)
    axes[1].set_ylim(0, 1.03)
    axes[2].set_ylim(-0.03, 1.03)
    labelled = next((ax for ax in axes if ax.get_legend_handles_labels()[1]), None)
    legend_rows = 0
    if labelled is not None:  # runs without training logs (committed folders) draw only their evaluations
        handles, labels = labelled.get_legend_handles_labels()
        ncol = 1 if max(map(len, labels)) > LEGEND_COLUMN_CHARS else 2  # long labels side by side get cut off
        legend_rows = math.ceil(len(labels) / ncol)
        fig.set_figheight(3.8 + 0.2 * legend_rows)
        fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0.2 * legend_rows / fig.get_figheight() + 0.01 * legend_rows, 1, 1))
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out
