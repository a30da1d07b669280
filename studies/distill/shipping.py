"""Shipping a chosen student: its tensors and a card recording the run and the selection."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from controllers.atomic_files import write_text_atomic
from controllers.distilled import SHIPPED_STUDENT
from controllers.policy_file import read_state_dict, write_state_dict
from controllers.student_network import StudentCard, card_path, load_student
from perception.weights_file import sha256_file
from studies.distill.dagger import student_path
from studies.distill.selection import chosen


def ship(run: Path, dest: Path | None = None) -> Path:
    """Write the run's chosen student to ``dest`` (default: the shipped policy) with its card."""
    iteration = chosen(run)
    source = student_path(run, iteration)
    card = load_student(source).card  # checks the file against its card before anything is written
    selection = json.loads((run / "selection.json").read_text())
    dest = dest if dest is not None else SHIPPED_STUDENT
    dest.parent.mkdir(parents=True, exist_ok=True)
    write_state_dict(read_state_dict(source), dest)
    training = {**card.training, "run": run.name, "selection": selection}
    shipped = StudentCard(card.observation, card.mean, card.std, card.activation, card.hidden, training,
                          sha256_file(dest))
    write_text_atomic(card_path(dest), json.dumps(shipped.to_json(), indent=1) + "\n")
    if dest.resolve() == SHIPPED_STUDENT.resolve():
        record = SHIPPED_STUDENT.parent / "distilled_training"
        record.mkdir(exist_ok=True)
        for name in ("progress.csv", "selection.json"):
            shutil.copyfile(run / name, record / name)
    return dest
