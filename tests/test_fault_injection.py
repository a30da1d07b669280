"""The fault probe's defects stay fixed: corrupt weights are refused, a worker that dies fails only its
episode (one worker or two) and the study finishes with exit status 4, a resume does not die on it
again, non-finite config values are refused by name, a cut-short results file is one line, and a
plugin whose constructor raises stops the study before it starts.

Everything runs on projected perception with a few steps; the command lines run through
``forked_cli`` (one warm interpreter forks a process per call), so the module takes seconds.
"""

from __future__ import annotations

import dataclasses
import importlib
import json
import math
import os
import pkgutil
import shutil
import sys
import types
import typing
import zipfile
from pathlib import Path

import pytest
from cli_scripts import script
from fault_plugin_base import ON_SEED_1
from forked_cli import run_many

from controllers.policy_file import PolicyError
from controllers.ppo import SHIPPED_POLICY, PpoConfig, PpoPolicy
from controllers.typed_config import ConfigError, from_dict
from perception.detector import WeightsError
from perception.weights_file import sha256_file
from perception.yolo import DEFAULT_WEIGHTS, load_model
from studies import StudySpec, run_study

ROOT = Path(__file__).resolve().parents[1]
PLUGINS = '''
import os
import signal

from controllers.base import Controller, VelocityCommand
''' + ON_SEED_1 + '''


class ExitsOnSeed1(_OnSeed1):
    name = "exits"

    def fault(self):
        os._exit(0)  # no Python handler runs: the process just ends


class KillsItsWorkerOnSeed1(_OnSeed1):
    name = "kills"

    def fault(self):
        os.kill(os.getpid(), signal.SIGKILL)  # as the OOM killer would


class RaisesInConstructor(Controller):
    name = "raises"

    def __init__(self, config=None):
        raise RuntimeError("no licence for the solver")

    def act(self, measurement):
        return VelocityCommand()
'''
QUICK = ["--episodes", "3", "--max-steps", "8", "--quiet", "--no-plots"]


@pytest.fixture(scope="module")
def plugins(tmp_path_factory) -> Path:
    """A folder holding ``fault_probe_plugins.py``, importable here and in spawned workers."""
    folder = tmp_path_factory.mktemp("plugins")
    (folder / "fault_probe_plugins.py").write_text(PLUGINS)
    sys.path.insert(0, str(folder))
    yield folder
    sys.path.remove(str(folder))
    sys.modules.pop("fault_probe_plugins", None)


def _flipped(source: Path, dest: Path, n: int, card: bool = True) -> Path:
    """A copy of ``source`` with ``n`` bytes inverted in its middle (its card copied beside it)."""
    data = bytearray(source.read_bytes())
    middle = len(data) // 2
    data[middle:middle + n] = bytes(b ^ 0xFF for b in data[middle:middle + n])
    dest.write_bytes(bytes(data))
    if card:
        shutil.copy(source.with_suffix(".json"), dest.with_suffix(".json"))
    return dest


def _without_digest(card: Path) -> None:
    """The card as written before cards kept their weights' sha256: the archive's CRCs still guard."""
    data = json.loads(card.read_text())
    data.pop("weights_sha256", None)
    card.write_text(json.dumps(data))


# ---------------------------------------------------------------------------------------- weights
def test_a_policy_with_flipped_bytes_is_refused_naming_the_file(tmp_path):
    bad = _flipped(SHIPPED_POLICY, tmp_path / "policy.pt", 200)
    with pytest.raises(PolicyError, match=f"{bad} is corrupt or not the one its model card describes"):
        PpoPolicy(PpoConfig(policy=str(bad)))
    _without_digest(bad.with_suffix(".json"))  # without the card's sha256, the CRC check still refuses it
    with pytest.raises(PolicyError, match=f"{bad} is corrupt: its archive entry .* fails its CRC check"):
        PpoPolicy(PpoConfig(policy=str(bad)))


