"""Finding a plug-in class by name: a built-in, an entry point of a group, or ``module:Class``.

One rule for every plug point (controllers, detectors, trackers). A ``module:Class`` name imports
that module, which runs its code: name only modules you trust. The current folder is importable for
it (as with ``python -m``), after the installed packages so that a file there cannot shadow them;
spawned worker processes inherit the same import path.
"""

from __future__ import annotations

import importlib
import os
import sys
from importlib.metadata import entry_points
from typing import Any


class UnknownPluginError(ValueError):
    """A name that is neither built in, registered under the entry-point group, nor an importable
    ``module:Class`` of the right base class."""


def load_path(path: str, what: str, error: type[UnknownPluginError] = UnknownPluginError) -> Any:
    """The object named ``module:attribute``."""
    module_name, _, attr = path.partition(":")
    cwd = os.getcwd()
    if cwd not in sys.path and "" not in sys.path:
        sys.path.append(cwd)
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise error(f"{what} {path!r}: cannot import module {module_name!r} ({exc})") from exc
    try:
        return getattr(module, attr)
    except AttributeError:
        raise error(f"{what} {path!r}: module {module_name!r} has no {attr!r}") from None


def registered(group: str) -> dict[str, Any]:
    return {ep.name: ep for ep in entry_points(group=group)}


def resolve_class(name: str, builtins: dict[str, str], group: str, base: type, what: str,
                  error: type[UnknownPluginError] = UnknownPluginError) -> type:
    """The class behind ``name``, checked to be a ``base`` subclass."""
    if name in builtins:
        cls = load_path(builtins[name], what, error)
    elif name in (eps := registered(group)):
        cls = eps[name].load()
    elif ":" in name:
        cls = load_path(name, what, error)
    else:
        known = sorted(set(builtins) | set(registered(group)))
        raise error(f"unknown {what} {name!r}: known are {', '.join(known)}, or give module:Class")
    if not (isinstance(cls, type) and issubclass(cls, base)):
        raise error(f"{what} {name!r} resolves to {cls!r}, not a {base.__name__} subclass")
    return cls
