"""Supervised regression of the student onto the expert's labels (DAgger's retraining step).

Mean squared error of the command over the limits, Adam, minibatches in an order drawn from a
generator seeded by the run's seed and the iteration, on one torch thread: the same data and seed
give the same weights on the same machine.
"""

from __future__ import annotations

import numpy as np
import torch

from studies.distill.network import StudentMlp


def fit(model: StudentMlp, optimizer: torch.optim.Optimizer, observations: np.ndarray, labels: np.ndarray,
        mean: np.ndarray, std: np.ndarray, epochs: int, batch_size: int, seed: int) -> float:
    """Train ``model`` in place for ``epochs`` passes over the data; returns the last pass's mean loss."""
    x = torch.from_numpy(((observations - mean) / std).astype(np.float32))
    y = torch.from_numpy(labels.astype(np.float32))
    generator = torch.Generator().manual_seed(seed)
    model.train()
    loss_sum = 0.0
    for _ in range(epochs):
        order = torch.randperm(len(x), generator=generator)
        loss_sum = 0.0
        for start in range(0, len(x), batch_size):
            idx = order[start:start + batch_size]
            loss = torch.nn.functional.mse_loss(model(x[idx]), y[idx])
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            optimizer.step()
            loss_sum += loss.item() * len(idx)
    model.eval()
    return loss_sum / len(x)
