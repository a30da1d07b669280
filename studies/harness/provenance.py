"""What a study's results depend on besides its configs: file contents and the code's version.

A study's fingerprint (``study.json``) holds the sha256 of every file its controllers, front-end and
scenario read (a policy and its card, detector weights, a user's scenario file and the trajectory it
replays), of the source file of every plug-in (a user's controller, target or metric) and of the
installed chasebench sources and data, so that resuming after a change, or swapping a file under a
running study, cannot mix two versions into one table. Each episode checks the files again before it
builds its controller.
"""

from __future__ import annotations

import hashlib
import inspect
from collections.abc import Sequence
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from controllers.base import Controller
from controllers.typed_config import ConfigError
from sim.config import EnvConfig
from sim.scenarios import distribution
from studies.harness.content_hash import sha256_file
from studies.harness.metrics import resolve_metric

PACKAGES = ("controllers", "perception", "sim", "studies")
SOURCE_SUFFIXES = (".py", ".yaml", ".json", ".pt", ".onnx", ".npz", ".csv")


class DependencyChangedError(ConfigError):
    """A file the study's results depend on changed while the study ran."""


ROOT = Path(__file__).resolve().parents[2]  # the folder holding the packages


def source_files() -> list[Path]:
    """The packages' sources and data files that ``code_version`` hashes, in a fixed order."""
    return [path for package in PACKAGES for path in sorted((ROOT / package).rglob("*"))
            if path.suffix in SOURCE_SUFFIXES and "__pycache__" not in path.parts and path.is_file()]


def code_version() -> dict[str, str]:
    """The distribution's version and one sha256 over the packages' sources and data files."""
    digest = hashlib.sha256()
    for path in source_files():
        digest.update(path.relative_to(ROOT).as_posix().encode() + b"\0")
        digest.update(sha256_file(path).encode())
    try:
        dist = version("chasebench")
    except PackageNotFoundError:
        dist = "not installed"
    return {"version": dist, "sources_sha256": digest.hexdigest()}


def plugin_source(obj: object) -> list[Path]:
    """The source file of a plug-in defined outside chasebench's packages (those count in code_version):
    a class, a function (unwrapped from its decorators or a ``functools.partial``) or, for a callable
    instance, its class. None for chasebench's own code, built-ins, and code with no file (typed at a
    prompt or made by ``exec``), which no hash could cover."""
    target = inspect.unwrap(getattr(obj, "func", obj))  # type: ignore[arg-type]
    if not (inspect.isclass(target) or inspect.isroutine(target)):
        target = type(target)
    try:
        source = inspect.getsourcefile(target)
    except (TypeError, OSError):  # a built-in, or a module without a file (__main__ at a prompt)
        return []
    if source is None or not Path(source).is_file():  # "<string>", "<stdin>": no file to hash
        return []
    path = Path(source).resolve()
    return [] if any(path.is_relative_to((ROOT / package).resolve()) for package in PACKAGES) else [path]


def dependency_files(env: EnvConfig, controllers: list[Controller], metrics: Sequence[str] = ()) -> dict[str, str]:
    """Resolved path -> sha256 of every file the episodes will read or run (beyond chasebench's code)."""
    paths = [p for ctl in controllers for p in (*ctl.files(), *plugin_source(type(ctl)))]
    shipped = (ROOT / "sim").resolve()  # the package's own scenario files count in code_version
    scenario = distribution(env.scenario.distribution)
    paths += [p for p in scenario.files() if not p.resolve().is_relative_to(shipped)]
    paths += plugin_source(scenario.target)
    paths += [p for metric in metrics for p in plugin_source(resolve_metric(metric)[1])]
    if env.perception != "projected":
        paths.append(Path(env.detector.path))
    out = {}
    for p in paths:
        resolved = Path(p).expanduser().resolve()
        if not resolved.is_file():
            raise ConfigError(f"{p} is not a file, and the study depends on it")
        out[str(resolved)] = sha256_file(resolved)
    return out


def check_unchanged(files: dict[str, str]) -> None:
    """Raises if any file's content differs from the hash the study started with."""
    for path, expected in files.items():
        try:
            now = sha256_file(Path(path))
        except OSError as exc:
            raise DependencyChangedError(f"{path} is gone ({exc.strerror}) since the study started: its results "
                                         f"would mix two versions; restore it, or start a new study") from None
        if now != expected:
            raise DependencyChangedError(f"{path} changed since the study started: its results would mix two "
                                         f"versions; restore it, or start a new study into another --out")
