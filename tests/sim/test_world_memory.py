"""The scenery's collision mesh exists only once something can reach it (PyBullet never frees it)."""

import numpy as np

from sim.scenery import SceneryConfig, savannah_mesh
from sim.world import World


def _canopy_top(seed: int) -> np.ndarray:
    """Centre of the highest canopy's top cap: a point that lies on the scenery mesh."""
    v = savannah_mesh(SceneryConfig(), np.random.default_rng(seed)).vertices
    return v[np.isclose(v[:, 2], v[:, 2].max())].mean(axis=0)


def test_rays_above_the_scenery_leave_it_uncreated_and_one_into_it_hits_it():
    world = World()
    try:
        world.reset(SceneryConfig(), np.random.default_rng(5))
        top = _canopy_top(5)
        assert np.isclose(world.scenery_top, top[2])
        above = world.first_hits(np.array([[top[0], top[1], top[2] + 30.0]]), np.array([[top[0] + 5, top[1], 40.0]]))
        assert above == [-1] and world.scenery_body is None
        down = world.first_hits(np.array([[top[0], top[1], top[2] + 5.0]]), np.array([[top[0], top[1], -1.0]]))
        assert world.scenery_body is not None and down == [world.scenery_body]  # the canopy, before the ground
    finally:
        world.close()


def test_resets_do_not_grow_memory_at_altitude():
    """An episode at 50 m renders nothing and reaches no scenery: resets used to leak 2.7 MB each."""
    from sim import ActiveTrackingEnv
    from sim.config import EnvConfig

    def rss_mb() -> float:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * 4096 / 1e6

    env = ActiveTrackingEnv(EnvConfig(perception="projected"))
    try:
        env.reset(seed=0)
        before = rss_mb()
        for seed in range(1, 31):
            env.reset(seed=seed)
        grown = rss_mb() - before
    finally:
        env.close()
    assert grown < 20.0  # 30 resets leaked ~80 MB before; allocator noise is a few MB
