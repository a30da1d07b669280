"""Controllers by name: built-ins, the ``chasebench.controllers`` entry-point group, or ``module:Class``.

A ``module:Class`` name imports that module, which runs its code: name only modules you trust. The
current folder is importable for it (as with ``python -m``), after the installed packages, so a
``my_controllers.py`` beside you resolves as ``my_controllers:MyController`` and cannot shadow them;
spawned study workers inherit the same import path.
"""

from __future__ import annotations

import importlib
import os
import sys
from importlib.metadata import entry_points
from typing import Any

from controllers.base import Controller
from controllers.config import ConfigError, merge

BUILTINS: dict[str, str] = {
    "pid": "controllers.pid:IbvsPid",
    "ekf_ibvs": "controllers.ekf_ibvs:EkfIbvs",
    "mpc": "controllers.mpc:Mpc",
    "ppo": "controllers.ppo:PpoPolicy",
}
ENTRY_POINT_GROUP = "chasebench.controllers"


class UnknownControllerError(ConfigError):
    """A controller name that is neither built in, registered, nor an importable ``module:Class``."""


def _entry_points() -> dict[str, Any]:
    return {ep.name: ep for ep in entry_points(group=ENTRY_POINT_GROUP)}


def available() -> list[str]:
    """Names ``make`` accepts without a ``module:Class`` path."""
    return sorted(set(BUILTINS) | set(_entry_points()))


def _load_path(path: str) -> type:
    module_name, _, attr = path.partition(":")
    cwd = os.getcwd()
    if cwd not in sys.path and "" not in sys.path:
        sys.path.append(cwd)
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise UnknownControllerError(f"controller {path!r}: cannot import module {module_name!r} ({exc})") from exc
    try:
        return getattr(module, attr)
    except AttributeError:
        raise UnknownControllerError(f"controller {path!r}: module {module_name!r} has no {attr!r}") from None


def resolve(name: str) -> type[Controller]:
    """The controller class behind a name."""
    if name in BUILTINS:
        cls = _load_path(BUILTINS[name])
    elif name in (eps := _entry_points()):
        cls = eps[name].load()
    elif ":" in name:
        cls = _load_path(name)
    else:
        raise UnknownControllerError(
            f"unknown controller {name!r}: known are {', '.join(available())}, or give module:Class"
        )
    if not (isinstance(cls, type) and issubclass(cls, Controller)):
        raise UnknownControllerError(f"controller {name!r} resolves to {cls!r}, not a Controller subclass")
    return cls


def make(name: str, config: object | None = None, **overrides: Any) -> Controller:
    """A controller by name; ``overrides`` (or a config mapping) update its default config."""
    cls = resolve(name)
    if cls.Config is None:
        if overrides or config is not None:
            raise ConfigError(f"controller {name!r} takes no configuration")
        return cls()
    if config is None:
        config = cls.Config()
    elif isinstance(config, dict):
        config = merge(cls.Config(), config, name)
    if overrides:
        config = merge(config, overrides, name)
    return cls(config)
