"""Train the YOLO-style target detector on rendered frames (``chasebench make-dataset``).

    python studies/train_detector.py --train data/detector/train --val data/detector/val \
        --epochs 24 --seed 0 --out runs/detector \
        --ship perception/data/yolo_tiny.pt

Samples are random 256 x 192 crops of rescaled frames (scale 0.6-1.6), with background swaps
(the target's mask pasted onto another frame), brightness/contrast, blur, noise and flips.
Loss: binary cross-entropy on objectness over every cell (normalised by the positives) plus
2 x (1 - GIoU) on the positive cells; a target is assigned to stride 8 below 32 px and stride 16
above, on its cell and the two nearest neighbours. AdamW, linear warm-up over 5 % of the steps,
then cosine decay. Each epoch is validated on full frames (AP50, precision and recall at the
0.75 threshold, false positives per 100 empty frames) and checkpointed; ``--resume`` continues
from ``<out>/last.pt``. The best epoch by validation AP50 is shipped with a model card (command,
seed, config, metrics) beside it.
"""

from __future__ import annotations

import math
import pickle
import shlex
import sys
import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from studies.harness.cli import OneLineParser, fail, run_cli
from studies.training.detector_config import TrainConfig

PROG = "train_detector.py"
CHECKPOINT_KEYS = ("model", "opt", "sched", "epoch", "best", "history")  # what last.pt holds


def parser() -> OneLineParser:
    p = OneLineParser(prog=PROG, description=__doc__.split("\n\n")[0])
    p.add_argument("--train", type=Path, default=Path("data/detector/train"))
    p.add_argument("--val", type=Path, default=Path("data/detector/val"))
    p.add_argument("--epochs", type=int, default=TrainConfig.epochs)
    p.add_argument("--batch", type=int, default=TrainConfig.batch)
    p.add_argument("--lr", type=float, default=TrainConfig.lr)
    p.add_argument("--samples-per-epoch", type=int, default=TrainConfig.samples_per_epoch)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--out", type=Path, default=Path("runs/detector"), help="checkpoints and log")
    p.add_argument("--ship", type=Path, default=None, help="write the best weights here (+ .json model card)")
    p.add_argument("--resume", action="store_true", help="continue from <out>/last.pt")
    return p


