"""An exclusive lock on an output folder, so two processes never write into one.

The lock is an ``flock`` on the folder's ``.lock`` file, which records the holder's pid; the
operating system drops it when the process dies, so a crash never leaves the folder locked. Where
``fcntl`` does not exist (not POSIX) there is no lock.
"""

from __future__ import annotations

import os
from pathlib import Path

try:
    import fcntl
except ImportError:  # not POSIX: no folder lock
    fcntl = None  # type: ignore[assignment]

LOCK = ".lock"


class FolderInUseError(RuntimeError):
    """Another process holds the folder's lock."""


def acquire(folder: Path, what: str) -> int:
    """The descriptor that holds ``folder``'s lock (``os.close`` releases it); a folder another process
    holds is a ``FolderInUseError`` naming ``what`` (e.g. "another study") and its pid."""
    fd = os.open(folder / LOCK, os.O_RDWR | os.O_CREAT, 0o666)
    if fcntl is not None:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.read(fd, 32).decode(errors="replace").strip() or "unknown"
            os.close(fd)
            raise FolderInUseError(f"--out {folder} is in use by {what} (pid {holder}): wait for it to finish "
                                   f"or pick another --out") from None
    os.ftruncate(fd, 0)
    os.write(fd, f"{os.getpid()}\n".encode())
    return fd
