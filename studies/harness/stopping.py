"""How a study stops: SIGINT and SIGTERM become ``StudyStopped``, which no controller can raise.

A controller is plugin code: whatever it raises (``SystemExit``, ``KeyboardInterrupt`` included)
fails its episode, and the study goes on. A real Ctrl-C or ``kill`` reaches the study as
``StudyStopped`` instead, which the episode code lets through, so the two cannot be confused.
Worker processes ignore SIGINT (the terminal sends it to the whole process group; the parent
decides and terminates them) and exit by themselves when their parent dies.
"""

from __future__ import annotations

import os
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
PARENT_POLL_S = 0.5


class StudyStopped(BaseException):
    """SIGINT or SIGTERM arrived; ``exit_code`` is the shell's 128 + signal number."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum

    def __reduce__(self) -> tuple[type[StudyStopped], tuple[int]]:
        """Rebuilt from the signal number (``args`` holds its name), so that it unpickles."""
        return type(self), (self.signum,)

    @property
    def exit_code(self) -> int:
        return 128 + self.signum


def _raise_stop(signum: int, frame: Any) -> None:
    raise StudyStopped(signum)


@contextmanager
def stop_on_signals() -> Iterator[None]:
    """SIGINT and SIGTERM raise ``StudyStopped`` inside the block (main thread only; elsewhere the
    block runs with the handlers it has)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, _raise_stop) for s in STOP_SIGNALS}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


def interrupts_handled() -> bool:
    """Whether a real Ctrl-C arrives as ``StudyStopped`` (or not at all, in a worker), so that a
    ``KeyboardInterrupt`` seen by episode code can only have come from plugin code."""
    return signal.getsignal(signal.SIGINT) in (_raise_stop, signal.SIG_IGN)


def init_worker(parent: int) -> None:
    """Pool initializer: ignore SIGINT, and exit when the parent (its pid, given by the parent) is
    gone, SIGKILL included. The pid comes from the parent because a worker still importing when the
    parent dies would read its reaper's pid from ``os.getppid()`` and never notice (seen: workers of
    a killed study alive an hour later, PPid 1)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if os.getppid() != parent:
        os._exit(1)  # orphaned before we started

    def watch() -> None:
        while True:
            threading.Event().wait(PARENT_POLL_S)
            if os.getppid() != parent:
                os._exit(1)  # orphaned: nobody will read our result

    threading.Thread(target=watch, name="parent-watch", daemon=True).start()
