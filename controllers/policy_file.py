"""PPO network weights as tensors only, so that opening a policy file cannot run code.

A policy is the ``state_dict`` of SB3's actor-critic network, written with ``torch.save`` and read
with ``torch.load(weights_only=True)``, which refuses every object but tensors and plain containers.
The architecture comes from the tensors' shapes and the card's ``network`` entry, not from a pickled
object. An SB3 ``.zip`` (a training checkpoint) is read the same way: only its ``policy.pth`` entry,
itself a state dict, is loaded; its ``data`` entry, where SB3 keeps pickled objects (spaces,
schedules), is never opened, so a crafted one stays inert. Every entry of the archive is checked
against its CRC before torch reads it (``perception.weights_file``: torch does not check them), and
``controllers.ppo`` compares the file with the sha256 its model card records.
"""

from __future__ import annotations

import io
import json
import os
import pickle
import re
import warnings
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from controllers.typed_config import ConfigError, error_line, read_text_file
from perception.weights_file import CorruptWeightsError, check_archive

ACTIVATIONS = ("tanh", "relu")
_LAYER = re.compile(r"^mlp_extractor\.(policy|value)_net\.(\d+)\.weight$")


class PolicyError(ConfigError):
    """A policy file that is missing, unreadable, or not compatible with this controller."""


class CorruptPolicyError(PolicyError, CorruptWeightsError):
    """A policy file whose bytes are not the ones written: a failed CRC, or not its card's sha256."""


@dataclass(frozen=True)
class NetworkSpec:
    """SB3's ``MlpPolicy`` shape: hidden layers of the actor (``pi``) and critic (``vf``) and their
    activation (SB3's PPO default is tanh)."""

    pi: tuple[int, ...]
    vf: tuple[int, ...]
    activation: str = "tanh"

    def __post_init__(self) -> None:
        if self.activation not in ACTIVATIONS:
            raise PolicyError(f"network.activation={self.activation!r} is invalid: allowed {', '.join(ACTIVATIONS)}")

    def to_json(self) -> dict[str, Any]:
        return {"pi": list(self.pi), "vf": list(self.vf), "activation": self.activation}


def read_state_dict(path: Path) -> dict[str, Any]:
    """The tensors of a ``.pt`` state dict, or of an SB3 ``.zip``'s ``policy.pth`` entry."""
    import torch

    if not path.is_file():
        raise PolicyError(f"policy {path} is not a file: train one with studies/train_ppo.py, or give "
                          f"policy=PATH to a .pt state dict (or an SB3 .zip)")
    check_archive(path, "policy", CorruptPolicyError)
    try:
        if path.suffix == ".zip":
            with zipfile.ZipFile(path) as z:
                source: Any = io.BytesIO(z.read("policy.pth"))
        else:
            source = path
        with warnings.catch_warnings():  # torch warns about a foreign pickle before refusing it: one line, ours
            warnings.filterwarnings("ignore", message="Detected pickle protocol", category=UserWarning)
            state = torch.load(source, map_location="cpu", weights_only=True)
    except KeyError:
        raise PolicyError(f"policy {path}: the zip has no policy.pth entry (not a stable-baselines3 file)") from None
    except (zipfile.BadZipFile, pickle.UnpicklingError, RuntimeError, EOFError, OSError, ValueError,
            TypeError, AttributeError, IndexError) as exc:
        raise PolicyError(f"policy {path} holds no readable weights "
                          f"({type(exc).__name__}: {error_line(exc)[:200]})") from None
    if not (isinstance(state, dict) and state and all(isinstance(v, torch.Tensor) for v in state.values())):
        raise PolicyError(f"policy {path} is not a state dict of tensors")
    return state


def read_card_json(path: Path) -> dict[str, Any]:
    """The JSON object of a model card (a PPO policy's or a student's), refused in one line when it is
    missing, unreadable or not an object."""
    text = read_text_file(path, "model card", PolicyError)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise PolicyError(f"model card {path} is unreadable ({type(exc).__name__}: {exc})") from None
    if not isinstance(data, dict):
        raise PolicyError(f"model card {path} is not a JSON object")
    return data


def same_tensors(a: Path, b: Path) -> bool:
    """Whether two policy files hold the same tensors under the same names (files may differ in bytes)."""
    import torch

    x, y = read_state_dict(a), read_state_dict(b)
    return x.keys() == y.keys() and all(torch.equal(x[k], y[k]) for k in x)


def infer_network(state: dict[str, Any], activation: str) -> NetworkSpec:
    """The hidden layer widths, read off the weight matrices of the state dict."""
    layers: dict[str, list[tuple[int, int]]] = {"policy": [], "value": []}
    for key, tensor in state.items():
        if m := _LAYER.match(key):
            layers[m.group(1)].append((int(m.group(2)), int(tensor.shape[0])))
    pi, vf = (tuple(width for _, width in sorted(layers[k])) for k in ("policy", "value"))
    return NetworkSpec(pi, vf, activation)


def build_policy(state: dict[str, Any], spec: NetworkSpec, n_observations: int, n_actions: int,
                 where: str) -> Any:
    """SB3's ``ActorCriticPolicy`` of ``spec`` with the given weights, in evaluation mode."""
    import numpy as np
    import torch
    from gymnasium import spaces
    from stable_baselines3.common.policies import ActorCriticPolicy

    activation = {"tanh": torch.nn.Tanh, "relu": torch.nn.ReLU}[spec.activation]
    policy = ActorCriticPolicy(spaces.Box(-np.inf, np.inf, (n_observations,), np.float32), spaces.Discrete(n_actions),
                               lambda _: 0.0, net_arch={"pi": list(spec.pi), "vf": list(spec.vf)},
                               activation_fn=activation)
    try:
        policy.load_state_dict(state, strict=True)
    except RuntimeError as exc:
        lines = [s.strip() for s in str(exc).splitlines() if s.strip()]
        raise PolicyError(f"policy {where} does not fit a network of {n_observations} inputs, hidden layers "
                          f"{list(spec.pi)} and {n_actions} actions ({lines[-1][:200]})") from None
    policy.set_training_mode(False)
    return policy


def write_state_dict(state: dict[str, Any], path: Path) -> None:
    """``torch.save`` under a temporary name, then renamed: no half-written policy is ever visible."""
    import torch

    tmp = path.with_name(path.name + ".tmp")
    torch.save({k: v.detach().cpu().clone() for k, v in state.items()}, tmp)
    os.replace(tmp, path)
