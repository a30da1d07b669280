"""How a number is written in a generated table: three significant digits, no exponent."""

from __future__ import annotations

import math
from typing import Any


def num(x: float, digits: int = 3) -> str:
    """``1000``, ``8.37``, ``0.655``; a value of 1000 or more is written whole."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    if abs(x) >= 10 ** digits:
        return f"{x:.0f}"
    return f"{x:.{digits}g}"


def median_iqr(m: dict[str, Any] | None) -> str:
    """``median [q1, q3]``."""
    return "n/a" if m is None else f"{num(m['median'])} [{num(m['q1'])}, {num(m['q3'])}]"


def median_ci(m: dict[str, Any] | None) -> str:
    """``median (low-high)``: the median and its bootstrap 95 % interval."""
    if m is None:
        return "n/a"
    low, high = m["median_ci"]
    return f"{num(m['median'])} ({num(low)}-{num(high)})"


def duration_ms(ms: float) -> str:
    """``113 us`` below a millisecond, ``1.52 ms`` above."""
    return f"{ms * 1000:.0f} us" if ms < 1 else f"{num(ms)} ms"


def pvalue(p: float) -> str:
    return "<0.001" if p < 0.001 else f"{p:.3f}"


def table(header: list[str], rows: list[list[str]]) -> str:
    """A markdown table; cells are escaped for pipes."""
    def line(cells: list[str]) -> str:
        return "| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |"
    return "\n".join([line(header), "|" + " --- |" * len(header), *(line(r) for r in rows)]) + "\n"
