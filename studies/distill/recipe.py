"""A distillation recipe: everything a DAgger run's result depends on, read from a YAML file.

Training episodes fly seeds ``TRAINING_SEED + 1000 * iteration + j`` (apart from the case studies'
0-99, the held-out 40000-40099 and the selection seeds, 50000 up to the training seeds). Iteration 0
flies the expert alone (there is no student yet: behaviour cloning); iteration ``i >= 1`` flies the
expert's command at each step with probability ``beta.initial * beta.decay ** i``, else the
student's. Every visited state is labelled with the expert's command as it flies, its zero-command
fallback on a failed solve included.

Selection rule, fixed before any candidate flies: the last ``selection.candidates`` iterations'
students each fly ``selection.episodes`` episodes per selection distribution from ``selection.seed``;
the most episodes kept to the end (summed) wins, ties to the lower mean over the distributions of
the median ``|avg_distance - d*|``, then to the later iteration.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from controllers.student_network import ACTIVATIONS
from controllers.student_observation import StudentObservationConfig
from controllers.typed_config import ConfigError, check_floats, from_dict, load_yaml, merge, to_dict
from sim.front_end_names import FRONT_ENDS
from sim.scenarios import distribution

RECIPES = Path(__file__).parent / "recipes"
DEFAULT_RECIPE = "dagger"
TRAINING_SEED = 100_000
MAX_EPISODES = 1000  # per iteration: iteration i's seeds are TRAINING_SEED + 1000 i + j
SELECTION_SEED = 50_000  # selection seeds are from here to below the training seeds
HELD_OUT_SEED = 40_000  # the evaluation seeds, 40000-40099: never flown while training or selecting


@dataclass(frozen=True)
class Beta:
    initial: float = 1.0
    decay: float = 0.5

    def __post_init__(self) -> None:
        check_floats(self)
        if not (0 <= self.initial <= 1 and 0 <= self.decay <= 1):
            raise ConfigError(f"beta.initial={self.initial}, beta.decay={self.decay}: allowed each in [0, 1]")

    def at(self, iteration: int) -> float:
        return self.initial * self.decay**iteration


@dataclass(frozen=True)
class Network:
    hidden: tuple[int, ...] = (128, 128)
    activation: str = "relu"

    def __post_init__(self) -> None:
        if not self.hidden or min(self.hidden) < 1:
            raise ConfigError(f"network.hidden={list(self.hidden)} is invalid: allowed one or more widths >= 1")
        if self.activation not in ACTIVATIONS:
            raise ConfigError(f"network.activation={self.activation!r} is invalid: allowed {', '.join(ACTIVATIONS)}")


@dataclass(frozen=True)
class Fit:
    epochs: int = 6
    batch_size: int = 512
    learning_rate: float = 1e-3

    def __post_init__(self) -> None:
        check_floats(self)
        if self.epochs < 1 or self.batch_size < 1 or not self.learning_rate > 0:
            raise ConfigError(f"fit: epochs={self.epochs}, batch_size={self.batch_size}, "
                              f"learning_rate={self.learning_rate}: allowed epochs and batch_size >= 1, rate > 0")


@dataclass(frozen=True)
class Selection:
    seed: int = 50_000
    episodes: int = 30
    distributions: tuple[str, ...] = ("nominal", "low_amp", "high_amp")
    candidates: int = 6

    def __post_init__(self) -> None:
        if self.episodes < 1 or self.candidates < 1:
            raise ConfigError(f"selection: episodes={self.episodes}, candidates={self.candidates}: allowed >= 1")
        last = self.seed + self.episodes - 1
        if not (self.seed >= SELECTION_SEED and last < TRAINING_SEED):
            raise ConfigError(f"selection seeds {self.seed}-{last} are invalid: allowed seeds from {SELECTION_SEED} "
                              f"to {TRAINING_SEED - 1}, apart from the case studies' 0-99, the held-out "
                              f"{HELD_OUT_SEED}-{HELD_OUT_SEED + 99} and the training seeds")
        if not self.distributions or len(set(self.distributions)) != len(self.distributions):
            raise ConfigError(f"selection.distributions={list(self.distributions)} is invalid: allowed one or more "
                              "distinct distributions")
        for name in self.distributions:
            distribution(name)


@dataclass(frozen=True)
class Recipe:
    seed: int = 0
    iterations: int = 12
    mixture: dict[str, int] = field(default_factory=lambda: {"nominal": 10, "low_amp": 4, "high_amp": 16})
    beta: Beta = field(default_factory=Beta)
    max_steps: int = 1000
    perception: str = "projected"
    observation: StudentObservationConfig = field(default_factory=StudentObservationConfig)
    network: Network = field(default_factory=Network)
    fit: Fit = field(default_factory=Fit)
    selection: Selection = field(default_factory=Selection)

    def __post_init__(self) -> None:
        if self.seed < 0 or self.iterations < 1 or self.max_steps < 1:
            raise ConfigError(f"seed={self.seed}, iterations={self.iterations}, max_steps={self.max_steps}: "
                              "allowed seed >= 0, iterations and max_steps >= 1")
        counts = list(self.mixture.values())
        if not all(isinstance(n, int) and not isinstance(n, bool) and n >= 0 for n in counts) or \
                not 1 <= sum(counts) <= MAX_EPISODES:
            raise ConfigError(f"mixture={self.mixture} is invalid: allowed episode counts >= 0, from 1 to "
                              f"{MAX_EPISODES} episodes in all")
        for name in self.mixture:
            distribution(name)
        if self.perception not in FRONT_ENDS:
            raise ConfigError(f"perception={self.perception!r} is invalid: allowed {', '.join(FRONT_ENDS)}")

    def episodes(self, iteration: int) -> list[tuple[str, int]]:
        """(distribution, seed) of each training episode of ``iteration``, in a fixed order."""
        names = [name for name, count in self.mixture.items() for _ in range(count)]
        return [(name, TRAINING_SEED + 1000 * iteration + j) for j, name in enumerate(names)]

    def to_json(self) -> dict[str, Any]:
        return dict(to_dict(self))


def recipe_names() -> list[str]:
    return sorted(p.stem for p in RECIPES.glob("*.yaml"))


def load_recipe(name_or_path: str, overrides: dict[str, Any] | None = None) -> Recipe:
    """A recipe by name (``studies/distill/recipes/NAME.yaml``) or path, with ``overrides`` merged in."""
    path = Path(name_or_path)
    if not path.suffix:
        path = RECIPES / f"{name_or_path}.yaml"
        if not path.is_file():
            raise ConfigError(f"recipe {name_or_path!r} is unknown: allowed {', '.join(recipe_names())} "
                              "or a .yaml path")
    recipe = from_dict(Recipe, load_yaml(path), "recipe")
    return merge(recipe, overrides, "recipe") if overrides else recipe
