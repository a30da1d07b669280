"""Typed dataclass configs: build them from dicts and YAML with checked keys, and apply dotted overrides.

Every config in chasebench is a dataclass with defaults. This module turns mappings (from YAML
or ``--set a.b=1`` overrides) into those dataclasses, refusing unknown keys and wrong types with a
message that names the key and what is allowed.

One rule for every float: a value must be finite. ``from_dict`` refuses NaN and infinities with the
field's dotted name; every config dataclass also calls ``check_floats`` first in its ``__post_init__``
(``perception.finite_floats``), so a direct construction or ``dataclasses.replace`` refuses them too,
naming the class and field.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
import types
import typing
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, TypeVar

import yaml

from perception import finite_floats
from perception.finite_floats import invalid_float

T = TypeVar("T")
# YAML 1.1 (PyYAML) reads 1e-3 and 1E5 as strings: a float field takes them as the numbers they are
_FLOAT_TEXT = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


class ConfigError(ValueError):
    """A configuration value, key or file is invalid; the message names it and what is allowed."""


def checked_float(number: float, where: str) -> float:
    """``number`` if finite, else ``ConfigError`` naming ``where``."""
    if math.isfinite(number):
        return number
    raise ConfigError(invalid_float(where, number))


def check_floats(config: Any) -> None:
    """``ConfigError`` naming ``Class.field`` at a NaN or an infinity in dataclass ``config``: every
    config dataclass outside perception calls this first in its ``__post_init__``."""
    finite_floats.check_floats(config, ConfigError)


def error_line(exc: BaseException) -> str:
    """The first non-empty line of an exception's message, or its type's name when it has none; an
    operating system's error names its file first (``x.json: No such file or directory``, not
    ``[Errno 2] ...``)."""
    if isinstance(exc, OSError) and exc.strerror and exc.filename is not None:
        other = f" -> {exc.filename2}" if exc.filename2 is not None else ""
        return f"{exc.filename}{other}: {exc.strerror}"
    lines = [s.strip() for s in str(exc).splitlines() if s.strip()]
    return lines[0] if lines else type(exc).__name__


def _field_types(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _coerce(value: Any, tp: Any, where: str) -> Any:
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if tp is Any:
        return value
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        errors = []
        for arg in args:
            if arg is type(None):
                continue
            try:
                return _coerce(value, arg, where)
            except ConfigError as exc:
                errors.append(str(exc))
        raise ConfigError(errors[0] if errors else f"{where}: invalid value {value!r}")
    if origin is typing.Literal:
        if value not in args:
            raise ConfigError(f"{where}={value!r} is invalid: allowed {', '.join(map(repr, args))}")
        return value
    if dataclasses.is_dataclass(tp) and isinstance(tp, type):
        if isinstance(value, tp):
            return value
        if not isinstance(value, Mapping):
            raise ConfigError(f"{where}: expected a mapping for {tp.__name__}, got {value!r}")
        return from_dict(tp, value, where)
    if origin in (tuple, list, Sequence) or tp in (tuple, list):
        if isinstance(value, str | bytes) or not isinstance(value, Sequence):
            raise ConfigError(f"{where}: expected a list, got {value!r}")
        if origin is tuple and args and args[-1] is not Ellipsis:
            if len(value) != len(args):
                raise ConfigError(f"{where}: expected {len(args)} items, got {len(value)}")
            return tuple(_coerce(v, a, f"{where}[{i}]") for i, (v, a) in enumerate(zip(value, args, strict=False)))
        item = args[0] if args else Any
        seq = [_coerce(v, item, f"{where}[{i}]") for i, v in enumerate(value)]
        return tuple(seq) if origin is tuple or tp is tuple else seq
    if origin is dict or tp is dict:
        if not isinstance(value, Mapping):
            raise ConfigError(f"{where}: expected a mapping, got {value!r}")
        return dict(value)
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{where}={value!r} is invalid: expected true or false")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where}={value!r} is invalid: expected an integer")
        return value
    if tp is float:
        if isinstance(value, str) and _FLOAT_TEXT.match(value.strip()):
            return checked_float(float(value), where)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{where}={value!r} is invalid: expected a number")
        try:
            return checked_float(float(value), where)
        except OverflowError:  # an int beyond float's range
            raise ConfigError(invalid_float(where, value)) from None
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where}={value!r} is invalid: expected a string")
        return value
    return value


def from_dict(cls: type[T], data: Mapping[str, Any], where: str = "") -> T:
    """Build dataclass ``cls`` from ``data``; missing keys keep their defaults."""
    names = {f.name for f in dataclasses.fields(cls)}  # type: ignore[arg-type]  # T is a dataclass
    unknown = sorted(set(data) - names)
    if unknown:
        prefix = f"{where}." if where else ""
        raise ConfigError(
            f"unknown config key {prefix}{unknown[0]}: allowed keys are {', '.join(sorted(names))}"
        )
    hints = _field_types(cls)
    kwargs = {key: _coerce(value, hints[key], f"{where}.{key}" if where else key) for key, value in data.items()}
    try:
        return cls(**kwargs)
    except (TypeError, ValueError) as exc:
        if isinstance(exc, ConfigError):
            raise
        raise ConfigError(str(exc)) from exc


def to_dict(obj: Any) -> Any:
    """Plain YAML-ready structure of a (nested) dataclass."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: to_dict(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, tuple | list):
        return [to_dict(v) for v in obj]
    if isinstance(obj, dict):
        return {k: to_dict(v) for k, v in obj.items()}
    return obj


