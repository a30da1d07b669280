"""A small YOLO-family one-stage detector in torch, sized for a CPU.

Backbone of strided 3x3 conv-BN-SiLU blocks; heads at strides 8 and 16 (the stride-16 map is
upsampled into the stride-8 one, a minimal FPN). Each cell predicts an objectness logit and a box,
anchor-free: centre offset ``(2 sigmoid(t) - 0.5)`` cells from the cell corner (the YOLOv5 form,
so a centre can sit on a cell border), size ``stride * exp(t)``. Decoding keeps cells above a
score floor and OpenCV's ``NMSBoxes`` removes duplicates. Single class: the target drone.

``YoloDetector`` runs it on RGB frames, in torch (default) or through ONNX Runtime when asked.
"""

from __future__ import annotations

import json
import warnings
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import torch
from torch import nn

from perception.box import BoundingBox, Detection
from perception.detector import CorruptDetectorWeightsError, Detector, WeightsError
from perception.finite_floats import check_floats
from perception.weights_file import card_digest, verify_weights

STRIDES = (8, 16)


@dataclass(frozen=True)
class YoloConfig:
    widths: tuple[int, ...] = (8, 16, 32, 64)
    neck: int = 32
    max_log_size: float = 3.5  # box side at most stride * e^3.5 (265 px at stride 8)

    def __post_init__(self) -> None:
        check_floats(self)


def _block(c_in: int, c_out: int, stride: int) -> nn.Sequential:
    return nn.Sequential(nn.Conv2d(c_in, c_out, 3, stride, 1, bias=False), nn.BatchNorm2d(c_out), nn.SiLU())


class YoloTiny(nn.Module):
    """Outputs a (N, 5, H/s, W/s) map for each s in STRIDES: objectness logit, tx, ty, tw, th."""

    def __init__(self, config: YoloConfig | None = None) -> None:
        super().__init__()
        self.config = config = config or YoloConfig()
        w1, w2, w3, w4 = config.widths
        self.stem = nn.Sequential(_block(3, w1, 2), _block(w1, w2, 2))
        self.c3 = nn.Sequential(_block(w2, w3, 2), _block(w3, w3, 1))
        self.c4 = nn.Sequential(_block(w3, w4, 2), _block(w4, w4, 1))
        self.fuse = nn.Sequential(nn.Conv2d(w3 + w4, config.neck, 1, bias=False), nn.BatchNorm2d(config.neck),
                                  nn.SiLU(), _block(config.neck, config.neck, 1))
        self.head8 = nn.Conv2d(config.neck, 5, 1)
        self.head16 = nn.Conv2d(w4, 5, 1)
        prior = -4.6  # objectness starts near 1 %: few cells hold the target
        for head in (self.head8, self.head16):
            bias = head.bias
            assert bias is not None  # Conv2d's default bias=True
            nn.init.constant_(bias, 0.0)
            with torch.no_grad():
                bias[0] = prior

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        p3 = self.c3(self.stem(x))
        p4 = self.c4(p3)
        up = nn.functional.interpolate(p4, size=p3.shape[-2:], mode="nearest")
        return self.head8(self.fuse(torch.cat((p3, up), 1))), self.head16(p4)


def _scaled_hwc(image: np.ndarray) -> np.ndarray:
    """RGB uint8 (H, W, 3) -> float32 (H', W', 3) in [0, 1], padded to a multiple of 16 (edge pixels)."""
    h, w = image.shape[:2]
    ph, pw = (-h) % 16, (-w) % 16
    if ph or pw:
        image = cv2.copyMakeBorder(image, 0, ph, 0, pw, cv2.BORDER_REPLICATE)
    return image.astype(np.float32) / np.float32(255.0)


def preprocess(image: np.ndarray) -> tuple[np.ndarray, tuple[int, int]]:
    """RGB uint8 (H, W, 3) -> float32 (1, 3, H', W') padded to a multiple of 16, and the original size."""
    return np.ascontiguousarray(_scaled_hwc(image).transpose(2, 0, 1)[None]), image.shape[:2]


