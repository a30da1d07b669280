"""The detector's held-out sets as caches: a command line that reads one at its default path renders
it there first, seeded exactly as the README's ``make_dataset.py`` commands make it.

A set counts as present when its ``manifest.json`` is (``sim/datasets.py`` writes it last). It is
rendered into ``<folder>.partial`` and renamed when complete, so an interrupted run leaves no folder
that looks finished; a folder without a manifest is someone's and is never overwritten.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from tqdm import tqdm

from sim.datasets import (
    BACKGROUNDS,
    MANEUVERS,
    EvalSetConfig,
    TrainSetConfig,
    generate_evaluation_set,
    generate_training_set,
)

DEFAULT_SETS: dict[Path, EvalSetConfig | TrainSetConfig] = {
    Path("data/detector/eval"): EvalSetConfig(),
    Path("data/detector/val"): TrainSetConfig(frames=800, scenes=8, seed=2),
    Path("data/detector/empty"): TrainSetConfig(frames=1000, scenes=10, empty_fraction=1.0, seed=3),
}


def ensure_set(folder: Path) -> None:
    """Render the default set at ``folder`` unless it is there; any other missing set is an error."""
    if (folder / "manifest.json").is_file():
        return
    if folder.exists():
        raise ValueError(f"{folder} exists without a manifest.json: remove it to have it rendered again")
    config = DEFAULT_SETS.get(folder)
    if config is None:
        raise ValueError(f"{folder} holds no data set: make one with chasebench make-dataset")
    partial = folder.with_name(folder.name + ".partial")
    shutil.rmtree(partial, ignore_errors=True)
    if isinstance(config, EvalSetConfig):
        total = len(MANEUVERS) * len(BACKGROUNDS) * config.sequences_per_case * config.frames_per_sequence
    else:
        total = config.frames
    print(f"{folder} is absent: rendering it (seed {config.seed}, {total} frames) once")
    with tqdm(total=total, unit="frame", desc=folder.name) as bar:
        if isinstance(config, EvalSetConfig):
            generate_evaluation_set(partial, config, progress=bar.update)
        else:
            generate_training_set(partial, config, progress=bar.update)
    partial.rename(folder)
