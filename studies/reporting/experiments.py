"""The experiment files (``results/experiments/<name>.yaml``): one small data file per experiment
(a PPO recipe, a tuning sweep, an ablation) with its command, overrides, seeds, selection rule and
result summary. The report reads them; no experiment name, recipe or seed list lives in the code.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from studies.reporting.experiment_fields import ExperimentFileError, check_fields
from studies.reporting.formats import table
from studies.reporting.sources import SourceError

EXPERIMENTS = Path("results/experiments")
REQUIRED = ("name", "kind", "purpose", "command", "overrides", "seeds", "selection_rule", "result", "regenerate")


def read_experiment(path: Path) -> dict[str, Any]:
    """One experiment file, checked for the fields every experiment has and the values its readers use
    (an ExperimentFileError names the file, the key and what is allowed)."""
    try:
        doc = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise SourceError(f"{path} is unreadable: {e}") from e
    if not isinstance(doc, dict):
        raise ExperimentFileError(f"{path} is not a mapping of fields")
    missing = [k for k in REQUIRED if k not in doc]
    if missing:
        raise ExperimentFileError(f"{path} lacks {', '.join(missing)}: allowed only files with {', '.join(REQUIRED)}")
    check_fields(doc, path)
    return doc


def experiments(root: Path) -> list[dict[str, Any]]:
    """Every experiment file under ``root``, by name."""
    folder = root / EXPERIMENTS
    paths = sorted(folder.glob("*.yaml"))
    if not paths:
        raise SourceError(f"{folder} holds no experiment files")
    return [read_experiment(p) for p in paths]


def experiment_path(root: Path, name: str) -> Path:
    path = root / EXPERIMENTS / f"{name}.yaml"
    if not path.is_file():
        known = ", ".join(p.stem for p in sorted((root / EXPERIMENTS).glob("*.yaml")))
        raise SourceError(f"experiment {name!r} has no file {path}: allowed {known}")
    return path


def of_kind(root: Path, kind: str) -> dict[str, Any]:
    """The one experiment of ``kind`` (a kind that a report block reads has exactly one file)."""
    found = [e for e in experiments(root) if e["kind"] == kind]
    if len(found) != 1:
        raise SourceError(f"{root / EXPERIMENTS}: expected one experiment of kind {kind!r}, found "
                          f"{[e['name'] for e in found]}")
    return found[0]


def experiments_table(root: Path) -> str:
    """One row per experiment file: its name, kind, purpose and result in a few words."""
    rows = [[e["name"], e["kind"], e["purpose"], str(e["result"]["headline"])]
            for e in experiments(root)]
    return table(["experiment", "kind", "purpose", "result"], rows)


class _NoAliases(yaml.SafeDumper):
    def ignore_aliases(self, data: Any) -> bool:
        return True


def write_experiment(path: Path, doc: dict[str, Any]) -> Path:
    """``doc`` back into its file, fields in their order, written whole under a temporary name."""
    from controllers.atomic_files import write_text_atomic

    write_text_atomic(path, yaml.dump(doc, Dumper=_NoAliases, sort_keys=False, width=110, allow_unicode=True))
    return path


def resolve(name_or_path: str, root: Path) -> Path:
    """An experiment named on a command line: a path to its file, or its name under ``root``."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml"):
        if not path.is_file():
            raise SourceError(f"experiment file {path} does not exist")
        return path
    return experiment_path(root, name_or_path)
