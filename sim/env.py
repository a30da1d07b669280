"""``ActiveTrackingEnv``: a chaser quadrotor keeps a maneuvering target quadrotor in its FPV view.

Gymnasium API. Action: a velocity command (vx, vy, vz, yaw_rate) in the chaser's level frame,
in units of the scenario ``Limits`` (a Box of 4 in [-1, 1], as gymnasium and SB3 recommend),
clipped to it: ``action = command / limits``; ``command_to_action`` converts. Observation: the
paper's stack of the last 5 tuples ``[xmin, ymin, xmax, ymax, d, vx, vy, vz, yaw]``, flattened
(``controllers.observation``). ``info`` holds the
``Measurement`` a controller would see, the ground truth (``Truth``), the tracker's APCE (None when no
correlation filter ran) and, under a hardware profile, the frames processed and dropped.

Episode end: ``terminated`` after ``lost_steps`` consecutive steps without a valid detection
("lost") or on any contact of the chaser ("crash"); ``truncated`` at ``max_steps``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

from controllers.base import Measurement, VelocityCommand
from controllers.observation import ObservationBuilder
from perception.box import BoundingBox, Detection
from sim.backdrop import Backdrop
from sim.camera import FpvCamera, Frame, Rect
from sim.compute import ComputeModel
from sim.compute import profile as compute_profile
from sim.config import EnvConfig
from sim.flight_step import ControlStep, loop_flags
from sim.frontends import make_front_end
from sim.lazy_frame import LazyFrame
from sim.quadrotor import Quadrotor, QuadrotorModel, create_body, hull_points, ray_points
from sim.render_scene import RenderScene
from sim.reward import RewardTerms, reward_terms
from sim.scenarios import distribution
from sim.sensing import TargetProjector, TargetView
from sim.targets.base import BodyState, Target, TargetError, Vector3, as_target
from sim.wind import Wind
from sim.world import GROUND_Z, World

# how far below its centre a drone may reach within one control step: its size plus this speed
# times dt, far beyond any speed the autopilot reaches; the scenery's collision mesh exists by then
DRONE_SIZE_M = 0.5
REACH_SPEED_M_S = 25.0
# a control step flies through sim.flight_step when at every tick both drones' centres are this much
# beyond their size from the ground, the scenery's top and each other: Bullet makes contact points
# within centimetres (its contact threshold and margins), so there its step is the free body's
CLEARANCE_M = 0.5

TARGET_COLOR = (0.10, 0.10, 0.12, 1.0)
CHASER_COLOR = (0.75, 0.2, 0.15, 1.0)


def _contains(box: BoundingBox, point: tuple[float, float]) -> bool:
    return box.xmin <= point[0] <= box.xmax and box.ymin <= point[1] <= box.ymax



@dataclass(frozen=True, slots=True)
class Truth:
    """The ground truth of one step (``info["truth"]``): what no controller sees, for metrics,
    rewards, plots and the projected front-end. World frame ENU, metres; ``view`` is the camera's
    exact view of the target (true box, in-view flag, occlusion)."""

    chaser_position: np.ndarray
    target_position: np.ndarray
    target_velocity: np.ndarray
    distance: float
    view: TargetView
    camera_position: np.ndarray
    camera_rotation: np.ndarray

    def __eq__(self, other: object) -> bool:  # field by field, arrays by value
        if not isinstance(other, Truth):
            return NotImplemented
        return all(np.array_equal(a, b) if isinstance(a, np.ndarray) else a == b
                   for a, b in zip(self._fields(), other._fields(), strict=True))

    def _fields(self) -> tuple[Any, ...]:
        return (self.chaser_position, self.target_position, self.target_velocity, self.distance, self.view,
                self.camera_position, self.camera_rotation)

    @property
    def box(self) -> BoundingBox | None:
        """The target's true box clipped to the image (None out of view)."""
        return self.view.box

    @property
    def in_view(self) -> bool:
        return self.view.in_view

