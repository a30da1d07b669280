"""Rendered detector datasets: frames, boxes from the segmentation mask, and a manifest.

Two sets, seeded apart:

- **training**: independent frames over many seeded savannah scenes; the camera anywhere from 3 to
  60 m up, pitched and rolled; the target 3-30 m away (log-uniform) anywhere in or just outside the
  view, in any attitude; varied light and sky; ``empty_fraction`` of the frames without the target.
- **evaluation**, the paper's lab-style dataset made in simulation: sequences of the four target
  maneuvers (line, sine, circle, random) over a plain background (camera below the target, sky
  behind it) and a complex one (camera above, ground and trees behind), filmed by an imperfect
  operator who turns the camera toward the target with lag and hand shake, so the target leaves and
  re-enters the frame: the operator re-aims only once the target is ``operator_deadband_deg`` off
  the optical axis, then follows with a first-order lag until it is centred again; it also walks
  (up to 3 m/s) to keep the target between 6 and 18 m away. Now and then
  (``distraction_rate`` per frame) the operator looks away, panning slowly for a few seconds.

Labels come from the rendered segmentation mask (tight box, pixel count); ``visible`` is the
fraction of the target inside the image times the fraction of its ray-tested points not occluded.
Each set folder holds ``images/*.png``, ``masks/*.png`` (target pixels, for background swaps),
``labels.csv`` (with each frame's camera centre and world<-optical rotation as a quaternion, what a
phone's or gimbal's IMU would give a tracker) and ``manifest.json`` (seed, config, counts), written
so that an interrupted run leaves no half-written manifest.
"""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import cv2
import numpy as np
from scipy.spatial.transform import Rotation

from controllers.atomic_files import write_text_atomic
from controllers.typed_config import ConfigError, check_floats
from perception.box import BoundingBox
from sim.backdrop import Backdrop
from sim.bullet import pybullet as p
from sim.camera import CameraConfig, FpvCamera, Frame, Lighting
from sim.maneuvers import CircleManeuver, LineManeuver, Maneuver, RandomManeuver, SineManeuver
from sim.quadrotor import QuadrotorModel, create_body, hull_points, ray_points
from sim.render_scene import RenderScene
from sim.scenery import SceneryConfig
from sim.sensing import TargetProjector, TargetView
from sim.world import World

CAMERA_COLUMNS = ("cam_x", "cam_y", "cam_z", "cam_qx", "cam_qy", "cam_qz", "cam_qw")  # world<-optical
LABEL_COLUMNS = ("image", "sequence", "frame", "present", "xmin", "ymin", "xmax", "ymax", "pixels", "visible",
                 "distance", *CAMERA_COLUMNS)


@dataclass(frozen=True)
class TrainSetConfig:
    frames: int = 8000
    scenes: int = 40
    empty_fraction: float = 0.12
    distance: tuple[float, float] = (3.0, 30.0)
    seed: int = 1

    def __post_init__(self) -> None:
        check_floats(self)
        if self.frames < 1 or self.scenes < 1:
            raise ConfigError(f"frames={self.frames}, scenes={self.scenes}: allowed >= 1")
        if not 0 <= self.empty_fraction <= 1:
            raise ConfigError(f"empty_fraction={self.empty_fraction} is invalid: allowed [0, 1]")
        lo, hi = self.distance
        if not 0.5 <= lo < hi:
            raise ConfigError(f"distance={self.distance} is invalid: need 0.5 <= low < high")


@dataclass(frozen=True)
class EvalSetConfig:
    sequences_per_case: int = 2
    frames_per_sequence: int = 300
    dt: float = 0.1
    operator_lag: float = 1.0
    operator_shake_deg: float = 3.0
    operator_deadband_deg: float = 28.0
    distraction_rate: float = 0.008
    distraction_seconds: tuple[float, float] = (1.5, 3.5)
    seed: int = 900_000

    def __post_init__(self) -> None:
        check_floats(self)
        if self.sequences_per_case < 1 or self.frames_per_sequence < 1:
            raise ConfigError("sequences_per_case and frames_per_sequence must be >= 1")
        if not self.dt > 0 or not self.operator_lag > 0:
            raise ConfigError(f"dt={self.dt}, operator_lag={self.operator_lag}: allowed > 0")


RIG_TARGET_COLOR = (0.10, 0.10, 0.12, 1.0)
MANEUVERS = ("line", "sine", "circle", "random")
BACKGROUNDS = ("plain", "complex")


