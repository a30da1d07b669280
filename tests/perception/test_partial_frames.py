"""YOLO-KCF reads only the pixels it asks for: on frames whose other pixels are noise it gives the
same boxes, to the bit, as on whole frames. A read outside a requested rectangle would see noise."""

import dataclasses

import numpy as np

from controllers.base import ControllerContext
from controllers.registry import make
from perception.pipeline import YoloKcfTracker
from perception.pixels import pixel_span
from sim import ActiveTrackingEnv
from sim.config import EnvConfig


class NoisyPixels:
    """A frame that holds the true pixels only inside the rectangles asked for, noise elsewhere."""

    def __init__(self, frame: np.ndarray, rng: np.random.Generator) -> None:
        self.truth = frame
        self._rgb = rng.integers(0, 256, frame.shape, dtype=np.uint8)
        self.asked: list[tuple[int, int, int, int]] = []

    @property
    def rgb(self) -> np.ndarray:
        return self._rgb

    def need(self, x0, y0, x1, y1) -> None:
        h, w = self.truth.shape[:2]
        (i0, i1), (j0, j1) = pixel_span(x0, x1, w), pixel_span(y0, y1, h)
        self._rgb[j0:j1, i0:i1] = self.truth[j0:j1, i0:i1]
        self.asked.append((i0, j0, i1, j1))

    def whole(self) -> np.ndarray:
        self._rgb[:] = self.truth
        return self._rgb


def test_the_tracker_on_requested_pixels_only_matches_it_on_whole_frames():
    config = EnvConfig(perception="yolo_kcf")
    env = ActiveTrackingEnv(dataclasses.replace(config, camera=dataclasses.replace(config.camera, roi=False)))
    ctl = make("pid")
    sc = env.config.scenario
    live = env._perception.tracker
    motions = []  # the camera motion the env hands its tracker each frame (the default uses it)
    live_update = live.update_pixels

    def recording_update(pixels, motion=None):
        motions.append(motion)
        return live_update(pixels, motion)

    live.update_pixels = recording_update
    _, info = env.reset(seed=0)
    ctl.reset(ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits, 0))
    frames, boxes = [env.frame().rgb.copy()], [info["measurement"].box]
    for _ in range(200):
        _, _, term, trunc, info = env.step(env.command_to_action(ctl.act(info["measurement"])))
        frames.append(env.frame().rgb.copy())
        boxes.append(info["measurement"].box)
        if term or trunc:
            break
    reference = live.stats
    tracker = YoloKcfTracker(live.detector, live.config)
    rng = np.random.default_rng(0)
    area = []
    for frame, box, motion in zip(frames, boxes, motions, strict=True):
        pixels = NoisyPixels(frame, rng)
        det = tracker.update_pixels(pixels, motion)
        assert (det.box if det else None) == box
        if pixels.asked:
            area.append(sum((x1 - x0) * (y1 - y0) for x0, y0, x1, y1 in pixels.asked) / frame[..., 0].size)
    env.close()
    assert tracker.stats == reference
    # the replay went through every branch: KCF frames, re-detection in a region, whole-frame searches
    assert min(reference["kcf_accepts"], reference["yolo_region_calls"], reference["yolo_frame_calls"] - 1) > 0
    # and a typical frame asks for a quarter of the frame or less: the KCF window grown by the physics
    # threshold on each side is about 120 px square (0.18 of the frame) for a target at d*
    assert np.median(area) < 0.25
