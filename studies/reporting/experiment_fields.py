"""The fields of an experiment file that code reads, checked once where the file is read
(``read_experiment``): a bad seed range, selection rule, bar or recorded choice is one
``ExperimentFileError`` naming the file, the key and what is allowed, never a KeyError or a
TypeError in the report or the ship path that reads it later.

Seeds are written as ranges: ``[first, last]`` (both included), ``[seed]`` for one, ``[]`` for none;
only the training seeds are a plain list, one run per seed.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from studies.reporting.sources import SourceError

SEED_ROLES = ("training", "selection", "evaluation")
CASE_DISTRIBUTIONS = ("nominal", "low_amp", "high_amp")  # those with committed case studies a bar reads
KIND_FIELDS = {"shipped_policy_bar": ("bar", "heldout_sets")}  # fields a kind's readers need
RANGE = "[first, last] seeds with 0 <= first <= last, [seed] or []"
SHA256 = re.compile(r"[0-9a-f]{64}")


class ExperimentFileError(SourceError):
    """An experiment file missing a field, or holding a value its readers cannot use; the message
    names the file, the key and what is allowed."""


def _is_seed(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 0


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and value == value


def _is_count(value: Any) -> bool:
    return _is_seed(value) and value >= 1


def _shown(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _require(ok: bool, path: Path, key: str, value: Any, allowed: str) -> None:
    if not ok:
        raise ExperimentFileError(f"{path}: {key} is {_shown(value)}: allowed {allowed}")


def seed_range(spec: Any, where: str = "seeds") -> list[int]:
    """The seeds an experiment file's range stands for (``[first, last]``, ``[seed]`` or ``[]``);
    anything else is an ExperimentFileError naming ``where``."""
    ok = (isinstance(spec, list) and len(spec) <= 2 and all(_is_seed(s) for s in spec)
          and (len(spec) < 2 or spec[0] <= spec[1]))
    if not ok:
        raise ExperimentFileError(f"{where} is {_shown(spec)}: allowed {RANGE}")
    return list(range(spec[0], spec[-1] + 1)) if spec else []


def _range(value: Any, path: Path, key: str, nonempty: bool = False) -> list[int]:
    seeds = seed_range(value, f"{path}: {key}")
    _require(bool(seeds) or not nonempty, path, key, value, "[first, last] seeds or [seed], not none")
    return seeds


def _mapping(doc: dict[str, Any], key: str, path: Path, dotted: str) -> dict[str, Any]:
    value = doc[key]
    _require(isinstance(value, dict), path, dotted, value, "a mapping of fields")
    return value  # type: ignore[no-any-return]


def _seeds(doc: dict[str, Any], path: Path) -> None:
    seeds = doc["seeds"]
    if not isinstance(seeds, dict) or any(k not in seeds for k in SEED_ROLES):
        raise ExperimentFileError(f"{path}: seeds must name {', '.join(SEED_ROLES)}")
    training = seeds["training"]
    _require(isinstance(training, list) and all(_is_seed(s) for s in training), path, "seeds.training",
             training, "a list of seeds >= 0 (one training run each)")
    _range(seeds["selection"], path, "seeds.selection")
    evaluation = seeds["evaluation"]
    _require(evaluation is None or isinstance(evaluation, dict), path, "seeds.evaluation", evaluation,
             "a mapping of set names to seed ranges")
    for name, spec in (evaluation or {}).items():
        if not isinstance(spec, str):  # a string names a data folder (rendered sequences), not seeds
            _range(spec, path, f"seeds.evaluation.{name}")


def _selection(doc: dict[str, Any], path: Path) -> None:
    rule = _mapping(doc, "selection", path, "selection")
    if "bar" in rule:
        _require(_is_number(rule["bar"]) and 0 < rule["bar"] <= 1, path, "selection.bar", rule["bar"],
                 "a fraction of the episodes in (0, 1]")
    for key in ("max_steps", "episodes"):
        if key in rule:
            _require(_is_count(rule[key]), path, f"selection.{key}", rule[key], "a whole number >= 1")


def _bar(doc: dict[str, Any], path: Path) -> None:
    bar = _mapping(doc, "bar", path, "bar")
    for key in ("seeds", "median_avg_distance_m"):
        if key not in bar:
            raise ExperimentFileError(f"{path}: bar lacks {key}: allowed a bar with seeds and median_avg_distance_m")
    _range(bar["seeds"], path, "bar.seeds", nonempty=True)
    limits = bar["median_avg_distance_m"]
    ok = (isinstance(limits, dict) and "nominal" in limits and set(limits) <= set(CASE_DISTRIBUTIONS)
          and all(_is_number(v) and v > 0 for v in limits.values()))
    _require(ok, path, "bar.median_avg_distance_m", limits,
             f"a mapping of distributions ({', '.join(CASE_DISTRIBUTIONS)}; nominal among them) to limits in m > 0")


def _heldout_sets(doc: dict[str, Any], path: Path) -> None:
    sets = doc["heldout_sets"]
    _require(isinstance(sets, list), path, "heldout_sets", sets, "a list of held-out sets")
    for i, s in enumerate(sets):
        key = f"heldout_sets[{i}]"
        fields = ("label", "seeds", "ppo", "pid", "policy_sha256")
        _require(isinstance(s, dict) and all(k in s for k in fields), path, key, s,
                 f"a mapping with {', '.join(fields)}")
        _range(s["seeds"], path, f"{key}.seeds", nonempty=True)
        for text in ("label", "ppo", "pid"):
            _require(isinstance(s[text], str) and bool(s[text]), path, f"{key}.{text}", s[text], "a non-empty string")
        _require(isinstance(s["policy_sha256"], str) and bool(SHA256.fullmatch(s["policy_sha256"])), path,
                 f"{key}.policy_sha256", s["policy_sha256"], "64 lowercase hex digits")


def _result(doc: dict[str, Any], path: Path) -> None:
    result = doc["result"]
    if not isinstance(result, dict) or "headline" not in result:
        raise ExperimentFileError(f"{path}: result needs a headline (the experiments table's cell)")
    if result.get("evaluation") is None:  # not evaluated yet
        return
    evaluation = _mapping(result, "evaluation", path, "result.evaluation")
    if "chosen" in evaluation:
        chosen = evaluation["chosen"]
        ok = (isinstance(chosen, dict) and isinstance(chosen.get("run"), str) and bool(chosen["run"])
              and _is_seed(chosen.get("step")))
        _require(ok, path, "result.evaluation.chosen", chosen, "a run folder (run: PATH) and a step >= 0 (step: N)")


def check_fields(doc: dict[str, Any], path: Path) -> None:
    """Refuse ``doc`` (read from ``path``) unless every field a reader uses holds what it needs."""
    for key in ("name", "kind"):
        _require(isinstance(doc[key], str) and bool(doc[key]), path, key, doc[key], "a non-empty string")
    if doc["name"] != path.stem:
        raise ExperimentFileError(f"{path} names itself {doc['name']!r}: the name must be the file's stem")
    missing = [k for k in KIND_FIELDS.get(doc["kind"], ()) if k not in doc]
    if missing:
        raise ExperimentFileError(f"{path} of kind {doc['kind']} lacks {', '.join(missing)}: allowed only a file "
                                  f"with {', '.join(KIND_FIELDS[doc['kind']])}")
    _seeds(doc, path)
    _result(doc, path)
    for key, check in (("selection", _selection), ("bar", _bar), ("heldout_sets", _heldout_sets)):
        if key in doc:
            check(doc, path)
