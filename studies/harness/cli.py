"""Shared pieces of the study command lines: one-line errors with exit status 2, --set overrides."""

from __future__ import annotations

import argparse
import signal
import sys
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from pathlib import Path
from typing import Any, NoReturn

from controllers.registry import UnknownControllerError, resolve
from controllers.typed_config import ConfigError, deep_merge, error_line, load_yaml, parse_overrides
from sim.scenarios import UnknownDistributionError
from studies.harness.folder_lock import FolderInUseError
from studies.harness.stopping import StudyStopped, stop_on_signals

# bad input, in files or values: one line and exit status 2 (configs raise ValueError subclasses)
USER_ERRORS = (ConfigError, UnknownControllerError, UnknownDistributionError, ValueError, OSError, ImportError,
               MemoryError)


# the name a command is shown under while the ``chasebench`` console runs it ("chasebench case-study")
_INVOKED_AS: ContextVar[str | None] = ContextVar("invoked_as", default=None)


@contextmanager
def invoked_as(name: str) -> Iterator[None]:
    """Show a command line's own name (``case_study.py``) as ``name`` in its usage, help and error
    lines while the block runs. A parser's own sub-commands keep their names after it."""
    token = _INVOKED_AS.set(name)
    try:
        yield
    finally:
        _INVOKED_AS.reset(token)


def shown_name(prog: str) -> str:
    """``prog``, or the name the console runs it under; ``prog`` with a space in it is a sub-command's
    (argparse names it after its parent's, already shown name) and stays."""
    name = _INVOKED_AS.get()
    return name if name is not None and " " not in prog else prog


class OneLineParser(argparse.ArgumentParser):
    """argparse whose errors are one line on stderr (no usage dump) and exit status 2."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.prog = shown_name(self.prog)

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}\n")


def fail(prog: str, message: str) -> NoReturn:
    sys.stderr.write(f"{shown_name(prog)}: error: {message}\n")
    raise SystemExit(2)


def run_cli(prog: str, main: Callable[[], int], on_interrupt: str = "") -> NoReturn:
    """Run ``main``; bad input becomes one line on stderr and exit status 2. Ctrl-C and SIGTERM stop it
    alike, with one line (``on_interrupt`` is added to it: what survives, how to continue) and the
    shell's status for the signal (130, 143)."""
    try:
        with stop_on_signals():
            code = main()
    except USER_ERRORS as exc:
        fail(prog, error_line(exc))
    except (KeyboardInterrupt, StudyStopped) as exc:
        what = "terminated (SIGTERM)" if getattr(exc, "signum", None) == signal.SIGTERM else "interrupted"
        sys.stderr.write(f"{shown_name(prog)}: {what}{'; ' + on_interrupt if on_interrupt else ''}\n")
        raise SystemExit(getattr(exc, "exit_code", 130)) from None
    except RuntimeError as exc:
        _study_stopped_early(prog, exc)
        raise
    raise SystemExit(code)


def _study_stopped_early(prog: str, exc: RuntimeError) -> None:
    """A folder in use is bad input (exit 2); a study stopped before it finished exits 3. The executors
    stand on the simulator, loaded by then since they raised; imported here, not at the top, so that a
    command's --help and argument errors never load the simulator."""
    from studies.harness.executors import StudyInterruptedError

    if isinstance(exc, FolderInUseError):
        fail(prog, error_line(exc))
    if isinstance(exc, StudyInterruptedError):
        sys.stderr.write(f"{shown_name(prog)}: {exc}\n")
        raise SystemExit(3) from None


def output_folder(path: Path) -> Path:
    """Check before any work that ``path`` can be a folder for results."""
    if path.exists() and not path.is_dir():
        raise ConfigError(f"--out {path} is a file: give a folder")
    return path


def add_override_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override a config value, e.g. pid.k_psi=1.2 or env.wind.enabled=false "
                             "(repeatable; the first part names a controller or 'env')")
    parser.add_argument("--config", metavar="YAML",
                        help="YAML file with 'env:' and per-controller sections (applied before --set)")


def collect_overrides(config_file: str | None, items: Sequence[str], lists: Sequence[str] = ()) -> dict[str, Any]:
    """Merge a YAML file's sections and --set items into {section: nested overrides}; the top-level keys
    in ``lists`` hold lists instead (a study's ``metrics:``)."""
    merged: dict[str, Any] = load_yaml(config_file) if config_file else {}
    merged = deep_merge(merged, parse_overrides(items))
    for key, value in merged.items():
        if key in lists:
            if not (isinstance(value, list) and all(isinstance(v, str) for v in value)):
                raise ConfigError(f"{key}: {value!r} is invalid: allowed a list of module:function names")
            continue
        if not isinstance(value, dict):
            raise ConfigError(f"override section {key!r} must be a mapping, e.g. {key}.some_key=value")
    return merged


def study_selection(controllers: str, config_file: str | None,
                    items: Sequence[str]) -> tuple[tuple[str, ...], dict[str, Any], dict[str, Any]]:
    """The comma-separated ``--controllers`` (each name resolved now, so a wrong one fails before any
    episode), the env's overrides and the controllers' ones, from ``--config`` and ``--set``
    (the config's ``metrics:`` list is ``study_metrics``'s)."""
    names = tuple(c.strip() for c in controllers.split(",") if c.strip())
    for name in names:
        resolve(name)
    overrides = collect_overrides(config_file, items, lists=("metrics",))
    overrides.pop("metrics", None)
    env = overrides.pop("env", {})
    return names, env, overrides


def study_metrics(config_file: str | None, metrics: Sequence[str]) -> tuple[str, ...]:
    """The user metrics (``module:function``) of the config's ``metrics:`` list, then ``--metric``'s."""
    listed = collect_overrides(config_file, (), lists=("metrics",)).get("metrics", [])
    return tuple(dict.fromkeys([*listed, *metrics]))
