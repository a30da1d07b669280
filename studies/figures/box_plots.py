"""Box plots in the style of the paper's case-study figures (one box per controller)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt

from studies.harness.rollout import EpisodeResult

LABELS = {"length": "Episode length (steps)", "avg_distance": "Average distance to target (m)"}


def boxes(ax: Any, data: Sequence[Sequence[float]], labels: list[str]) -> None:
    """The house style of a box: red median, hollow outliers."""
    ax.boxplot(data, tick_labels=labels, widths=0.5, showfliers=True,
               medianprops={"color": "tab:red", "linewidth": 1.6},
               flierprops={"marker": "o", "markersize": 4, "markerfacecolor": "none"})


def box_plot(results: Sequence[EpisodeResult], controllers: Sequence[str], metric: str,
             title: str, path_stem: Path, reference: float | None = None) -> list[Path]:
    """Write ``<stem>.png`` and ``<stem>.pdf``; ``reference`` draws a dashed line (e.g. d*)."""
    data = [[r.metrics[metric] for r in results if r.controller == c and not r.failed] for c in controllers]
    fig, ax = plt.subplots(figsize=(max(4.0, 1.6 + 1.2 * len(controllers)), 3.6))
    boxes(ax, data, list(controllers))
    if reference is not None:
        ax.axhline(reference, color="0.4", linestyle="--", linewidth=1.0)
    ax.set_ylabel(LABELS.get(metric, metric))
    ax.set_title(title, fontsize=9)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    paths = []
    for ext in ("png", "pdf"):
        path = path_stem.with_suffix(f".{ext}")
        fig.savefig(path, dpi=150)
        paths.append(path)
    plt.close(fig)
    return paths


def study_box_plots(results: Sequence[EpisodeResult], controllers: Sequence[str], title: str, out: Path,
                    desired_distance: float) -> dict[str, Path]:
    """The case-study pair: episode length, and average distance with d* marked (PNG; PDF beside)."""
    return {"plot_length": box_plot(results, controllers, "length", title, out / "box_length")[0],
            "plot_distance": box_plot(results, controllers, "avg_distance", title, out / "box_distance",
                                      reference=desired_distance)[0]}
