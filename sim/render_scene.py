"""What the camera draws, in a PyBullet client of its own: the scenery's visual mesh and a copy of the
target, apart from the physics.

Bullet refreshes the bounds of every collision object on every physics step, static or not (about
0.1 us per body per step, measured), so visual tiles in the physics client cost the physics
0.15 ms a control step at 61 tiles and 0.9 ms at 352. Yet a region render wants small tiles:
TinyRenderer pays about 0.2 us for every triangle of a shown body, however small the region
(measured: 3600 scenery triangles a region render with 80 m tiles, 1200 with 20 m). This client is
never stepped, so tiles here cost the physics nothing. Before each render the target's copy takes
the physics body's pose as PyBullet reports it; the frames are the same to the bit as frames
rendered in the physics client (tested).

Segmentation keeps the physics meaning: the target copy's pixels carry the physics target's body
id (the caller's), scenery pixels ``SCENERY_ID + tile``, and pixels of no body -1.

PyBullet never frees visual shapes (about 2.6 MB per episode, even across a reconnect), so the
mesh is created only for an episode that renders a frame.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from sim.backdrop import Backdrop
from sim.bullet import pybullet as p
from sim.camera import FpvCamera, Frame, Lighting, Rect
from sim.scenery import SceneryPlan, atlas_texture

VISUAL_TILE_M = 20.0  # 352 tiles over the default 320 m disc
SCENERY_ID = 1 << 20  # above any body id of the physics client
_SHOWN, _HIDDEN = (1.0, 1.0, 1.0, 1.0), (1.0, 1.0, 1.0, 0.0)

Pose = tuple[tuple[float, float, float], tuple[float, float, float, float]]


class RenderSceneError(RuntimeError):
    """PyBullet refused to build the render scene (lost client, refused shape)."""


class RenderScene:
    """The render client of one environment (or data-set rig).

    ``make_target(client)`` creates the target's body in a client and returns its id: the same
    function that builds the physics target, so the copy has the same visual shapes."""

    def __init__(self, make_target: Callable[[int], int]) -> None:
        self._make_target = make_target
        self._client: int | None = None
        self._plan: SceneryPlan | None = None
        self._built = False
        self.tile_centers = np.zeros((0, 3))
        self.tile_half_extents = np.zeros((0, 3))
        self._tile_bodies: list[int] = []
        self._shown = np.zeros(0, dtype=bool)
        self._target = -1
        self._lut = np.full(1, -1, dtype=np.int32)

    def reset(self, plan: SceneryPlan | None) -> None:
        """A new episode's scenery (None: bare ground); nothing is created until the first render."""
        self._plan = None if plan is None or plan.empty else plan
        self._built = False

    @property
    def tile_count(self) -> int:
        return len(self._tile_bodies)

    def _build(self) -> None:
        if self._client is None:
            self._client = p.connect(p.DIRECT)
            if self._client < 0:
                raise RenderSceneError("could not open a PyBullet DIRECT client for rendering")
        cid = self._client
        p.resetSimulation(physicsClientId=cid)
        self._target = self._make_target(cid)
        self._tile_bodies, lows, highs = [], [], []
        if self._plan is not None:
            tex = p.loadTexture(atlas_texture(), physicsClientId=cid)
            for tile in self._plan.mesh().tiles(VISUAL_TILE_M):
                visual = p.createVisualShape(p.GEOM_MESH, vertices=tile.vertices.tolist(),
                                             indices=tile.indices.tolist(), uvs=tile.uvs.tolist(),
                                             normals=tile.normals.tolist(), physicsClientId=cid)
                if visual < 0:
                    raise RenderSceneError(f"PyBullet refused a scenery tile ({len(tile.vertices)} vertices)")
                body = p.createMultiBody(0, -1, visual, (0, 0, 0), useMaximalCoordinates=True, physicsClientId=cid)
                p.changeVisualShape(body, -1, textureUniqueId=tex, rgbaColor=_SHOWN, physicsClientId=cid)
                self._tile_bodies.append(body)
                lows.append(tile.vertices.min(axis=0))
                highs.append(tile.vertices.max(axis=0))
        low, high = np.array(lows, dtype=np.float64).reshape(-1, 3), np.array(highs, dtype=np.float64).reshape(-1, 3)
        self.tile_centers, self.tile_half_extents = (low + high) / 2, (high - low) / 2
        self._shown = np.ones(len(self._tile_bodies), dtype=bool)
        n = p.getNumBodies(physicsClientId=cid)
        self._lut = np.full(n + 1, -1, dtype=np.int32)  # the last entry maps -1 (no body) to itself
        self._lut[self._tile_bodies] = SCENERY_ID + np.arange(len(self._tile_bodies), dtype=np.int32)
        self._built = True

    def show(self, shown: np.ndarray) -> None:
        """Make the tiles with ``shown`` True visible to the camera and the rest not."""
        if not self._built:
            self._build()
        cid = self._client
        for i in np.flatnonzero(shown != self._shown):
            p.changeVisualShape(self._tile_bodies[i], -1, rgbaColor=_SHOWN if shown[i] else _HIDDEN,
                                physicsClientId=cid)
        self._shown = np.array(shown, dtype=bool)

    def render(self, camera: FpvCamera, cam_pos: np.ndarray, r_wc: np.ndarray, backdrop: Backdrop,
               target_pose: Pose, target_id: int, rect: Rect | None = None, lighting: Lighting | None = None,
               cull: bool = True) -> Frame:
        """The frame (or ``rect`` of it) with the target at ``target_pose``; its pixels are labelled
        ``target_id``. ``cull`` hides the tiles that cannot cover a pixel of it (no pixel changes)."""
        if not self._built:
            self._build()
        self.show(camera.sees(self.tile_centers, self.tile_half_extents, cam_pos, r_wc, rect) if cull
                  else np.ones(len(self._tile_bodies), dtype=bool))
        cid = self._client
        assert cid is not None
        p.resetBasePositionAndOrientation(self._target, target_pose[0], target_pose[1], physicsClientId=cid)
        self._lut[self._target] = target_id
        return camera.render(cid, cam_pos, r_wc, backdrop, lighting, rect, self._lut)

    def close(self) -> None:
        if self._client is not None and p.isConnected(physicsClientId=self._client):
            p.disconnect(physicsClientId=self._client)
        self._client = None
