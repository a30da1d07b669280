"""A fixed-length history of feature rows, oldest first, flattened for a network's input.

The first row of an episode fills the whole history, so a network never sees zeros that no
measurement produced. The paper's observation (``controllers.observation``) and the distilled
student's (``controllers.student_observation``) both stack their rows here.
"""

from __future__ import annotations

import numpy as np


class HistoryStack:
    """The last ``length`` rows of ``width`` features."""

    def __init__(self, length: int, width: int, dtype: type[np.floating] = np.float64) -> None:
        self._stack = np.zeros((length, width), dtype=dtype)
        self._empty = True

    def reset(self) -> None:
        """Forget the rows: the next one fills the history again."""
        self._stack[:] = 0.0
        self._empty = True

    def push(self, row: np.ndarray) -> np.ndarray:
        """Append ``row``, dropping the oldest; the history flattened oldest-first (a copy)."""
        if self._empty:
            self._stack[:] = row
            self._empty = False
        else:
            self._stack[:-1] = self._stack[1:]
            self._stack[-1] = row
        return self._stack.reshape(-1).copy()
