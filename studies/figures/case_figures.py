"""A case study's figures: box plots of length and distance, and the survival curves."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from studies.figures.box_plots import study_box_plots
from studies.figures.survival_plot import survival_plot
from studies.harness.rollout import EpisodeResult


def case_figures(results: Sequence[EpisodeResult], controllers: Sequence[str], summary: dict[str, Any],
                 title: str, out: Path, desired_distance: float, dt: float) -> dict[str, Path]:
    """``box_length``, ``box_distance`` and ``survival`` (PNG, a PDF beside each) in ``out``."""
    paths = study_box_plots(results, controllers, title, out, desired_distance)
    paths["plot_survival"] = survival_plot(results, controllers, summary["comparisons"], title,
                                           out / "survival", dt)[0]
    return paths
