"""The scenery mesh: each prism is the closed solid its parameters describe, wherever it sits in the
vectorised build."""

import math
from collections import Counter

import numpy as np

from sim.scenery import SceneryConfig, SceneryPlan, _build, savannah_plan


def test_a_prism_has_its_rings_caps_and_normals():
    plan = SceneryPlan()
    plan.prism(1.0, 2.0, 0.5, 3.0, 0.4, 0.2, 6, (0.25, 0.75), squash=0.8)
    m = plan.mesh()
    ang = np.arange(6) * 2 * math.pi / 6
    ring = np.column_stack((np.cos(ang), 0.8 * np.sin(ang)))
    np.testing.assert_allclose(m.vertices[:6], np.column_stack((1 + 0.4 * ring[:, 0], 2 + 0.4 * ring[:, 1],
                                                                np.full(6, 0.5))), atol=1e-12)
    np.testing.assert_allclose(m.vertices[6:12, :2], 0.2 * ring + [1.0, 2.0], atol=1e-12)
    np.testing.assert_allclose(m.vertices[12:], [[1, 2, 0.5], [1, 2, 3.0]])
    np.testing.assert_allclose(m.normals[:6, :2], ring, atol=1e-12)
    np.testing.assert_allclose(m.normals[12:], [[0, 0, -1], [0, 0, 1]])
    assert (m.uvs == [0.25, 0.75]).all() and len(m.indices) == 3 * 4 * 6


def test_every_prism_of_a_savannah_is_closed_and_indexes_its_own_vertices():
    """Closed: every edge of the mesh is shared by exactly two triangles, in opposite directions."""
    plan = savannah_plan(SceneryConfig(trees=20, bushes=30), np.random.default_rng(4))
    m = plan.mesh()
    tris = m.indices.reshape(-1, 3)
    edges = Counter((int(a), int(b)) for t in tris for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])))
    assert all(edges[(b, a)] == 1 for (a, b) in edges) and all(n == 1 for n in edges.values())
    assert tris.max() == len(m.vertices) - 1 and m.indices.dtype == np.int64


def test_a_tile_mesh_cut_from_the_shared_build_is_the_tile_built_alone():
    """Tiles slice one vectorised build of all their prisms; a renderer must get the same bytes as
    building each tile on its own (so frames stay bit-identical), at any tile size."""
    plan = savannah_plan(SceneryConfig(), np.random.default_rng(5))
    for size in (7.0, 20.0, 80.0):
        tiles = plan.tiles(size)
        assert sum(len(t.mesh().vertices) for t in tiles) == len(plan.mesh().vertices)
        for tile in tiles:
            shared, alone = tile.mesh(), _build(tile._prisms)
            for name in ("vertices", "indices", "uvs", "normals"):
                a, b = getattr(shared, name), getattr(alone, name)
                assert a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes(), (size, name)
