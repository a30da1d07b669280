"""``train_detector.py --resume`` reads ``<out>/last.pt`` only after its archive's CRCs hold, and a
corrupt, foreign or unreadable checkpoint is one line on stderr and exit status 2, before any
dataset is read."""

import math
import zipfile
from pathlib import Path

import pytest
import torch

from perception.yolo import YoloConfig, YoloTiny
from studies import train_detector
from studies.harness.cli import run_cli


def _states() -> tuple[YoloTiny, torch.optim.Optimizer, torch.optim.lr_scheduler.LambdaLR]:
    model = YoloTiny(YoloConfig())
    opt = torch.optim.AdamW(model.parameters(), lr=1e-3)
    sched = torch.optim.lr_scheduler.LambdaLR(opt, lambda k: 0.5 * (1.0 + math.cos(math.pi * k / 10)))
    return model, opt, sched


def _checkpoint(path: Path, **changes) -> Path:
    model, opt, sched = _states()
    ckpt = {"model": model.state_dict(), "opt": opt.state_dict(), "sched": sched.state_dict(), "epoch": 3,
            "best": 0.42, "history": [{"epoch": 3, "ap50": 0.42}], **changes}
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save(ckpt, path)
    return path


def _flip_a_tensor_byte(path: Path) -> None:
    """One byte changed inside the largest tensor's bytes, as a damaged disk or copy would."""
    with zipfile.ZipFile(path) as archive:
        entry = max((i for i in archive.infolist() if "/data/" in i.filename), key=lambda i: i.file_size)
    data = bytearray(path.read_bytes())
    start = entry.header_offset + 30 + len(entry.filename.encode()) + int.from_bytes(
        data[entry.header_offset + 28: entry.header_offset + 30], "little")
    data[start + entry.file_size // 2] ^= 0xFF
    path.write_bytes(bytes(data))


def _resume(tmp_path: Path, capsys) -> str:
    argv = ["--resume", "--out", str(tmp_path / "out"), "--train", str(tmp_path / "no_train"),
            "--val", str(tmp_path / "no_val"), "--threads", "1"]
    with pytest.raises(SystemExit) as stop:
        run_cli("train_detector.py", lambda: train_detector.main(argv))
    err = capsys.readouterr().err
    assert stop.value.code == 2 and err.count("\n") == 1, err
    assert err.startswith("train_detector.py: error: --resume: "), err
    return err


def test_a_checkpoint_with_changed_bytes_fails_its_crc_check(tmp_path, capsys):
    _flip_a_tensor_byte(_checkpoint(tmp_path / "out" / "last.pt"))
    assert "is corrupt: its archive entry" in _resume(tmp_path, capsys)


@pytest.mark.parametrize(("write", "message"), [
    (lambda p: torch.save({"weights": torch.zeros(3)}, p), "is not a train_detector.py checkpoint: it lacks model, op"),
    (lambda p: torch.save([1, 2, 3], p), "is not a train_detector.py checkpoint: it lacks model"),
    (lambda p: _checkpoint(p, model={"conv.weight": torch.zeros(2, 2)}), "does not fit this detector and optimiser"),
    (lambda p: _checkpoint(p, epoch="three"), "holds epoch 'three', best 0.42: allowed an epoch >= 0"),
    (lambda p: p.write_bytes(b"not a checkpoint at all"), "is not a readable checkpoint"),
], ids=["foreign-dict", "not-a-dict", "other-model", "bad-epoch", "not-torch"])
def test_a_wrong_checkpoint_is_one_line_and_exit_2(tmp_path, capsys, write, message):
    path = tmp_path / "out" / "last.pt"
    path.parent.mkdir(parents=True)
    write(path)
    assert message in _resume(tmp_path, capsys)


def test_a_missing_checkpoint_is_named(tmp_path, capsys):
    assert f"{tmp_path / 'out' / 'last.pt'} does not exist" in _resume(tmp_path, capsys)


def test_a_sound_checkpoint_resumes_where_it_stopped(tmp_path):
    last = _checkpoint(tmp_path / "last.pt")
    assert train_detector.resume(last, *_states()) == (3, 0.42, [{"epoch": 3, "ap50": 0.42}])
