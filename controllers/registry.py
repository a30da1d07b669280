"""Controllers by name: built-ins, the ``chasebench.controllers`` entry-point group, or ``module:Class``.

Names resolve as every plug point's do (``perception.plugins``): a ``module:Class`` name imports that
module, which runs its code, with the current folder importable after the installed packages, so a
``my_controllers.py`` beside you resolves as ``my_controllers:MyController``. A constructor that raises
is refused as ``ControllerBuildError``, naming the controller and the error (a ``ConfigError`` it raises,
such as a policy file refused, keeps its own message).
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
    "distilled": "controllers.distilled:Distilled",
}
# the benchmark's own controllers, a study's default (the privileged reference, studies.reference.oracle,
# is registered as a plug-in and flown on request)
BENCHMARK = tuple(BUILTINS)
REFERENCE = "oracle"  # the name the privileged reference registers under: its kept episodes are the feasible ones
ENTRY_POINT_GROUP = "chasebench.controllers"


class UnknownControllerError(ConfigError, UnknownPluginError):
    """A controller name that is neither built in, registered, nor an importable ``module:Class``."""


class ControllerBuildError(ConfigError):
    """A controller's constructor raised: the message names the controller and the error."""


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
        return _construct(name, cls)
    if config is None:
        config = _construct(name, cls.Config, "config")
    elif isinstance(config, dict):
        config = merge(_construct(name, cls.Config, "config"), config, name)
    if overrides:
        config = merge(config, overrides, name)
    return _construct(name, cls, "", config)


def _construct(name: str, factory: Any, what: str = "", *args: Any) -> Any:
    """``factory(*args)``; plugin code that raises (``SystemExit`` included) is one ``ControllerBuildError``."""
    try:
        return factory(*args)
    except ConfigError:
        raise
    except (Exception, SystemExit) as exc:
        part = f"{what} " if what else ""
        detail = " ".join(str(exc).split())[:300] or "no message"
        raise ControllerBuildError(f"controller {name!r}: its {part}constructor raised "
                                   f"{type(exc).__name__}: {detail}") from exc
