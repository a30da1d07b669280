"""Box plots in the style of the paper's case-study figures, with every episode drawn on its box.

A box alone hides what episode lengths are: most episodes are either lost early or kept to the step
limit, and a box of that is a line with a few circles. So each episode is a point (jittered
sideways by a seeded generator, the same figure every time), and each box's label states how many
episodes were kept to the end.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np

from studies.harness.rollout import EpisodeResult
from studies.harness.survival import kept_to_end

LABELS = {"length": "Episode length (steps)", "avg_distance": "Average distance to target (m)"}


def boxes(ax: Any, data: Sequence[Sequence[float]], labels: list[str], points: bool = False) -> None:
    """The house style of a box: red median; with ``points`` every value is drawn instead of outliers."""
    ax.boxplot(data, tick_labels=labels, widths=0.5, showfliers=not points,
               medianprops={"color": "tab:red", "linewidth": 1.6},
               flierprops={"marker": "o", "markersize": 4, "markerfacecolor": "none"})
    if points:
        rng = np.random.default_rng(0)
        for i, values in enumerate(data, start=1):
            x = i + rng.uniform(-0.18, 0.18, size=len(values))
            ax.scatter(x, values, s=9, color="tab:blue", alpha=0.45, linewidths=0, zorder=3)


def save(fig: Any, path_stem: Path) -> list[Path]:
    """``<stem>.png`` (150 dpi) and ``<stem>.pdf``; the figure is closed."""
    fig.tight_layout()
    paths = []
    for ext in ("png", "pdf"):
        path = path_stem.with_suffix(f".{ext}")
        fig.savefig(path, dpi=150)
        paths.append(path)
    plt.close(fig)
    return paths


def box_plot(results: Sequence[EpisodeResult], controllers: Sequence[str], metric: str,
             title: str, path_stem: Path, reference: tuple[float, str] | None = None) -> list[Path]:
    """Write ``<stem>.png`` and ``<stem>.pdf``; ``reference`` is a labelled dashed line (e.g. d*)."""
    mine = [[r for r in results if r.controller == c and not r.failed] for c in controllers]
    data = [[r.metrics[metric] for r in rs] for rs in mine]
    kept = [sum(kept_to_end(r) for r in results if r.controller == c) for c in controllers]
    total = [sum(r.controller == c for r in results) for c in controllers]
    labels = [f"{c}\n{k}/{n} kept" for c, k, n in zip(controllers, kept, total, strict=True)]
    fig, ax = plt.subplots(figsize=(max(4.0, 1.6 + 1.2 * len(controllers)), 3.8))
    boxes(ax, data, labels, points=True)
    if reference is not None:
        ax.axhline(reference[0], color="0.4", linestyle="--", linewidth=1.0, label=reference[1])
        ax.legend(fontsize=7, loc="best")
    ax.set_ylabel(LABELS.get(metric, metric))
    ax.set_title(title, fontsize=9)
    ax.grid(axis="y", alpha=0.3)
    return save(fig, path_stem)


def study_box_plots(results: Sequence[EpisodeResult], controllers: Sequence[str], title: str, out: Path,
                    desired_distance: float) -> dict[str, Path]:
    """The case-study pair: episode length, and average distance with d* marked (PNG; PDF beside)."""
    return {"plot_length": box_plot(results, controllers, "length", title, out / "box_length")[0],
            "plot_distance": box_plot(results, controllers, "avg_distance", title, out / "box_distance",
                                      reference=(desired_distance, f"d* = {desired_distance:g} m"))[0]}
