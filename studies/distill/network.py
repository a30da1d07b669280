"""The student's network on the training side: a torch MLP whose state dict the controller reads.

Its layers are named ``linear0``, ``linear1``, ... as ``controllers.student_network`` expects, and
``export`` writes its tensors (``controllers.policy_file.write_state_dict``: tensors only, renamed
into place) with the card beside it, the card recording the weights' sha256.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import torch

from controllers.atomic_files import write_text_atomic
from controllers.policy_file import write_state_dict
from controllers.student_network import N_OUTPUTS, StudentCard, card_path
from perception.weights_file import sha256_file


class StudentMlp(torch.nn.Module):
    """Observation (standardised by the caller) -> command over the limits."""

    def __init__(self, n_inputs: int, hidden: tuple[int, ...], activation: str) -> None:
        super().__init__()
        sizes = [n_inputs, *hidden, N_OUTPUTS]
        self.n_layers = len(sizes) - 1
        for i in range(self.n_layers):
            self.add_module(f"linear{i}", torch.nn.Linear(sizes[i], sizes[i + 1]))
        self.activation = torch.relu if activation == "relu" else torch.tanh

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        for i in range(self.n_layers):
            x = getattr(self, f"linear{i}")(x)
            if i < self.n_layers - 1:
                x = self.activation(x)
        return x


def weights(model: StudentMlp) -> dict[str, np.ndarray]:
    """The state dict as numpy arrays (what a rollout worker flies)."""
    return {k: v.detach().cpu().numpy().copy() for k, v in model.state_dict().items()}


def export(model: StudentMlp, card: StudentCard, path: Path) -> StudentCard:
    """Write the weights to ``path`` and the card, with their sha256, beside it; returns that card."""
    path.parent.mkdir(parents=True, exist_ok=True)
    write_state_dict(model.state_dict(), path)
    signed = dataclasses.replace(card, weights_sha256=sha256_file(path))
    write_text_atomic(card_path(path), json.dumps(signed.to_json(), indent=1) + "\n")
    return signed


def standardisation(observations: np.ndarray, floor: float = 0.05) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Per-feature mean and deviation (at least ``floor``: a feature constant in the data, such as a
    perception age of 0, must not blow up when it moves)."""
    mean = observations.mean(axis=0, dtype=np.float64)
    std = np.maximum(observations.std(axis=0, dtype=np.float64), floor)
    return tuple(float(v) for v in mean), tuple(float(v) for v in std)