def test_detector_weights_with_flipped_bytes_are_refused_naming_the_file(tmp_path):
    bad = _flipped(DEFAULT_WEIGHTS, tmp_path / "yolo.pt", 64)
    with pytest.raises(WeightsError, match=f"{bad} is corrupt or not the one its model card describes"):
        load_model(bad)
    bare = _flipped(DEFAULT_WEIGHTS, tmp_path / "bare.pt", 64, card=False)
    with pytest.raises(WeightsError, match=f"{bare} is corrupt: its archive entry .* fails its CRC check"):
        load_model(bare)


def test_the_shipped_cards_record_their_weights_sha256():
    import hashlib

    for weights in (SHIPPED_POLICY, DEFAULT_WEIGHTS):
        card = json.loads(weights.with_suffix(".json").read_text())
        assert card["weights_sha256"] == hashlib.sha256(weights.read_bytes()).hexdigest(), weights


@pytest.mark.parametrize("digest", ["abc", 12, "g" * 64])
def test_a_card_whose_sha256_is_not_64_hex_digits_is_refused_for_policies_and_detectors(tmp_path, digest):
    for source, error, load in ((SHIPPED_POLICY, PolicyError, lambda p: PpoPolicy(PpoConfig(policy=str(p)))),
                                (DEFAULT_WEIGHTS, WeightsError, load_model)):
        weights = tmp_path / source.name
        shutil.copy(source, weights)
        card = json.loads(source.with_suffix(".json").read_text())
        weights.with_suffix(".json").write_text(json.dumps({**card, "weights_sha256": digest}))
        with pytest.raises(error, match=rf"weights_sha256={digest!r} is invalid: allowed 64 hex digits"):
            load(weights)


def test_a_policy_load_reads_the_archive_crcs_once(monkeypatch):
    tested = []
    testzip = zipfile.ZipFile.testzip
    monkeypatch.setattr(zipfile.ZipFile, "testzip", lambda self: tested.append(self.filename) or testzip(self))
    PpoPolicy(PpoConfig(policy=str(SHIPPED_POLICY)))
    assert tested == [str(SHIPPED_POLICY)]


