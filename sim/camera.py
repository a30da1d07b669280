"""The chaser's FPV camera: mount, world->pixel projection, and PyBullet rendering.

Default: 400 x 300, 80 deg horizontal FOV (fx = 238 px, 64 deg vertical FOV). At the desired
distance of 8 m the target (0.57 m rotor tip to rotor tip seen from behind) spans 17 px, above
the project's 16 px floor. The vertical FOV is what limits the YZ-plane maneuvers: at 320 x 240 and
60 deg (47 deg vertical) a nominal YZ target (5 m/s vertical peak against the chaser's 3 m/s)
climbs out of the frame within 5 s whatever the controller does (measured with the PID), so the
wider lens, closer to the paper's AirSim camera (90 deg), is the default. The camera is fixed to
the body (it pitches and rolls with it), 0.1 m ahead of the centre; the near plane at 0.3 m
keeps the chaser's own rotors out of the image.

One projection serves both the renderer (an OpenGL matrix built from the intrinsics) and the
projected perception, so the two agree to the pixel.

A region of the frame renders on its own (``render(..., rect=...)``) through an off-axis projection:
the whole frame's matrix with its clip-space x and y mapped onto the region, so the region's pixels
are the whole frame's but for a few on body edges (``tests/sim/test_region_render.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import cv2
import numpy as np

from controllers.typed_config import ConfigError, check_floats
from perception.camera_model import CameraIntrinsics
from sim.backdrop import Backdrop
from sim.bullet import pybullet as p

# optical (x right, y down, z forward) axes expressed in the body frame (x fwd, y left, z up)
_R_BODY_FROM_OPTICAL = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


Rect = tuple[int, int, int, int]  # x0, y0, x1, y1 in pixels, x1 and y1 exclusive

# measured with PyBullet 3.2.7 and Mesa's llvmpipe: the EGL plugin draws none of the scenery's meshes,
# crashed the process (SIGSEGV) within an episode, and rendered a 60 x 60 region in 11 ms to TinyRenderer's 0.6 ms
_WHY_TINY_ONLY = ("PyBullet's EGL renderer does not draw the scenery's mesh shapes and crashed the process; "
                  "TinyRenderer is the renderer whose frames the detector was trained on")

MAX_SIDE_PX = 4096  # a 4096 x 4096 RGBA frame is 64 MiB; a larger one is a typo, not a camera


@dataclass(frozen=True)
class CameraConfig:
    width: int = 400
    height: int = 300
    hfov_deg: float = 80.0
    mount_offset: tuple[float, float, float] = (0.10, 0.0, 0.0)
    uptilt_deg: float = 0.0
    near: float = 0.3
    far: float = 1500.0
    renderer: Literal["tiny"] = "tiny"
    roi: bool = True

    def __post_init__(self) -> None:
        check_floats(self)
        if not 0.0 < self.hfov_deg < 180.0:
            raise ConfigError(f"camera.hfov_deg={self.hfov_deg} is invalid: allowed 0 < hfov_deg < 180")
        if not (0 < self.width <= MAX_SIDE_PX and 0 < self.height <= MAX_SIDE_PX):
            raise ConfigError(f"camera size {self.width}x{self.height} is invalid: allowed 1 to {MAX_SIDE_PX} "
                             f"pixels a side")
        if not 0.0 < self.near < self.far:
            raise ConfigError(f"camera near={self.near}, far={self.far} are invalid: need 0 < near < far")
        if self.renderer != "tiny":
            raise ConfigError(f"camera.renderer={self.renderer!r} is invalid: allowed 'tiny' ({_WHY_TINY_ONLY})")

    @property
    def intrinsics(self) -> CameraIntrinsics:
        return CameraIntrinsics.from_fov(self.width, self.height, self.hfov_deg)


@dataclass(frozen=True)
class Lighting:
    """TinyRenderer's light; the default is PyBullet's own (for dataset variety, see sim.datasets)."""

    direction: tuple[float, float, float] = (0.4, 0.3, 1.0)
    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    ambient: float = 0.6
    diffuse: float = 0.35
    specular: float = 0.05

    def __post_init__(self) -> None:
        check_floats(self)

    def kwargs(self) -> dict:
        return {"lightDirection": self.direction, "lightColor": self.color, "lightAmbientCoeff": self.ambient,
                "lightDiffuseCoeff": self.diffuse, "lightSpecularCoeff": self.specular}


@dataclass
class Frame:
    rgb: np.ndarray  # (H, W, 3) uint8
    segmentation: np.ndarray  # (H, W) int32 body id, -1 for sky


class FpvCamera:
    """Camera rigidly mounted on a body; poses come from the body's position and rotation."""

    def __init__(self, config: CameraConfig) -> None:
        self.config = config
        self.intrinsics = config.intrinsics
        tilt = math.radians(config.uptilt_deg)
        c, s = math.cos(tilt), math.sin(tilt)
        r_tilt = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])  # pitch up about body y
        self.r_body_cam = r_tilt @ _R_BODY_FROM_OPTICAL
        self.t_body_cam = np.asarray(config.mount_offset, dtype=np.float64)
        self._projection = self._gl_projection()
        k = self.intrinsics
        u = (np.arange(config.width) + 0.5 - k.cx) / k.fx
        v = (np.arange(config.height) + 0.5 - k.cy) / k.fy
        xn, yn = np.meshgrid(u, v)
        self._xn, self._yn = xn.astype(np.float32), yn.astype(np.float32)

    def pose(self, body_pos: np.ndarray, body_rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Camera centre (world) and rotation world<-optical."""
        return body_pos + body_rot @ self.t_body_cam, body_rot @ self.r_body_cam

    def to_camera(self, points_world: np.ndarray, cam_pos: np.ndarray, r_wc: np.ndarray) -> np.ndarray:
        return (points_world - cam_pos) @ r_wc

    def project(self, points_world: np.ndarray, cam_pos: np.ndarray, r_wc: np.ndarray) -> np.ndarray:
        """World points (N, 3) -> (N, 3) of pixel u, v and depth z (metres along the optical axis)."""
        pc = self.to_camera(points_world, cam_pos, r_wc)
        uv = self.intrinsics.project(pc)
        return np.column_stack((uv, pc[:, 2]))

    def _gl_projection(self) -> list[float]:
        k, cfg = self.intrinsics, self.config
        w, h, n, f = cfg.width, cfg.height, cfg.near, cfg.far
        m = np.array([
            [2 * k.fx / w, 0.0, 1.0 - 2 * k.cx / w, 0.0],
            [0.0, 2 * k.fy / h, 2 * k.cy / h - 1.0, 0.0],
            [0.0, 0.0, -(f + n) / (f - n), -2 * f * n / (f - n)],
            [0.0, 0.0, -1.0, 0.0],
        ])
        return m.T.reshape(-1).tolist()  # column-major for OpenGL

    def _region_projection(self, rect: Rect) -> list[float]:
        """The whole frame's projection with NDC x, y rescaled so that ``rect`` fills the viewport."""
        x0, y0, x1, y1 = rect
        w, h = self.config.width, self.config.height
        full = np.array(self._projection).reshape(4, 4).T
        m = full.copy()
        rw, rh = x1 - x0, y1 - y0
        m[0] = (w / rw) * full[0] + ((w - 2 * x0) / rw - 1.0) * full[3]  # NDC x = 2 u / w - 1
        m[1] = (h / rh) * full[1] + (1.0 - (h - 2 * y0) / rh) * full[3]  # NDC y = 1 - 2 v / h
        return m.T.reshape(-1).tolist()

    def sees(self, centers: np.ndarray, half_extents: np.ndarray, cam_pos: np.ndarray, r_wc: np.ndarray,
             rect: Rect | None = None) -> np.ndarray:
        """Which axis-aligned boxes (T, 3 centres and half extents, world) may cover a pixel of ``rect``
        (default the frame), with a pixel of margin.

        Conservative: a box is dropped only when it lies wholly outside one of the five planes that
        bound the rect's view (its four sides through the camera centre, and the near plane); one
        matrix product for all boxes."""
        if len(centers) == 0:
            return np.zeros(0, dtype=bool)
        x0, y0, x1, y1 = rect or (0, 0, self.config.width, self.config.height)
        k = self.intrinsics
        a0, a1 = (x0 - 1 - k.cx) / k.fx, (x1 + 1 - k.cx) / k.fx
        b0, b1 = (y0 - 1 - k.cy) / k.fy, (y1 + 1 - k.cy) / k.fy
        # inward normals in optical coordinates: x >= a0 z, x <= a1 z, y >= b0 z, y <= b1 z, z >= near
        normals = np.array([[1.0, 0.0, -a0], [-1.0, 0.0, a1], [0.0, 1.0, -b0], [0.0, -1.0, b1], [0.0, 0.0, 1.0]])
        offsets = np.array([0.0, 0.0, 0.0, 0.0, self.config.near])
        world = normals @ r_wc.T  # each normal in world coordinates
        reach = (centers - cam_pos) @ world.T + half_extents @ np.abs(world).T  # the box's farthest point, per plane
        return (reach >= offsets).all(axis=1)

    @staticmethod
    def _gl_view(cam_pos: np.ndarray, r_wc: np.ndarray) -> list[float]:
        r_gl = r_wc * np.array([1.0, -1.0, -1.0])  # optical -> OpenGL camera axes (y up, z back)
        view = np.eye(4)
        view[:3, :3] = r_gl.T
        view[:3, 3] = -r_gl.T @ cam_pos
        return view.T.reshape(-1).tolist()

    def render(self, client: int, cam_pos: np.ndarray, r_wc: np.ndarray, backdrop: Backdrop,
               lighting: Lighting | None = None, rect: Rect | None = None) -> Frame:
        """Render the bodies seen from ``cam_pos`` (orientation ``r_wc``) over ground and sky: the
        whole frame, or only the pixels of ``rect`` (a frame of the rect's size)."""
        cfg = self.config
        extra = lighting.kwargs() if lighting is not None else {}
        whole = rect is None or rect == (0, 0, cfg.width, cfg.height)
        x0, y0, x1, y1 = (0, 0, cfg.width, cfg.height) if rect is None else rect
        if not (0 <= x0 < x1 <= cfg.width and 0 <= y0 < y1 <= cfg.height):
            raise ValueError(f"rect {rect} is not inside the {cfg.width}x{cfg.height} frame")
        w, h = x1 - x0, y1 - y0
        projection = self._projection if whole else self._region_projection((x0, y0, x1, y1))
        _, _, rgba, _, seg = p.getCameraImage(
            w, h, self._gl_view(cam_pos, r_wc), projection,
            shadow=0, renderer=p.ER_TINY_RENDERER, physicsClientId=client, **extra,
        )
        rgb = cv2.cvtColor(np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4), cv2.COLOR_RGBA2RGB)  # 60x a slice copy
        segm = np.asarray(seg, dtype=np.int32).reshape(h, w)  # PyBullet's own new array: no copy
        backdrop.paint(rgb, segm, cam_pos, r_wc, self._xn, self._yn, (x0, y0))
        return Frame(rgb, segm)
