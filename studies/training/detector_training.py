"""Training the YOLO-style detector: the augmenting sampler, the loss, validation on full frames.

Samples are random 256 x 192 crops of rescaled frames (scale 0.6-1.6), with background swaps
(the target's mask pasted onto another frame), brightness/contrast, blur, noise and flips.
Loss: binary cross-entropy on objectness over every cell (normalised by the positives) plus
2 x (1 - GIoU) on the positive cells; a target is assigned to stride 8 below 32 px and stride 16
above, on its cell and the two nearest neighbours. The command line is ``chasebench train-detector``.
"""

from __future__ import annotations

import json
import queue
import threading
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import torch

from controllers.atomic_files import write_text_atomic
from perception.box import BoundingBox, Detection
from perception.evaluation import evaluate
from perception.weights_file import CARD_KEY, sha256_file
from perception.yolo import STRIDES, YoloTiny, detections, raw_boxes
from studies.training.detector_config import TrainConfig
from studies.training.detector_data import load_rgb, read_labels

CROP_W, CROP_H = 256, 192


def read_set(folder: Path) -> tuple[list[np.ndarray], list[np.ndarray | None], list[BoundingBox | None]]:
    """Images (RGB), target masks and true boxes of a dataset folder."""
    images: list[np.ndarray] = []
    masks: list[np.ndarray | None] = []
    boxes: list[BoundingBox | None] = []
    for label in read_labels(folder):
        images.append(load_rgb(label.image))
        boxes.append(label.box)
        mask_path = label.image.parent.parent / "masks" / label.image.name
        mask = cv2.imread(str(mask_path), cv2.IMREAD_GRAYSCALE) if label.box is not None else None
        masks.append(None if mask is None else mask > 0)
    return images, masks, boxes


class Sampler:
    """Augmented crops with their box in crop pixels (or None), from a seeded generator."""

    def __init__(self, images, masks, boxes, config: TrainConfig) -> None:
        self.images, self.masks, self.boxes, self.config = images, masks, boxes, config

    def sample(self, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray | None]:
        i = int(rng.integers(len(self.images)))
        img, mask, box = self.images[i], self.masks[i], self.boxes[i]
        if mask is not None and rng.uniform() < self.config.swap_prob:
            other = self.images[int(rng.integers(len(self.images)))]
            img = np.where(mask[..., None], img, other)
        s = float(np.exp(rng.uniform(*np.log(self.config.scale))))
        h, w = img.shape[:2]
        img = cv2.resize(img, (max(CROP_W, round(w * s)), max(CROP_H, round(h * s))), interpolation=cv2.INTER_AREA
                         if s < 1 else cv2.INTER_LINEAR)
        sx, sy = img.shape[1] / w, img.shape[0] / h
        if box is not None and rng.uniform() < 0.9:  # crop around the target most of the time
            cx, cy = (box.xmin + box.xmax) / 2 * sx, (box.ymin + box.ymax) / 2 * sy
            x0 = int(np.clip(cx - rng.uniform(0.1, 0.9) * CROP_W, 0, img.shape[1] - CROP_W))
            y0 = int(np.clip(cy - rng.uniform(0.1, 0.9) * CROP_H, 0, img.shape[0] - CROP_H))
        else:
            x0 = int(rng.integers(0, img.shape[1] - CROP_W + 1))
            y0 = int(rng.integers(0, img.shape[0] - CROP_H + 1))
        crop = img[y0:y0 + CROP_H, x0:x0 + CROP_W].astype(np.float32)
        target = None
        if box is not None:
            b = np.array([box.xmin * sx - x0, box.ymin * sy - y0, box.xmax * sx - x0, box.ymax * sy - y0])
            clipped = np.clip(b, 0, [CROP_W, CROP_H, CROP_W, CROP_H])
            full_area = (b[2] - b[0]) * (b[3] - b[1])
            area = max(clipped[2] - clipped[0], 0) * max(clipped[3] - clipped[1], 0)
            if area >= 0.3 * full_area and clipped[2] - clipped[0] >= 2 and clipped[3] - clipped[1] >= 2:
                target = clipped
            elif area > 0:
                target = np.full(4, np.nan)  # a sliver of target: neither positive nor negative
        gain, bias = rng.uniform(0.7, 1.3), rng.uniform(-25, 25)
        crop = cv2.convertScaleAbs(crop, alpha=gain, beta=bias).astype(np.float32)
        if rng.uniform() < 0.3:
            crop = cv2.GaussianBlur(crop, (0, 0), rng.uniform(0.3, 1.2))
        if rng.uniform() < 0.5:
            crop += np.float32(rng.uniform(0, 6)) * rng.standard_normal(crop.shape, dtype=np.float32)
        if rng.uniform() < 0.5:
            crop = crop[:, ::-1]
            if target is not None and not np.isnan(target[0]):
                target = np.array([CROP_W - target[2], target[1], CROP_W - target[0], target[3]])
        return np.clip(crop, 0, 255).astype(np.uint8), target

    def batch(self, rng: np.random.Generator, n: int) -> tuple[torch.Tensor, list[np.ndarray | None]]:
        crops, targets = zip(*(self.sample(rng) for _ in range(n)), strict=True)
        x = torch.from_numpy(np.stack(crops).transpose(0, 3, 1, 2).astype(np.float32) / 255.0)
        return x.contiguous(memory_format=torch.channels_last), list(targets)