class ActiveTrackingEnv(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}  # noqa: RUF012 (gymnasium's attribute)

    def __init__(self, config: EnvConfig | None = None, render_mode: str | None = None) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode={render_mode!r} is invalid: allowed None or 'rgb_array'")
        self.config = config = config or EnvConfig()
        self.render_mode = render_mode
        sc = config.scenario
        self.limits = sc.limits
        self.camera = FpvCamera(config.camera)
        self.intrinsics = self.camera.intrinsics
        self.model = QuadrotorModel.load(config.airframe)
        self._hull = hull_points(self.model.airframe)
        self._obs = ObservationBuilder(config.observation, self.intrinsics, self.limits)
        self._compute = ComputeModel(compute_profile(config.hardware))
        self._perception = make_front_end(config.perception, config.sensing, config.detector, config.pipeline,
                                          self.intrinsics)
        self.distribution = distribution(sc.distribution)
        self._limit_array = self.limits.as_array()
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
        self.observation_space = gym.spaces.Box(self._obs.low_flat, self._obs.high_flat, dtype=np.float32)
        self.world = World(sc.physics_hz)
        airframe = self.model.airframe
        self._scene = RenderScene(lambda cid: create_body(cid, airframe, (0.0, 0.0, -50.0), 0.0, TARGET_COLOR))
        self.maneuver: Target | None = None
        self._states: tuple[BodyState, BodyState] | None = None  # target's, chaser's, at the step's start
        self._frame: LazyFrame | None = None
        self._control_step: ControlStep | None = None  # built at the first step it flies

    # ------------------------------------------------------------------ episode
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = options or {}
        sc = self.config.scenario
        episode_seed = int(self.np_random.integers(0, 2**63 - 1))
        rng_scene, rng_maneuver, rng_wind, rng_sense = (
            np.random.default_rng(s) for s in np.random.SeedSequence(episode_seed).spawn(4)
        )
        bodies = self.world.reset(self.config.scenery, rng_scene)
        self._backdrop = Backdrop(self.config.scenery, bodies.ground)
        cid = self.world.client
        self.chaser = Quadrotor(cid, self.model, (0.0, 0.0, sc.altitude), 0.0, sc.physics_hz, CHASER_COLOR)
        self.chaser.hide_from_cameras()
        self.target = Quadrotor(cid, self.model, (sc.target_ahead, 0.0, sc.altitude), 0.0,
                                sc.physics_hz, TARGET_COLOR)
        self._scene.reset(self.world.scenery_plan, self.target.body)
        self._projector = TargetProjector(self.camera, self._hull, ray_points(self.model.airframe),
                                          self.target.body)
        given = options.get("maneuver")
        self.maneuver = as_target(given) if given is not None else self.distribution.sample(rng_maneuver)
        self.wind = Wind(self.config.wind, rng_wind)
        self._perception.reset(rng_sense)
        self._compute.reset()
        self._delivered_apce = math.nan
        self._range_rng = rng_sense
        self.t = 0.0
        self.steps = 0
        self._lost = 0
        self._consecutive = 0
        self._frame = None
        self._obs.reset()
        meas, truth = self._sense()
        self.maneuver.reset(*self._body_states())
        obs = self._obs.push(meas)
        return obs, {"measurement": meas, "truth": truth, "maneuver": self.maneuver, "apce": self._apce()}

    def step(self, action):
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != (4,) or not np.all(np.isfinite(a)):
            raise ValueError(f"action {action!r} is invalid: need 4 finite values (vx, vy, vz, yaw_rate)")
        cmd = VelocityCommand.from_array(np.clip(a, -1.0, 1.0) * self._limit_array)
        sc = self.config.scenario
        self.chaser.set_command(cmd)
        wind = self.wind.velocity
        self.chaser.wind = self.target.wind = wind
        world, chaser, target, maneuver = self.world, self.chaser, self.target, self.maneuver
        world.ensure_collision(self._lowest_z - DRONE_SIZE_M - REACH_SPEED_M_S * sc.dt)
        if not self._fly_compiled(cmd, wind, maneuver):
            substeps, dt_phys = sc.substeps, 1.0 / sc.physics_hz
            for i in range(substeps):
                if i % chaser.velocity_loop_every == 0:
                    vx, vy, vz = self._target_velocity(maneuver, self.t + i * dt_phys)
                    yaw = target.yaw()
                    c, s = math.cos(yaw), math.sin(yaw)
                    target.set_command(VelocityCommand(c * vx + s * vy, -s * vx + c * vy, vz, 0.0))
                chaser.substep()
                target.substep()
                world.step()
        self.t += sc.dt
        self.steps += 1
        self.wind.advance(sc.dt)
        self._frame = None

        meas, truth = self._sense()
        detected = meas.box is not None
        self._consecutive = self._consecutive + 1 if detected else 0
        self._lost = 0 if detected else self._lost + 1
        terms = reward_terms(self.config.reward, meas.box, self.intrinsics, truth.distance,
                             sc.desired_distance, self._consecutive, sc.max_steps)
        reason = self._termination()
        terminated = reason is not None
        truncated = not terminated and self.steps >= sc.max_steps
        if truncated:
            reason = "max_steps"
        obs = self._obs.push(meas)
        info = {"measurement": meas, "truth": truth, "reward_terms": terms, "command": cmd,
                "termination": reason, "apce": self._apce(),
                "frames": {"processed": self._compute.processed, "dropped": self._compute.dropped}}
        return obs, float(terms.total), terminated, truncated, info

    def _body_states(self) -> tuple[BodyState, BodyState]:
        assert self._states is not None
        return self._states

    def _target_velocity(self, maneuver: Target, t: float) -> Vector3:
        """The target behaviour's world velocity command at ``t``, from both drones' states at the
        control step's start; a non-finite one is a ``TargetError``."""
        own, chaser = self._body_states()
        v = maneuver.command(t, own, chaser)
        if len(v) != 3 or not all(math.isfinite(c) for c in v):
            raise TargetError(f"target {type(maneuver).__name__} commanded {v!r} at t={t:.3f} s: need 3 finite "
                              f"values (m/s)")
        return v

    def _fly_compiled(self, cmd: VelocityCommand, wind: tuple[float, float, float], maneuver: Target) -> bool:
        """Fly this control step's physics ticks through ``sim.flight_step`` and set both bodies'
        poses and velocities, if both drones stay clear of the ground, the scenery and each other at
        every tick (and PyBullet has integrated each once since its creation); False, with nothing
        changed, otherwise: then the caller steps PyBullet, which makes the contacts."""
        chaser, target, sc = self.chaser, self.target, self.config.scenario
        if not (chaser.ticked and target.ticked):
            return False
        substeps, dt_phys, every = sc.substeps, 1.0 / sc.physics_hz, chaser.velocity_loop_every
        t0 = self.t
        velocities = [c for i in range(0, substeps, every) for c in self._target_velocity(maneuver, t0 + i * dt_phys)]
        if self._control_step is None:
            self._control_step = ControlStep(self.model, sc.physics_hz, substeps)
        xc, xt, lowest, gap = self._control_step(chaser.flight_state(), target.flight_state(), cmd.as_array(),
                                                 velocities, wind, loop_flags(chaser.loop_phase, substeps, every))
        floor = max(GROUND_Z, self.world.scenery_top) + DRONE_SIZE_M + CLEARANCE_M
        if min(float(lowest[0]), float(lowest[1])) <= floor or gap <= 2.0 * (DRONE_SIZE_M + CLEARANCE_M):
            return False
        chaser.set_flight_state(xc, substeps)
        target.set_flight_state(xt, substeps)
        self.world.bodies_moved()
        return True

    def _apce(self) -> float | None:
        """The APCE behind the measurement the controller gets (under a hardware profile, the delivered
        result's frame), None when no correlation filter ran (NaN would make equal infos unequal)."""
        apce = self._perception.apce if self._compute.hardware.bypass else self._delivered_apce
        return None if math.isnan(apce) else apce

    def command_to_action(self, cmd: VelocityCommand) -> np.ndarray:
        """The action that applies ``cmd`` (saturated at the limits)."""
        return np.clip(cmd.as_array() / self._limit_array, -1.0, 1.0).astype(np.float32)

    def _termination(self) -> str | None:
        if self.world.contacts(self.chaser.body):
            return "crash"
        if self._lost >= self.config.scenario.lost_steps:
            return "lost"
        return None

    # ------------------------------------------------------------------ sensing
    def _sense(self) -> tuple[Measurement, Truth]:
        c_pos, c_rot, c_vel, _ = self.chaser.state()
        t_pos, t_rot, t_vel, _ = self.target.state()
        cam_pos, r_wc = self.camera.pose(c_pos, c_rot)
        view = self._projector.view(self.world, cam_pos, r_wc, t_pos, t_rot)
        self._cam = (cam_pos, r_wc)
        self._lowest_z = float(min(c_pos[2], t_pos[2]))  # where the next step starts (scenery reach)
        det, rng_m, age = self._perceive(view)
        yaw = math.atan2(c_rot[1, 0], c_rot[0, 0])
        pitch = math.asin(max(-1.0, min(1.0, -c_rot[2, 0])))
        roll = math.atan2(c_rot[2, 1], c_rot[2, 2])
        c, s = math.cos(yaw), math.sin(yaw)
        v_level = (c * c_vel[0] + s * c_vel[1], -s * c_vel[0] + c * c_vel[1], float(c_vel[2]))
        meas = self._measurement(det, rng_m, age, v_level, (roll, pitch, yaw))
        truth = Truth(c_pos, t_pos, t_vel, float(np.linalg.norm(t_pos - c_pos)), view, cam_pos, r_wc)
        t_yaw = math.atan2(t_rot[1, 0], t_rot[0, 0])
        self._states = (BodyState.of(t_pos, t_vel, t_yaw), BodyState.of(c_pos, c_vel, yaw))
        return meas, truth

    def _range(self, det: Detection | None, view: TargetView) -> float | None:
        noise = self._range_rng.standard_normal()
        if det is not None and view.full_box is not None and _contains(view.full_box, det.box.center):
            # a rangefinder along the box centre's ray returns the target only if the ray hits it
            return max(view.distance * (1.0 + self.config.scenario.range_noise * noise), 0.0)
        return None

    def _perceive(self, view: TargetView) -> tuple[Detection | None, float | None, float]:
        """This step's detection and range, and their age: through the compute model when a hardware
        profile is set (``sim.compute``), directly otherwise. The range noise is drawn every step either
        way, so with a rendered front-end its sequence matches the no-latency run's; the projected
        front-end's own draws (same generator) are skipped on a dropped frame, so there it does not."""
        compute = self._compute
        if compute.hardware.bypass:
            det = self._perception.perceive(view, self.pixels, self._cam)
            return det, self._range(det, view), 0.0
        if compute.accepts(self.t):
            before = self._perception.calls()
            rendering = self.pixels().render_s
            t0 = time.perf_counter()
            det = self._perception.perceive(view, self.pixels, self._cam)
            # rendering is the camera's time, not perception's
            wall = time.perf_counter() - t0 - (self.pixels().render_s - rendering)
            after = self._perception.calls()
            calls = (after[0] - before[0], after[1] - before[1], after[2] - before[2])
            cost = compute.hardware.cost(calls, wall)
            compute.submit(self.t, cost, (det, self._range(det, view), self._perception.apce))
        else:
            self._range_rng.standard_normal()  # the rangefinder's draw happens every step, dropped or not
        res = compute.latest(self.t)
        if res is None:
            self._delivered_apce = math.nan
            return None, None, 0.0
        det, rng_m, self._delivered_apce = res.payload
        return det, rng_m, self.t - res.frame_time

    def _measurement(self, det: Detection | None, rng_m: float | None, age: float,
                     v_level: tuple[float, float, float], attitude: tuple[float, float, float]) -> Measurement:
        return Measurement(
            t=self.t, box=det.box if det else None, confidence=det.confidence if det else 0.0,
            source=det.source if det else "none", range=rng_m, velocity=v_level, yaw=attitude[2],
            intrinsics=self.intrinsics, age=age, roll=attitude[0], pitch=attitude[1],
        )

    # ------------------------------------------------------------------ frames
    def pixels(self) -> LazyFrame:
        """The FPV frame of the current step, rendered on demand (by regions with ``camera.roi``)."""
        if self._frame is None:
            cam = self.config.camera
            self._frame = LazyFrame(self._render, cam.width, cam.height, cam.roi)
        return self._frame

    def frame(self) -> Frame:
        """The whole FPV frame of the current step (rendered once per step, on demand)."""
        return self.pixels().frame()

    def _render(self, rect: Rect | None) -> Frame:
        cam_pos, r_wc = self._cam
        return self._scene.render(self.camera, cam_pos, r_wc, self._backdrop, self.target.pose(), rect)

    def render(self):
        if self.render_mode == "rgb_array":
            return self.frame().rgb
        return None

    def close(self) -> None:
        self._scene.close()
        self.world.close()


__all__ = ["ActiveTrackingEnv", "RewardTerms"]
