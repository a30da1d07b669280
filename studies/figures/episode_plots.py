"""The paper's two episode figures: trajectories (3-D, top, side) and per-step signals over time."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from studies.harness.episode_log import EpisodeLog

SOURCE_COLORS = {"yolo": "tab:orange", "kcf": "tab:cyan", "projected": "tab:purple", "none": "tab:gray"}
SOURCE_ROWS = ("none", "projected", "kcf", "yolo")


def lost_steps(log: EpisodeLog) -> np.ndarray:
    """Indices where the detection was lost (a step without a box after one with a box)."""
    detected = log["source"] != "none"
    return np.flatnonzero(~detected[1:] & detected[:-1]) + 1


def _title(log: EpisodeLog) -> str:
    m = log.meta
    man = m.get("maneuver", {})
    shape = ", ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}" for k, v in man.items())
    return (f"{m['controller']} | {m['distribution']} seed {m['seed']} | {m['perception']} | "
            f"{log.steps} steps, {m['termination']}" + (f"\n{shape}" if shape else ""))


def trajectory_figure(log: EpisodeLog, path: Path) -> Path:
    chaser, target = log["chaser_position"], log["target_position"]
    lost = lost_steps(log)
    fig = plt.figure(figsize=(13, 4.4))
    ax3 = fig.add_subplot(1, 3, 1, projection="3d")
    ax3.plot(*chaser.T, color="tab:red", label="chaser")
    ax3.plot(*target.T, color="k", label="target")
    ax3.scatter(*target[lost].T, marker="x", color="tab:red", s=40, label="target lost")
    ax3.set_xlabel("x (m)")
    ax3.set_ylabel("y (m)")
    ax3.set_zlabel("z (m)")
    ax3.legend(fontsize=7, loc="upper left")
    for i, (a, b, name) in enumerate(((0, 1, "top view"), (0, 2, "side view"))):
        ax = fig.add_subplot(1, 3, 2 + i)
        ax.plot(chaser[:, a], chaser[:, b], color="tab:red", label="chaser")
        ax.plot(target[:, a], target[:, b], color="k", label="target")
        ax.plot(chaser[0, a], chaser[0, b], "o", color="tab:red", ms=4)
        ax.plot(target[0, a], target[0, b], "o", color="k", ms=4)
        ax.scatter(target[lost, a], target[lost, b], marker="x", color="tab:red", s=40, zorder=3,
                   label="target lost")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)" if b == 1 else "z (m)")
        ax.set_title(name, fontsize=9)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    fig.suptitle(_title(log), fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def timeseries_figure(log: EpisodeLog, path: Path) -> Path:
    t = log["t"]
    lost = lost_steps(log)
    cmd = log["command"]
    terms = log["reward_terms"]
    fig, axes = plt.subplots(6, 1, figsize=(9, 12), sharex=True)
    ax = axes[0]
    ax.plot(t, log["distance"], color="k", label="distance")
    ax.axhline(log.meta["desired_distance"], ls="--", color="tab:green", label="d*")
    ax.set_ylabel("distance (m)")
    axes[1].plot(t, log["centering_px"], color="tab:blue")
    axes[1].set_ylabel("centring error (px)")
    for k, (name, color) in enumerate((("R_a", "tab:blue"), ("R_t", "tab:green"), ("R_c", "tab:orange"))):
        axes[2].plot(t, terms[:, k], color=color, label=name, lw=1)
    axes[2].set_ylabel("reward terms")
    for k, name in enumerate(("vx", "vy", "vz")):
        axes[3].plot(t, cmd[:, k], label=name, lw=1)
    axes[3].set_ylabel("command (m/s)")
    axes[4].plot(t, np.degrees(cmd[:, 3]), color="tab:purple", lw=1)
    axes[4].set_ylabel("yaw rate (deg/s)")
    rows = {s: i for i, s in enumerate(SOURCE_ROWS)}
    src = log["source"]
    for name in dict.fromkeys(src.tolist()):
        sel = src == name
        axes[5].scatter(t[sel], np.full(sel.sum(), rows.get(name, len(rows))), s=4,
                        color=SOURCE_COLORS.get(name, "k"), label=name)
    axes[5].set_yticks(range(len(SOURCE_ROWS)), SOURCE_ROWS)
    axes[5].set_ylabel("detection")
    axes[5].set_xlabel("time (s)")
    for ax in axes:
        for i in lost:
            ax.axvline(t[i], color="tab:red", alpha=0.25, lw=0.8)
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="upper right", ncol=3)
    axes[0].set_title(_title(log) + "\nred lines: target lost", fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def _save(fig: plt.Figure, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".tmp" + path.suffix)
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    tmp.replace(path)
    return path


