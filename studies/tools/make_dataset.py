"""Generate the detector's rendered datasets (see ``sim/datasets.py``).

    chasebench make-dataset train --out data/detector/train --frames 8000 --seed 1
    chasebench make-dataset train --out data/detector/val --frames 800 --scenes 8 --seed 2
    chasebench make-dataset eval --out data/detector/eval --seed 900000
    chasebench make-dataset train --out data/detector/empty --frames 1000 --scenes 10 \
        --empty-fraction 1 --seed 3

The evaluation set (4 maneuvers x 2 backgrounds x 2 sequences of 300 frames) is seeded apart
from training. Each folder gets images/, masks/, labels.csv and manifest.json.
"""

from __future__ import annotations

from pathlib import Path

from tqdm import tqdm

from studies.harness.cli import OneLineParser, fail, run_cli


def parser() -> OneLineParser:
    p = OneLineParser(prog="make_dataset.py", description=__doc__.split("\n\n")[0])
    p.add_argument("set", choices=["train", "eval"], help="train: independent frames; eval: operator sequences")
    p.add_argument("--out", type=Path, required=True, help="output folder (must be empty or absent)")
    p.add_argument("--seed", type=int, default=None, help="seed (default: 1 for train, 900000 for eval)")
    p.add_argument("--frames", type=int, default=8000, help="train: number of frames (default: 8000)")
    p.add_argument("--scenes", type=int, default=40, help="train: scenery draws (default: 40)")
    p.add_argument("--empty-fraction", type=float, default=0.12,
                   help="train: fraction of frames without the target (default: 0.12; 1 = a target-free set)")
    p.add_argument("--sequences-per-case", type=int, default=2, help="eval: sequences per maneuver x background")
    p.add_argument("--frames-per-sequence", type=int, default=300, help="eval: frames per sequence (10 Hz)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    if args.out.exists() and (not args.out.is_dir() or any(args.out.iterdir())):
        fail("make_dataset.py", f"--out {args.out} exists and is not an empty folder: choose a new one")
    if args.seed is not None and args.seed < 0:
        fail("make_dataset.py", f"--seed={args.seed} is invalid: allowed >= 0")
    from sim.datasets import (
        BACKGROUNDS,
        MANEUVERS,
        EvalSetConfig,
        TrainSetConfig,
        generate_evaluation_set,
        generate_training_set,
    )

    if args.set == "train":
        train = TrainSetConfig(frames=args.frames, scenes=args.scenes, empty_fraction=args.empty_fraction,
                               seed=1 if args.seed is None else args.seed)
        with tqdm(total=train.frames, unit="frame", desc=args.set) as bar:
            manifest = generate_training_set(args.out, train, progress=bar.update)
    else:
        evaluation = EvalSetConfig(sequences_per_case=args.sequences_per_case,
                                   frames_per_sequence=args.frames_per_sequence,
                                   seed=900_000 if args.seed is None else args.seed)
        total = len(MANEUVERS) * len(BACKGROUNDS) * evaluation.sequences_per_case * evaluation.frames_per_sequence
        with tqdm(total=total, unit="frame", desc=args.set) as bar:
            manifest = generate_evaluation_set(args.out, evaluation, progress=bar.update)
    print(f"wrote {manifest['frames']} frames ({manifest['with_target']} with the target) to {args.out}")
    return 0


if __name__ == "__main__":
    run_cli("make_dataset.py", main)
