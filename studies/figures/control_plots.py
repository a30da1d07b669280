"""Figures of the control analysis: Bode, Nyquist, step responses, predicted vs simulated limits."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import control
import matplotlib.pyplot as plt
import numpy as np

from controllers.linear.loops import TrackingLoop
from controllers.linear.prediction import Boundary
from studies.figures.axes import dress

COLORS = {"pid": "tab:blue", "ekf_ibvs": "tab:orange"}


def _save(fig: plt.Figure, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _omega(dt: float) -> np.ndarray:
    return np.logspace(-2, math.log10(0.999 * math.pi / dt), 600)


def bode(loops: Sequence[TrackingLoop], path: Path) -> Path:
    fig, (mag, phase) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for loop in loops:
        w = _omega(loop.setup.dt)
        resp = loop.open_loop.frequency_response(w)
        h = resp.complex.ravel()
        style = "-" if loop.setup.delay_steps == 0 else ":"
        label = f"{loop.controller} {loop.axis}" + (f", +{loop.setup.delay_steps} step delay"
                                                     if loop.setup.delay_steps else "")
        hz = w / (2 * math.pi)
        mag.semilogx(hz, 20 * np.log10(np.abs(h)), style, color=COLORS.get(loop.controller), label=label,
                     alpha=1.0 if loop.axis == "horizontal" else 0.55)
        phase.semilogx(hz, np.degrees(np.unwrap(np.angle(h))), style, color=COLORS.get(loop.controller),
                       alpha=1.0 if loop.axis == "horizontal" else 0.55)
    mag.axhline(0, color="k", lw=0.6)
    phase.axhline(-180, color="k", lw=0.6)
    mag.set_ylabel("|L| (dB)")
    phase.set_ylabel("phase (deg)")
    phase.set_xlabel("frequency (Hz)")
    mag.legend(fontsize=7)
    for ax in (mag, phase):
        ax.grid(alpha=0.3, which="both")
    mag.set_title("loop gain broken at the sensor (Nyquist 5 Hz)", fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def nyquist(loops: Sequence[TrackingLoop], path: Path) -> Path:
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    for loop in loops:
        h = loop.open_loop.frequency_response(_omega(loop.setup.dt)).complex.ravel()
        style = "-" if loop.setup.delay_steps == 0 else ":"
        ax.plot(h.real, h.imag, style, color=COLORS.get(loop.controller), label=f"{loop.controller} {loop.axis}"
                + (f" +{loop.setup.delay_steps}" if loop.setup.delay_steps else ""),
                alpha=1.0 if loop.axis == "horizontal" else 0.55)
    ax.plot([-1], [0], "r+", ms=12)
    ax.set_xlim(-3, 1.5)
    ax.set_ylim(-3, 1.5)
    ax.set_aspect("equal")
    dress(ax, "Re L", "Im L", "Nyquist (positive frequencies, near -1)")
    fig.tight_layout()
    return _save(fig, path)


def steps(loops: Sequence[TrackingLoop], path: Path, seconds: float = 6.0) -> Path:
    """Bearing error after the target jumps 1 m sideways (or up): how fast each loop re-centres."""
    fig, ax = plt.subplots(figsize=(7, 3.4))
    for loop in loops:
        t = np.arange(0, seconds, loop.setup.dt)
        resp = control.step_response(loop.closed, T=t)
        beta = np.asarray(resp.outputs)[0].ravel()
        ax.step(t, np.degrees(beta), where="post", color=COLORS.get(loop.controller),
                ls="-" if loop.axis == "horizontal" else "--", label=f"{loop.controller} {loop.axis}")
    dress(ax, "time (s)", "bearing error (deg)",
          f"target steps 1 m across the line of sight at d* = {loops[0].setup.distance:g} m")
    fig.tight_layout()
    return _save(fig, path)


def limits_map(amplitudes: np.ndarray, frequencies: np.ndarray, lengths: dict[str, np.ndarray],
               boundaries: dict[str, Boundary], max_steps: int, path: Path) -> Path:
    """Simulated episode length per (A, f) cell with the predicted FOV and saturation boundaries."""
    names = list(lengths)
    fig, axes = plt.subplots(1, len(names), figsize=(5.2 * len(names), 4.2), squeeze=False)
    for ax, name in zip(axes[0], names, strict=True):
        im = ax.pcolormesh(frequencies, amplitudes, lengths[name] / max_steps, vmin=0, vmax=1, cmap="viridis",
                           shading="nearest")
        b = boundaries[name]
        ax.plot(b.frequency_hz, b.fov_amplitude, "w-", lw=2, label="predicted: target leaves FOV")
        ax.plot(b.frequency_hz, b.saturation_amplitude, "r--", lw=2, label="predicted: a command saturates")
        ax.set_ylim(amplitudes.min() - 0.5, amplitudes.max() + 0.5)
        ax.set_xlabel("maneuver frequency f (Hz)")
        ax.set_ylabel("maneuver amplitude A (m/s)")
        ax.set_title(f"{name}: simulated length / {max_steps}", fontsize=9)
        ax.legend(fontsize=7, loc="upper right")
    fig.colorbar(im, ax=axes[0].tolist(), shrink=0.85)
    return _save(fig, path)
