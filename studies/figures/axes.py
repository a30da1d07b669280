"""The house style of a line plot's axes, in one place: labels, a 9-point title, a light grid, a legend."""

from __future__ import annotations

from typing import Any


def dress(ax: Any, xlabel: str, ylabel: str, title: str, legend_size: float = 7) -> None:
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=legend_size)
