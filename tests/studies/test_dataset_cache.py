"""The held-out detector sets are caches: rendered where absent at their default path, refused where
half there or not a default."""

import subprocess

import pytest
from cli_scripts import ROOT, command

from studies.training.dataset_cache import ensure_set


def test_a_folder_without_a_manifest_is_refused_not_overwritten(tmp_path):
    folder = tmp_path / "eval"
    folder.mkdir()
    (folder / "labels.csv").write_text("someone's own data\n")
    with pytest.raises(ValueError, match="exists without a manifest.json: remove it"):
        ensure_set(folder)
    assert (folder / "labels.csv").read_text() == "someone's own data\n"


def test_a_set_with_its_manifest_is_used_as_it_is(tmp_path):
    folder = tmp_path / "eval"
    folder.mkdir()
    (folder / "manifest.json").write_text("{}")
    ensure_set(folder)  # nothing rendered: the call returns at once
    assert sorted(p.name for p in folder.iterdir()) == ["manifest.json"]


def test_a_missing_set_that_is_not_a_default_is_an_error(tmp_path):
    with pytest.raises(ValueError, match="holds no data set: make one with chasebench make-dataset"):
        ensure_set(tmp_path / "mine")
    assert not (tmp_path / "mine").exists() and not (tmp_path / "mine.partial").exists()


def test_a_given_data_folder_that_does_not_exist_is_one_line_and_exit_2(tmp_path):
    proc = subprocess.run(command("perception_study.py", "--data", str(tmp_path / "nope"), "--out",
                                  str(tmp_path / "out")), capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "is not a folder: give one made by make_dataset.py eval" in proc.stderr
    assert not (tmp_path / "out").exists()
