"""The distilled student's network: an MLP read from a tensors-only file and evaluated in numpy.

A student is a ``.pt`` state dict of tensors (``linear0.weight``, ``linear0.bias``, ``linear1.weight``,
...; read with ``controllers.policy_file.read_state_dict``, which never unpickles and checks the
archive's CRCs) with a model card beside it (same name, ``.json``): the card's format, the sha256 of
the weights (checked before they are read; every card this project writes records it), the hidden
layers' widths and activation, the observation settings, the
input standardisation frozen at training time, and how it was trained. The output is the command
over the limits, per axis (vx, vy, vz, yaw rate).

The forward pass is a few small matrix products (one per layer), so it runs in numpy: torch's
per-call dispatch would cost more than the arithmetic (``benchmarks/controller_latency.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from controllers.policy_file import CorruptPolicyError, PolicyError, read_card_json, read_state_dict
from controllers.student_observation import StudentObservationConfig
from perception.weights_file import CARD_KEY, card_digest, check_sha256

STUDENT_FORMAT = "chasebench-student/1"
ACTIVATIONS = ("relu", "tanh")
N_OUTPUTS = 4  # vx, vy, vz, yaw rate, each over its limit


@dataclass(frozen=True)
class StudentCard:
    """What a student needs from its surroundings, and (free-form ``training``) how it was made."""

    observation: StudentObservationConfig
    mean: tuple[float, ...]
    std: tuple[float, ...]
    activation: str = "relu"
    hidden: tuple[int, ...] = ()
    training: dict[str, Any] = field(default_factory=dict)
    weights_sha256: str | None = None

    def __post_init__(self) -> None:
        n = self.observation.size
        if len(self.mean) != n or len(self.std) != n:
            raise PolicyError(f"standardisation has {len(self.mean)} means and {len(self.std)} deviations: "
                              f"allowed {n} each (the observation's size)")
        if not all(math.isfinite(x) for x in (*self.mean, *self.std)) or min(self.std) <= 0:
            raise PolicyError("standardisation: allowed finite means and finite deviations > 0")
        if self.activation not in ACTIVATIONS:
            raise PolicyError(f"network.activation={self.activation!r} is invalid: allowed {', '.join(ACTIVATIONS)}")

    def to_json(self) -> dict[str, Any]:
        digest = {CARD_KEY: self.weights_sha256} if self.weights_sha256 else {}
        o = self.observation
        return {"format": STUDENT_FORMAT, **digest,
                "network": {"activation": self.activation, "hidden": list(self.hidden)},
                "observation": {"history": o.history, "unseen_cap": o.unseen_cap},
                "standardisation": {"mean": list(self.mean), "std": list(self.std)},
                "training": self.training}

    @classmethod
    def from_json(cls, data: Any, where: str) -> StudentCard:
        if not isinstance(data, dict) or data.get("format") != STUDENT_FORMAT:
            got = data.get("format") if isinstance(data, dict) else type(data).__name__
            raise PolicyError(f"{where}: format {got!r} is not supported: allowed {STUDENT_FORMAT!r}")
        try:
            network, obs, std = data["network"], data["observation"], data["standardisation"]
            history, hidden = obs["history"], network["hidden"]
            if not (_is_int(history) and isinstance(hidden, list) and all(map(_is_int, hidden))):
                raise PolicyError(f"{where}: observation.history={history!r}, network.hidden={hidden!r}: "
                                  "allowed an integer and a list of integers")
            fields = (float(obs["unseen_cap"]), tuple(float(v) for v in std["mean"]),
                      tuple(float(v) for v in std["std"]), str(network["activation"]))
            digest = card_digest(data, where, PolicyError)  # its message names the card
        except PolicyError:
            raise
        except (KeyError, TypeError, ValueError) as exc:
            raise PolicyError(f"{where}: malformed model card ({type(exc).__name__}: {exc})") from None
        unseen_cap, mean, deviations, activation = fields
        try:  # the fields' own checks: ConfigError from the observation's, PolicyError from the card's
            return cls(StudentObservationConfig(history, unseen_cap), mean, deviations, activation, tuple(hidden),
                       dict(data.get("training", {})), digest)
        except ValueError as exc:
            raise PolicyError(f"{where}: {exc}") from None


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def card_path(policy: Path) -> Path:
    """Where a student's card is: beside its weights, with the suffix ``.json``."""
    return policy.with_suffix(".json")