def test_a_detector_card_is_written_whole_or_not_at_all(tmp_path, monkeypatch):
    from studies.training.detector_training import write_model_card

    weights = tmp_path / "yolo.pt"
    shutil.copy(DEFAULT_WEIGHTS, weights)
    write_model_card(weights.with_suffix(".json"), {"seed": 1})
    assert json.loads(weights.with_suffix(".json").read_text())["weights_sha256"] == sha256_file(weights)
    load_model(weights)

    def interrupted(*args: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_model_card(weights.with_suffix(".json"), {"seed": 2})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["yolo.json", "yolo.pt"]  # no temporary file left
    assert json.loads(weights.with_suffix(".json").read_text())["seed"] == 1


# -------------------------------------------------------------------------------- float configs
def _config_classes() -> list[type]:
    """Every dataclass of the project whose fields all have defaults: the typed configs."""
    found: dict[str, type] = {}
    for package in ("controllers", "perception", "sim", "studies"):
        root = importlib.import_module(package)
        for info in pkgutil.walk_packages(root.__path__, f"{package}."):
            try:
                module = importlib.import_module(info.name)
            except ImportError:  # an optional dependency (ray, ultralytics, onnxruntime) not installed
                continue
            for value in vars(module).values():
                if (isinstance(value, type) and dataclasses.is_dataclass(value) and value.__module__ == info.name
                        and all(f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING
                                for f in dataclasses.fields(value))):
                    found[f"{value.__module__}.{value.__qualname__}"] = value
    return [found[k] for k in sorted(found)]


def _float_paths(cls: type, prefix: tuple[str, ...] = (), depth: int = 0) -> list[tuple[tuple[str, ...], object]]:
    """(dotted path, a NaN value of the field's shape) for every float field, nested configs included."""
    out: list[tuple[tuple[str, ...], object]] = []
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        tp = hints[f.name]
        if typing.get_origin(tp) in (typing.Union, types.UnionType):  # float | None: the float
            tp = next((a for a in typing.get_args(tp) if a is not type(None)), tp)
        args = typing.get_args(tp)
        if tp is float:
            out.append(((*prefix, f.name), math.nan))
        elif typing.get_origin(tp) in (tuple, list) and float in args:  # NaN in the first item
            out.append(((*prefix, f.name), [math.nan] * (1 if Ellipsis in args or not args else len(args))))
        elif dataclasses.is_dataclass(tp) and isinstance(tp, type) and depth < 4:
            out += _float_paths(tp, (*prefix, f.name), depth + 1)
    return out


def _nested(path: tuple[str, ...], value: object) -> dict:
    node: object = value
    for part in reversed(path):
        node = {part: node}
    return node  # type: ignore[return-value]


def test_nan_is_refused_in_every_float_field_of_every_config_by_its_dotted_name():
    classes = _config_classes()
    names = {c.__name__ for c in classes}
    assert {"EnvConfig", "StudySpec", "PidConfig", "WindConfig", "ScenarioConfig"} <= names, names
    checked = 0
    for cls in classes:
        for path, nan in _float_paths(cls):
            dotted = "cfg." + ".".join(path)
            with pytest.raises(ConfigError, match=rf"^{dotted}(\[0\])?=nan is invalid"):
                from_dict(cls, _nested(path, nan), "cfg")
            checked += 1
    assert checked > 60  # the env's, the controllers', the study's and the trainers' float fields


VALUES = {"VelocityCommand", "RewardTerms"}  # a step's command and reward, not configs: the env checks them


def _non_finite(cls: type, bad: float) -> dict[str, object]:
    """Each top-level float field of ``cls`` -> ``bad`` in that field's shape (every item of a list)."""
    out: dict[str, object] = {}
    for path, nan in _float_paths(cls):
        if len(path) == 1:
            out[path[0]] = [bad] * len(nan) if isinstance(nan, list) else bad
    return out


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_every_config_refuses_non_finite_floats_however_it_is_built(bad):
    classes = [c for c in _config_classes() if c.__name__ not in VALUES]
    checked = 0
    for cls in classes:
        default = cls()
        for name, value in _non_finite(cls, bad).items():
            shown = rf"({cls.__name__}\.)?{name}(\[0\])?={bad!r}"  # StudySpec's budget: its own check
            built = tuple(value) if isinstance(getattr(default, name), tuple) else value
            with pytest.raises(ValueError, match=rf"^{shown} is invalid: allowed"):
                dataclasses.replace(default, **{name: built})
            with pytest.raises(ValueError, match=rf"^{shown} is invalid"):
                cls(**{name: built})
            with pytest.raises(ConfigError, match=rf"^cfg\.{name}(\[0\])?={bad!r} is invalid"):
                from_dict(cls, {name: value}, "cfg")
            checked += 1
    assert checked > 150  # the env's, the controllers', the perception's, the study's and the trainers'


@pytest.mark.parametrize("key, value", [("wind.sigma_xy", math.nan), ("scenario.desired_distance", math.inf),
                                        ("scenario.range_noise", math.nan), ("camera.hfov_deg", math.nan)])
def test_non_finite_env_values_are_refused_by_the_study(key, value):
    section, name = key.split(".")
    with pytest.raises(ConfigError, match=rf"^env\.{key}=(nan|inf) is invalid"):
        StudySpec(env={section: {name: value}})


@pytest.mark.parametrize("budget", [True, False, math.inf, math.nan, 0, -1.0, "1"])
def test_a_step_budget_is_a_finite_number_of_seconds_above_0_not_a_bool(budget):
    with pytest.raises(ConfigError, match=rf"^step_budget_s={budget!r} is invalid: allowed > 0 seconds"):
        StudySpec(step_budget_s=budget)


# ---------------------------------------------------------------------------------- command lines
@pytest.fixture(scope="module")
def study(plugins, tmp_path_factory) -> Path:
    """A finished two-episode study folder, to damage copies of."""
    out = tmp_path_factory.mktemp("study")
    run_study(StudySpec(controllers=("pid",), episodes=2, max_steps=8, workers=1), out, progress=False)
    return out


@pytest.fixture(scope="module")
def runs(plugins, study, tmp_path_factory):
    """Every command line below, run once in order: name -> (result, its --out)."""
    d = tmp_path_factory.mktemp("runs")
    policy = _flipped(SHIPPED_POLICY, d / "flipped_policy.pt", 200)
    detector = _flipped(DEFAULT_WEIGHTS, d / "flipped_yolo.pt", 64)
    cut = d / "cut"
    shutil.copytree(study, cut)
    text = (cut / "episodes.csv").read_text()
    (cut / "episodes.csv").write_text(text[: text.rindex("\n", 0, len(text) - 1) + 30])  # mid-row
    garbled = d / "garbled"
    shutil.copytree(study, garbled)
    rows = (garbled / "episodes.csv").read_text().splitlines()
    cells = rows[2].split(",")
    cells[8] = "abc"  # mean_range_error of the second episode
    rows[2] = ",".join(cells)
    (garbled / "episodes.csv").write_text("\n".join(rows) + "\n")
    fingerprint = d / "fingerprint"
    shutil.copytree(study, fingerprint)
    (fingerprint / "study.json").write_text((fingerprint / "study.json").read_text()[:40])
    case = ["--controllers", "pid"]
    calls = {
        "policy": ["--controllers", "ppo", "--set", f"ppo.policy={policy}"],
        "detector": ["--perception", "yolo", "--set", f"env.detector.weights={detector}", *case],
        "missing_policy": ["--controllers", "ppo", "--set", f"ppo.policy={d / 'nope.pt'}"],
        "sigma_nan": [*case, "--set", "env.wind.sigma_xy=.nan"],
        "distance_inf": [*case, "--set", "env.scenario.desired_distance=.inf"],
        "range_noise_nan": [*case, "--set", "env.scenario.range_noise=.nan"],
        "pid_nan": [*case, "--set", "pid.k_psi=.nan"],
        "budget_inf": [*case, "--step-budget", "inf"],
        "budget_nan": [*case, "--step-budget", "nan"],
        "constructor": ["--controllers", "pid,fault_probe_plugins:RaisesInConstructor"],
        "exit_1": ["--controllers", "pid,fault_probe_plugins:ExitsOnSeed1", "--workers", "1"],
        "exit_2": ["--controllers", "pid,fault_probe_plugins:ExitsOnSeed1", "--workers", "2"],
        "kill": ["--controllers", "fault_probe_plugins:KillsItsWorkerOnSeed1", "--workers", "1"],
    }
    outs = {name: d / name for name in calls}
    projected = ["--perception", "projected"]
    order = [(name, script("case_study.py"), [*projected, *argv, *QUICK, "--out", str(outs[name])])
             for name, argv in calls.items()]  # the detector's call asks for yolo after the default
    for name, extra in (("kill_resume", []), ("kill_retry", ["--retry-failed"])):
        order.append((name, script("case_study.py"), [*projected, *calls["kill"], *QUICK, *extra, "--out",
                                                      str(outs["kill"])]))
        outs[name] = outs["kill"]
    for name, folder in (("cut", cut), ("garbled", garbled)):
        order.append((name, script("summarize_study.py"), [str(folder), "--no-plots"]))
        outs[name] = folder
    order.append(("fingerprint", script("case_study.py"), [*case, "--episodes", "2", "--max-steps", "8", "--perception",
                                                           "projected", "--workers", "1", "--quiet", "--no-plots",
                                                           "--out", str(fingerprint)]))
    outs["fingerprint"] = fingerprint
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(plugins), str(ROOT)])}
    results = run_many([(path, argv, d) for _, path, argv in order], env=env, timeout=120)
    return {name: (proc, outs[name]) for (name, _, _), proc in zip(order, results, strict=True)}


