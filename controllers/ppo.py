"""The paper's neuro-controller: a stable-baselines3 PPO policy over the 13 discrete actions.

It builds its observation from the measurement stream with ``controllers.observation`` (the
code the environment uses) and maps the chosen index through ``controllers.actions`` (the table
the environment's ``DiscreteActions`` uses), so a policy acts in evaluation exactly as it was
trained. By default it takes the most probable action; ``sample`` draws one instead (seeded).

A policy is its network's weights as a tensors-only ``.pt`` state dict (``controllers.policy_file``:
nothing in it can run code when it is read) with a model card beside it (same name, ``.json``) that
records the network's activation, the observation and action settings it was trained with, the
frozen observation normalisation of its training env (SB3's ``VecNormalize`` statistics, as plain
numbers) if it had one, the sha256 of the weights file (``weights_sha256``: checked before the
weights are read, with the archive's CRCs, so a corrupt or swapped file is refused), and how it was
trained (``studies.training.policy_export`` writes the card). An SB3
``.zip`` with a card is read too, for its weights only. The shipped policy is
``controllers/data/ppo_policy.pt``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from controllers.actions import ACTION_TABLE, action_commands
from controllers.base import Controller, ControllerContext, Measurement, VelocityCommand
from controllers.observation import ObservationBuilder, ObservationConfig
from controllers.policy_file import (
    CorruptPolicyError,
    PolicyError,
    build_policy,
    infer_network,
    read_card_json,
    read_state_dict,
)
from controllers.typed_config import ConfigError
from perception.weights_file import CARD_KEY, card_digest, check_sha256

__all__ = ["CARD_FORMAT", "SHIPPED_POLICY", "CorruptPolicyError", "ObservationNormalization", "PolicyCard",
           "PolicyError", "PpoConfig", "PpoPolicy", "load_card", "load_policy", "read_card"]

SHIPPED_POLICY = Path(__file__).parent / "data" / "ppo_policy.pt"
CARD_FORMAT = "chasebench-ppo/3"
# /1: no normalisation entry; /1 and /2: no network entry (SB3's default tanh activation)
READABLE_FORMATS = ("chasebench-ppo/1", "chasebench-ppo/2", CARD_FORMAT)


@dataclass(frozen=True)
class ObservationNormalization:
    """``clip((obs - mean) / sqrt(var + epsilon), -clip, clip)``: SB3's ``VecNormalize`` in evaluation
    mode, with the statistics frozen when the policy was selected."""

    mean: tuple[float, ...]
    var: tuple[float, ...]
    epsilon: float = 1e-8
    clip: float = 10.0

    def __post_init__(self) -> None:
        if len(self.mean) != len(self.var) or min(self.var, default=0.0) < 0 or not self.clip > 0:
            raise ConfigError(f"normalization: need mean and var of one length, var >= 0 and clip > 0 "
                             f"(got {len(self.mean)} means, {len(self.var)} variances, clip {self.clip})")
        object.__setattr__(self, "_mean", np.asarray(self.mean, dtype=np.float32))
        object.__setattr__(self, "_scale", 1.0 / np.sqrt(np.asarray(self.var, dtype=np.float32) + self.epsilon))

    def apply(self, observation: np.ndarray) -> np.ndarray:
        z = (observation - self._mean) * self._scale  # type: ignore[attr-defined]
        return np.clip(z, -self.clip, self.clip).astype(np.float32)

    def to_json(self) -> dict[str, Any]:
        return {"mean": list(self.mean), "var": list(self.var), "epsilon": self.epsilon, "clip": self.clip}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> ObservationNormalization:
        return cls(tuple(float(v) for v in data["mean"]), tuple(float(v) for v in data["var"]),
                   float(data["epsilon"]), float(data["clip"]))


@dataclass(frozen=True)
class PolicyCard:
    """What a policy needs from its surroundings, plus how it was made (free-form ``training``)."""

    observation: ObservationConfig
    linear_fraction: float
    yaw_fraction: float
    training: dict[str, Any]
    normalization: ObservationNormalization | None = None
    activation: str = "tanh"
    hidden: dict[str, list[int]] | None = None  # the layer widths, for readers; the weights decide
    weights_sha256: str | None = None  # the weights file's content; None on cards written before it was kept

    def to_json(self) -> dict[str, Any]:
        o = self.observation
        norm = self.normalization.to_json() if self.normalization else None
        digest = {CARD_KEY: self.weights_sha256} if self.weights_sha256 else {}
        return {"format": CARD_FORMAT, **digest,
                "network": {"activation": self.activation, **(self.hidden or {})},
                "observation": {"history": o.history, "normalize": o.normalize, "range_scale": o.range_scale},
                "normalization": norm,
                "actions": {"table": [n for n, _ in ACTION_TABLE], "linear_fraction": self.linear_fraction,
                            "yaw_fraction": self.yaw_fraction},
                "training": self.training}

    @classmethod
    def from_json(cls, data: dict[str, Any], where: str) -> PolicyCard:
        if data.get("format") not in READABLE_FORMATS:
            raise PolicyError(f"{where}: format {data.get('format')!r} is not supported: "
                              f"allowed {', '.join(map(repr, READABLE_FORMATS))}")
        try:
            actions = data["actions"]
            if list(actions["table"]) != [n for n, _ in ACTION_TABLE]:
                raise PolicyError(f"{where}: the policy's action table differs from controllers.actions")
            observation = ObservationConfig(**data["observation"])
            norm = data.get("normalization")
            normalization = ObservationNormalization.from_json(norm) if norm else None
            if normalization is not None and len(normalization.mean) != observation.history * 9:
                raise PolicyError(f"{where}: normalization has {len(normalization.mean)} entries; "
                                  f"the observation has {observation.history * 9}")
            network = data.get("network") or {}
            digest = card_digest(data, where, PolicyError)
            return cls(observation, float(actions["linear_fraction"]), float(actions["yaw_fraction"]),
                       dict(data.get("training", {})), normalization, str(network.get("activation", "tanh")),
                       {k: [int(w) for w in network[k]] for k in ("pi", "vf") if k in network} or None,
                       digest)
        except PolicyError:
            raise
        except (KeyError, TypeError, ValueError) as exc:
            raise PolicyError(f"{where}: malformed model card ({type(exc).__name__}: {exc})") from None


def card_path(policy: Path) -> Path:
    return policy.with_suffix(".json")


def load_card(policy: Path) -> PolicyCard:
    """The card beside ``policy``."""
    return read_card(card_path(policy))


def read_card(path: Path) -> PolicyCard:
    """A model card (each policy has its ``.json`` card beside it)."""
    return PolicyCard.from_json(read_card_json(path), str(path))


def load_policy(path: Path, card: PolicyCard) -> Any:
    """SB3's actor-critic network with the weights in ``path`` (tensors only), its input size checked
    against the card's observation and its output against the 13 actions. The file must have the
    sha256 its card records (where the card records one) and intact archive CRCs (which
    ``read_state_dict`` checks)."""
    check_sha256(path, card.weights_sha256, "policy", card_path(path), CorruptPolicyError)
    state = read_state_dict(path)
    spec = infer_network(state, card.activation)
    n_obs = card.observation.history * 9
    first = state.get("mlp_extractor.policy_net.0.weight")
    if first is not None and first.ndim == 2 and first.shape[1] != n_obs:
        raise PolicyError(f"policy {path} expects observations of shape ({first.shape[1]},); its card's observation "
                          f"(history {card.observation.history}) gives ({n_obs},)")
    head = state.get("action_net.weight")
    if head is not None and head.ndim == 2 and head.shape[0] != len(ACTION_TABLE):
        raise PolicyError(f"policy {path} has {head.shape[0]} actions: allowed {len(ACTION_TABLE)} "
                          f"(controllers.actions)")
    return build_policy(state, spec, n_obs, len(ACTION_TABLE), str(path))


@dataclass(frozen=True)
class PpoConfig:
    """``policy``: a ``.pt`` state dict (or an SB3 PPO ``.zip``) with its ``.json`` card; empty means the
    shipped policy.
    ``sample``: draw the action from the policy's distribution (seeded by the episode) instead of
    taking the most probable one: PPO trains the stochastic policy, which is what its training curve
    measures; the paper's deterministic controller is the default."""

    policy: str = ""
    sample: bool = False

    def path(self) -> Path:
        return Path(self.policy).expanduser() if self.policy else SHIPPED_POLICY