def resume(last: Path, model: Any, opt: Any, sched: Any) -> tuple[int, float, list[dict[str, Any]]]:
    """The epoch, best validation AP50 and history in ``last``, whose states are loaded into ``model``,
    ``opt`` and ``sched``. Its archive's CRCs are checked first (``torch.load`` does not), so a missing,
    corrupt or foreign checkpoint is one line and exit status 2, never a traceback."""
    import torch

    from perception.weights_file import CorruptWeightsError, verify_weights

    if not last.is_file():
        fail(PROG, f"--resume: {last} does not exist")
    try:
        verify_weights(last, None, "--resume: checkpoint")
    except CorruptWeightsError as exc:
        fail(PROG, str(exc))
    try:  # tensors and plain containers only: a checkpoint cannot run code when it is read
        ckpt = torch.load(last, map_location="cpu", weights_only=True)
    except (pickle.UnpicklingError, RuntimeError, EOFError, OSError) as exc:
        fail(PROG, f"--resume: {last} is not a readable checkpoint ({type(exc).__name__})")
    missing = [k for k in CHECKPOINT_KEYS if k not in ckpt] if isinstance(ckpt, dict) else list(CHECKPOINT_KEYS)
    if missing:
        fail(PROG, f"--resume: {last} is not a train_detector.py checkpoint: it lacks {', '.join(missing)} "
             f"(allowed the last.pt this command writes, with {', '.join(CHECKPOINT_KEYS)})")
    epoch, best, history = ckpt["epoch"], ckpt["best"], ckpt["history"]
    if not (isinstance(epoch, int) and epoch >= 0 and isinstance(best, (int, float)) and isinstance(history, list)):
        fail(PROG, f"--resume: {last} holds epoch {epoch!r}, best {best!r}: allowed an epoch >= 0, a number and "
             "a list of epochs")
    try:
        model.load_state_dict(ckpt["model"])
        opt.load_state_dict(ckpt["opt"])
        sched.load_state_dict(ckpt["sched"])
    except (RuntimeError, ValueError, KeyError, TypeError, AttributeError, IndexError) as exc:
        detail = next((line.strip() for line in str(exc).splitlines() if line.strip()), "no message")
        fail(PROG, f"--resume: {last} does not fit this detector and optimiser ({type(exc).__name__}: "
             f"{detail[:120]})")
    return epoch, float(best), history


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    if args.epochs < 1 or args.batch < 1 or not args.lr > 0 or args.samples_per_epoch < args.batch:
        fail(PROG, f"--epochs={args.epochs}, --batch={args.batch}, --lr={args.lr}, --samples-per-epoch="
             f"{args.samples_per_epoch}: need epochs >= 1, batch >= 1, lr > 0, samples >= batch")
    import torch

    from perception.yolo import YoloConfig, YoloTiny, save_model
    from studies.training.detector_training import (
        Sampler,
        detection_loss,
        prefetch,
        read_set,
        validate,
        write_model_card,
    )

    config = TrainConfig(epochs=args.epochs, batch=args.batch, lr=args.lr, seed=args.seed,
                         samples_per_epoch=args.samples_per_epoch)
    torch.manual_seed(config.seed)
    torch.set_num_threads(args.threads)
    model = YoloTiny(YoloConfig()).to(memory_format=torch.channels_last)  # type: ignore[call-overload]
    steps_per_epoch = config.samples_per_epoch // config.batch
    opt = torch.optim.AdamW(model.parameters(), lr=config.lr, weight_decay=config.weight_decay)
    total = config.epochs * steps_per_epoch
    warmup = max(1, total // 20)
    sched = torch.optim.lr_scheduler.LambdaLR(
        opt, lambda k: min(1.0, (k + 1) / warmup) * 0.5 * (1.0 + math.cos(math.pi * min(k, total) / total)))
    start, best = 0, -1.0
    history: list[dict[str, Any]] = []
    last = args.out / "last.pt"
    if args.resume:  # before the datasets are read: a wrong checkpoint is refused at once
        start, best, history = resume(last, model, opt, sched)
    images, masks, boxes = read_set(args.train)
    val_images, _, val_boxes = read_set(args.val)
    sampler = Sampler(images, masks, boxes, config)
    args.out.mkdir(parents=True, exist_ok=True)
    model.train()
    for epoch in range(start, config.epochs):
        rng = np.random.default_rng([config.seed, epoch])
        t0 = time.perf_counter()
        bar = tqdm(prefetch(sampler, rng, config.batch, steps_per_epoch), total=steps_per_epoch,
                   desc=f"epoch {epoch + 1}/{config.epochs}", unit="batch")
        for x, targets in bar:
            obj, box = detection_loss(model(x), targets, model.config.max_log_size)
            loss = obj + box
            opt.zero_grad(set_to_none=True)
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 10.0)
            opt.step()
            sched.step()
            bar.set_postfix(obj=f"{obj.item():.3f}", box=f"{box.item():.3f}")
        metrics = validate(model, val_images, val_boxes)
        rate = steps_per_epoch * config.batch / (time.perf_counter() - t0)
        history.append({"epoch": epoch + 1, **metrics, "img_per_s": rate})
        print(f"epoch {epoch + 1}: " + " ".join(f"{k}={v:.4f}" for k, v in metrics.items()) + f" ({rate:.0f} img/s)",
              flush=True)
        if metrics["ap50"] > best:
            best = metrics["ap50"]
            save_model(model, args.out / "best.pt", {"epoch": epoch + 1, "val": metrics})
        tmp = last.with_suffix(".tmp")
        torch.save({"model": model.state_dict(), "opt": opt.state_dict(), "sched": sched.state_dict(),
                    "epoch": epoch + 1, "best": best, "history": history}, tmp)
        tmp.replace(last)
    if args.ship:
        from perception.yolo import load_model

        best_model, meta = load_model(args.out / "best.pt")
        card = {"command": "python studies/train_detector.py " + shlex.join(sys.argv[1:]), "seed": config.seed,
                "train_config": asdict(config), "model_config": asdict(best_model.config),
                "parameters": sum(q.numel() for q in best_model.parameters()),
                "train_set": str(args.train), "val_set": str(args.val), "best_epoch": meta["epoch"],
                "val": meta["val"], "history": history}
        save_model(best_model, args.ship, card)
        write_model_card(args.ship.with_suffix(".json"), card)
        print(f"shipped {args.ship} (epoch {meta['epoch']}, val AP50 {meta['val']['ap50']:.4f})")
    return 0


if __name__ == "__main__":
    run_cli(PROG, main)