def _one_line(proc, code: int, *needles: str) -> None:
    assert proc.returncode == code, (proc.returncode, proc.stderr)
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr, proc.stderr
    for needle in needles:
        assert needle in proc.stderr, proc.stderr


@pytest.mark.parametrize("name, needles", [
    ("policy", ["flipped_policy.pt is corrupt"]),
    ("detector", ["flipped_yolo.pt is corrupt"]),
    ("missing_policy", ["policy", "nope.pt does not exist"]),
    ("sigma_nan", ["env.wind.sigma_xy=nan is invalid"]),
    ("distance_inf", ["env.scenario.desired_distance=inf is invalid"]),
    ("range_noise_nan", ["env.scenario.range_noise=nan is invalid"]),
    ("pid_nan", ["pid.k_psi=nan is invalid"]),
    ("budget_inf", ["step_budget_s=inf is invalid", "--step-budget"]),
    ("budget_nan", ["step_budget_s=nan is invalid", "--step-budget"]),
    ("constructor", ["fault_probe_plugins:RaisesInConstructor", "RuntimeError: no licence for the solver"]),
])
def test_refused_before_any_episode_runs_with_one_line_and_exit_2(runs, name, needles):
    proc, out = runs[name]
    _one_line(proc, 2, *needles)
    assert "nope.json" not in proc.stderr  # a missing policy is reported as such, not as a missing card
    assert not (out / "episodes.jsonl").exists()  # no episode ran


