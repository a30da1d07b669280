"""Procedural savannah: acacia-like trees and bushes drawn from the episode seed.

All scenery is merged into one static triangle mesh (visual) with a matching concave
collision mesh, textured from a small colour atlas. One static body keeps PyBullet's step cost
flat (separate bodies cost about 0.5 us each per physics step, measured) and one mesh keeps
the renderer's draw calls few. The atlas is generated (no files to ship) into a cache folder;
the ground and sky are painted by ``sim.backdrop``.
"""

from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from controllers.typed_config import ConfigError, check_floats

ATLAS_CELLS = 4  # the atlas is a 4 x 4 grid of colour swatches
_SWATCHES = (
    # bark (row 0), canopies (rows 1-2), bushes and dry grass (row 3); RGB 0-255
    (92, 70, 50), (110, 84, 60), (75, 58, 44), (120, 100, 80),
    (70, 98, 42), (84, 112, 50), (62, 88, 40), (96, 118, 58),
    (78, 104, 46), (58, 80, 36), (102, 124, 60), (88, 106, 52),
    (120, 128, 64), (138, 132, 70), (104, 110, 56), (150, 140, 84),
)


@dataclass(frozen=True)
class SceneryConfig:
    """Scenery density and extent. Defaults keep a rendered frame under the 16 ms budget."""

    trees: int = 120
    bushes: int = 200
    radius: float = 320.0
    center: tuple[float, float] = (60.0, 0.0)
    tree_height: tuple[float, float] = (4.0, 11.0)
    ground_tile: float = 24.0
    ground_blur_distance: float = 150.0
    haze_distance: float = 1500.0
    sky_horizon: tuple[int, int, int] = (200, 214, 228)
    sky_zenith: tuple[int, int, int] = (96, 142, 206)

    def __post_init__(self) -> None:
        check_floats(self)
        if self.trees < 0 or self.bushes < 0:
            raise ConfigError(f"scenery counts trees={self.trees}, bushes={self.bushes}: allowed >= 0")
        if not self.radius > 0:
            raise ConfigError(f"scenery.radius={self.radius} is invalid: allowed > 0")
        lo, hi = self.tree_height
        if not 0 < lo <= hi:
            raise ConfigError(f"scenery.tree_height={self.tree_height} is invalid: need 0 < low <= high")


@dataclass
class Mesh:
    vertices: np.ndarray  # (N, 3)
    indices: np.ndarray  # (M,) int, triangles
    uvs: np.ndarray  # (N, 2)
    normals: np.ndarray  # (N, 3)

    @property
    def empty(self) -> bool:
        return len(self.indices) == 0


def _swatch_uv(index: int, rng: np.random.Generator) -> tuple[float, float]:
    row, col = divmod(index, ATLAS_CELLS)
    jitter = rng.uniform(0.3, 0.7, size=2)
    return ((col + jitter[0]) / ATLAS_CELLS, (row + jitter[1]) / ATLAS_CELLS)


