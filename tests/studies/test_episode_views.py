"""Episode views: a replay is the study's episode, the video is readable, plots survive early ends."""

import math
from pathlib import Path

import cv2
import numpy as np
import pytest
from cli_scripts import script
from forked_cli import run_many

from studies import StudySpec, run_study
from studies.figures.episode_plots import lost_steps, timeseries_figure, trajectory_figure
from studies.figures.episode_video import EpisodeVideo
from studies.harness import episode_log
from studies.harness.metrics import TIMING_METRICS
from studies.harness.replay import replay

ROOT = Path(__file__).resolve().parents[2]


def _same_metrics(a: dict, b: dict) -> None:
    for key in a:
        if key in TIMING_METRICS:
            continue  # wall-clock act() timings differ between runs by nature
        assert (math.isnan(a[key]) and math.isnan(b[key])) or a[key] == b[key], key


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    spec = StudySpec(controllers=("pid", "sample_controllers:Hover"), distribution="high_amp", episodes=2,
                     max_steps=120, seed=5, workers=1, save_episodes="worst")
    return run_study(spec, out, progress=False), out


def test_study_keeps_the_worst_episode_of_each_controller(study):
    res, out = study
    files = sorted(p.name for p in (out / "episodes").glob("*.npz"))
    assert len(files) == 2  # one per controller
    for name in res.spec.controllers:
        worst = min(res.of(name), key=lambda r: r.metrics["length"])
        log = episode_log.load(out / "episodes" / episode_log.file_name(name, worst.episode))
        assert log.steps == worst.metrics["length"]
        assert log.meta["seed"] == worst.seed


def test_replaying_a_study_episode_gives_the_metrics_the_study_recorded(study):
    res, _ = study
    for r in res.episodes:
        log = replay(r.controller, "high_amp", r.seed, "projected", 120)
        _same_metrics(r.metrics, log.meta["metrics"])
        assert log.meta["termination"] == r.termination


def test_video_has_one_readable_frame_per_step_and_the_reset(tmp_path):
    video = tmp_path / "ep.mp4"
    writer = EpisodeVideo(video)
    log = replay("pid", "nominal", 0, "projected", 25, observer=writer)
    writer.close()
    cap = cv2.VideoCapture(str(video))
    frames = []
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        frames.append(frame)
    cap.release()
    assert len(frames) == log.steps + 1 == 26
    assert frames[0].shape == (300, 400, 3)
    assert float(np.std(frames[-1])) > 5.0  # a rendered scene, not a blank frame
    assert not list(tmp_path.glob("*.tmp*"))  # the temporary file was renamed into place


def test_plots_are_written_for_an_episode_that_ends_early(tmp_path):
    log = replay("sample_controllers:Hover", "high_amp", 1, "projected", 1000)
    assert log.meta["termination"] == "lost" and log.steps < 1000
    assert len(lost_steps(log)) >= 1  # the loss is marked
    for path in (trajectory_figure(log, tmp_path / "t.png"), timeseries_figure(log, tmp_path / "s.png")):
        assert path.stat().st_size > 10_000


def test_episode_cli_plots_a_saved_log_and_rejects_a_corrupt_one(study, tmp_path):
    _, out = study
    saved = next((out / "episodes").glob("pid_*.npz"))
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"garbage")
    ok, proc = run_many([(script("episode.py"), ["--from", str(saved), "--out", str(tmp_path / "view")], ROOT),
                         (script("episode.py"), ["--from", str(bad)], ROOT)])
    assert ok.returncode == 0, ok.stderr
    assert (tmp_path / "view" / "timeseries.png").exists() and (tmp_path / "view" / "trajectory.png").exists()
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "unreadable" in proc.stderr