def prefetch(sampler: Sampler, rng: np.random.Generator, batch: int, count: int, depth: int = 4):
    """Yield ``count`` batches made by one background thread (cv2 and numpy release the GIL), so
    augmentation overlaps the training step; one producer keeps the order deterministic."""
    q: queue.Queue = queue.Queue(maxsize=depth)

    def work() -> None:
        try:
            for _ in range(count):
                q.put(sampler.batch(rng, batch))
        except BaseException as exc:  # handed to the consumer, which would otherwise wait forever
            q.put(exc)

    thread = threading.Thread(target=work, daemon=True)
    thread.start()
    for _ in range(count):
        item = q.get()
        if isinstance(item, BaseException):
            raise item
        yield item
    thread.join()


def objectness_loss(logits: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Plain binary cross-entropy summed over cells: unweighted, so the scores stay calibrated
    probabilities that a fixed 0.75 threshold can be applied to (a focal loss, tried first,
    kept true detections below 0.5)."""
    return torch.nn.functional.binary_cross_entropy_with_logits(logits, target, reduction="sum")


def giou(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Generalised IoU of matching rows of (N, 4) xyxy boxes."""
    iw = (torch.min(a[:, 2], b[:, 2]) - torch.max(a[:, 0], b[:, 0])).clamp(min=0)
    ih = (torch.min(a[:, 3], b[:, 3]) - torch.max(a[:, 1], b[:, 1])).clamp(min=0)
    inter = iw * ih
    area_a = (a[:, 2] - a[:, 0]) * (a[:, 3] - a[:, 1])
    area_b = (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1])
    union = area_a + area_b - inter + 1e-9
    cw = torch.max(a[:, 2], b[:, 2]) - torch.min(a[:, 0], b[:, 0])
    ch = torch.max(a[:, 3], b[:, 3]) - torch.min(a[:, 1], b[:, 1])
    hull = cw * ch + 1e-9
    return inter / union - (hull - union) / hull


def detection_loss(maps: list[torch.Tensor], targets: list[np.ndarray | None],
                   max_log_size: float) -> tuple[torch.Tensor, torch.Tensor]:
    obj_loss = maps[0].new_zeros(())
    pred_boxes, true_boxes = [], []
    n_pos = 0
    for stride, m in zip(STRIDES, maps, strict=True):
        n, _, gh, gw = m.shape
        obj_t = torch.zeros(n, gh, gw)
        ignore = torch.zeros(n, gh, gw, dtype=torch.bool)
        for b, t in enumerate(targets):
            if t is None:
                continue
            if np.isnan(t[0]):
                ignore[b] = True  # do not teach "no target" next to a cut-off sliver of one
                continue
            side = max(t[2] - t[0], t[3] - t[1])
            if (stride == 8) != (side < 32):
                continue
            gx, gy = (t[0] + t[2]) / 2 / stride, (t[1] + t[3]) / 2 / stride
            i, j = int(gx), int(gy)
            cells = {(i, j), (i - 1 if gx - i < 0.5 else i + 1, j), (i, j - 1 if gy - j < 0.5 else j + 1)}
            for ci, cj in cells:
                if 0 <= ci < gw and 0 <= cj < gh:
                    obj_t[b, cj, ci] = 1.0
                    tx, ty, tw, th = m[b, 1:, cj, ci]
                    cx = (ci + 2 * torch.sigmoid(tx) - 0.5) * stride
                    cy = (cj + 2 * torch.sigmoid(ty) - 0.5) * stride
                    bw = stride * torch.exp(tw.clamp(-4.0, max_log_size))
                    bh = stride * torch.exp(th.clamp(-4.0, max_log_size))
                    pred_boxes.append(torch.stack((cx - bw / 2, cy - bh / 2, cx + bw / 2, cy + bh / 2)))
                    true_boxes.append(torch.as_tensor(t, dtype=torch.float32))
                    n_pos += 1
        keep = ~ignore
        obj_loss = obj_loss + objectness_loss(m[:, 0][keep], obj_t[keep])
    obj_loss = obj_loss / max(n_pos, 1)
    if pred_boxes:
        box_loss = (1 - giou(torch.stack(pred_boxes), torch.stack(true_boxes))).mean()
    else:
        box_loss = obj_loss.new_zeros(())
    return obj_loss, 2.0 * box_loss


def predict(model: YoloTiny, image: np.ndarray, score_floor: float = 0.05) -> list[Detection]:
    """The in-training model's detections, exactly as ``YoloDetector`` makes them from its weights."""
    return detections(*raw_boxes(model, image, score_floor), iou_threshold=0.45, source="yolo")


def validate(model: YoloTiny, images, boxes) -> dict[str, float]:
    model.eval()
    dets = [predict(model, img) for img in images]
    report = evaluate(dets, boxes)
    big = evaluate(dets, boxes, truth_mask=[b is not None and b.size >= 12 for b in boxes])
    model.train()
    return {"ap50": report.ap50, "ap50_12px": big.ap50, "precision": report.precision, "recall": report.recall,
            "fp_per_100_empty": report.false_positives_per_100_empty}


def write_model_card(path: Path, meta: dict[str, Any], weights: Path | None = None) -> None:
    """The card ``path`` (JSON): ``meta`` and the sha256 of ``weights`` (default: the ``.pt`` of the
    card's name), which ``perception.yolo.load_model`` checks; written whole or not at all."""
    weights = weights if weights is not None else path.with_suffix(".pt")
    write_text_atomic(path, json.dumps({**meta, CARD_KEY: sha256_file(weights)}, indent=2) + "\n")