def look_rotation(forward: np.ndarray, roll: float = 0.0) -> np.ndarray:
    """World<-optical rotation looking along ``forward`` (z) with the image's 'down' toward -z world."""
    z = forward / np.linalg.norm(forward)
    up = np.array([0.0, 0.0, 1.0])
    x = np.cross(z, up)
    if np.linalg.norm(x) < 1e-6:
        x = np.array([1.0, 0.0, 0.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    c, s = math.cos(roll), math.sin(roll)
    return np.column_stack((c * x + s * y, -s * x + c * y, z))


def _rotation(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """World<-body rotation, ZYX Euler angles (positive pitch is nose down)."""
    return Rotation.from_euler("ZYX", (yaw, pitch, roll)).as_matrix()


class RenderRig:
    """A world with the target body only; the camera is placed freely (no chaser)."""

    def __init__(self, camera: CameraConfig | None = None, scenery: SceneryConfig | None = None) -> None:
        self.camera = FpvCamera(camera or CameraConfig())
        self.scenery = scenery or SceneryConfig()
        self.world = World()
        model = QuadrotorModel.load()
        self._hull = hull_points(model.airframe)
        self._rays = ray_points(model.airframe)
        self._model = model
        self._scene = RenderScene(lambda cid: create_body(cid, model.airframe, (0, 0, -50), 0.0, RIG_TARGET_COLOR))

    def new_scene(self, rng: np.random.Generator, vary_sky: bool = False) -> None:
        """Fresh seeded scenery; with ``vary_sky`` the sky colours and haze are drawn too."""
        scenery = self.scenery
        if vary_sky:
            scale = rng.uniform(0.8, 1.1, size=(2, 1)) * rng.uniform(0.97, 1.03, size=(2, 3))
            scenery = replace(scenery, sky_horizon=_scaled_rgb(scenery.sky_horizon, scale[0]),
                              sky_zenith=_scaled_rgb(scenery.sky_zenith, scale[1]),
                              haze_distance=float(rng.uniform(600.0, 2500.0)))
        bodies = self.world.reset(scenery, rng)
        self.backdrop = Backdrop(scenery, bodies.ground)
        self.target = create_body(self.world.client, self._model.airframe, (0, 0, -50), 0.0, RIG_TARGET_COLOR)
        self._scene.reset(self.world.scenery_plan, self.target)
        self.projector = TargetProjector(self.camera, self._hull, self._rays, self.target)

    def shot(self, cam_pos: np.ndarray, r_wc: np.ndarray, target_pos: np.ndarray, target_rot: np.ndarray,
             lighting: Lighting | None = None) -> tuple[Frame, TargetView]:
        quat = Rotation.from_matrix(target_rot).as_quat().tolist()
        p.resetBasePositionAndOrientation(self.target, target_pos.tolist(), quat, physicsClientId=self.world.client)
        view = self.projector.view(self.world, cam_pos, r_wc, target_pos, target_rot)
        pose = (tuple(target_pos.tolist()), tuple(quat))
        return self._scene.render(self.camera, cam_pos, r_wc, self.backdrop, pose, lighting=lighting), view

    def close(self) -> None:
        self._scene.close()
        self.world.close()


def mask_label(frame: Frame, target: int) -> tuple[BoundingBox | None, np.ndarray]:
    """Tight box of the target's pixels (continuous coordinates) and its binary mask."""
    mask = frame.segmentation == target
    ys, xs = np.nonzero(mask)
    if len(xs) == 0:
        return None, mask
    return BoundingBox(float(xs.min()), float(ys.min()), float(xs.max() + 1), float(ys.max() + 1)), mask


def _scaled_rgb(rgb: tuple[int, int, int], factors: np.ndarray) -> tuple[int, int, int]:
    r, g, b = (int(min(255, c * f)) for c, f in zip(rgb, factors, strict=True))
    return r, g, b


def _random_lighting(rng: np.random.Generator) -> Lighting:
    az, el = rng.uniform(0, 2 * math.pi), rng.uniform(0.2, 1.4)
    tint = 1.0 + rng.uniform(-0.08, 0.08, size=3)
    return Lighting((math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)),
                    (float(tint[0]), float(tint[1]), float(tint[2])), float(rng.uniform(0.35, 0.8)),
                    float(rng.uniform(0.2, 0.7)), float(rng.uniform(0.0, 0.2)))


class _Writer:
    """Images, masks and label rows of one set; the manifest is written last, atomically."""

    def __init__(self, out: Path) -> None:
        self.out = out
        (out / "images").mkdir(parents=True, exist_ok=True)
        (out / "masks").mkdir(exist_ok=True)
        self.rows: list[dict] = []

    def add(self, name: str, sequence: str, index: int, frame: Frame, box: BoundingBox | None,
            mask: np.ndarray, view: TargetView, camera: tuple[np.ndarray, np.ndarray]) -> None:
        """``camera``: the centre (world) and world<-optical rotation the frame was taken with."""
        cv2.imwrite(str(self.out / "images" / f"{name}.png"), cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2BGR))
        present = box is not None
        if present:
            cv2.imwrite(str(self.out / "masks" / f"{name}.png"), mask.astype(np.uint8) * 255)
        b = box.as_tuple() if box is not None else ("",) * 4
        visible = view.inside_fraction * view.visible_fraction if present else 0.0
        pose = (*(round(float(x), 6) for x in camera[0]),
                *(round(float(q), 12) for q in Rotation.from_matrix(camera[1]).as_quat()))
        self.rows.append(dict(zip(LABEL_COLUMNS, (f"{name}.png", sequence, index, int(present), *b,
                                                  int(mask.sum()), round(visible, 4), round(view.distance, 3),
                                                  *pose), strict=True)))

    def finish(self, manifest: dict) -> dict:
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=LABEL_COLUMNS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(self.rows)
        write_text_atomic(self.out / "labels.csv", buf.getvalue())
        manifest = {**manifest, "frames": len(self.rows),
                    "with_target": sum(r["present"] for r in self.rows),
                    "without_target": sum(1 - r["present"] for r in self.rows)}
        write_text_atomic(self.out / "manifest.json", json.dumps(manifest, indent=2) + "\n")
        return manifest


def generate_training_set(out: Path, config: TrainSetConfig, camera: CameraConfig | None = None,
                          progress=None) -> dict:
    """Independent frames over ``config.scenes`` scenes; returns the manifest."""
    rig = RenderRig(camera)
    k = rig.camera.intrinsics
    writer = _Writer(out)
    root = np.random.SeedSequence(config.seed)
    per_scene = math.ceil(config.frames / config.scenes)
    log_lo, log_hi = math.log(config.distance[0]), math.log(config.distance[1])
    index = 0
    for scene_seq in root.spawn(config.scenes):
        rng = np.random.default_rng(scene_seq)
        rig.new_scene(rng, vary_sky=True)
        for _ in range(per_scene):
            if index >= config.frames:
                break
            cam_pos = np.array([rng.uniform(-60, 60), rng.uniform(-60, 60), rng.uniform(3.0, 60.0)])
            r_wc = _rotation(rng.uniform(0, 2 * math.pi), rng.uniform(-0.35, 0.5), rng.uniform(-0.45, 0.45)) \
                @ np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
            empty = rng.uniform() < config.empty_fraction
            for _attempt in range(20):
                u = rng.uniform(-0.03, 1.03) * k.width
                v = rng.uniform(-0.03, 1.03) * k.height
                if empty:
                    u, v = u + math.copysign(1.5 * k.width, u - k.cx), v
                d = math.exp(rng.uniform(log_lo, log_hi))
                ray = r_wc @ np.array([(u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0])
                target_pos = cam_pos + d * ray / np.linalg.norm(ray)
                if target_pos[2] > 1.0:
                    break
            target_rot = _rotation(rng.uniform(0, 2 * math.pi), rng.normal(0, 0.25), rng.normal(0, 0.25))
            frame, view = rig.shot(cam_pos, r_wc, target_pos, target_rot, _random_lighting(rng))
            box, mask = mask_label(frame, rig.target)
            writer.add(f"{index:06d}", "train", index, frame, box, mask, view, (cam_pos, r_wc))
            index += 1
            if progress:
                progress(1)
    rig.close()
    return writer.finish({"set": "training", "seed": config.seed, "config": asdict(config),
                          "camera": asdict(camera or CameraConfig())})


def _eval_maneuver(name: str, rng: np.random.Generator, duration: float) -> Maneuver:
    if name == "line":
        ang = rng.uniform(0, 2 * math.pi)
        return LineManeuver((math.cos(ang), math.sin(ang), rng.uniform(-0.2, 0.2)), rng.uniform(1.5, 3.5))
    if name == "sine":
        return SineManeuver(float(rng.uniform(3.0, 6.0)), float(rng.uniform(0.08, 0.15)),
                            "xy" if rng.uniform() < 0.5 else "yz")
    if name == "circle":
        return CircleManeuver(float(rng.uniform(2.0, 4.0)), float(rng.uniform(6.0, 12.0)))
    return RandomManeuver.sample(rng, duration, speed=2.5)


def generate_evaluation_set(out: Path, config: EvalSetConfig, camera: CameraConfig | None = None,
                            progress=None) -> dict:
    """Sequences: 4 maneuvers x 2 backgrounds x ``sequences_per_case``; returns the manifest."""
    rig = RenderRig(camera)
    writer = _Writer(out)
    seqs = np.random.SeedSequence(config.seed).spawn(len(MANEUVERS) * len(BACKGROUNDS) * config.sequences_per_case)
    n = 0
    duration = config.frames_per_sequence * config.dt
    alpha = 1.0 - math.exp(-config.dt / config.operator_lag)
    shake = math.radians(config.operator_shake_deg)
    for maneuver_name in MANEUVERS:
        for background in BACKGROUNDS:
            for rep in range(config.sequences_per_case):
                rng = np.random.default_rng(seqs[n])
                n += 1
                name = f"{maneuver_name}_{background}_{rep}"
                rig.new_scene(rng)
                maneuver = _eval_maneuver(maneuver_name, rng, duration)
                altitude = rng.uniform(25.0, 45.0)
                above = 12.0 if background == "complex" else -6.0
                start = rng.uniform(8.0, 14.0)
                target = np.array([start, 0.0, altitude])
                cam_pos = np.array([0.0, 0.0, altitude + above + rng.uniform(-2, 2)])
                aim = (target - cam_pos) / np.linalg.norm(target - cam_pos)
                shake_state = np.zeros(2)
                following = False
                distracted = 0
                pan = np.zeros(3)
                for i in range(config.frames_per_sequence):
                    t = i * config.dt
                    wanted = (target - cam_pos) / np.linalg.norm(target - cam_pos)
                    off = math.degrees(math.acos(float(np.clip(wanted @ aim, -1.0, 1.0))))
                    following = off > config.operator_deadband_deg or (following and off > 3.0)
                    if distracted == 0 and rng.uniform() < config.distraction_rate:
                        distracted = int(rng.uniform(*config.distraction_seconds) / config.dt)
                        pan = np.cross(aim, [0.0, 0.0, 1.0]) * rng.choice([-1.0, 1.0]) * 0.04
                    if distracted > 0:
                        distracted -= 1
                        aim = (aim + pan) / np.linalg.norm(aim + pan)
                    elif following:
                        aim = aim + alpha * (wanted - aim)
                        aim /= np.linalg.norm(aim)
                    shake_state = 0.8 * shake_state + 0.6 * shake * rng.standard_normal(2)
                    yaw = math.atan2(aim[1], aim[0]) + shake_state[0]
                    pitch = math.atan2(aim[2], math.hypot(aim[0], aim[1])) + shake_state[1]
                    forward = np.array([math.cos(pitch) * math.cos(yaw), math.cos(pitch) * math.sin(yaw),
                                        math.sin(pitch)])
                    r_wc = look_rotation(forward, roll=0.05 * math.sin(0.7 * t))
                    vel = np.asarray(maneuver.velocity(t))
                    heading = math.atan2(vel[1], vel[0]) if np.linalg.norm(vel[:2]) > 0.1 else 0.0
                    target_rot = _rotation(heading, 0.08 * min(float(np.linalg.norm(vel)), 4.0), 0.0)
                    frame, view = rig.shot(cam_pos, r_wc, target, target_rot)
                    box, mask = mask_label(frame, rig.target)
                    writer.add(f"{name}_{i:04d}", name, i, frame, box, mask, view, (cam_pos, r_wc))
                    target = target + vel * config.dt
                    rng_now = float(np.linalg.norm(target - cam_pos))
                    if not 6.0 <= rng_now <= 18.0:
                        toward = (target - cam_pos) / rng_now * (1.0 if rng_now > 18.0 else -1.0)
                        cam_pos = cam_pos + 3.0 * config.dt * toward * np.array([1.0, 1.0, 0.3])
                    target[2] = max(target[2], 3.0)
                    if progress:
                        progress(1)
    rig.close()
    return writer.finish({"set": "evaluation", "seed": config.seed, "config": asdict(config),
                          "camera": asdict(camera or CameraConfig()), "maneuvers": list(MANEUVERS),
                          "backgrounds": list(BACKGROUNDS)})
