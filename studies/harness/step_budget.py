"""The per-step hang guard: an ``act()`` that runs past its budget fails its episode as hung.

Light on purpose (no simulator): the study's spec checks a budget when a command line is parsed.
"""

from __future__ import annotations

import math
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from controllers.typed_config import ConfigError


def check_step_budget(seconds: float) -> None:
    """The hang guard is always on: a budget is a finite number of seconds above 0 (infinity or NaN
    would turn it off unnoticed; ``True`` is no number of seconds, though Python counts it as 1)."""
    if isinstance(seconds, bool) or not (isinstance(seconds, int | float) and math.isfinite(seconds) and seconds > 0):
        raise ConfigError(f"step_budget_s={seconds!r} is invalid: allowed > 0 seconds, finite (--step-budget)")


class StepBudgetError(TimeoutError):
    """A controller's act() ran past the per-step budget."""


@contextmanager
def step_budget(seconds: float) -> Iterator[None]:
    """Interrupt the block after ``seconds``, a budget ``check_step_budget`` accepted (SIGALRM; main
    thread of a POSIX process only). Where
    signals are not available, or the controller is stuck in C code that does not return to Python,
    the caller still checks the elapsed time afterwards."""
    usable = hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()
    if not usable:
        yield
        return

    def expire(signum: int, frame: Any) -> None:
        raise StepBudgetError(f"act() ran past the {seconds:g} s step budget")

    previous = signal.signal(signal.SIGALRM, expire)
    try:
        outer = signal.setitimer(signal.ITIMER_REAL, seconds)
        try:
            yield
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0.0)
    finally:  # restored even if the alarm fired between the block's end and the timer's cancel
        signal.signal(signal.SIGALRM, previous)
        if outer[0] > 0:  # someone else's timer was running: give it back what is left of it
            signal.setitimer(signal.ITIMER_REAL, max(outer[0] - seconds, 1e-3), outer[1])