def decode(maps: list[np.ndarray], score_floor: float = 0.05, max_log_size: float = 3.5,
           ) -> tuple[np.ndarray, np.ndarray]:
    """Head maps (1, 5, H, W) per stride -> boxes (K, 4) xyxy in pixels and scores (K,)."""
    boxes, scores = [], []
    for stride, m in zip(STRIDES, maps, strict=True):
        m = m[0]
        obj = 1.0 / (1.0 + np.exp(-m[0]))
        ys, xs = np.nonzero(obj >= score_floor)
        if len(xs) == 0:
            continue
        t = m[1:, ys, xs]
        sig = 1.0 / (1.0 + np.exp(-t[:2]))
        cx = (xs + 2.0 * sig[0] - 0.5) * stride
        cy = (ys + 2.0 * sig[1] - 0.5) * stride
        bw = stride * np.exp(np.clip(t[2], -4.0, max_log_size))
        bh = stride * np.exp(np.clip(t[3], -4.0, max_log_size))
        boxes.append(np.stack((cx - bw / 2, cy - bh / 2, cx + bw / 2, cy + bh / 2), axis=1))
        scores.append(obj[ys, xs])
    if not boxes:
        return np.zeros((0, 4), np.float32), np.zeros(0, np.float32)
    return np.concatenate(boxes).astype(np.float32), np.concatenate(scores).astype(np.float32)


def nms(boxes: np.ndarray, scores: np.ndarray, iou_threshold: float = 0.45) -> np.ndarray:
    """Indices kept by OpenCV's non-maximum suppression, best first."""
    if len(boxes) == 0:
        return np.zeros(0, dtype=np.int64)
    xywh = np.column_stack((boxes[:, :2], boxes[:, 2:] - boxes[:, :2])).tolist()
    kept = np.asarray(cv2.dnn.NMSBoxes(xywh, scores.tolist(), 0.0, iou_threshold), dtype=np.int64).reshape(-1)
    return kept[np.argsort(-scores[kept], kind="stable")]


