"""Generated detector labels agree with the camera projection; manifests count what was written."""

import csv
import json

import numpy as np

from sim.datasets import (
    EvalSetConfig,
    RenderRig,
    TrainSetConfig,
    generate_evaluation_set,
    generate_training_set,
    look_rotation,
    mask_label,
)


def test_training_labels_match_projection_and_manifest(tmp_path):
    manifest = generate_training_set(tmp_path, TrainSetConfig(frames=30, scenes=1, seed=5))
    rows = list(csv.DictReader((tmp_path / "labels.csv").open()))
    assert manifest["frames"] == len(rows) == 30
    assert manifest["with_target"] == sum(r["present"] == "1" for r in rows)
    assert json.loads((tmp_path / "manifest.json").read_text())["seed"] == 5
    for r in rows:
        assert (tmp_path / "images" / r["image"]).is_file()
        assert (tmp_path / "masks" / r["image"]).is_file() == (r["present"] == "1")


def test_mask_box_agrees_with_projected_box():
    """The mask box lies inside the projected one, to 1.5 px (a pixel is drawn where geometry covers its
    centre) and misses at most 2.5 px at an end: rotor discs seen edge-on taper to sub-pixel
    slivers there (2.15 px the worst seen). Within 12 m; farther, whole rims drop out."""
    rig = RenderRig()
    rig.new_scene(np.random.default_rng(0))
    rng = np.random.default_rng(1)
    checked = 0
    for _ in range(20):
        cam = np.array([0.0, 0.0, 40.0])
        target = cam + np.array([rng.uniform(5, 12), rng.uniform(-3, 3), rng.uniform(-2, 2)])
        r_wc = look_rotation(np.array([1.0, 0.0, 0.0]), roll=rng.uniform(-0.3, 0.3))
        yaw = rng.uniform(0, 6.28)
        rot = np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0], [0, 0, 1]])
        frame, view = rig.shot(cam, r_wc, target, rot)
        box, mask = mask_label(frame, rig.target)
        if view.box is None or view.inside_fraction < 1 or view.visible_fraction < 1:
            continue
        got, want = np.array(box.as_tuple()), np.array(view.box.as_tuple())
        np.testing.assert_allclose(got, want, atol=2.5)
        assert np.all(got[:2] >= want[:2] - 1.5) and np.all(got[2:] <= want[2:] + 1.5)
        assert mask.sum() > 10
        checked += 1
    assert checked >= 15
    rig.close()


def test_evaluation_sequences_cover_maneuvers_and_backgrounds(tmp_path):
    manifest = generate_evaluation_set(tmp_path, EvalSetConfig(sequences_per_case=1, frames_per_sequence=5))
    rows = list(csv.DictReader((tmp_path / "labels.csv").open()))
    sequences = {r["sequence"] for r in rows}
    assert len(sequences) == 8 and manifest["frames"] == 40
    assert {s.split("_")[0] for s in sequences} == {"line", "sine", "circle", "random"}
    assert {s.split("_")[1] for s in sequences} == {"plain", "complex"}