def parse_overrides(items: Sequence[str]) -> dict[str, Any]:
    """``["pid.k_psi=1.2", "env.camera.width=640"]`` -> nested dict; values parsed as YAML scalars."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, raw = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"override {item!r} is invalid: expected KEY=VALUE, e.g. pid.k_psi=1.2")
        try:
            value = yaml.safe_load(raw)
        except yaml.YAMLError as exc:
            raise ConfigError(f"override {item!r}: value is not valid YAML ({exc})") from exc
        node = out
        key = key.strip()
        colon = key.find(":")
        if colon >= 0 and "." in key[colon:]:  # a module:Class section may itself contain dots
            dot = key.index(".", colon)
            parts = [key[:dot], *key[dot + 1:].split(".")]
        else:
            parts = key.split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise ConfigError(f"override {item!r} conflicts with an earlier override of {part}")
        node[parts[-1]] = value
    return out


def deep_merge(base: Mapping[str, Any], updates: Mapping[str, Any]) -> dict[str, Any]:
    """``base`` with ``updates`` laid over it, mapping by mapping (neither is modified)."""
    out = dict(base)
    for k, v in updates.items():
        out[k] = deep_merge(out[k], v) if isinstance(v, Mapping) and isinstance(out.get(k), Mapping) else v
    return out


def merge(base: Any, updates: Mapping[str, Any], where: str = "") -> Any:
    """A copy of dataclass ``base`` with nested ``updates`` applied and validated."""
    return from_dict(type(base), deep_merge(to_dict(base), updates), where)


def read_text_file(path: Path, what: str, error: type[ConfigError] = ConfigError) -> str:
    """The UTF-8 text of a regular file; ``error`` names ``what`` and the path when it is missing, not a
    regular file (a FIFO or a device would block the read), unreadable or not UTF-8."""
    if not path.exists():
        raise error(f"{what} {path} does not exist")
    if not path.is_file():
        raise error(f"{what} {path} is not a regular file")
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise error(f"{what} {path} is not UTF-8 text (byte {exc.start}): save it as UTF-8") from None
    except OSError as exc:
        raise error(f"{what} {path} is unreadable ({exc.strerror})") from None


def load_yaml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a YAML mapping; a missing or malformed file raises ConfigError naming the path."""
    p = Path(path)
    text = read_text_file(p, "config file")
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        what = getattr(exc, "problem", None) or error_line(exc)
        raise ConfigError(f"config file {p} is not valid YAML{where}: {what}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"config file {p} must hold a mapping at the top level, got {type(data).__name__}")
    return data