def card_sha256(weights: Path) -> str | None:
    """The sha256 that the model card beside ``weights`` (same name, ``.json``) records, if any."""
    card = weights.with_suffix(".json")
    if not card.is_file():
        return None
    try:
        data = json.loads(card.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise WeightsError(f"model card {card} of detector weights {weights} is unreadable "
                           f"({type(exc).__name__}: {exc})") from None
    return card_digest(data, f"model card {card}", WeightsError)


def load_model(path: str | Path) -> tuple[YoloTiny, dict]:
    """A model and its metadata from a ``.pt`` checkpoint (``state_dict`` + ``config`` + ``meta``),
    refused unless its archive's CRCs hold and it has the sha256 its model card records."""
    path = Path(path)
    if not path.is_file():
        problem = "are not a regular file" if path.exists() else "do not exist"
        raise WeightsError(f"detector weights {path} {problem}")
    verify_weights(path, card_sha256(path), "detector weights", path.with_suffix(".json"),
                   CorruptDetectorWeightsError)
    try:
        ckpt = torch.load(path, map_location="cpu", weights_only=True)
        fields: dict[str, Any] = {k: tuple(v) if isinstance(v, list) else v for k, v in ckpt["config"].items()}
        model = YoloTiny(YoloConfig(**fields))
        model.load_state_dict(ckpt["state_dict"])
    except WeightsError:
        raise
    except Exception as exc:
        detail = next((line.strip() for line in str(exc).splitlines() if line.strip()), "no message")
        raise WeightsError(f"detector weights {path} are unreadable or not chasebench YOLO weights "
                           f"({type(exc).__name__}: {detail[:120]})") from None
    return model.eval(), ckpt.get("meta", {})


def save_model(model: YoloTiny, path: str | Path, meta: dict) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    torch.save({"state_dict": model.state_dict(), "config": asdict(model.config), "meta": meta}, tmp)
    tmp.replace(path)


DEFAULT_WEIGHTS = Path(__file__).resolve().parent / "data" / "yolo_tiny.pt"


class YoloDetector(Detector):
    """The shipped (or any compatible) YOLO weights on RGB frames.

    ``backend="torch"`` runs the model traced and frozen by TorchScript (batch norms folded into the
    convolutions, no Python between layers) in channels-last memory: measured on this project's
    2-core VM, 0.57 -> 0.32 ms on a 96 px region and 3.5 -> 2.2 ms on a 400 x 304 frame against
    eager torch, outputs within 3e-5 of eager's (the folding's rounding). ``"onnx"`` exports the
    model once (to a temporary file) and runs ONNX Runtime.
    ``threads`` sets the intra-op threads (1 beside simulation workers, see measurements).
    """

    source = "yolo"

    def __init__(self, weights: str | Path = DEFAULT_WEIGHTS, backend: str = "torch", threads: int = 1,
                 score_floor: float = 0.05, iou_threshold: float = 0.45) -> None:
        if backend not in ("torch", "onnx"):
            raise ValueError(f"backend={backend!r} is invalid: allowed 'torch' or 'onnx'")
        self.model, self.meta = load_model(weights)
        self.score_floor, self.iou_threshold = score_floor, iou_threshold
        self.backend = backend
        self._threads = threads
        self.model = self.model.to(memory_format=torch.channels_last)  # type: ignore[call-overload]  # stub lacks it
        self._session = self._onnx_session() if backend == "onnx" else None
        self._frozen = self._freeze() if backend == "torch" else None

    def _freeze(self) -> torch.jit.ScriptModule | YoloTiny:
        """The model traced on a frame-sized input and frozen (convolutions take any size); the
        eager model where this torch has no TorchScript (deprecated in recent releases; 2.13 has it)."""
        if not (hasattr(torch.jit, "trace") and hasattr(torch.jit, "freeze")):
            return self.model
        example = torch.zeros(1, 3, 304, 400).contiguous(memory_format=torch.channels_last)
        with torch.inference_mode(False), torch.no_grad(), warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            return torch.jit.freeze(torch.jit.trace(self.model, example))

    def _onnx_session(self):
        try:
            import onnxruntime as ort
        except ImportError as exc:
            raise ImportError("backend='onnx' needs onnxruntime: pip install onnxruntime onnx") from exc
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "yolo.onnx"
            export_onnx(self.model, path)
            opts = ort.SessionOptions()
            opts.intra_op_num_threads = self._threads
            opts.inter_op_num_threads = 1
            return ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])

    def _maps(self, image: np.ndarray) -> list[np.ndarray]:
        """The head maps of one RGB frame, from whichever backend this detector runs."""
        if self._session is not None:
            return self._session.run(None, {"image": preprocess(image)[0]})
        if torch.get_num_threads() != self._threads:
            torch.set_num_threads(self._threads)
        assert self._frozen is not None  # the torch backend freezes at construction
        return head_maps(self._frozen, image)

    def raw(self, image: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """All decoded boxes above the score floor, before NMS."""
        return decode_clipped(self._maps(image), image.shape[:2], self.score_floor, self.model.config.max_log_size)

    def detect(self, image: np.ndarray) -> list[Detection]:
        boxes, scores = self.raw(image)
        return detections(boxes, scores, self.iou_threshold, self.source)

    def best(self, image: np.ndarray, threshold: float) -> Detection | None:
        """``detect(image)[0]`` when it reaches ``threshold``, without decoding the other cells: NMS
        always keeps the top-scoring box, so only the cell with the largest objectness logit is
        decoded (a tie of scores, which float32 sigmoids give above logit 17, goes to the larger
        logit). A frame with no cell above ``threshold`` (most region checks of a lost target)
        costs the forward pass alone. A degenerate top box takes the full decode of the same maps."""
        maps = self._maps(image)
        tops = [float(m[0, 0].max()) for m in maps]
        k = int(np.argmax(tops))
        score = float(1.0 / (1.0 + np.exp(-np.float32(tops[k]))))
        if score < max(threshold, self.score_floor):
            return None
        m, stride = maps[k][0], STRIDES[k]
        y, x = np.unravel_index(int(np.argmax(m[0])), m[0].shape)
        box = _cell_box(m[1:, y, x], int(x), int(y), stride, self.model.config.max_log_size)
        h, w = image.shape[:2]  # float32 and clipped, as decode_clipped leaves every box
        x0, y0, x1, y1 = (float(v) for v in np.clip(np.asarray(box, np.float32), 0, np.array([w, h, w, h], np.float32)))
        if not (x1 > x0 and y1 > y0):  # NMS's next box: decode all cells of the maps already computed
            boxes, scores = decode_clipped(maps, (h, w), self.score_floor, self.model.config.max_log_size)
            dets = detections(boxes, scores, self.iou_threshold, self.source)
            return dets[0] if dets and dets[0].confidence >= threshold else None
        return Detection(BoundingBox(x0, y0, x1, y1), score, self.source)


def _cell_box(t: np.ndarray, x: int, y: int, stride: int, max_log_size: float) -> tuple[float, float, float, float]:
    """One cell's box (xyxy, pixels) from its four regression outputs, as ``decode`` computes it."""
    sx, sy = (float(v) for v in 1.0 / (1.0 + np.exp(-t[:2])))
    cx, cy = (x + 2.0 * sx - 0.5) * stride, (y + 2.0 * sy - 0.5) * stride
    bw = stride * float(np.exp(np.clip(t[2], -4.0, max_log_size)))
    bh = stride * float(np.exp(np.clip(t[3], -4.0, max_log_size)))
    return cx - bw / 2, cy - bh / 2, cx + bw / 2, cy + bh / 2


def decode_clipped(maps: list[np.ndarray], size: tuple[int, int], score_floor: float,
                   max_log_size: float) -> tuple[np.ndarray, np.ndarray]:
    """Decoded boxes above the floor, clipped to the ``(height, width)`` image."""
    h, w = size
    boxes, scores = decode(maps, score_floor, max_log_size)
    np.clip(boxes[:, 0::2], 0, w, out=boxes[:, 0::2])
    np.clip(boxes[:, 1::2], 0, h, out=boxes[:, 1::2])
    return boxes, scores


def head_maps(model: YoloTiny | torch.jit.ScriptModule, image: np.ndarray) -> list[np.ndarray]:
    """A torch model's head maps on an RGB frame; the caller sets the threads."""
    with torch.inference_mode():
        # an HWC array seen as NCHW is channels-last memory already: no transpose copy, no reorder
        t = torch.from_numpy(_scaled_hwc(image)).permute(2, 0, 1)[None]
        return [m.numpy() for m in model(t)]


def raw_boxes(model: YoloTiny | torch.jit.ScriptModule, image: np.ndarray, score_floor: float,
              max_log_size: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """A torch model's decoded, clipped boxes on an RGB frame (the detector's frozen model and a
    training run's eager one alike); the caller sets the threads. ``max_log_size`` defaults to the
    eager model's config."""
    limit = model.config.max_log_size if max_log_size is None else max_log_size
    return decode_clipped(head_maps(model, image), image.shape[:2], score_floor, limit)


def detections(boxes: np.ndarray, scores: np.ndarray, iou_threshold: float, source: str) -> list[Detection]:
    """Non-maximum suppression, best first, boxes of zero area dropped."""
    out = []
    for i in nms(boxes, scores, iou_threshold):
        x0, y0, x1, y1 = (float(v) for v in boxes[i])
        if x1 > x0 and y1 > y0:
            out.append(Detection(BoundingBox(x0, y0, x1, y1), float(scores[i]), source))
    return out


def export_onnx(model: YoloTiny, path: str | Path, height: int = 304, width: int = 400) -> None:
    """ONNX (opset 17) with dynamic image size, through the TorchScript exporter: the newer
    torch.export one needs the onnxscript package, which chasebench does not otherwise use."""
    model = model.eval()
    dummy = torch.zeros(1, 3, height, width)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        torch.onnx.export(model, (dummy,), str(path), input_names=["image"], output_names=["p8", "p16"],
                          dynamic_axes={"image": {2: "h", 3: "w"}}, opset_version=17, dynamo=False)
