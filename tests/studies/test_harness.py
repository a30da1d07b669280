"""run_study: outputs, pairing, independence from the worker count, and faulty controllers."""

import csv
import json

import pytest

from studies import StudySpec, run_study
from studies.figures.box_plots import study_box_plots
from studies.harness.metrics import TIMING_METRICS


def _rows(path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


def test_user_controller_runs_next_to_pid_and_outputs_are_written(tmp_path):
    spec = StudySpec(controllers=("pid", "sample_controllers:Hover"), episodes=2, max_steps=80, workers=1)
    res = run_study(spec, tmp_path, progress=False)
    rows = _rows(tmp_path / "episodes.csv")
    assert [(r["controller"], r["episode"]) for r in rows] == [
        ("pid", "0"), ("pid", "1"), ("sample_controllers:Hover", "0"), ("sample_controllers:Hover", "1")]
    # paired: episode i has the same seed and maneuver for every controller
    for i in ("0", "1"):
        a, b = [r for r in rows if r["episode"] == i]
        assert (a["seed"], a["amplitude"], a["frequency"], a["plane"]) == (
            b["seed"], b["amplitude"], b["frequency"], b["plane"])
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert set(summary["controllers"]) == {"pid", "sample_controllers:Hover"}
    assert [(c["a"], c["b"]) for c in summary["comparisons"]] == [("pid", "sample_controllers:Hover")]
    assert summary["controllers"]["pid"]["metrics"]["length"]["n"] == 2
    assert not list(tmp_path.glob("*.png"))  # the harness is headless: the command lines draw
    study_box_plots(res.episodes, spec.controllers, "t", tmp_path, 8.0)
    for name in ("box_length", "box_distance"):
        assert (tmp_path / f"{name}.png").stat().st_size > 1000
        assert (tmp_path / f"{name}.pdf").stat().st_size > 1000
    assert "controllers:" in (tmp_path / "config.yaml").read_text()
    assert res.of("pid")[0].metrics["length"] > 0


def test_results_do_not_depend_on_worker_count(tmp_path):
    spec = dict(controllers=("pid",), episodes=3, max_steps=60, distribution="high_amp")
    run_study(StudySpec(**spec, workers=1), tmp_path / "one", progress=False)
    run_study(StudySpec(**spec, workers=2), tmp_path / "two", progress=False)
    one, two = _rows(tmp_path / "one" / "episodes.csv"), _rows(tmp_path / "two" / "episodes.csv")
    for row in one + two:
        for key in TIMING_METRICS:
            row.pop(key)
    assert one == two


def test_faulty_controllers_fail_their_episodes_and_the_study_goes_on(tmp_path):
    spec = StudySpec(controllers=("sample_controllers:RaisesAtStep5", "sample_controllers:NanAtStep3", "pid"),
                     episodes=2, max_steps=40, workers=1)
    res = run_study(spec, tmp_path, progress=False)
    raiser, nan, pid = res.of(spec.controllers[0]), res.of(spec.controllers[1]), res.of("pid")
    assert all(r.failed and "sensor fusion diverged" in r.error for r in raiser)
    assert all(r.metrics["length"] == 4 for r in raiser)
    assert all(r.failed and "finite" in r.error for r in nan)
    assert all(not r.failed for r in pid)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["controllers"][spec.controllers[0]]["failed"] == 2
    assert summary["controllers"]["pid"]["failed"] == 0
    rows = _rows(tmp_path / "episodes.csv")
    assert len(rows) == 6 and sum(r["failed"] == "1" for r in rows) == 4


def test_spec_refuses_bad_values():
    from controllers.typed_config import ConfigError

    with pytest.raises(ConfigError, match="episodes=-1"):
        StudySpec(episodes=-1)
    with pytest.raises(ConfigError, match="allowed nominal"):
        StudySpec(distribution="wild")
    with pytest.raises(ConfigError, match="unknown config key env.wind.gusty"):
        StudySpec(env={"wind": {"gusty": True}})
    with pytest.raises(ConfigError, match="use --max-steps instead"):
        StudySpec(env={"scenario": {"max_steps": 10}})
    with pytest.raises(ConfigError, match="use --perception instead"):
        StudySpec(env={"perception": "yolo"})
