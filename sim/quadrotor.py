"""A quadrotor in PyBullet: rotor physics plus a PX4-style cascaded velocity autopilot.

Physics: four rotors with first-order speed lag produce thrust ``k_f w^2`` and drag torque
``k_m w^2``; body drag acts on the air-relative velocity. PyBullet integrates the rigid body.
The autopilot takes a ``VelocityCommand`` in the yaw-aligned level frame and runs
velocity (PI, ``velocity_rate_hz``) -> attitude (quaternion P) -> body rate (P) -> mixer at the
physics rate. Constants live in ``sim/data/x450.yaml``.

Measured step response of the default airframe (``tests/sim/test_quadrotor.py`` checks it):
a 0 -> 2 m/s forward step reaches 90% in 0.73 s with 6% overshoot; a 0 -> 60 deg/s yaw-rate
step reaches 90% in 0.11 s. These are the figures quoted in the README.

``Quadrotor.substep`` is the reference model, one physics tick in PyBullet. The env flies whole
control steps of both drones through ``sim.flight_step`` (the same autopilot and Bullet's
rigid-body step as one compiled CasADi Function) whenever they stay clear of everything, and then
sets the bodies' poses and velocities (``set_flight_state``); near the ground, the scenery or each
other it steps PyBullet with ``substep`` as here, so contacts are Bullet's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib import resources

import numpy as np

from controllers.base import VelocityCommand
from controllers.typed_config import ConfigError, check_floats, from_dict, load_yaml
from sim.bullet import pybullet as p

GRAVITY = 9.81


@dataclass(frozen=True)
class AirframeParams:
    """Physical constants of one quadrotor (SI units)."""

    mass: float = 1.0
    diagonal: float = 0.45
    inertia: tuple[float, float, float] = (0.0082, 0.0082, 0.0149)
    thrust_coeff: float = 6.0e-6
    torque_coeff: float = 1.0e-7
    motor_speed_max: float = 950.0
    motor_speed_min: float = 100.0
    motor_time_constant: float = 0.03
    drag_linear: float = 0.05
    drag_quadratic: float = 0.03
    rotor_radius: float = 0.127
    body_half_extents: tuple[float, float, float] = (0.07, 0.07, 0.04)

    def __post_init__(self) -> None:
        check_floats(self)
        for name in ("mass", "diagonal", "thrust_coeff", "torque_coeff", "motor_speed_max",
                     "motor_time_constant", "rotor_radius"):
            if not getattr(self, name) > 0:
                raise ConfigError(f"airframe.{name}={getattr(self, name)} is invalid: allowed > 0")
        if self.thrust_coeff * self.motor_speed_max**2 * 4 <= self.mass * GRAVITY:
            raise ConfigError("airframe cannot hover: 4 * thrust_coeff * motor_speed_max^2 <= m g")

    @property
    def arm(self) -> float:
        """Motor offset along body x and y (m): half the diagonal over sqrt(2)."""
        return self.diagonal / (2.0 * math.sqrt(2.0))


@dataclass(frozen=True)
class AutopilotGains:
    """Gains of the cascaded velocity autopilot."""

    velocity_rate_hz: float = 48.0
    vel_p_xy: float = 2.2
    vel_i_xy: float = 0.6
    vel_p_z: float = 3.0
    vel_i_z: float = 1.0
    vel_i_limit: float = 2.0
    tilt_max_deg: float = 35.0
    att_p_rp: float = 7.0
    att_p_yaw: float = 2.0
    rate_p_rp: float = 22.0
    rate_p_yaw: float = 15.0
    rate_max_rp_deg: float = 220.0
    rate_max_yaw_deg: float = 120.0

    def __post_init__(self) -> None:
        check_floats(self)


@dataclass(frozen=True)
class QuadrotorModel:
    airframe: AirframeParams = field(default_factory=AirframeParams)
    autopilot: AutopilotGains = field(default_factory=AutopilotGains)

    @classmethod
    def load(cls, name: str = "x450") -> QuadrotorModel:
        """The airframe file ``sim/data/<name>.yaml``."""
        path = resources.files("sim") / "data" / f"{name}.yaml"
        return from_dict(cls, load_yaml(str(path)), name)


def hull_points(airframe: AirframeParams, rim_points: int = 16) -> np.ndarray:
    """Body-frame points on the drawn shape's outline (rotor rims, hub corners), for projection."""
    a = airframe.arm
    hx, hy, hz = airframe.body_half_extents
    pts = [(sx * hx, sy * hy, sz * hz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    bx, by, bz = BATTERY_HALF
    pts += [(sx * bx, sy * by, BATTERY_Z + sz * bz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    pts += [(sx * SKID_HALF_LENGTH, sy * SKID_Y, SKID_Z + sz * SKID_RADIUS)
            for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    angles = np.linspace(0.0, 2 * math.pi, rim_points, endpoint=False)
    for mx, my in ((a, -a), (-a, a), (a, a), (-a, -a)):
        for z in (ROTOR_Z - ROTOR_HALF_THICK, ROTOR_Z + ROTOR_HALF_THICK):
            for ang in angles:
                pts.append((mx + airframe.rotor_radius * math.cos(ang),
                            my + airframe.rotor_radius * math.sin(ang), z))
        pts.append((mx, my, -MOTOR_HALF_HEIGHT))
    return np.asarray(pts, dtype=np.float64)


def ray_points(airframe: AirframeParams) -> np.ndarray:
    """Body-frame points for occlusion ray tests: the centre and the four motor hubs."""
    a = airframe.arm
    return np.array([(0.0, 0.0, 0.0)] + [(sx * a, sy * a, 0.0) for sx, sy in _MOTOR_SIGNS])


ROTOR_Z = 0.045
BATTERY_HALF = (0.07, 0.035, 0.022)
BATTERY_Z = -0.062
SKID_Y = 0.10
SKID_Z = -0.17
SKID_RADIUS = 0.016
SKID_HALF_LENGTH = 0.12
ROTOR_HALF_THICK = 0.010
MOTOR_HALF_HEIGHT = 0.025
# Motor order as PX4's quad X: front-right, rear-left, front-left, rear-right; first two spin CCW.
_MOTOR_SIGNS = ((1, -1), (-1, 1), (1, 1), (-1, -1))


def create_body(client: int, af: AirframeParams, position: tuple[float, float, float],
                 yaw: float, color: tuple[float, float, float, float]) -> int:
    a = af.arm
    arm_len = af.diagonal / 2.0
    q45 = p.getQuaternionFromEuler((0, 0, math.pi / 4))
    qm45 = p.getQuaternionFromEuler((0, 0, -math.pi / 4))
    rotor_color = (0.55, 0.55, 0.58, 1.0)
    shapes, extents, radii, lengths, positions, orientations, colors = [], [], [], [], [], [], []

    def add(kind, pos, orn=(0, 0, 0, 1), half=(0, 0, 0), radius=0.0, length=0.0, rgba=color):
        shapes.append(kind)
        extents.append(half)
        radii.append(radius)
        lengths.append(length)
        positions.append(pos)
        orientations.append(orn)
        colors.append(rgba)

    add(p.GEOM_BOX, (0, 0, 0), half=af.body_half_extents)
    add(p.GEOM_BOX, (0, 0, 0), q45, half=(arm_len, 0.012, 0.010))
    add(p.GEOM_BOX, (0, 0, 0), qm45, half=(arm_len, 0.012, 0.010))
    add(p.GEOM_BOX, (0, 0, BATTERY_Z), half=BATTERY_HALF, rgba=(0.25, 0.3, 0.55, 1.0))
    q_skid = p.getQuaternionFromEuler((0, math.pi / 2, 0))
    leg_len = abs(SKID_Z) - af.body_half_extents[2]
    for sy in (-1, 1):
        add(p.GEOM_CYLINDER, (0, sy * SKID_Y, SKID_Z), q_skid, radius=SKID_RADIUS, length=2 * SKID_HALF_LENGTH)
        add(p.GEOM_CYLINDER, (0, sy * SKID_Y, SKID_Z + leg_len / 2), radius=0.008, length=leg_len)
    for sx, sy in _MOTOR_SIGNS:
        add(p.GEOM_CYLINDER, (sx * a, sy * a, 0.0), radius=0.022, length=2 * MOTOR_HALF_HEIGHT)
        add(p.GEOM_CYLINDER, (sx * a, sy * a, ROTOR_Z), radius=af.rotor_radius,
            length=2 * ROTOR_HALF_THICK, rgba=rotor_color)
    visual = p.createVisualShapeArray(
        shapeTypes=shapes, halfExtents=extents, radii=radii, lengths=lengths,
        rgbaColors=colors, visualFramePositions=positions, visualFrameOrientations=orientations,
        physicsClientId=client,
    )
    reach = a + af.rotor_radius
    collision = p.createCollisionShape(p.GEOM_BOX, halfExtents=(reach, reach, 0.05), physicsClientId=client)
    body = p.createMultiBody(
        baseMass=af.mass, baseCollisionShapeIndex=collision, baseVisualShapeIndex=visual,
        basePosition=position, baseOrientation=p.getQuaternionFromEuler((0, 0, yaw)),
        useMaximalCoordinates=True, physicsClientId=client,
    )
    p.changeDynamics(body, -1, mass=af.mass, linearDamping=0.0, angularDamping=0.0,
                     localInertiaDiagonal=af.inertia, physicsClientId=client)
    return body


class Quadrotor:
    """One simulated quadrotor with its autopilot, living in a PyBullet client."""

    def __init__(self, client: int, model: QuadrotorModel, position: tuple[float, float, float],
                 yaw: float = 0.0, physics_hz: float = 240.0,
                 color: tuple[float, float, float, float] = (0.12, 0.12, 0.14, 1.0)) -> None:
        self.client = client
        self.model = model
        af, ap = model.airframe, model.autopilot
        self.body = create_body(client, af, position, yaw, color)
        self._dt = 1.0 / physics_hz
        self._vel_every = max(1, round(physics_hz / ap.velocity_rate_hz))
        self._dt_vel = self._vel_every * self._dt
        self._alpha = 1.0 - math.exp(-self._dt / af.motor_time_constant)
        self._cmd = VelocityCommand()
        self._counter = 0
        self._yaw_sp = yaw
        self._ix = self._iy = self._iz = 0.0
        self._acc = (0.0, 0.0, GRAVITY)
        hover = math.sqrt(af.mass * GRAVITY / (4.0 * af.thrust_coeff))
        self._w = [hover] * 4
        self.wind = (0.0, 0.0, 0.0)
        self._tan_tilt = math.tan(math.radians(ap.tilt_max_deg))
        self._rate_max_rp = math.radians(ap.rate_max_rp_deg)
        self._rate_max_y = math.radians(ap.rate_max_yaw_deg)
        self._c = af.torque_coeff / af.thrust_coeff
        self._t_min = af.thrust_coeff * af.motor_speed_min**2
        self._t_max = af.thrust_coeff * af.motor_speed_max**2
        # Bullet computes a body's inverse inertia in the world frame at the end of each tick it
        # integrates, and a pose reset leaves it as it was: the first tick after creation uses the
        # collision box's inertia (kept: the reference does so), and the first PyBullet tick after
        # ``set_flight_state`` would use the orientation of the last tick PyBullet integrated, so
        # that tick's torque is mapped through it (``_through_stale_inertia``).
        self._ticked = False
        self._stale_orn: tuple[float, float, float, float] | None = None
        self._exact_orn: tuple[float, float, float, float] | None = None

    @property
    def velocity_loop_every(self) -> int:
        """Physics steps per velocity-loop update (the rate at which a new set-point matters)."""
        return self._vel_every

    @property
    def loop_phase(self) -> int:
        """Physics ticks since the last velocity-loop update, modulo its period (0: it runs next tick)."""
        return self._counter % self._vel_every

    @property
    def ticked(self) -> bool:
        """Whether PyBullet has integrated this body since its creation (``sim.flight_step`` models
        Bullet's ticks from then on)."""
        return self._ticked

    def flight_state(self) -> np.ndarray:
        """The state vector ``sim.flight_step.STATE``: pose and velocities as PyBullet holds them
        (the quaternion the last ``set_flight_state`` stored, which PyBullet reads back rounded),
        rotor speeds and the autopilot's memory."""
        pos, orn = p.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        lin, ang = p.getBaseVelocity(self.body, physicsClientId=self.client)
        if self._exact_orn is not None:
            orn = self._exact_orn
        ax, ay, az = self._acc
        return np.array((*pos, *orn, *lin, *ang, *self._w, self._ix, self._iy, self._iz, ax, ay, az, self._yaw_sp),
                        dtype=np.float64)

    def set_flight_state(self, x: np.ndarray, ticks: int) -> None:
        """Take the state ``x`` (``sim.flight_step.STATE``) reached after ``ticks`` physics ticks:
        the body's pose and velocities go to PyBullet, the rest to the autopilot and rotors."""
        v = [float(c) for c in x]
        if self._stale_orn is None:
            self._stale_orn = p.getBasePositionAndOrientation(self.body, physicsClientId=self.client)[1]
        self._exact_orn = (v[3], v[4], v[5], v[6])
        p.resetBasePositionAndOrientation(self.body, v[0:3], self._exact_orn, physicsClientId=self.client)
        p.resetBaseVelocity(self.body, v[7:10], v[10:13], physicsClientId=self.client)
        self._w = v[13:17]
        self._ix, self._iy, self._iz = v[17:20]
        self._acc = (v[20], v[21], v[22])
        self._yaw_sp = v[23]
        self._counter += ticks

    def hide_from_cameras(self) -> None:
        """Stop drawing the body. The chaser hides from its own camera: its near-plane-clipped
        triangles cost TinyRenderer 3 ms a frame (measured) and would never be seen."""
        p.changeVisualShape(self.body, -1, rgbaColor=(1.0, 1.0, 1.0, 0.0), physicsClientId=self.client)

    def set_command(self, cmd: VelocityCommand) -> None:
        """Velocity set-point (level frame) held until the next call."""
        self._cmd = cmd

    def pose(self) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        """Position and quaternion exactly as PyBullet holds them (what a render copy is given)."""
        return p.getBasePositionAndOrientation(self.body, physicsClientId=self.client)

    def state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Position (world), rotation matrix world<-body, velocity (world), angular velocity (world)."""
        pos, orn = p.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        lin, ang = p.getBaseVelocity(self.body, physicsClientId=self.client)
        rot = np.array(p.getMatrixFromQuaternion(orn), dtype=np.float64).reshape(3, 3)
        return np.array(pos), rot, np.array(lin), np.array(ang)

    def yaw(self) -> float:
        _, orn = p.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        x, y, z, w = orn
        return math.atan2(2.0 * (x * y + z * w), 1.0 - 2.0 * (y * y + z * z))

    def substep(self) -> None:
        """Run the autopilot and rotor models for one physics step and apply the net wrench."""
        cid, body = self.client, self.body
        af, ap = self.model.airframe, self.model.autopilot
        pos, (qx, qy, qz, qw) = p.getBasePositionAndOrientation(body, physicsClientId=cid)
        (vx, vy, vz), (wx, wy, wz) = p.getBaseVelocity(body, physicsClientId=cid)
        r00 = 1.0 - 2.0 * (qy * qy + qz * qz)
        r01 = 2.0 * (qx * qy - qz * qw)
        r02 = 2.0 * (qx * qz + qy * qw)
        r10 = 2.0 * (qx * qy + qz * qw)
        r11 = 1.0 - 2.0 * (qx * qx + qz * qz)
        r12 = 2.0 * (qy * qz - qx * qw)
        r20 = 2.0 * (qx * qz - qy * qw)
        r21 = 2.0 * (qy * qz + qx * qw)
        r22 = 1.0 - 2.0 * (qx * qx + qy * qy)
        yaw = math.atan2(r10, r00)
        cy, sy = math.cos(yaw), math.sin(yaw)
        cmd = self._cmd

        if self._counter % self._vel_every == 0:
            # Velocity loop: level-frame set-point to world, PI to an acceleration, tilt-limited.
            ex = cy * cmd.vx - sy * cmd.vy - vx
            ey = sy * cmd.vx + cy * cmd.vy - vy
            ez = cmd.vz - vz
            lim, dtv = ap.vel_i_limit, self._dt_vel
            self._ix = min(max(self._ix + ap.vel_i_xy * ex * dtv, -lim), lim)
            self._iy = min(max(self._iy + ap.vel_i_xy * ey * dtv, -lim), lim)
            self._iz = min(max(self._iz + ap.vel_i_z * ez * dtv, -lim), lim)
            ax = ap.vel_p_xy * ex + self._ix
            ay = ap.vel_p_xy * ey + self._iy
            az = max(ap.vel_p_z * ez + self._iz + GRAVITY, 0.3 * GRAVITY)
            ah = math.hypot(ax, ay)
            ah_max = az * self._tan_tilt
            if ah > ah_max:
                ax, ay = ax * ah_max / ah, ay * ah_max / ah
            self._acc = (ax, ay, az)
        self._counter += 1
        ax, ay, az = self._acc

        # Attitude set-point: body z along the acceleration, heading from the integrated yaw rate.
        self._yaw_sp += cmd.yaw_rate * self._dt
        yaw_err = math.remainder(self._yaw_sp - yaw, 2.0 * math.pi)
        if abs(yaw_err) > 0.5:
            self._yaw_sp = yaw + math.copysign(0.5, yaw_err)
        axl = cy * ax + sy * ay
        ayl = -sy * ax + cy * ay
        pitch = math.atan2(axl, az)
        roll = math.atan2(-ayl, math.hypot(axl, az))
        hr, hp, hy = 0.5 * roll, 0.5 * pitch, 0.5 * self._yaw_sp
        cr, sr, cp, sp, ch, sh = math.cos(hr), math.sin(hr), math.cos(hp), math.sin(hp), math.cos(hy), math.sin(hy)
        dw = cr * cp * ch + sr * sp * sh
        dx = sr * cp * ch - cr * sp * sh
        dy = cr * sp * ch + sr * cp * sh
        dz = cr * cp * sh - sr * sp * ch
        # Attitude error q^-1 (x) q_d, in the body frame.
        ew = qw * dw + qx * dx + qy * dy + qz * dz
        ex = qw * dx - qx * dw - qy * dz + qz * dy
        ey = qw * dy + qx * dz - qy * dw - qz * dx
        ez = qw * dz - qx * dy + qy * dx - qz * dw
        if ew < 0.0:
            ex, ey, ez = -ex, -ey, -ez
        rmax, ymax = self._rate_max_rp, self._rate_max_y
        p_sp = min(max(2.0 * ap.att_p_rp * ex, -rmax), rmax)
        q_sp = min(max(2.0 * ap.att_p_rp * ey, -rmax), rmax)
        r_sp = min(max(2.0 * ap.att_p_yaw * ez + cmd.yaw_rate * r22, -ymax), ymax)

        # Rate loop (body frame) -> desired torques; collective thrust along the current body z.
        bp = r00 * wx + r10 * wy + r20 * wz
        bq = r01 * wx + r11 * wy + r21 * wz
        br = r02 * wx + r12 * wy + r22 * wz
        jx, jy, jz = af.inertia
        tx = jx * ap.rate_p_rp * (p_sp - bp)
        ty = jy * ap.rate_p_rp * (q_sp - bq)
        tz = jz * ap.rate_p_yaw * (r_sp - br)
        thrust = max(af.mass * (ax * r02 + ay * r12 + az * r22), 0.0)

        # Mixer (inverse of the X allocation), motor limits, first-order rotor lag.
        a4, c4, t4 = 4.0 * af.arm, 4.0 * self._c, 0.25 * thrust
        cmd_t = (
            t4 - tx / a4 - ty / a4 - tz / c4,
            t4 + tx / a4 + ty / a4 - tz / c4,
            t4 + tx / a4 - ty / a4 + tz / c4,
            t4 - tx / a4 + ty / a4 + tz / c4,
        )
        kf, alpha, tmin, tmax, w = af.thrust_coeff, self._alpha, self._t_min, self._t_max, self._w
        for i in range(4):
            target = math.sqrt(min(max(cmd_t[i], tmin), tmax) / kf)
            w[i] += alpha * (target - w[i])
        f0, f1, f2, f3 = (kf * w[0] * w[0], kf * w[1] * w[1], kf * w[2] * w[2], kf * w[3] * w[3])
        arm, c = af.arm, self._c
        total = f0 + f1 + f2 + f3
        mx = arm * (-f0 + f1 + f2 - f3)
        my = arm * (-f0 + f1 - f2 + f3)
        mz = c * (-f0 - f1 + f2 + f3)

        # Body drag on the air-relative velocity.
        rx, ry, rz = vx - self.wind[0], vy - self.wind[1], vz - self.wind[2]
        k = af.drag_linear + af.drag_quadratic * math.sqrt(rx * rx + ry * ry + rz * rz)
        force = (total * r02 - k * rx, total * r12 - k * ry, total * r22 - k * rz)
        torque = (
            r00 * mx + r01 * my + r02 * mz,
            r10 * mx + r11 * my + r12 * mz,
            r20 * mx + r21 * my + r22 * mz,
        )
        if self._stale_orn is not None:
            torque = _through_stale_inertia(torque, (qx, qy, qz, qw), self._stale_orn, af.inertia)
        self._ticked, self._stale_orn, self._exact_orn = True, None, None
        p.applyExternalForce(body, -1, force, pos, p.WORLD_FRAME, physicsClientId=cid)
        p.applyExternalTorque(body, -1, torque, p.WORLD_FRAME, physicsClientId=cid)


def _rotation(q: tuple[float, float, float, float]) -> np.ndarray:
    x, y, z, w = q
    return np.array([[1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)],
                     [2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)],
                     [2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)]])


def _through_stale_inertia(torque: tuple[float, float, float], orn: tuple[float, float, float, float],
                           stale: tuple[float, float, float, float],
                           inertia: tuple[float, float, float]) -> tuple[float, float, float]:
    """The torque that Bullet, holding the inverse inertia of orientation ``stale``, turns into the
    angular impulse ``torque`` gives at orientation ``orn``: I_stale I_orn^-1 torque (world)."""
    r, rs = _rotation(orn), _rotation(stale)
    j = np.asarray(inertia, dtype=np.float64)
    impulse = r @ ((r.T @ np.asarray(torque)) / j)
    out = rs @ ((rs.T @ impulse) * j)
    return (float(out[0]), float(out[1]), float(out[2]))
