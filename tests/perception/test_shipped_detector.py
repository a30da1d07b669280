"""The shipped weights find the target in a few shipped frames (held-out evaluation sequences)."""

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from perception.yolo import DEFAULT_WEIGHTS, YoloDetector

DATA = Path(__file__).resolve().parent / "data"
BOXES = json.loads((DATA / "boxes.json").read_text())


@pytest.fixture(scope="module")
def detector():
    return YoloDetector(DEFAULT_WEIGHTS)


@pytest.mark.parametrize("name", sorted(BOXES))
def test_shipped_weights_find_the_target_within_a_few_pixels(detector, name):
    image = cv2.cvtColor(cv2.imread(str(DATA / name)), cv2.COLOR_BGR2RGB)
    det = detector.best(image, 0.75)
    assert det is not None, f"no detection at 0.75 in {name}"
    truth = np.array(BOXES[name])
    # centre within 3 px and each edge within 4 px: the box is 12-40 px, so this is a tight fit
    assert np.hypot(*(np.array(det.box.center) - (truth[:2] + truth[2:]) / 2)) < 3.0
    np.testing.assert_allclose(det.box.as_tuple(), truth, atol=4.0)


def test_model_card_ships_beside_the_weights():
    card = json.loads(DEFAULT_WEIGHTS.with_suffix(".json").read_text())
    assert card["command"].startswith("python studies/train_detector.py")
    assert {"seed", "train_config", "val", "parameters"} <= set(card)
    assert DEFAULT_WEIGHTS.stat().st_size < 5_000_000


@pytest.mark.parametrize("name", sorted(BOXES))
def test_the_frozen_model_gives_the_eager_models_boxes(detector, name):
    # the torch backend runs the TorchScript-frozen model (batch norms folded into the convolutions);
    # folding only reorders float32 arithmetic, so every box above the floor must be the eager model's
    # to 1e-3 px and its score to 1e-4 (measured: 3e-5), on the frame and on a 96 px region of it
    from perception.yolo import raw_boxes

    assert detector._frozen is not detector.model  # torch 2.13 has TorchScript: the frozen path runs
    image = cv2.cvtColor(cv2.imread(str(DATA / name)), cv2.COLOR_BGR2RGB)
    x, y = (int(v) for v in np.array(BOXES[name][:2]))
    x0, y0 = max(0, min(x - 40, image.shape[1] - 96)), max(0, min(y - 40, image.shape[0] - 96))
    for crop in (image, np.ascontiguousarray(image[y0:y0 + 96, x0:x0 + 96])):
        frozen_boxes, frozen_scores = detector.raw(crop)
        eager_boxes, eager_scores = raw_boxes(detector.model, crop, detector.score_floor)
        assert len(frozen_boxes) == len(eager_boxes) > 0
        np.testing.assert_allclose(frozen_boxes, eager_boxes, atol=1e-3)
        np.testing.assert_allclose(frozen_scores, eager_scores, atol=1e-4)


@pytest.mark.parametrize("name", sorted(BOXES))
def test_best_decodes_only_the_top_cell_and_equals_the_full_decode(detector, name):
    # best() skips decoding and NMS: NMS always keeps the top-scoring box, so the top cell's box,
    # float32 and clipped as decode_clipped leaves it, must equal detect()[0] exactly; and it must say
    # None exactly when detect()'s best is below the threshold. Regions of 32-96 px around the target
    # and away from it, at a low and at the default threshold (measured on 2298 crops of the
    # evaluation set: no difference)
    from perception.detector import Detector

    image = cv2.cvtColor(cv2.imread(str(DATA / name)), cv2.COLOR_BGR2RGB)
    x, y = (int(v) for v in np.array(BOXES[name][:2]))
    h, w = image.shape[:2]
    crops = [image]
    for side, dx in ((32, 0), (48, -10), (64, 8), (96, 0), (96, 150)):
        x0, y0 = max(0, min(x - side // 3 + dx, w - side)), max(0, min(y - side // 3, h - side))
        crops.append(np.ascontiguousarray(image[y0:y0 + side, x0:x0 + side]))
    found = 0
    for crop in crops:
        for threshold in (0.3, 0.75, 0.999):
            fast, full = detector.best(crop, threshold), Detector.best(detector, crop, threshold)
            assert fast == full
            found += fast is not None
    assert 0 < found < 3 * len(crops)  # both outcomes were exercised
