"""The named PPO recipes, shipped as data (``studies/training/recipes/<name>.yaml``), and the light
names a training command line offers before anything heavy is imported.

A recipe is how PPO optimises the paper's fixed task: SB3's PPO hyperparameters (``sb3``) and the
training options (``training``); ``--set sb3.KEY=VALUE`` and ``--set training.KEY=VALUE`` go on top.
"""

from __future__ import annotations

from importlib import resources
from typing import Any

from controllers.typed_config import ConfigError, load_yaml

DEFAULT_RECIPE = "authors"
VEC_ENV_NAMES = ("dummy", "subproc")  # SB3's in-process and subprocess vectorised envs
_FOLDER = resources.files("studies.training") / "recipes"


def recipe_names() -> list[str]:
    """Every shipped recipe, sorted."""
    return sorted(f.name.removesuffix(".yaml") for f in _FOLDER.iterdir() if f.name.endswith(".yaml"))


def recipe_sections(name: str) -> dict[str, dict[str, Any]]:
    """The recipe's ``sb3`` and ``training`` mappings; an unknown name raises ConfigError naming the allowed."""
    if name not in recipe_names():
        raise ConfigError(f"--recipe {name!r} is invalid: allowed {', '.join(recipe_names())}")
    data = load_yaml(str(_FOLDER / f"{name}.yaml"))
    unknown = set(data) - {"sb3", "training"}
    if unknown:
        raise ConfigError(f"recipe {name!r} has unknown section {sorted(unknown)[0]!r}: allowed sb3, training")
    return {section: dict(data.get(section) or {}) for section in ("sb3", "training")}
