"""Why an episode was lost: the target out of view through the final loss window is the controller's
loss, a visible target without a box is perception's; the CLI writes what it prints."""

import json
import subprocess

import numpy as np
import pytest
from cli_scripts import command

from studies.harness import episode_log
from studies.harness.episode_log import ARRAY_SHAPES, EpisodeLog
from studies.harness.loss_cause import KEPT, LEFT_VIEW, MISSED, account
from studies.harness.replay import replay
from studies.tools.why_lost import default_label

LOST_STEPS = 25


def _log(in_view: list[bool], boxed: list[bool], termination: str) -> EpisodeLog:
    """A log of ``len(in_view)`` control steps after the reset row (which is in view and boxed)."""
    n = len(in_view) + 1
    arrays = {k: np.zeros((n, *w)) for k, w in ARRAY_SHAPES.items()}
    arrays["in_view"] = np.array([True, *in_view])
    arrays["source"] = np.array(["yolo", *("kcf" if b else "none" for b in boxed)])
    meta = {"controller": "pid", "episode": 0, "seed": 7, "termination": termination, "lost_steps": LOST_STEPS}
    return EpisodeLog(meta, arrays)


def test_a_target_that_leaves_the_view_is_the_controllers_loss():
    # 40 steps in view and boxed, 5 boxed out of view (an estimate carried on), then 25 with nothing
    in_view = [True] * 40 + [False] * 30
    boxed = [True] * 45 + [False] * 25
    a = account(_log(in_view, boxed, "lost"))
    assert (a.steps, a.in_view, a.missed, a.carried, a.visible_at_loss) == (70, 40, 0, 5, 0)
    assert (a.last_in_view, a.longest_miss) == (40, 0)
    assert a.cause == LEFT_VIEW


def test_a_visible_target_without_a_box_is_perceptions_loss():
    # the target stays in view; the boxes stop for the final 25 steps, 3 of which it is still in view
    in_view = [True] * 48 + [False] * 22
    boxed = [True] * 45 + [False] * 25
    a = account(_log(in_view, boxed, "lost"))
    assert (a.missed, a.visible_at_loss, a.longest_miss, a.last_in_view) == (3, 3, 3, 48)
    assert a.cause == MISSED


def test_an_episode_flown_to_the_end_is_kept_whatever_it_missed():
    in_view = [True] * 60
    boxed = [True] * 20 + [False, True] * 5 + [False] * 30
    a = account(_log(in_view, boxed, "max_steps"))
    assert (a.missed, a.longest_miss, a.visible_at_loss, a.cause) == (35, 30, 0, KEPT)


def test_box_errors_count_only_boxes_with_the_target_in_view():
    # 10 boxed steps in view: 8 exact, one 3-4-5 px off, one 30 px off; a box out of view is not scored
    log = _log([True] * 10 + [False], [True] * 11, "max_steps")
    log.arrays["box"][1:, :] = log.arrays["true_box"][1:, :] = [100.0, 100.0, 120.0, 120.0]
    log.arrays["box"][9] += [3.0, 4.0, 3.0, 4.0]
    log.arrays["box"][10] += [30.0, 0.0, 30.0, 0.0]
    log.arrays["box"][11] += [500.0, 0.0, 500.0, 0.0]
    a = account(log)
    assert (a.boxed_in_view, a.box_error_sq, a.far_boxes) == (10, 25.0 + 900.0, 1)


def test_a_hovering_chaser_loses_a_high_amp_target_by_letting_it_leave_the_view():
    # a real replay: the Hover sample controller never moves, so the target flies out of the image
    log = replay("sample_controllers:Hover", "high_amp", 5, "projected", 400)
    a = account(log)
    assert log.meta["termination"] == "lost"
    assert a.cause == LEFT_VIEW and a.visible_at_loss == 0
    assert a.steps == log.meta["metrics"]["length"]
    assert a.in_view == round(log.meta["metrics"]["in_view_fraction"] * a.steps)


def test_the_cli_prints_and_writes_one_row_per_log(tmp_path):
    paths = []
    for name, (in_view, boxed, end) in {"gone": ([True] * 40 + [False] * 30, [True] * 45 + [False] * 25, "lost"),
                                        "kept": ([True] * 60, [True] * 60, "max_steps")}.items():
        log = _log(in_view, boxed, end)
        log.meta.update({"format": episode_log.FORMAT, "metrics": {}, "maneuver": {}, "desired_distance": 8.0,
                         "dt": 0.1, "max_steps": 1000, "image_size": [4, 3]})
        paths.append(episode_log.save(tmp_path / name / "episode.npz", log))
    out = tmp_path / "out"
    proc = subprocess.run(command("tools/why_lost.py", *map(str, paths), "--out", str(out)), capture_output=True,
                          text=True, check=True)
    rows = json.loads((out / "why_lost.json").read_text())
    assert [(r["label"], r["cause"]) for r in rows] == [("gone", LEFT_VIEW), ("kept", KEPT)]
    assert (out / "why_lost.md").read_text() == proc.stdout
    summary, episodes = proc.stdout.split("\n\n")
    assert summary.splitlines()[2:] == ["| gone | 1 | 0 | 1 | 0 | 0 of 40 (0 %) | 0 | 0 px | 0 (0 %) |",
                                        "| kept | 1 | 1 | 0 | 0 | 0 of 60 (0 %) | 0 | 0 px | 0 (0 %) |"]
    assert episodes.count("\n") == 4  # header, rule, two rows


def test_a_log_a_study_kept_is_labelled_by_its_study(tmp_path):
    assert default_label(tmp_path / "default" / "episodes" / "mpc_ep019.npz") == "default"
    assert default_label(tmp_path / "ep23" / "episode.npz") == "ep23"


@pytest.mark.parametrize("labels", [["a"], ["a", "b", "c"]])
def test_labels_must_name_every_log_or_none(tmp_path, labels):
    args = [str(tmp_path / "x.npz"), str(tmp_path / "y.npz")]
    for label in labels:
        args += ["--label", label]
    proc = subprocess.run(command("tools/why_lost.py", *args), capture_output=True, text=True)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert f"--label was given {len(labels)} times for 2 logs" in proc.stderr
