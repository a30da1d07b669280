"""Decoding, NMS and metrics on hand-made tensors; weights file errors."""

import math

import numpy as np
import pytest
import torch

from perception.box import BoundingBox, Detection
from perception.detector import WeightsError
from perception.evaluation import average_precision, evaluate, iou
from perception.yolo import YoloDetector, YoloTiny, decode, nms, preprocess, save_model


def _maps(h8=4, w8=5):
    p8 = np.full((1, 5, h8, w8), -20.0, dtype=np.float32)
    p16 = np.full((1, 5, h8 // 2, w8 // 2), -20.0, dtype=np.float32)
    return p8, p16


def test_decode_places_a_box_from_cell_offset_and_size():
    p8, p16 = _maps()
    p8[0, :, 2, 3] = [3.0, 0.0, 0.0, math.log(2.0), 0.0]  # sigmoid(0) = 0.5 -> offset 0.5 cell
    boxes, scores = decode([p8, p16], score_floor=0.5)
    assert len(boxes) == 1
    assert scores[0] == pytest.approx(1 / (1 + math.exp(-3.0)))
    cx, cy = (3 + 0.5) * 8, (2 + 0.5) * 8
    assert boxes[0] == pytest.approx([cx - 8, cy - 4, cx + 8, cy + 4])  # 16 x 8 px


def test_decode_uses_stride_16_and_the_score_floor():
    p8, p16 = _maps()
    p16[0, :, 1, 1] = [0.0, 10.0, -10.0, 0.0, 0.0]  # score 0.5; offsets to +1.5 and -0.5 cells
    boxes, _ = decode([p8, p16], score_floor=0.4)
    assert boxes[0][:2] + 8 == pytest.approx([(1 + 1.5) * 16, (1 - 0.5) * 16], abs=0.01)  # sigmoid(10) is 1 - 5e-5
    assert len(decode([p8, p16], score_floor=0.6)[0]) == 0


def test_nms_keeps_the_best_of_overlapping_boxes_and_distinct_ones():
    boxes = np.array([[10, 10, 30, 30], [11, 11, 31, 31], [100, 100, 120, 120]], dtype=np.float32)
    scores = np.array([0.8, 0.9, 0.7], dtype=np.float32)
    assert nms(boxes, scores).tolist() == [1, 2]
    assert nms(np.zeros((0, 4), np.float32), np.zeros(0, np.float32)).size == 0


def test_preprocess_pads_to_multiple_of_16_by_replicating_the_edge():
    """A constant grey band made the network see a target along the padded rows (measured: 1.5
    false boxes per empty frame); replicated edge rows carry no edge to respond to."""
    image = np.random.default_rng(0).integers(0, 255, (300, 400, 3), dtype=np.uint8)
    x, size = preprocess(image)
    assert x.shape == (1, 3, 304, 400) and size == (300, 400)
    np.testing.assert_array_equal(x[0, :, 300:, :], np.repeat(x[0, :, 299:300, :], 4, axis=1))


def test_model_outputs_match_strides():
    maps = YoloTiny()(torch.zeros(1, 3, 304, 400))
    assert [tuple(m.shape) for m in maps] == [(1, 5, 38, 50), (1, 5, 19, 25)]
    assert sum(p.numel() for p in YoloTiny().parameters()) < 1_000_000


def test_iou_and_average_precision_by_hand():
    a, b = BoundingBox(0, 0, 10, 10), BoundingBox(5, 0, 15, 10)
    assert iou(a, b) == pytest.approx(50 / 150)
    # ranked: hit, miss, hit with 2 truths -> precision 1 at recall 0.5, 2/3 at recall 1
    ap = average_precision(np.array([0.9, 0.8, 0.7]), np.array([True, False, True]), 2)
    assert ap == pytest.approx(0.5 * 1.0 + 0.5 * (2 / 3))


def test_evaluate_counts_false_positives_on_empty_frames():
    t = BoundingBox(10, 10, 30, 30)
    dets = [[Detection(t, 0.9, "x")], [Detection(BoundingBox(0, 0, 5, 5), 0.8, "x")], []]
    report = evaluate(dets, [t, None, None])
    assert report.ap50 == pytest.approx(1.0)
    assert report.false_positives_per_100_empty == pytest.approx(50.0)
    assert report.precision == pytest.approx(0.5) and report.recall == pytest.approx(1.0)


def test_missing_and_corrupt_weights_name_the_path(tmp_path):
    missing = tmp_path / "nope.pt"
    with pytest.raises(WeightsError, match=str(missing)):
        YoloDetector(missing)
    corrupt = tmp_path / "bad.pt"
    corrupt.write_bytes(b"not a checkpoint")
    with pytest.raises(WeightsError, match="bad.pt are unreadable"):
        YoloDetector(corrupt)


def test_saved_weights_round_trip_and_onnx_matches_torch(tmp_path):
    pytest.importorskip("onnxruntime")
    model = YoloTiny().eval()
    path = tmp_path / "w.pt"
    save_model(model, path, {"note": "test"})
    image = (np.random.default_rng(0).uniform(0, 255, (300, 400, 3))).astype(np.uint8)
    torch_boxes, torch_scores = YoloDetector(path, score_floor=0.0).raw(image)
    onnx_boxes, onnx_scores = YoloDetector(path, backend="onnx", score_floor=0.0).raw(image)
    np.testing.assert_allclose(onnx_scores, torch_scores, atol=1e-5)
    np.testing.assert_allclose(onnx_boxes, torch_boxes, atol=1e-3)
