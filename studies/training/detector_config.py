"""The detector training's settings (``studies.training.detector_training`` trains with them), light
to import: the command line shows their defaults before torch loads."""

from __future__ import annotations

from dataclasses import dataclass

from controllers.typed_config import check_floats


@dataclass(frozen=True)
class TrainConfig:
    """Epochs, batch, learning rate and weight decay, samples drawn per epoch, the crops' rescaling
    range, the chance of a background swap, and the seed."""

    epochs: int = 24
    batch: int = 32
    lr: float = 3e-3
    weight_decay: float = 5e-4
    samples_per_epoch: int = 8000
    scale: tuple[float, float] = (0.6, 1.6)
    swap_prob: float = 0.3
    seed: int = 0

    def __post_init__(self) -> None:
        check_floats(self)