def read_card(path: Path) -> StudentCard:
    """The card in ``path``; anything but a student card of this format is a ``PolicyError``."""
    return StudentCard.from_json(read_card_json(path), str(path))


def _real(tensor: Any) -> bool:
    """A real floating-point tensor or array (float16 to float64; not complex, integer or bfloat16,
    which numpy cannot hold)."""
    dtype = getattr(tensor, "dtype", None)
    return dtype is not None and str(dtype).removeprefix("torch.") in ("float16", "float32", "float64")


def _kind(tensor: Any) -> str:
    return "nothing" if tensor is None else str(getattr(tensor, "dtype", type(tensor).__name__))


class StudentNetwork:
    """``y = W_L act(... act(W_0 (x - mean) / std + b_0) ...) + b_L``, in float64."""

    def __init__(self, layers: list[tuple[np.ndarray, np.ndarray]], card: StudentCard) -> None:
        self.card = card
        self.layers = [(np.ascontiguousarray(w, dtype=np.float64), np.asarray(b, dtype=np.float64))
                       for w, b in layers]
        self._mean = np.asarray(card.mean)
        self._inv_std = 1.0 / np.asarray(card.std)
        self._relu = card.activation == "relu"

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        h = (observation - self._mean) * self._inv_std
        last = len(self.layers) - 1
        for i, (w, b) in enumerate(self.layers):
            h = w @ h + b
            if i < last:
                h = np.maximum(h, 0.0) if self._relu else np.tanh(h)
        return h

    @classmethod
    def from_state(cls, state: dict[str, Any], card: StudentCard, where: str) -> StudentNetwork:
        """The network of a state dict (tensors or arrays), its shapes checked against the card."""
        layers, i = [], 0
        while f"linear{i}.weight" in state:
            raw = [state.get(f"linear{i}.{k}") for k in ("weight", "bias")]
            if not all(_real(t) for t in raw):
                raise PolicyError(f"policy {where}: layer {i} needs a real floating-point weight and bias "
                                  f"(got {', '.join(_kind(t) for t in raw)})")
            w, b = (np.asarray(t, dtype=np.float64) for t in raw)
            if w.ndim != 2 or b.shape != (w.shape[0],) or not (np.isfinite(w).all() and np.isfinite(b).all()):
                raise PolicyError(f"policy {where}: layer {i} has weight {tuple(w.shape)} and bias "
                                  f"{tuple(b.shape)}: allowed a finite (out, in) matrix and an (out,) vector")
            layers.append((w, b))
            i += 1
        extra = sorted(set(state) - {f"linear{j}.{k}" for j in range(i) for k in ("weight", "bias")})
        if not layers or extra:
            raise PolicyError(f"policy {where} is not a student network: "
                              + (f"unexpected tensor {extra[0]!r}" if extra else "no linear0.weight"))
        sizes = [card.observation.size] + [w.shape[0] for w, _ in layers]
        for j, (w, _) in enumerate(layers):
            if w.shape[1] != sizes[j]:
                raise PolicyError(f"policy {where}: layer {j} takes {w.shape[1]} inputs; allowed {sizes[j]} "
                                  f"(the card's observation of {card.observation.size} values and the layers before)")
        if sizes[-1] != N_OUTPUTS:
            raise PolicyError(f"policy {where} has {sizes[-1]} outputs: allowed {N_OUTPUTS} (vx, vy, vz, yaw rate)")
        if card.hidden and list(card.hidden) != sizes[1:-1]:
            raise PolicyError(f"policy {where} has hidden layers {sizes[1:-1]}; its card says {list(card.hidden)}")
        return cls(layers, card)


def load_student(path: Path) -> StudentNetwork:
    """The student in ``path`` with the card beside it; its sha256 checked against the card's record."""
    if not path.is_file():
        what = "is not a regular file" if path.exists() else "does not exist"
        raise PolicyError(f"policy {path} {what}: give policy=PATH to a student .pt with its .json card "
                          "beside it (train one with chasebench train-distilled)")
    card = read_card(card_path(path))
    check_sha256(path, card.weights_sha256, "policy", card_path(path), CorruptPolicyError)
    return StudentNetwork.from_state(read_state_dict(path), card, str(path))