@pytest.mark.parametrize("name", ["exit_1", "exit_2"])
def test_a_worker_that_exits_fails_its_episode_and_the_study_finishes_with_status_4(runs, name):
    proc, out = runs[name]
    _one_line(proc, 4, "1 of 6 episodes failed", "WorkerDied")
    rows = (out / "episodes.csv").read_text().splitlines()
    assert len(rows) == 7  # header + every episode, the five others finished
    died = [r for r in rows if "WorkerDied" in r]
    assert len(died) == 1 and "fault_probe_plugins:ExitsOnSeed1,1,1," in died[0]
    assert "exited with status 0" in died[0]
    summary = json.loads((out / "summary.json").read_text())["controllers"]
    assert summary["fault_probe_plugins:ExitsOnSeed1"]["failures"] == {"WorkerDied": 1}
    assert summary["pid"]["failed"] == 0


def test_a_worker_killed_on_one_episode_is_recorded_and_the_resume_finishes(runs):
    """Defect 3: the episode that kills its worker used to kill every resume too."""
    first, out = runs["kill"]
    _one_line(first, 4, "1 of 3 episodes failed", "--retry-failed")
    assert "killed by SIGKILL" in (out / "episodes.csv").read_text()
    again, _ = runs["kill_resume"]
    _one_line(again, 4, "1 of 3 episodes failed")  # finishes: the failed episode is not run again
    assert "resumed: 3 episodes" in again.stdout
    retry, _ = runs["kill_retry"]  # asked to, it runs the failed episode again (which dies again)
    _one_line(retry, 4, "1 of 3 episodes failed")
    assert "resumed: 2 episodes" in retry.stdout
    lines = [json.loads(line) for line in (out / "episodes.jsonl").read_text().splitlines()]
    assert [(r["episode"], r["failed"]) for r in lines[3:]] == [(1, True)]  # one more line: the retried episode


@pytest.mark.parametrize("name, needles", [
    ("cut", ["cut/episodes.csv line 3", "cut short"]),
    ("garbled", ["garbled/episodes.csv line 3, column", "'abc' is not a number"]),
    ("fingerprint", ["fingerprint/study.json is not valid JSON", "cut short"]),
])
def test_a_damaged_results_file_is_one_line_naming_the_file_and_the_row(runs, name, needles):
    proc, _ = runs[name]
    _one_line(proc, 2, *needles)
