"""Rendering part of the frame: a region alone gives the whole frame's pixels, culled scenery tiles
change nothing they could not show, and the render client draws the physics target to the bit."""

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from sim import ActiveTrackingEnv
from sim.config import EnvConfig
from sim.lazy_frame import LazyFrame
from sim.render_scene import VISUAL_TILE_M
from sim.scenery import SceneryConfig, savannah_plan

# The bound on pixels that differ between a region rendered alone and the same pixels of
# the whole frame: the off-axis projection moves vertices by float rounding, which flips the
# coverage of a few pixels on body edges (measured: about 0.01 %).
MAX_DIFFERING = 0.005

RECTS = [(150, 100, 250, 200), (0, 0, 64, 48), (336, 252, 400, 300), (7, 131, 118, 196), (201, 3, 203, 299)]


@pytest.fixture(scope="module")
def env():
    e = ActiveTrackingEnv(EnvConfig(perception="projected"))
    e.reset(seed=3)
    for _ in range(5):
        e.step(np.zeros(4, dtype=np.float32))
    yield e
    e.close()


def poses(env):
    """The chaser's own view (target ahead, horizon), and views down into the trees from 15 m."""
    cam_pos, r_wc = env._cam
    yield cam_pos, r_wc
    for yaw, pitch in ((0.3, 0.5), (2.0, 0.9), (-1.2, 0.25)):
        body = Rotation.from_euler("ZY", [yaw, pitch]).as_matrix()
        yield env.camera.pose(np.array([60.0, 10.0, 15.0]), body)


def render(env, cam_pos, r_wc, rect=None, cull=True):
    return env._scene.render(env.camera, cam_pos, r_wc, env._backdrop, env.target.pose(), rect, cull=cull)


def whole_unculled(env, cam_pos, r_wc):
    return render(env, cam_pos, r_wc, cull=False)


def test_a_region_rendered_alone_has_the_whole_frames_pixels(env):
    seen_scenery = False
    for cam_pos, r_wc in poses(env):
        whole = whole_unculled(env, cam_pos, r_wc)
        for rect in RECTS:
            x0, y0, x1, y1 = rect
            part = render(env, cam_pos, r_wc, rect)
            ref_rgb, ref_seg = whole.rgb[y0:y1, x0:x1], whole.segmentation[y0:y1, x0:x1]
            differs = (part.rgb != ref_rgb).any(axis=2) | (part.segmentation != ref_seg)
            assert differs.mean() <= MAX_DIFFERING, (rect, differs.mean())
            seen_scenery |= bool(np.isin(ref_seg, env._scene.scenery_ids).any())
    assert seen_scenery, "no region showed scenery: the test would not see a wrongly culled tile"


def test_the_backdrop_of_a_region_is_the_whole_frames_to_the_bit(env):
    """Ground and sky are painted, not rasterised: a region's colours are the same arithmetic."""
    for cam_pos, r_wc in poses(env):
        full_rgb = np.zeros((300, 400, 3), np.uint8)
        full_seg = np.full((300, 400), -1, np.int32)
        cam = env.camera
        env._backdrop.paint(full_rgb, full_seg, cam_pos, r_wc, cam._xn, cam._yn)
        for x0, y0, x1, y1 in RECTS:
            rgb = np.zeros((y1 - y0, x1 - x0, 3), np.uint8)
            seg = np.full((y1 - y0, x1 - x0), -1, np.int32)
            env._backdrop.paint(rgb, seg, cam_pos, r_wc, cam._xn, cam._yn, (x0, y0))
            np.testing.assert_array_equal(rgb, full_rgb[y0:y1, x0:x1])
            np.testing.assert_array_equal(seg, full_seg[y0:y1, x0:x1])


def test_culling_whole_frames_changes_no_pixel(env):
    for cam_pos, r_wc in poses(env):
        shown = env.camera.sees(env._scene.tile_centers, env._scene.tile_half_extents, cam_pos, r_wc)
        whole = whole_unculled(env, cam_pos, r_wc)
        culled = render(env, cam_pos, r_wc)
        np.testing.assert_array_equal(culled.rgb, whole.rgb)
        np.testing.assert_array_equal(culled.segmentation, whole.segmentation)
    assert 0 < shown.sum() < len(shown), "the down-looking view should hide some tiles and show others"