def _build(prisms: list[tuple]) -> Mesh:
    """The closed (possibly tapered) prisms ``(x, y, z0, z1, r0, r1, sides, uv, squash)``, from z0
    (radius r0) to z1 (radius r1), as one mesh, in their order.

    Vectorised over the prisms of one side count: per prism, numpy calls cost 0.5 ms a prism
    (profiled, most of a rendered reset); the arithmetic is the same, element by element."""
    if not prisms:
        z3, z2 = np.zeros((0, 3)), np.zeros((0, 2))
        return Mesh(z3, np.zeros(0, dtype=np.int64), z2, z3)
    sides = np.array([prism[6] for prism in prisms])
    counts = 2 * sides + 2
    starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
    v_parts: list[np.ndarray] = [np.zeros(0)] * len(prisms)
    n_parts, i_parts, uv_parts = list(v_parts), list(v_parts), list(v_parts)
    for n in np.unique(sides):
        idx = np.flatnonzero(sides == n)
        x, y, z0, z1, r0, r1 = (np.array([prisms[i][j] for i in idx], dtype=np.float64)[:, None] for j in range(6))
        squash = np.array([prisms[i][8] for i in idx], dtype=np.float64)[:, None]
        ang = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
        ring_x, ring_y = np.broadcast_to(np.cos(ang), (len(idx), n)), np.sin(ang) * squash
        verts = np.empty((len(idx), 2 * n + 2, 3))
        verts[:, :n, 0], verts[:, :n, 1], verts[:, :n, 2] = x + r0 * ring_x, y + r0 * ring_y, z0
        verts[:, n:2 * n, 0], verts[:, n:2 * n, 1], verts[:, n:2 * n, 2] = x + r1 * ring_x, y + r1 * ring_y, z1
        verts[:, 2 * n, :] = np.column_stack((x, y, z0))
        verts[:, 2 * n + 1, :] = np.column_stack((x, y, z1))
        normals = np.zeros_like(verts)
        normals[:, :n, 0] = normals[:, n:2 * n, 0] = ring_x
        normals[:, :n, 1] = normals[:, n:2 * n, 1] = ring_y
        normals[:, 2 * n, 2], normals[:, 2 * n + 1, 2] = -1.0, 1.0
        k = np.arange(n)
        k1 = (k + 1) % n
        local = np.concatenate((
            np.stack((k, k1, n + k1), axis=1), np.stack((k, n + k1, n + k), axis=1),
            np.stack((np.full(n, 2 * n), k1, k), axis=1), np.stack((np.full(n, 2 * n + 1), n + k, n + k1), axis=1),
        )).reshape(-1)
        for j, i in enumerate(idx):
            v_parts[i], n_parts[i] = verts[j], normals[j]
            i_parts[i] = local + starts[i]
            uv_parts[i] = np.tile(prisms[i][7], (2 * n + 2, 1))
    return Mesh(np.concatenate(v_parts), np.concatenate(i_parts).astype(np.int64), np.concatenate(uv_parts),
                np.concatenate(n_parts))


class SceneryPlan:
    """A scenery's prisms as drawn from its seed; the mesh is built the first time it is asked for.

    Building the mesh was 80 % of an env reset (110 of 138 ms, profiled), and an episode at
    altitude with projected perception (PPO training) never needs it: only its top height.
    """

    def __init__(self) -> None:
        self._prisms: list[tuple] = []
        self._mesh: Mesh | None = None

    def prism(self, x: float, y: float, z0: float, z1: float, r0: float, r1: float,
              sides: int, uv: tuple[float, float], squash: float = 1.0) -> None:
        self._prisms.append((x, y, z0, z1, r0, r1, sides, uv, squash))

    @property
    def empty(self) -> bool:
        return not self._prisms

    @property
    def top(self) -> float:
        """The highest vertex's height (a prism's top ring and cap centre lie at its z1)."""
        return max(prism[3] for prism in self._prisms)

    def mesh(self) -> Mesh:
        if self._mesh is None:
            self._mesh = _build(self._prisms)
        return self._mesh

    def tiles(self, size: float) -> list[SceneryTile]:
        """The prisms grouped into square ground tiles of ``size`` metres by their axis, each with
        its bounds; the tiles' meshes are built only when one is asked for.

        A renderer that draws a region of the frame creates and shows only the tiles it can see:
        TinyRenderer pays for every triangle of a shown body whatever the region's size (about
        0.2 us each, measured), and building the whole mesh and its bodies was most of a rendered
        episode's reset."""
        groups: dict[tuple[int, int], list[tuple]] = {}
        for prism in self._prisms:
            groups.setdefault((math.floor(prism[0] / size), math.floor(prism[1] / size)), []).append(prism)
        meshes = _TileMeshes([groups[key] for key in sorted(groups)])
        return [SceneryTile(groups[key], meshes, i) for i, key in enumerate(sorted(groups))]


class _TileMeshes:
    """Every tile's mesh from one vectorised ``_build`` of all their prisms, tile after tile, the
    first time any tile's mesh is asked for; a tile's mesh is its slice, the same bytes as building
    the tile alone. A tile holds one or two prisms, for which ``_build``'s fixed cost dominates: the
    270 tiles of a savannah took 89-111 ms built one by one and 8-13 ms in one pass (measured
    under load), and an episode's renders typically see about half of them."""

    def __init__(self, groups: list[list[tuple]]) -> None:
        self._groups = groups
        self._mesh: Mesh | None = None
        # a prism of n sides has 2 n + 2 vertices and 4 n triangles (see _build)
        self._vertex_starts = np.cumsum([0] + [sum(2 * q[6] + 2 for q in g) for g in groups])
        self._index_starts = np.cumsum([0] + [sum(12 * q[6] for q in g) for g in groups])

    def mesh(self, tile: int) -> Mesh:
        if self._mesh is None:
            self._mesh = _build([prism for group in self._groups for prism in group])
        m = self._mesh
        v0, v1 = int(self._vertex_starts[tile]), int(self._vertex_starts[tile + 1])
        i0, i1 = int(self._index_starts[tile]), int(self._index_starts[tile + 1])
        return Mesh(m.vertices[v0:v1], m.indices[i0:i1] - v0, m.uvs[v0:v1], m.normals[v0:v1])


