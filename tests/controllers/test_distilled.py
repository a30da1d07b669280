"""The distilled student: what it sees, that it flies what training trained, and its files refused when bad."""

import json
import os
import pickle
import subprocess
from pathlib import Path

import numpy as np
import pytest
import torch
from cli_scripts import command

from controllers.base import ControllerContext, Limits, Measurement
from controllers.distilled import SHIPPED_STUDENT, Distilled, DistilledConfig
from controllers.policy_file import CorruptPolicyError, PolicyError
from controllers.student_network import StudentCard, load_student
from controllers.student_observation import FEATURES, StudentObservation, StudentObservationConfig
from perception.box import BoundingBox
from perception.camera_model import CameraIntrinsics
from perception.weights_file import sha256_file
from studies.distill.network import StudentMlp, export
from studies.distill.recipe import DEFAULT_RECIPE, load_recipe

K = CameraIntrinsics.from_fov(320, 240, 90.0)
CONTEXT = ControllerContext(0.1, K, 5.0, Limits())


def _measurement(box: BoundingBox | None, rng: float | None = None, t: float = 0.0) -> Measurement:
    return Measurement(t, box, 1.0 if box else 0.0, "test", rng, (1.5, -3.0, 0.0), 2.0, K, 0.0, 0.1, -0.2)


def _student(path: Path, hidden: tuple[int, ...] = (16,), seed: int = 0) -> Path:
    """A small random student, exported as training exports one."""
    torch.manual_seed(seed)
    config = StudentObservationConfig(history=3)
    model = StudentMlp(config.size, hidden, "relu")
    n = config.size
    card = StudentCard(config, tuple(np.linspace(-0.1, 0.1, n)), tuple(np.linspace(0.5, 2.0, n)), "relu", hidden)
    export(model, card, path)
    return path


def test_features_are_normalised_image_coordinates_and_odometry():
    obs = StudentObservation(StudentObservationConfig(history=2), CONTEXT)
    # a box centred on the principal point, 32 px wide: u = v = 0, width 32 / fx
    row = obs.features(_measurement(BoundingBox(144, 100, 176, 140), rng=7.5))
    f = dict(zip(FEATURES, row, strict=True))
    assert f["u"] == pytest.approx(0.0) and f["v"] == pytest.approx(0.0)
    assert f["width"] == pytest.approx(32 / K.fx) and f["height"] == pytest.approx(40 / K.fy)
    assert (f["seen"], f["unseen_s"], f["ranged"]) == (1.0, 0.0, 1.0)
    assert f["range"] == pytest.approx(7.5 / 5.0)  # over d*
    assert (f["vx"], f["vy"]) == pytest.approx((0.5, -1.0))  # over the 3 m/s limits
    assert (f["roll"], f["pitch"]) == pytest.approx((0.1, -0.2))


def test_time_without_a_box_grows_to_its_cap():
    obs = StudentObservation(StudentObservationConfig(history=1, unseen_cap=0.25), CONTEXT)
    obs.features(_measurement(BoundingBox(0, 0, 10, 10)))
    seen = [obs.features(_measurement(None))[FEATURES.index("unseen_s")] for _ in range(4)]
    assert seen == pytest.approx([0.4, 0.8, 1.0, 1.0])  # 0.1 s a step over the 0.25 s cap


def test_the_history_is_oldest_first_and_the_first_row_fills_it():
    obs = StudentObservation(StudentObservationConfig(history=3), CONTEXT)
    first = obs.push(_measurement(BoundingBox(0, 0, 10, 10))).reshape(3, -1)
    assert (first == first[0]).all()
    second = obs.push(_measurement(None)).reshape(3, -1)
    assert second[-1][FEATURES.index("seen")] == 0.0 and second[0][FEATURES.index("seen")] == 1.0


def test_the_numpy_forward_is_the_trained_torch_network(tmp_path):
    path = _student(tmp_path / "s.pt", hidden=(32, 32))
    network = load_student(path)
    model = StudentMlp(network.card.observation.size, (32, 32), "relu")
    model.load_state_dict(torch.load(path, weights_only=True))
    x = np.random.default_rng(1).normal(size=(5, network.card.observation.size))
    z = (x - np.asarray(network.card.mean)) / np.asarray(network.card.std)
    with torch.no_grad():
        expected = model(torch.from_numpy(z).float()).numpy()
    assert np.allclose([network(row) for row in x], expected, atol=1e-5)


