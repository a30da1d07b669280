"""What the camera draws, in a PyBullet client of its own: the scenery's visual mesh and a copy of the
target, apart from the physics.

Bullet refreshes the bounds of every collision object on every physics step, static or not (about
0.1 us per body per step, measured), so visual tiles in the physics client cost the physics
0.15 ms a control step at 61 tiles and 0.9 ms at 352. Yet a region render wants small tiles:
TinyRenderer pays about 0.2 us for every triangle of a shown body, however small the region
(measured: 3600 scenery triangles a region render with 80 m tiles, 860 with 20 m tiles and the
five-plane culling of ``FpvCamera.sees``). This client is never stepped, so tiles here cost the
physics nothing. Before each render the target's copy takes the physics body's pose as PyBullet
reports it; the frames are the same to the bit as frames rendered in the physics client (tested).

A tile's body is created the first time a render can see it: most tiles of an episode are never in
view, and PyBullet never frees visual shapes (about 2.6 MB per rendered episode for the whole mesh,
even across a reconnect), so an episode that renders nothing creates none.

Segmentation keeps the physics meaning without a per-pixel relabelling: the copy is created with
the physics target's body id (bodies without shapes, which draw nothing, fill the ids below it),
scenery tiles take the ids above it, and pixels of no body are -1.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from sim.backdrop import Backdrop
from sim.bullet import pybullet as p
from sim.camera import FpvCamera, Frame, Lighting, Rect
from sim.scenery import SceneryPlan, SceneryTile, atlas_texture

VISUAL_TILE_M = 20.0  # about 350 tiles over the default 320 m disc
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
        self._ready = False
        self._tiles: list[SceneryTile] = []
        self.tile_centers = np.zeros((0, 3))
        self.tile_half_extents = np.zeros((0, 3))
        self._bodies = np.zeros(0, dtype=np.int64)  # -1: not created yet
        self._shown = np.zeros(0, dtype=bool)
        self._target = -1
        self._texture = -1

    def reset(self, plan: SceneryPlan | None, target_id: int) -> None:
        """A new episode: its scenery (None: bare ground) and the physics target's body id, which the
        copy takes. Nothing is created until the first render."""
        if target_id < 0:
            raise ValueError(f"target_id={target_id} is invalid: allowed a PyBullet body id >= 0")
        self._plan = None if plan is None or plan.empty else plan
        self._target = target_id
        self._ready = False

    @property
    def scenery_ids(self) -> np.ndarray:
        """Body ids (segmentation labels) of the tiles created so far."""
        return self._bodies[self._bodies >= 0]

    def _start(self) -> None:
        if self._client is None:
            self._client = p.connect(p.DIRECT)
            if self._client < 0:
                raise RenderSceneError("could not open a PyBullet DIRECT client for rendering")
        cid = self._client
        p.resetSimulation(physicsClientId=cid)
        while p.getNumBodies(physicsClientId=cid) < self._target:
            p.createMultiBody(0, -1, -1, physicsClientId=cid)  # no shape: never drawn, only takes an id
        if self._make_target(cid) != self._target:
            raise RenderSceneError(f"the render copy of the target did not get body id {self._target}")
        self._texture = -1
        self._tiles = [] if self._plan is None else self._plan.tiles(VISUAL_TILE_M)
        low = np.array([t.low for t in self._tiles], dtype=np.float64).reshape(-1, 3)
        high = np.array([t.high for t in self._tiles], dtype=np.float64).reshape(-1, 3)
        self.tile_centers, self.tile_half_extents = (low + high) / 2, (high - low) / 2
        self._bodies = np.full(len(self._tiles), -1, dtype=np.int64)
        self._shown = np.zeros(len(self._tiles), dtype=bool)
        self._ready = True

    def _create(self, index: int) -> None:
        cid = self._client
        if self._texture < 0:
            self._texture = p.loadTexture(atlas_texture(), physicsClientId=cid)
        mesh = self._tiles[index].mesh()
        visual = p.createVisualShape(p.GEOM_MESH, vertices=mesh.vertices.tolist(), indices=mesh.indices.tolist(),
                                     uvs=mesh.uvs.tolist(), normals=mesh.normals.tolist(), physicsClientId=cid)
        if visual < 0:
            raise RenderSceneError(f"PyBullet refused a scenery tile ({len(mesh.vertices)} vertices)")
        body = p.createMultiBody(0, -1, visual, (0, 0, 0), useMaximalCoordinates=True, physicsClientId=cid)
        p.changeVisualShape(body, -1, textureUniqueId=self._texture, rgbaColor=_SHOWN, physicsClientId=cid)
        self._bodies[index] = body

    def show(self, shown: np.ndarray) -> None:
        """Make the tiles with ``shown`` True visible to the camera (creating them first) and the rest not."""
        if not self._ready:
            self._start()
        cid = self._client
        for i in np.flatnonzero(shown != self._shown):
            if self._bodies[i] < 0:
                self._create(int(i))  # created shown
            else:
                p.changeVisualShape(int(self._bodies[i]), -1, rgbaColor=_SHOWN if shown[i] else _HIDDEN,
                                    physicsClientId=cid)
        self._shown = np.array(shown, dtype=bool)

    def render(self, camera: FpvCamera, cam_pos: np.ndarray, r_wc: np.ndarray, backdrop: Backdrop,
               target_pose: Pose, rect: Rect | None = None, lighting: Lighting | None = None,
               cull: bool = True) -> Frame:
        """The frame (or ``rect`` of it) with the target at ``target_pose``. ``cull`` shows only the
        tiles that may cover a pixel of it (no pixel changes)."""
        if not self._ready:
            self._start()
        self.show(camera.sees(self.tile_centers, self.tile_half_extents, cam_pos, r_wc, rect) if cull
                  else np.ones(len(self._tiles), dtype=bool))
        cid = self._client
        assert cid is not None
        p.resetBasePositionAndOrientation(self._target, target_pose[0], target_pose[1], physicsClientId=cid)
        return camera.render(cid, cam_pos, r_wc, backdrop, lighting, rect)

    def close(self) -> None:
        if self._client is not None and p.isConnected(physicsClientId=self._client):
            p.disconnect(physicsClientId=self._client)
        self._client = None
