"""Shipping a chosen student: its tensors and a card recording the run and the selection."""

from __future__ import annotations

import dataclasses
import json
import os
from pathlib import Path

from controllers.atomic_files import write_text_atomic
from controllers.distilled import SHIPPED_STUDENT
from controllers.policy_file import read_state_dict, write_state_dict
from controllers.student_network import card_path, load_student
from controllers.typed_config import ConfigError, read_text_file
from perception.weights_file import sha256_file
from studies.distill.dagger import student_path
from studies.distill.selection import chosen

RECORD_FILES = ("progress.csv", "selection.json")  # kept beside the shipped student, in distilled_training/


def ship(run: Path, dest: Path | None = None) -> Path:
    """Write the run's chosen student to ``dest`` (default: the shipped policy) with its card: both
    written under temporary names and renamed one after the other, so no card describes other weights."""
    dest = dest if dest is not None else SHIPPED_STUDENT
    if dest.suffix != ".pt" or dest.is_dir():
        raise ConfigError(f"--dest {dest} is invalid: allowed a .pt file path (its .json card goes beside it)")
    iteration, selection = chosen(run)
    source = student_path(run, iteration)
    card = load_student(source).card  # checks the file against its card before anything is written
    dest.parent.mkdir(parents=True, exist_ok=True)
    weights_tmp = dest.with_name(dest.name + ".new")
    write_state_dict(read_state_dict(source), weights_tmp)
    shipped = dataclasses.replace(card, training={**card.training, "run": run.name, "selection": selection},
                                  weights_sha256=sha256_file(weights_tmp))
    card_tmp = card_path(dest).with_name(card_path(dest).name + ".new")
    write_text_atomic(card_tmp, json.dumps(shipped.to_json(), indent=1) + "\n")
    os.replace(weights_tmp, dest)
    os.replace(card_tmp, card_path(dest))
    if dest.resolve() == SHIPPED_STUDENT.resolve():
        for name in RECORD_FILES:
            text = read_text_file(run / name, "the run's record")
            write_text_atomic(SHIPPED_STUDENT.parent / "distilled_training" / name, text)
    return dest
