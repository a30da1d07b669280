"""Controllers by name: built-ins, the ``chasebench.controllers`` entry-point group, or ``module:Class``.

Names resolve as every plug point's do (``perception.plugins``): a ``module:Class`` name imports that
module, which runs its code, with the current folder importable after the installed packages, so a
``my_controllers.py`` beside you resolves as ``my_controllers:MyController``.
"""

from __future__ import annotations

from typing import Any

from controllers.base import Controller
from controllers.typed_config import ConfigError, merge
from perception.plugins import UnknownPluginError, registered, resolve_class

BUILTINS: dict[str, str] = {
    "pid": "controllers.pid:IbvsPid",
    "ekf_ibvs": "controllers.ekf_ibvs:EkfIbvs",
    "mpc": "controllers.mpc:Mpc",
    "ppo": "controllers.ppo:PpoPolicy",
}
ENTRY_POINT_GROUP = "chasebench.controllers"


class UnknownControllerError(ConfigError, UnknownPluginError):
    """A controller name that is neither built in, registered, nor an importable ``module:Class``."""


def available() -> list[str]:
    """Names ``make`` accepts without a ``module:Class`` path."""
    return sorted(set(BUILTINS) | set(registered(ENTRY_POINT_GROUP)))


def resolve(name: str) -> type[Controller]:
    """The controller class behind a name."""
    return resolve_class(name, BUILTINS, ENTRY_POINT_GROUP, Controller, "controller", UnknownControllerError)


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
