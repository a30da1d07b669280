"""The PyBullet world of one environment: its own DIRECT client, ground, scenery, gravity.

Each World owns a separate physics client, so several environments in one process never share
bodies, textures or state.

PyBullet frees neither a triangle mesh's collision shape on ``resetSimulation`` nor any visual
shape, even on disconnect (measured: 2.7 MB per scenery, whichever of removeBody, removeCollisionShape
or a reconnect is tried). So the world creates the scenery's collision mesh only when a ray or a
body comes within reach of its top: an episode at altitude creates none, and its results are
exactly those of a world that created it (a segment above a mesh's top cannot hit it). The
scenery's visual mesh is not in this client at all: the camera draws it in a client of its own
(``sim.render_scene``), where its tiles cost the physics steps nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.bullet import pybullet as p
from sim.scenery import Mesh, SceneryConfig, SceneryPlan, savannah_plan

GROUND_Z = 0.0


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
        self._contacts_current = True

    def reset(self, scenery: SceneryConfig, rng: np.random.Generator) -> SceneBodies:
        """Clear everything and lay down ground and a fresh seeded scenery."""
        cid = self.client
        p.resetSimulation(physicsClientId=cid)
        p.setGravity(0.0, 0.0, -9.81, physicsClientId=cid)
        p.setTimeStep(1.0 / self.physics_hz, physicsClientId=cid)
        ground = self._ground(scenery)
        plan = savannah_plan(scenery, rng)
        self.scenery_plan: SceneryPlan | None = None if plan.empty else plan  # what a render scene draws
        self._untouched = self.scenery_plan
        self.scenery_top = GROUND_Z if plan.empty else float(plan.top)
        self.scenery_body: int | None = None
        self.bodies = SceneBodies(ground)
        self._contacts_current = True
        return self.bodies

    def ensure_collision(self, lowest_z: float) -> None:
        """Create the scenery's collision mesh if anything reaches down to ``lowest_z``, which must
        bound from below every point a ray test or contact may involve before the next call."""
        if self._untouched is not None and lowest_z <= self.scenery_top:
            plan, self._untouched = self._untouched, None
            self.scenery_body = self._static_collision(plan.mesh())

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
        self._contacts_current = True

    def bodies_moved(self) -> None:
        """The dynamic bodies were given new poses, every one clear of all other bodies, without a
        physics step (``sim.flight_step``): the last step's contact points are stale, and
        ``contacts`` reports none until the next step."""
        self._contacts_current = False

    def contacts(self, body: int) -> list[tuple]:
        """Contacts of ``body`` from the last physics step (call ``ensure_collision`` before stepping
        a body that may reach the scenery); none after ``bodies_moved``."""
        if not self._contacts_current:
            return []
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
