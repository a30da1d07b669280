"""The PyBullet world of one environment: its own DIRECT client, ground, scenery, gravity.

Each World owns a separate physics client, so several environments in one process never share
bodies, textures or state.

PyBullet frees neither a triangle mesh's collision shape on ``resetSimulation`` nor any visual
shape, even on disconnect (measured: 2.7 MB per scenery, whichever of removeBody, removeCollisionShape
or a reconnect is tried). So the world creates each scenery mesh only when something can touch it:
the visual mesh before the first rendered frame, the collision mesh when a ray or a body comes
within reach of the scenery's top. An episode at altitude then creates neither, and its results
are exactly those of a world that created both (a segment above a mesh's top cannot hit it).

The visual mesh is cut into ground tiles (``VISUAL_TILE_M``), each its own body, so a render of part
of the frame can hide the tiles outside its view (``show_tiles``): TinyRenderer skips a fully
transparent body, and otherwise pays for every triangle of it.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from sim.bullet import pybullet as p
from sim.scenery import Mesh, SceneryConfig, atlas_texture, savannah_plan

GROUND_Z = 0.0
VISUAL_TILE_M = 80.0  # 59 tiles over the default 320 m disc
_SHOWN, _HIDDEN = (1.0, 1.0, 1.0, 1.0), (1.0, 1.0, 1.0, 0.0)


class SimulationError(RuntimeError):
    """PyBullet refused an operation (lost client, failed body creation)."""


@dataclass(frozen=True)
class SceneBodies:
    ground: int


class World:
    """A DIRECT client with the static scene; dynamic bodies are added by their owners."""

    def __init__(self, physics_hz: float = 240.0) -> None:
        self.client = p.connect(p.DIRECT)
        if self.client < 0:
            raise SimulationError("could not open a PyBullet DIRECT client")
        self.physics_hz = physics_hz
        self._closed = False

    def reset(self, scenery: SceneryConfig, rng: np.random.Generator) -> SceneBodies:
        """Clear everything and lay down ground and a fresh seeded scenery."""
        cid = self.client
        p.resetSimulation(physicsClientId=cid)
        p.setGravity(0.0, 0.0, -9.81, physicsClientId=cid)
        p.setTimeStep(1.0 / self.physics_hz, physicsClientId=cid)
        ground = self._ground(scenery)
        plan = savannah_plan(scenery, rng)
        self._unseen = None if plan.empty else plan
        self._untouched = None if plan.empty else plan
        self.scenery_top = GROUND_Z if plan.empty else float(plan.top)
        self.scenery_body: int | None = None
        self.tile_bodies: list[int] = []
        self.tile_corners = np.zeros((0, 8, 3))
        self._tile_shown = np.zeros(0, dtype=bool)
        self.bodies = SceneBodies(ground)
        return self.bodies

    def ensure_collision(self, lowest_z: float) -> None:
        """Create the scenery's collision mesh if anything reaches down to ``lowest_z``, which must
        bound from below every point a ray test or contact may involve before the next call."""
        if self._untouched is not None and lowest_z <= self.scenery_top:
            plan, self._untouched = self._untouched, None
            self.scenery_body = self._static_collision(plan.mesh())

    def ensure_visuals(self) -> None:
        """Give the scenery its visual mesh, once per episode, before the first rendered frame.

        PyBullet never frees visual shapes (2.6 MB per episode measured, even across a reconnect),
        so episodes that render nothing (projected perception, PPO training) must not create one.
        Collisions and ray tests use the collision mesh made at reset either way."""
        if self._unseen is None:
            return
        mesh, self._unseen = self._unseen.mesh(), None
        cid = self.client
        tex = p.loadTexture(atlas_texture(), physicsClientId=cid)
        corners = []
        for tile in mesh.tiles(VISUAL_TILE_M):
            visual = p.createVisualShape(p.GEOM_MESH, vertices=tile.vertices.tolist(),
                                         indices=tile.indices.tolist(), uvs=tile.uvs.tolist(),
                                         normals=tile.normals.tolist(), physicsClientId=cid)
            if visual < 0:
                raise SimulationError(f"PyBullet refused a scenery tile ({len(tile.vertices)} vertices)")
            body = p.createMultiBody(0, -1, visual, (0, 0, 0), useMaximalCoordinates=True, physicsClientId=cid)
            p.changeVisualShape(body, -1, textureUniqueId=tex, rgbaColor=_SHOWN, physicsClientId=cid)
            self.tile_bodies.append(body)
            corners.append(list(itertools.product(*zip(tile.vertices.min(axis=0), tile.vertices.max(axis=0),
                                                          strict=True))))
        self.tile_corners = np.array(corners, dtype=np.float64).reshape(-1, 8, 3)
        self._tile_shown = np.ones(len(self.tile_bodies), dtype=bool)

    def show_tiles(self, shown: np.ndarray) -> None:
        """Make the scenery tiles with ``shown`` True visible to the cameras and the rest not."""
        for i in np.flatnonzero(shown != self._tile_shown):
            p.changeVisualShape(self.tile_bodies[i], -1, rgbaColor=_SHOWN if shown[i] else _HIDDEN,
                                physicsClientId=self.client)
        self._tile_shown = shown.copy()

    def _ground(self, scenery: SceneryConfig) -> int:
        """The ground's collision plane; its pixels are painted by ``sim.backdrop``."""
        collision = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=self.client)
        body = p.createMultiBody(0, collision, -1, (0, 0, GROUND_Z), physicsClientId=self.client)
        # without a visual shape PyBullet draws the collision plane; fully transparent hides it
        p.changeVisualShape(body, -1, rgbaColor=(1, 1, 1, 0), physicsClientId=self.client)
        return body

    def _static_collision(self, mesh: Mesh) -> int:
        cid = self.client
        collision = p.createCollisionShape(p.GEOM_MESH, vertices=mesh.vertices.tolist(),
                                           indices=mesh.indices.tolist(), flags=p.GEOM_FORCE_CONCAVE_TRIMESH,
                                           physicsClientId=cid)
        if collision < 0:
            raise SimulationError(f"PyBullet refused the scenery collision mesh ({len(mesh.vertices)} vertices)")
        return p.createMultiBody(0, collision, -1, (0, 0, 0), useMaximalCoordinates=True, physicsClientId=cid)

    def step(self) -> None:
        p.stepSimulation(physicsClientId=self.client)

    def contacts(self, body: int) -> list[tuple]:
        """Contacts of ``body`` from the last physics step (call ``ensure_collision`` before stepping
        a body that may reach the scenery)."""
        return p.getContactPoints(bodyA=body, physicsClientId=self.client)

    def first_hits(self, starts: np.ndarray, ends: np.ndarray) -> list[int]:
        """Body id of the first hit along each segment (-1 for none)."""
        self.ensure_collision(float(min(starts[:, 2].min(), ends[:, 2].min())))
        hits = p.rayTestBatch(starts.tolist(), ends.tolist(), physicsClientId=self.client)
        return [h[0] for h in hits]

    def is_connected(self) -> bool:
        return not self._closed and p.isConnected(physicsClientId=self.client)

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            if p.isConnected(physicsClientId=self.client):
                p.disconnect(physicsClientId=self.client)