def test_culling_keeps_every_box_with_a_point_in_the_rect_and_drops_some():
    """The five-plane test may keep a box it could drop, never drop one that shows a pixel."""
    from sim.camera import CameraConfig, FpvCamera

    cam = FpvCamera(CameraConfig())
    rng = np.random.default_rng(0)
    body = Rotation.from_euler("ZY", [0.4, 0.3]).as_matrix()
    cam_pos, r_wc = cam.pose(np.array([0.0, 0.0, 20.0]), body)
    centers = rng.uniform(-150, 150, size=(400, 3)) + np.array([0, 0, 10.0])
    half = rng.uniform(0.5, 20, size=(400, 3))
    dropped = 0
    for rect in [*RECTS, None]:
        seen = cam.sees(centers, half, cam_pos, r_wc, rect)
        x0, y0, x1, y1 = rect or (0, 0, 400, 300)
        points = centers[:, None] + half[:, None] * rng.uniform(-1, 1, size=(400, 200, 3))
        uvz = cam.project(points.reshape(-1, 3), cam_pos, r_wc).reshape(400, 200, 3)
        inside = ((uvz[..., 2] > cam.config.near) & (uvz[..., 0] >= x0) & (uvz[..., 0] <= x1)
                  & (uvz[..., 1] >= y0) & (uvz[..., 1] <= y1)).any(axis=1)
        assert seen[inside].all(), rect
        dropped += int((~seen).sum())
    assert dropped > 1000  # it does cull: most boxes are out of a small rect's view


def test_the_render_client_draws_the_physics_target_to_the_bit():
    """The camera draws a copy of the target in a client of its own; rendered in the physics client
    itself (no scenery, so nothing else differs) the target gives the same pixels and labels."""
    bare = dataclasses.replace(EnvConfig(perception="projected"), scenery=SceneryConfig(trees=0, bushes=0))
    e = ActiveTrackingEnv(bare)
    try:
        e.reset(seed=7)
        compared = 0
        for step in range(40):
            e.step(np.array([0.0, 0.0, 0.0, 0.1 * np.sin(step / 5)], dtype=np.float32))
            cam_pos, r_wc = e._cam
            ours = render(e, cam_pos, r_wc)
            physics = e.camera.render(e.world.client, cam_pos, r_wc, e._backdrop)
            np.testing.assert_array_equal(ours.rgb, physics.rgb)
            np.testing.assert_array_equal(ours.segmentation, physics.segmentation)
            compared += bool((physics.segmentation == e.target.body).any())
        assert compared >= 20  # the target was in view on 26 of the 40 frames: its pixels were compared
    finally:
        e.close()


def test_tiles_partition_the_scenery_mesh_within_their_bounds():
    plan = savannah_plan(SceneryConfig(), np.random.default_rng(2))
    mesh = plan.mesh()
    tiles = plan.tiles(VISUAL_TILE_M)
    whole = sorted(tuple(np.round(mesh.vertices[t].ravel(), 9)) for t in mesh.indices.reshape(-1, 3))
    parts = []
    for tile in tiles:
        m = tile.mesh()
        assert (m.vertices >= tile.low - 1e-9).all() and (m.vertices <= tile.high + 1e-9).all()
        parts += [tuple(np.round(m.vertices[t].ravel(), 9)) for t in m.indices.reshape(-1, 3)]
    assert sorted(parts) == whole and len(tiles) > 100


def test_lazy_frame_renders_each_region_once_and_the_whole_frame_on_request():
    calls = []

    def render(rect):
        calls.append(rect)
        x0, y0, x1, y1 = rect or (0, 0, 40, 30)
        rgb = np.full((y1 - y0, x1 - x0, 3), len(calls), np.uint8)
        return dataclasses.make_dataclass("F", ["rgb", "segmentation"])(rgb, np.zeros(rgb.shape[:2], np.int32))

    lazy = LazyFrame(render, 40, 30, roi=True)
    lazy.need(10.2, 5.0, 20.7, 15.0)
    lazy.need(11, 6, 19, 14)  # inside the first: no render
    assert calls == [(9, 4, 23, 17)]  # a pixel of margin each side for bilinear reads
    assert (lazy.rgb[4:17, 9:23] == 1).all() and (lazy.rgb[:4] == 0).all()
    lazy.whole()
    lazy.need(0, 0, 5, 5)
    assert calls[1:] == [None] and (lazy.rgb == 2).all()
    off = LazyFrame(render, 40, 30, roi=False)
    off.need(10, 5, 20, 15)
    assert calls[2:] == [None]  # roi off: the first read renders the whole frame, as before regions