def test_act_is_a_finite_command_within_the_limits(tmp_path):
    ctl = Distilled(DistilledConfig(policy=str(_student(tmp_path / "s.pt"))))
    ctl.network.layers[-1][1][:] = [50.0, -50.0, 0.0, 50.0]  # a bias that saturates every axis
    ctl.reset(CONTEXT)
    cmd = ctl.act(_measurement(BoundingBox(0, 0, 10, 10)))
    assert cmd.is_finite()
    assert (cmd.vx, cmd.vy, cmd.yaw_rate) == pytest.approx((3.0, -3.0, Limits().yaw_rate))


def test_the_shipped_student_is_the_committed_recipes_chosen_iteration():
    """The recipe file regenerates the shipped weights: the card records that recipe and the choice."""
    card = json.loads(SHIPPED_STUDENT.with_suffix(".json").read_text())
    training = card["training"]
    assert training["expert"] == "oracle" and training["method"] == "DAgger"
    assert training["recipe"] == load_recipe(DEFAULT_RECIPE).to_json()
    assert training["iteration"] == training["selection"]["chosen"]
    assert sha256_file(SHIPPED_STUDENT) == card["weights_sha256"]
    assert Distilled().network.card.hidden == tuple(training["recipe"]["network"]["hidden"])


def _unsigned(path: Path) -> dict:
    """``path``'s card without its sha256 record, so the loader reaches the tensors of an edited file."""
    card = json.loads(path.with_suffix(".json").read_text())
    card.pop("weights_sha256")
    return card


def _bad_files(tmp_path: Path) -> dict[str, tuple[Path, type[Exception]]]:
    good = _student(tmp_path / "good.pt")
    cases: dict[str, tuple[Path, type[Exception]]] = {"missing": (tmp_path / "nothing.pt", PolicyError)}
    truncated = tmp_path / "truncated.pt"
    truncated.write_bytes(good.read_bytes()[:2000])
    card = json.loads(good.with_suffix(".json").read_text())
    truncated.with_suffix(".json").write_text(json.dumps(card))  # the card's sha256 is the whole file's
    cases["truncated"] = (truncated, CorruptPolicyError)
    wide = _student(tmp_path / "wide.pt", hidden=(16,))
    state = torch.load(wide, weights_only=True)
    state["linear1.weight"] = torch.zeros(6, 16)  # six outputs where a command has four
    state["linear1.bias"] = torch.zeros(6)
    torch.save(state, wide)
    wide_card = json.loads(wide.with_suffix(".json").read_text())
    wide_card.pop("weights_sha256")
    wide.with_suffix(".json").write_text(json.dumps(wide_card))
    cases["wrong shapes"] = (wide, PolicyError)
    for what, change in (("no bias", lambda st: st.pop("linear1.bias")),
                         ("bfloat16", lambda st: st.update({"linear0.weight": st["linear0.weight"].bfloat16()}))):
        odd = _student(tmp_path / f"{what.replace(' ', '_')}.pt")
        state = torch.load(odd, weights_only=True)
        change(state)
        torch.save(state, odd)
        odd.with_suffix(".json").write_text(json.dumps(_unsigned(odd)))
        cases[what] = (odd, PolicyError)
    narrow = _student(tmp_path / "narrow.pt", hidden=(16,))
    narrow_card = _unsigned(narrow)
    narrow_card["network"]["hidden"] = [32]  # the card's widths are not the weights'
    narrow.with_suffix(".json").write_text(json.dumps(narrow_card))
    cases["a card of other widths"] = (narrow, PolicyError)
    pickled = tmp_path / "pickled.pt"
    pickled.write_bytes(pickle.dumps((os.mkdir, (str(tmp_path / "pwned"),))))
    pickled.with_suffix(".json").write_text(json.dumps(wide_card))
    cases["a pickle"] = (pickled, PolicyError)
    return cases


def test_bad_policy_files_are_refused_by_the_library(tmp_path):
    for what, (path, error) in _bad_files(tmp_path).items():
        with pytest.raises(error) as info:
            Distilled(DistilledConfig(policy=str(path)))
        assert str(path) in str(info.value), what
    assert not (tmp_path / "pwned").exists()


def test_bad_policy_files_are_one_line_and_exit_2_in_a_study(tmp_path):
    for what, (path, _) in _bad_files(tmp_path).items():
        out = tmp_path / f"study_{what.replace(' ', '_')}"
        proc = subprocess.run(command("case_study.py", "--controllers", "distilled", "--episodes", "1",
                                      "--perception", "projected", "--set", f"distilled.policy={path}",
                                      "--out", str(out), "--quiet"), capture_output=True, text=True, timeout=120)
        lines = proc.stderr.strip().splitlines()
        assert proc.returncode == 2 and len(lines) == 1 and str(path) in lines[0], (what, proc.stderr)
        assert not out.exists(), what
    assert not (tmp_path / "pwned").exists()
