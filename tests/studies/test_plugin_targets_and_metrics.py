"""A user's target and metric, in a folder outside the clone, fly in ``chasebench case-study`` and appear
in its outputs; a bad scenario file or metric is one line and exit status 2, with no output folder; an
edited plug-in is not resumed into the same table."""

import csv
import json
import os
import subprocess
from pathlib import Path

import pytest
from cli_scripts import ROOT, console

PLUGIN = '''
from dataclasses import dataclass

import numpy as np

from sim.targets.base import Target


@dataclass(frozen=True)
class DriftConfig:
    speed: float = 1.0


class Drift(Target):
    """Flies away from the chaser at a drawn speed."""

    Config = DriftConfig

    def __init__(self, speed):
        self.speed = speed

    @classmethod
    def draw(cls, config, rng):
        return cls(float(rng.uniform(0.5, 1.0)) * config.speed)

    def command(self, t, own, chaser):
        away = np.subtract(own.position, chaser.position)
        away = away / np.linalg.norm(away) * self.speed
        return (float(away[0]), float(away[1]), 0.0)


def top_speed(record):
    """The target's fastest speed over the episode (m/s)."""
    return float(np.linalg.norm(record.target_velocity, axis=1).max())


def final_gap(record):
    return float(record.distance[-1])
'''


def _console(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}  # this clone's code; the plug-in is found in cwd
    return subprocess.run(console(*args), capture_output=True, text=True, timeout=240, cwd=cwd, env=env)


@pytest.fixture()
def folder(tmp_path):
    assert ROOT not in tmp_path.parents
    (tmp_path / "my_targets.py").write_text(PLUGIN)
    (tmp_path / "drift.yaml").write_text("target: my_targets:Drift\nparameters: {speed: 2.0}\n")
    (tmp_path / "study.yaml").write_text("metrics: [my_targets:top_speed]\n")
    return tmp_path


def test_a_plugin_target_and_metrics_fly_in_a_case_study(folder):
    out = folder / "out"
    proc = _console("case-study", "--dist", "drift.yaml", "--controllers", "pid", "--episodes", "2",
                    "--perception", "projected", "--max-steps", "40", "--workers", "1", "--no-plots", "--quiet",
                    "--config", "study.yaml", "--metric", "my_targets:final_gap", "--out", str(out), cwd=folder)
    assert proc.returncode == 0, proc.stderr
    rows = list(csv.DictReader((out / "episodes.csv").open()))
    assert len(rows) == 2 and all(r["failed"] == "0" for r in rows), rows
    header = next(csv.reader((out / "episodes.csv").open()))
    assert header.index("top_speed") == header.index("act_p95_ms") + 1 and "final_gap" in header
    assert all(0.0 < float(r["top_speed"]) < 2.5 for r in rows)  # drawn at 1 to 2 m/s
    metrics = json.loads((out / "summary.json").read_text())["controllers"]["pid"]["metrics"]
    assert set(metrics["top_speed"]) == set(metrics["length"])  # the built-ins' statistics
    assert metrics["final_gap"]["n"] == 2


def test_resuming_after_a_plugin_changed_is_refused(folder):
    """Each plug-in's source is part of the fingerprint: episodes flown before and after an edit of the
    target or the metric would otherwise land in one table as if one study. The metric has a file of
    its own here, and only it is edited."""
    (folder / "my_metrics.py").write_text("def gap(record):\n    return float(record.distance[-1])\n")
    out = folder / "out"
    argv = ("case-study", "--dist", "drift.yaml", "--controllers", "pid", "--episodes", "1", "--perception",
            "projected", "--max-steps", "20", "--workers", "1", "--no-plots", "--quiet", "--metric",
            "my_metrics:gap", "--out", str(out))
    assert _console(*argv, cwd=folder).returncode == 0
    files = json.loads((out / "study.json").read_text())["files"]
    assert {str((folder / f).resolve()) for f in ("my_targets.py", "my_metrics.py")} <= set(files), files
    (folder / "my_metrics.py").write_text("def gap(record):\n    return 2.0 * float(record.distance[-1])\n")
    proc = _console(*argv, cwd=folder)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and "my_metrics.py" in proc.stderr and "pick another --out" in proc.stderr


PLUGIN_FORMS = """
import functools


class Policy:
    def __call__(self, record):
        return 0.0


def _logged(fn):
    @functools.wraps(fn)
    def wrapper(record):
        return fn(record)
    return wrapper


@_logged
def decorated(record):
    return 1.0
"""


def test_a_plugin_s_source_file_is_found_in_each_form_and_none_without_one(tmp_path, monkeypatch):
    """A class, a callable instance, a partial and a decorated function name their module's file; code
    with no file (made by exec), built-ins and chasebench's own classes name none (the latter count in
    the code version)."""
    import functools
    import importlib
    import math

    from controllers.pid import IbvsPid
    from studies.harness.provenance import plugin_source

    (tmp_path / "plugin_forms.py").write_text(PLUGIN_FORMS)
    monkeypatch.syspath_prepend(str(tmp_path))
    forms = importlib.import_module("plugin_forms")
    here = [(tmp_path / "plugin_forms.py").resolve()]
    for obj in (forms.Policy, forms.Policy(), forms.decorated, functools.partial(forms.decorated)):
        assert plugin_source(obj) == here, obj
    made: dict = {}
    exec("def typed(record):\n    return 0.0\n", made)
    for obj in (made["typed"], math.sqrt, IbvsPid):
        assert plugin_source(obj) == [], obj


@pytest.mark.parametrize("argv,needle", [
    (["--dist", "missing.yaml"], "distribution 'missing.yaml': no such scenario file"),
    (["--dist", "nowhere"], "unknown distribution 'nowhere': allowed nominal"),
    (["--dist", "broken.yaml"], "broken.yaml is not valid YAML at line 2"),
    (["--dist", "negative.yaml"], "parameters.speed_min=-2.0 is invalid: allowed a finite number > 0 m/s"),
    (["--dist", "nan.yaml"], "parameters.amp_mean"),
    (["--dist", "replay.yaml"], "path.csv line 3: t=0.0 is invalid: allowed a time after the previous row's"),
    (["--metric", "my_targets:nothing"], "module 'my_targets' has no 'nothing'"),
    (["--metric", "length"], "metric 'length' is invalid: allowed module:function"),
])
def test_bad_scenarios_and_metrics_are_one_line_and_exit_2(folder, argv, needle):
    (folder / "broken.yaml").write_text("target: [line\n")
    (folder / "negative.yaml").write_text("target: line\nparameters: {speed_min: -2}\n")
    (folder / "path.csv").write_text("t,x,y,z\n0,0,0,50\n0,1,0,50\n")
    (folder / "replay.yaml").write_text("target: replay\nparameters: {path: ./path.csv}\n")
    (folder / "nan.yaml").write_text("target: sine\nparameters: {amp_mean: .nan, amp_std: 1.0}\n")
    out = folder / "out"
    proc = _console("case-study", *argv, "--perception", "projected", "--episodes", "1", "--out", str(out),
                    cwd=folder)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert needle in proc.stderr, proc.stderr
    assert not out.exists()