class SceneryTile:
    """Some prisms of a scenery: conservative bounds at once, the mesh on demand."""

    def __init__(self, prisms: list[tuple], meshes: _TileMeshes | None = None, index: int = 0) -> None:
        self._prisms = prisms
        self._meshes, self._index = meshes, index
        reach = np.array([(x, y, max(r0, r1) * max(1.0, abs(squash)), z0, z1)
                          for x, y, z0, z1, r0, r1, _, _, squash in prisms])
        self.low = np.column_stack((reach[:, 0] - reach[:, 2], reach[:, 1] - reach[:, 2], reach[:, 3])).min(axis=0)
        self.high = np.column_stack((reach[:, 0] + reach[:, 2], reach[:, 1] + reach[:, 2], reach[:, 4])).max(axis=0)

    def mesh(self) -> Mesh:
        return _build(self._prisms) if self._meshes is None else self._meshes.mesh(self._index)


def savannah_mesh(config: SceneryConfig, rng: np.random.Generator) -> Mesh:
    return savannah_plan(config, rng).mesh()


def savannah_plan(config: SceneryConfig, rng: np.random.Generator) -> SceneryPlan:
    """Trees (trunk + flat umbrella canopy) and bushes (low domes), uniformly over a disc."""
    builder = SceneryPlan()
    cx, cy = config.center

    def spot() -> tuple[float, float]:
        r = config.radius * math.sqrt(rng.uniform())
        a = rng.uniform(0.0, 2 * math.pi)
        return cx + r * math.cos(a), cy + r * math.sin(a)

    for _ in range(config.trees):
        x, y = spot()
        h = rng.uniform(*config.tree_height)
        trunk_r = 0.12 + 0.03 * h
        canopy_r = h * rng.uniform(0.45, 0.75)
        builder.prism(x, y, 0.0, h, trunk_r, 0.7 * trunk_r, 6, _swatch_uv(int(rng.integers(0, 4)), rng))
        thick = rng.uniform(0.8, 1.6)
        builder.prism(x, y, h - 0.3, h - 0.3 + thick, canopy_r * 0.8, canopy_r, 9,
                      _swatch_uv(int(rng.integers(4, 12)), rng), squash=rng.uniform(0.7, 1.0))
    for _ in range(config.bushes):
        x, y = spot()
        r = rng.uniform(0.6, 2.0)
        builder.prism(x, y, 0.0, r * rng.uniform(0.6, 1.1), r, 0.5 * r, 7,
                      _swatch_uv(int(rng.integers(8, 16)), rng))
    return builder


def _write_png_cached(name: str, image_rgb: np.ndarray) -> str:
    folder = Path(os.environ.get("CHASEBENCH_CACHE", Path(tempfile.gettempdir()) / "chasebench-cache"))
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    if not path.exists():
        fd, tmp = tempfile.mkstemp(dir=folder, suffix=".png")
        os.close(fd)
        if not cv2.imwrite(tmp, cv2.cvtColor(image_rgb, cv2.COLOR_RGB2BGR)):
            Path(tmp).unlink(missing_ok=True)
            raise OSError(f"could not write texture {tmp}")
        os.replace(tmp, path)
    return str(path)


def atlas_texture() -> str:
    """Path of the 64 x 64 colour atlas (4 x 4 swatches with a little noise)."""
    rng = np.random.default_rng(7)
    cell = 16
    img = np.zeros((ATLAS_CELLS * cell, ATLAS_CELLS * cell, 3), dtype=np.float64)
    for idx, rgb in enumerate(_SWATCHES):
        row, col = divmod(idx, ATLAS_CELLS)
        img[row * cell:(row + 1) * cell, col * cell:(col + 1) * cell] = rgb
    img += rng.normal(0.0, 6.0, img.shape)
    return _write_png_cached("atlas_v1.png", np.clip(img, 0, 255).astype(np.uint8))
