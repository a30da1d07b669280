"""The training figure of the paper: mean episode reward and length over environment steps."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def _read(path: Path) -> np.ndarray:
    if not path.exists() or path.stat().st_size == 0:
        return np.empty((0, 3))
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return data[np.argsort(data[:, 0], kind="stable")] if data.size else np.empty((0, 3))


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


def learning_curves(episodes_csv: Path, evaluations_csv: Path, out: Path) -> Path:
    """Training episodes (binned means) and deterministic evaluations, reward and length panels."""
    train, evals = _read(Path(episodes_csv)), _read(Path(evaluations_csv))
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, col, label in ((axes[0], 1, "episode reward"), (axes[1], 2, "episode length (steps)")):
        if len(train):
            ax.plot(train[:, 0], train[:, col], ".", ms=1.5, alpha=0.25, color="tab:blue")
            x, y = smoothed(train[:, 0], train[:, col])
            ax.plot(x, y, color="tab:blue", label="training (binned mean)")
        if len(evals):
            ax.plot(evals[:, 0], evals[:, col], "o-", color="tab:orange", ms=3, label="evaluation (deterministic)")
        ax.set_xlabel("environment steps")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[1].legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out
