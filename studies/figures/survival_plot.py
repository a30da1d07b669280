"""Fraction of episodes still tracking against time: Kaplan-Meier curves, censored at the step limit.

The curve drops at each loss; episodes that reach the limit end the curve at the fraction kept to
the end. The shaded band is the pointwise 95 % interval (Greenwood, from ``scipy.stats.ecdf``). The
box lists the log-rank p-values of the study's comparisons (Holm-corrected with its other tests).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt

from studies.figures.axes import dress
from studies.figures.box_plots import save
from studies.harness.rollout import EpisodeResult
from studies.harness.survival import curve, kept_to_end

MAX_PAIRS_LISTED = 6


def survival_plot(results: Sequence[EpisodeResult], controllers: Sequence[str], comparisons: Sequence[dict[str, Any]],
                  title: str, path_stem: Path, dt: float) -> list[Path]:
    """Write ``<stem>.png`` and ``<stem>.pdf``; time in seconds (``dt`` per step)."""
    fig, ax = plt.subplots(figsize=(6.0, 3.8))
    for name in controllers:
        mine = [r for r in results if r.controller == name and not r.failed]
        if not mine:
            continue
        c = curve(mine)
        kept = sum(kept_to_end(r) for r in mine)
        line, = ax.step(c["t"] * dt, c["s"], where="post", label=f"{name} ({kept}/{len(mine)} kept)")
        ax.fill_between(c["t"] * dt, c["low"], c["high"], step="post", color=line.get_color(), alpha=0.12)
    listed = [c for c in comparisons if "survival" in c][:MAX_PAIRS_LISTED]
    if listed:
        text = "log-rank p (Holm)\n" + "\n".join(f"{c['a']} vs {c['b']}: {c['survival']['p_holm']:.3g}"
                                                 for c in listed)
        ax.text(0.02, 0.03, text, transform=ax.transAxes, fontsize=6.5, va="bottom",
                bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "0.8"})
    ax.set_ylim(-0.02, 1.02)
    dress(ax, "Time (s)", "Fraction still tracking", title)
    return save(fig, path_stem)