class PpoPolicy(Controller[PpoConfig]):
    name = "ppo"
    Config = PpoConfig

    def __init__(self, config: PpoConfig | None = None) -> None:
        super().__init__(config)
        import torch

        # a 45-input MLP gains nothing from intra-op threads, and study workers (one per core) that each
        # spin up a thread pool contend for the cores: measured 0.6-6.7 ms act() medians at 2 threads
        torch.set_num_threads(1)
        self._torch = torch
        path = self.config.path()
        if not path.is_file():  # before the card: a missing policy is not a missing card
            what = "is not a regular file" if path.exists() else "does not exist"
            raise PolicyError(f"policy {path} {what}: give policy=PATH to a .pt state dict (or an SB3 .zip) "
                              f"with its .json model card beside it")
        self.card = load_card(path)
        self._policy = load_policy(path, self.card)
        self._builder: ObservationBuilder | None = None
        self.last_observation: np.ndarray | None = None
        self.last_action: int | None = None

    def files(self) -> tuple[Path, ...]:
        path = self.config.path()
        return (path, card_path(path))

    def reset(self, context: ControllerContext) -> None:
        super().reset(context)
        self._builder = ObservationBuilder(self.card.observation, context.intrinsics, context.limits)
        self._commands = action_commands(context.limits, self.card.linear_fraction, self.card.yaw_fraction)
        self._rng = np.random.default_rng(context.seed)

    def logits(self, observation: np.ndarray) -> np.ndarray:
        """The policy's action logits for one observation, normalised as in training (SB3's actor,
        without its batching and distribution objects: 44 against 100 microseconds a call)."""
        torch, policy = self._torch, self._policy
        if self.card.normalization is not None:
            observation = self.card.normalization.apply(observation)
        with torch.inference_mode():
            obs = torch.as_tensor(observation, dtype=torch.float32).unsqueeze(0)
            latent = policy.mlp_extractor.forward_actor(policy.pi_features_extractor(obs))
            return policy.action_net(latent)[0].numpy()

    def action_index(self, observation: np.ndarray) -> int:
        """The most probable action (SB3's ``predict(deterministic=True)``), or a draw with ``sample``."""
        z = self.logits(observation)
        if not self.config.sample:
            return int(z.argmax())
        p = np.exp(z - z.max())
        return int(self._rng.choice(len(p), p=p / p.sum()))

    def act(self, measurement: Measurement) -> VelocityCommand:
        if self._builder is None:
            raise RuntimeError("PpoPolicy.act() before reset()")
        self.last_observation = self._builder.push(measurement)
        self.last_action = self.action_index(self.last_observation)
        return self._commands[self.last_action]
