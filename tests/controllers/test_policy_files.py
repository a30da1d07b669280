"""Opening a policy file cannot run code: pickle payloads in an SB3 zip stay inert or are refused."""

import base64
import hashlib
import io
import json
import os
import pickle
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
import torch
from cli_scripts import command

from controllers.base import ControllerContext
from controllers.policy_file import PolicyError, read_state_dict
from controllers.ppo import SHIPPED_POLICY, PpoConfig, PpoPolicy
from sim import ActiveTrackingEnv


class _Payload:
    """Unpickling this creates ``marker``: proof that a loader ran code from the file."""

    def __init__(self, marker: Path) -> None:
        self.marker = str(marker)

    def __reduce__(self):
        return os.mkdir, (self.marker,)


def _sb3_zip(path: Path, marker: Path, payload_in: str) -> Path:
    """An SB3-shaped zip of the shipped weights, a pickle payload in ``data`` (as SB3 serialises its
    objects: base64 in JSON) or in ``policy.pth``, and the shipped card beside it."""
    weights = io.BytesIO()
    torch.save(read_state_dict(SHIPPED_POLICY), weights)
    evil = base64.b64encode(pickle.dumps(_Payload(marker))).decode()
    data = {"observation_space": {":type:": "<class 'gymnasium.spaces.box.Box'>", ":serialized:": evil}}
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("data", json.dumps(data))
        z.writestr("policy.pth", pickle.dumps(_Payload(marker)) if payload_in == "policy.pth" else weights.getvalue())
    _card_for(path)
    return path


def _card_for(path: Path) -> None:
    """The shipped card beside ``path``, recording ``path``'s sha256 (a card describes its own weights)."""
    card = json.loads(SHIPPED_POLICY.with_suffix(".json").read_text())
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    path.with_suffix(".json").write_text(json.dumps({**card, "weights_sha256": digest}))


def test_a_payload_in_data_stays_inert_and_the_weights_load(tmp_path):
    marker = tmp_path / "pwned"
    policy = PpoPolicy(PpoConfig(policy=str(_sb3_zip(tmp_path / "evil.zip", marker, "data"))))
    shipped = PpoPolicy()
    assert not marker.exists()
    obs = np.random.default_rng(0).normal(size=45).astype(np.float32)
    np.testing.assert_array_equal(policy.logits(obs), shipped.logits(obs))  # the zip's weights, nothing else


@pytest.mark.filterwarnings("ignore:Detected pickle protocol")  # torch's note on the crafted file, expected
def test_a_payload_in_the_weights_is_refused(tmp_path):
    marker = tmp_path / "pwned"
    with pytest.raises(PolicyError, match="holds no readable weights"):
        PpoPolicy(PpoConfig(policy=str(_sb3_zip(tmp_path / "evil.zip", marker, "policy.pth"))))
    (tmp_path / "evil.pt").write_bytes(pickle.dumps(_Payload(marker)))
    _card_for(tmp_path / "evil.pt")
    with pytest.raises(PolicyError, match="holds no readable weights"):
        PpoPolicy(PpoConfig(policy=str(tmp_path / "evil.pt")))
    assert not marker.exists()


def test_the_study_command_line_runs_a_crafted_zip_without_running_its_payload(tmp_path):
    marker = tmp_path / "pwned"
    evil = _sb3_zip(tmp_path / "evil.zip", marker, "data")
    proc = subprocess.run([*command("case_study.py"), "--controllers", "ppo",
                           "--set", f"ppo.policy={evil}", "--episodes", "1", "--max-steps", "5", "--perception",
                           "projected", "--out", str(tmp_path / "out"), "--quiet", "--no-plots"],
                          capture_output=True, text=True, timeout=180)
    assert proc.returncode == 0, proc.stderr
    assert not marker.exists()


def test_the_shipped_policy_is_a_tensors_only_file_that_acts():
    assert SHIPPED_POLICY.suffix == ".pt"
    state = torch.load(SHIPPED_POLICY, weights_only=True)
    assert state["action_net.weight"].shape == (13, 128)
    env = ActiveTrackingEnv()
    sc = env.config.scenario
    ctl = PpoPolicy()
    ctl.reset(ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits))
    _, info = env.reset(seed=0)
    ctl.act(info["measurement"])
    env.close()
    assert 0 <= ctl.last_action < 13
