"""One control step of both drones' rotors, autopilots and rigid bodies as one compiled CasADi Function.

``sim.quadrotor.Quadrotor.substep`` followed by ``stepSimulation`` is the reference: per physics
tick, the autopilot reads the pose and velocities PyBullet holds, the rotors give the wrench, and
Bullet integrates the free rigid body. Away from every other body that integration is Bullet's
semi-implicit Euler step with its implicit gyroscopic term and exponential-map rotation
(btSequentialImpulseConstraintSolver's external impulses, btRigidBody's
computeGyroscopicImpulseImplicit_Body, btTransformUtil::integrateTransform), with the rotation
stored as a matrix and read back as a quaternion every tick. This module writes the autopilot and
that integration, in the same order of floating-point operations, as one expression graph over all
the ticks of a control step and both drones, which CasADi evaluates in a few tens of microseconds
instead of the milliseconds the Python and PyBullet calls take. The env uses it only when both
drones stay clear of the ground, the scenery and each other for the whole step (its outputs say
how close they came); otherwise it steps PyBullet as before, so contacts are Bullet's.

A drone's state vector (``STATE``): position, the quaternion Bullet last stored its rotation from,
linear and angular velocity (world), the four rotor speeds, the velocity loop's integrators, its
held acceleration set-point and the yaw set-point.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

from sim.quadrotor import GRAVITY, QuadrotorModel

STATE = ("px", "py", "pz", "qx", "qy", "qz", "qw", "vx", "vy", "vz", "wx", "wy", "wz",
         "rotor0", "rotor1", "rotor2", "rotor3", "ix", "iy", "iz", "ax", "ay", "az", "yaw_sp")
N_STATE = len(STATE)
# Bullet, double precision: SIMD_EPSILON, and integrateTransform's limit on one tick's rotation
_BT_EPSILON = 2.220446049250313e-16
_BT_ANGULAR_MOTION_THRESHOLD = 0.5 * (3.1415926535897932384626433832795029 * 0.5)


def _ca() -> Any:
    import casadi

    return casadi


def _set_rotation(q):
    """btMatrix3x3::setRotation: the rotation matrix Bullet stores for quaternion ``q``."""
    x, y, z, w = q
    d = x * x + y * y + z * z + w * w
    s = 2.0 / d
    xs, ys, zs = x * s, y * s, z * s
    wx, wy, wz = w * xs, w * ys, w * zs
    xx, xy, xz = x * xs, x * ys, x * zs
    yy, yz, zz = y * ys, y * zs, z * zs
    return ((1.0 - (yy + zz), xy - wz, xz + wy),
            (xy + wz, 1.0 - (xx + zz), yz - wx),
            (xz - wy, yz + wx, 1.0 - (xx + yy)))


def _get_rotation(m):
    """btMatrix3x3::getRotation (scalar path): the quaternion Bullet reads back from matrix ``m``."""
    ca = _ca()
    trace = m[0][0] + m[1][1] + m[2][2]
    s = ca.sqrt(trace + 1.0)
    h = 0.5 / s
    pos = ((m[2][1] - m[1][2]) * h, (m[0][2] - m[2][0]) * h, (m[1][0] - m[0][1]) * h, s * 0.5)

    def largest(i):
        j, k = (i + 1) % 3, (i + 2) % 3
        s = ca.sqrt(m[i][i] - m[j][j] - m[k][k] + 1.0)
        out = [None, None, None, None]
        out[i] = s * 0.5
        s = 0.5 / s
        out[3] = (m[k][j] - m[j][k]) * s
        out[j] = (m[j][i] + m[i][j]) * s
        out[k] = (m[k][i] + m[i][k]) * s
        return out

    q0, q1, q2 = largest(0), largest(1), largest(2)
    first = ca.if_else(m[1][1] < m[2][2], 2, 1)
    choice = ca.if_else(m[0][0] < m[1][1], first, ca.if_else(m[0][0] < m[2][2], 2, 0))
    neg = [ca.if_else(choice == 0, q0[c], ca.if_else(choice == 1, q1[c], q2[c])) for c in range(4)]
    return tuple(ca.if_else(trace > 0.0, pos[c], neg[c]) for c in range(4))


def _quat_mul(a, b):
    """btQuaternion operator*(q1, q2)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by + ay * bw + az * bx - ax * bz,
            aw * bz + az * bw + ax * by - ay * bx,
            aw * bw - ax * bx - ay * by - az * bz)


def _quat_rotate(q, v):
    """btQuaternion quatRotate(q, v): (q * v) *= q.inverse()."""
    qx, qy, qz, qw = q
    vx, vy, vz = v
    tx = qw * vx + qy * vz - qz * vy
    ty = qw * vy + qz * vx - qx * vz
    tz = qw * vz + qx * vy - qy * vx
    tw = -qx * vx - qy * vy - qz * vz
    rx, ry, rz, rw = -qx, -qy, -qz, qw
    return (tw * rx + tx * rw + ty * rz - tz * ry,
            tw * ry + ty * rw + tz * rx - tx * rz,
            tw * rz + tz * rw + tx * ry - ty * rx)


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


class _Drone:
    """Symbolic state of one drone during the graph's construction."""

    def __init__(self, x) -> None:
        self.pos = (x[0], x[1], x[2])
        self.qn = (x[3], x[4], x[5], x[6])
        self.v = (x[7], x[8], x[9])
        self.w = (x[10], x[11], x[12])
        self.rotor = [x[13], x[14], x[15], x[16]]
        self.i = (x[17], x[18], x[19])
        self.acc = (x[20], x[21], x[22])
        self.yaw_sp = x[23]

    def vector(self):
        return _ca().vertcat(*self.pos, *self.qn, *self.v, *self.w, *self.rotor, *self.i, *self.acc, self.yaw_sp)


class _Tick:
    """The model's constants, as ``Quadrotor`` derives them, and one physics tick of one drone."""

    def __init__(self, model: QuadrotorModel, physics_hz: float) -> None:
        af, ap = model.airframe, model.autopilot
        self.af, self.ap = af, ap
        self.dt = 1.0 / physics_hz
        self.vel_every = max(1, round(physics_hz / ap.velocity_rate_hz))
        self.dt_vel = self.vel_every * self.dt
        self.alpha = 1.0 - math.exp(-self.dt / af.motor_time_constant)
        self.tan_tilt = math.tan(math.radians(ap.tilt_max_deg))
        self.rate_max_rp = math.radians(ap.rate_max_rp_deg)
        self.rate_max_y = math.radians(ap.rate_max_yaw_deg)
        self.c = af.torque_coeff / af.thrust_coeff
        self.t_min = af.thrust_coeff * af.motor_speed_min**2
        self.t_max = af.thrust_coeff * af.motor_speed_max**2
        self.inv_mass = 1.0 / af.mass
        self.gravity_force = -GRAVITY * (1.0 / self.inv_mass)
        self.inv_inertia = tuple(1.0 / j for j in af.inertia)
        self.local_inertia = tuple(1.0 / j for j in self.inv_inertia)  # btRigidBody::getLocalInertia

    def run(self, d: _Drone, cmd, velocity_loop, wind) -> None:
        """``Quadrotor.substep`` then Bullet's step of the free body, on ``d`` in place;
        ``velocity_loop`` (1 or 0) says whether the velocity loop runs this tick."""
        ca, af, ap = _ca(), self.af, self.ap
        basis = _set_rotation(d.qn)
        q = _get_rotation(basis)
        qx, qy, qz, qw = q
        vx, vy, vz = d.v
        wx, wy, wz = d.w
        r00 = 1.0 - 2.0 * (qy * qy + qz * qz)
        r01 = 2.0 * (qx * qy - qz * qw)
        r02 = 2.0 * (qx * qz + qy * qw)
        r10 = 2.0 * (qx * qy + qz * qw)
        r11 = 1.0 - 2.0 * (qx * qx + qz * qz)
        r12 = 2.0 * (qy * qz - qx * qw)
        r20 = 2.0 * (qx * qz - qy * qw)
        r21 = 2.0 * (qy * qz + qx * qw)
        r22 = 1.0 - 2.0 * (qx * qx + qy * qy)
        yaw = ca.atan2(r10, r00)
        cy, sy = ca.cos(yaw), ca.sin(yaw)
        cvx, cvy, cvz, cyr = cmd
        # velocity loop: level-frame set-point to world, PI to an acceleration, tilt-limited
        ex = cy * cvx - sy * cvy - vx
        ey = sy * cvx + cy * cvy - vy
        ez = cvz - vz
        lim, dtv = ap.vel_i_limit, self.dt_vel
        ix = ca.fmin(ca.fmax(d.i[0] + ap.vel_i_xy * ex * dtv, -lim), lim)
        iy = ca.fmin(ca.fmax(d.i[1] + ap.vel_i_xy * ey * dtv, -lim), lim)
        iz = ca.fmin(ca.fmax(d.i[2] + ap.vel_i_z * ez * dtv, -lim), lim)
        ax = ap.vel_p_xy * ex + ix
        ay = ap.vel_p_xy * ey + iy
        az = ca.fmax(ap.vel_p_z * ez + iz + GRAVITY, 0.3 * GRAVITY)
        ah = ca.hypot(ax, ay)
        ah_max = az * self.tan_tilt
        over = ah > ah_max
        ax, ay = ca.if_else(over, ax * ah_max / ah, ax), ca.if_else(over, ay * ah_max / ah, ay)
        d.i = tuple(ca.if_else(velocity_loop, new, old) for new, old in zip((ix, iy, iz), d.i, strict=True))
        d.acc = tuple(ca.if_else(velocity_loop, new, old) for new, old in zip((ax, ay, az), d.acc, strict=True))
        ax, ay, az = d.acc

        yaw_sp = d.yaw_sp + cyr * self.dt
        yaw_err = ca.remainder(yaw_sp - yaw, 2.0 * math.pi)
        yaw_sp = ca.if_else(ca.fabs(yaw_err) > 0.5, yaw + ca.copysign(0.5, yaw_err), yaw_sp)
        d.yaw_sp = yaw_sp
        axl = cy * ax + sy * ay
        ayl = -sy * ax + cy * ay
        pitch = ca.atan2(axl, az)
        roll = ca.atan2(-ayl, ca.hypot(axl, az))
        hr, hp, hy = 0.5 * roll, 0.5 * pitch, 0.5 * yaw_sp
        cr, sr, cp, sp, ch, sh = ca.cos(hr), ca.sin(hr), ca.cos(hp), ca.sin(hp), ca.cos(hy), ca.sin(hy)
        dw = cr * cp * ch + sr * sp * sh
        dx = sr * cp * ch - cr * sp * sh
        dy = cr * sp * ch + sr * cp * sh
        dz = cr * cp * sh - sr * sp * ch
        ew = qw * dw + qx * dx + qy * dy + qz * dz
        ex = qw * dx - qx * dw - qy * dz + qz * dy
        ey = qw * dy + qx * dz - qy * dw - qz * dx
        ez = qw * dz - qx * dy + qy * dx - qz * dw
        flip = ew < 0.0
        ex, ey, ez = ca.if_else(flip, -ex, ex), ca.if_else(flip, -ey, ey), ca.if_else(flip, -ez, ez)
        rmax, ymax = self.rate_max_rp, self.rate_max_y
        p_sp = ca.fmin(ca.fmax(2.0 * ap.att_p_rp * ex, -rmax), rmax)
        q_sp = ca.fmin(ca.fmax(2.0 * ap.att_p_rp * ey, -rmax), rmax)
        r_sp = ca.fmin(ca.fmax(2.0 * ap.att_p_yaw * ez + cyr * r22, -ymax), ymax)

        bp = r00 * wx + r10 * wy + r20 * wz
        bq = r01 * wx + r11 * wy + r21 * wz
        br = r02 * wx + r12 * wy + r22 * wz
        jx, jy, jz = af.inertia
        tx = jx * ap.rate_p_rp * (p_sp - bp)
        ty = jy * ap.rate_p_rp * (q_sp - bq)
        tz = jz * ap.rate_p_yaw * (r_sp - br)
        thrust = ca.fmax(af.mass * (ax * r02 + ay * r12 + az * r22), 0.0)

        a4, c4, t4 = 4.0 * af.arm, 4.0 * self.c, 0.25 * thrust
        cmd_t = (t4 - tx / a4 - ty / a4 - tz / c4,
                 t4 + tx / a4 + ty / a4 - tz / c4,
                 t4 + tx / a4 - ty / a4 + tz / c4,
                 t4 - tx / a4 + ty / a4 + tz / c4)
        kf, w = af.thrust_coeff, d.rotor
        for i in range(4):
            target = ca.sqrt(ca.fmin(ca.fmax(cmd_t[i], self.t_min), self.t_max) / kf)
            w[i] = w[i] + self.alpha * (target - w[i])
        f0, f1, f2, f3 = (kf * w[0] * w[0], kf * w[1] * w[1], kf * w[2] * w[2], kf * w[3] * w[3])
        arm, c = af.arm, self.c
        total = f0 + f1 + f2 + f3
        mx = arm * (-f0 + f1 + f2 - f3)
        my = arm * (-f0 + f1 - f2 + f3)
        mz = c * (-f0 - f1 + f2 + f3)
        rx, ry, rz = vx - wind[0], vy - wind[1], vz - wind[2]
        k = af.drag_linear + af.drag_quadratic * ca.sqrt(rx * rx + ry * ry + rz * rz)
        force = (total * r02 - k * rx, total * r12 - k * ry, total * r22 - k * rz)
        torque = (r00 * mx + r01 * my + r02 * mz,
                  r10 * mx + r11 * my + r12 * mz,
                  r20 * mx + r21 * my + r22 * mz)
        self._integrate(d, basis, q, force, torque)

    def _integrate(self, d: _Drone, basis, q, force, torque) -> None:
        """Bullet's step of a free rigid body under ``force`` and ``torque`` plus gravity."""
        ca, dt = _ca(), self.dt
        total_force = (force[0], force[1], force[2] + self.gravity_force)
        dv = tuple(f * self.inv_mass * dt for f in total_force)
        inv_i = self.inv_inertia
        scaled = tuple(tuple(basis[i][k] * inv_i[k] for k in range(3)) for i in range(3))
        inv_world = tuple(tuple(basis[j][0] * scaled[i][0] + basis[j][1] * scaled[i][1] + basis[j][2] * scaled[i][2]
                                for j in range(3)) for i in range(3))
        dw = [(inv_world[0][j] * torque[0] + inv_world[1][j] * torque[1] + inv_world[2][j] * torque[2]) * dt
              for j in range(3)]
        # computeGyroscopicImpulseImplicit_Body: one Newton step of the body-frame Euler equation
        idl = self.local_inertia
        w1 = d.w
        ob = _quat_rotate((-q[0], -q[1], -q[2], q[3]), w1)
        ibo = (idl[0] * ob[0], idl[1] * ob[1], idl[2] * ob[2])
        f = tuple(dt * c for c in _cross(ob, ibo))
        s0 = ((0.0, -ob[2], ob[1]), (ob[2], 0.0, -ob[0]), (-ob[1], ob[0], 0.0))
        s1 = ((0.0, -ibo[2], ibo[1]), (ibo[2], 0.0, -ibo[0]), (-ibo[1], ibo[0], 0.0))
        jac = [[(idl[i] if i == j else 0.0) + (s0[i][j] * idl[j] - s1[i][j]) * dt for j in range(3)]
               for i in range(3)]
        col1 = (jac[0][0], jac[1][0], jac[2][0])
        col2 = (jac[0][1], jac[1][1], jac[2][1])
        col3 = (jac[0][2], jac[1][2], jac[2][2])
        det = _dot(col1, _cross(col2, col3))
        det = ca.if_else(ca.fabs(det) > _BT_EPSILON, 1.0 / det, det)
        step = (det * _dot(f, _cross(col2, col3)), det * _dot(col1, _cross(f, col3)),
                det * _dot(col1, _cross(col2, f)))
        ob2 = (ob[0] - step[0], ob[1] - step[1], ob[2] - step[2])
        w2 = _quat_rotate(q, ob2)
        for j in range(3):
            dw[j] = dw[j] + (w2[j] - w1[j])
        v = (d.v[0] + dv[0], d.v[1] + dv[1], d.v[2] + dv[2])
        w = (w1[0] + dw[0], w1[1] + dw[1], w1[2] + dw[2])
        # btTransformUtil::integrateTransform (exponential map)
        d.pos = (d.pos[0] + v[0] * dt, d.pos[1] + v[1] * dt, d.pos[2] + v[2] * dt)
        angle2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
        angle = ca.if_else(angle2 > _BT_EPSILON, ca.sqrt(angle2), 0.0)
        angle = ca.if_else(angle * dt > _BT_ANGULAR_MOTION_THRESHOLD, _BT_ANGULAR_MOTION_THRESHOLD / dt, angle)
        small = 0.5 * dt - (dt * dt * dt) * 0.020833333333 * angle * angle  # Taylor series of the sinc
        w_scale = ca.if_else(angle < 0.001, small, ca.sin(0.5 * angle * dt) / angle)
        dorn = (w[0] * w_scale, w[1] * w_scale, w[2] * w_scale, ca.cos(angle * dt * 0.5))
        pred = _quat_mul(dorn, q)
        l2 = pred[0] * pred[0] + pred[1] * pred[1] + pred[2] * pred[2] + pred[3] * pred[3]
        inv_len = 1.0 / ca.sqrt(l2)
        d.qn = tuple(ca.if_else(l2 > _BT_EPSILON, c * inv_len, c) for c in pred)
        d.v, d.w = v, w


def _tick_function(model: QuadrotorModel, physics_hz: float) -> Any:
    """One drone's physics tick as an SX Function (state, command, velocity-loop flag, wind)."""
    ca = _ca()
    x, cmd, loop, wind = ca.SX.sym("x", N_STATE), ca.SX.sym("cmd", 4), ca.SX.sym("loop"), ca.SX.sym("wind", 3)
    d = _Drone([x[i] for i in range(N_STATE)])
    _Tick(model, physics_hz).run(d, (cmd[0], cmd[1], cmd[2], cmd[3]), loop, (wind[0], wind[1], wind[2]))
    return ca.Function("tick", [x, cmd, loop, wind], [d.vector()])


def _target_command_function() -> Any:
    """The env's command to the target: the maneuver's world velocity in the target's level frame."""
    ca = _ca()
    x, vel = ca.SX.sym("x", N_STATE), ca.SX.sym("velocity", 3)
    qx, qy, qz, qw = _get_rotation(_set_rotation((x[3], x[4], x[5], x[6])))
    yaw = ca.atan2(2.0 * (qx * qy + qz * qw), 1.0 - 2.0 * (qy * qy + qz * qz))
    c, s = ca.cos(yaw), ca.sin(yaw)
    return ca.Function("target_command", [x, vel], [ca.vertcat(c * vel[0] + s * vel[1], -s * vel[0] + c * vel[1],
                                                                vel[2], 0.0)])


def loop_flags(phase: int, substeps: int, every: int) -> list[float]:
    """1.0 at the ticks of a control step where the velocity loop runs, given ``phase`` (ticks since
    its last update modulo ``every`` at the step's start)."""
    return [1.0 if (phase + i) % every == 0 else 0.0 for i in range(substeps)]


@lru_cache(maxsize=16)
def control_step(model: QuadrotorModel, physics_hz: float, substeps: int) -> Any:
    """The CasADi Function of one control step of a chaser and a target flying ``model``.

    Inputs: the chaser's and the target's states (``STATE``), the chaser's level-frame command
    (vx, vy, vz, yaw_rate), the target's world-frame velocity set-points at the ticks where the env
    gives it a command (every velocity-loop period from the step's start: 3 values each), the wind
    (world, m/s) and ``loop_flags``. Outputs: both new states, each drone's lowest centre height
    over the step's ticks, and the least centre distance between the drones.
    """
    ca = _ca()
    tick, target_command = _tick_function(model, physics_hz), _target_command_function()
    every = _Tick(model, physics_hz).vel_every
    n_cmd = len(range(0, substeps, every))
    xc, xt = ca.SX.sym("chaser", N_STATE), ca.SX.sym("target", N_STATE)
    cmd, tgt = ca.SX.sym("command", 4), ca.SX.sym("target_velocity", 3 * n_cmd)
    wind, flags = ca.SX.sym("wind", 3), ca.SX.sym("loop", substeps)
    chaser, target, t_cmd = xc, xt, ca.SX.zeros(4)
    low_c, low_t, gap2 = [], [], []
    for i in range(substeps):
        if i % every == 0:
            t_cmd = target_command(target, tgt[3 * (i // every):3 * (i // every) + 3])
        chaser = tick(chaser, cmd, flags[i], wind)
        target = tick(target, t_cmd, flags[i], wind)
        low_c.append(chaser[2])
        low_t.append(target[2])
        gap2.append(ca.sumsqr(chaser[0:3] - target[0:3]))
    lows = ca.vertcat(ca.mmin(ca.vertcat(*low_c)), ca.mmin(ca.vertcat(*low_t)))
    gap = ca.sqrt(ca.mmin(ca.vertcat(*gap2)))
    return ca.Function("control_step", [xc, xt, cmd, tgt, wind, flags], [chaser, target, lows, gap],
                       ["chaser", "target", "command", "target_velocity", "wind", "loop"],
                       ["chaser_next", "target_next", "lowest_z", "least_gap"], {"cse": True})


class ControlStep:
    """``control_step`` evaluated through CasADi's buffer interface: arguments and results live in
    numpy arrays the Function reads and writes in place (an ordinary call converts every argument
    and result, about 0.2 ms a call, as long as the evaluation itself)."""

    def __init__(self, model: QuadrotorModel, physics_hz: float, substeps: int) -> None:
        import numpy as np

        fn = control_step(model, physics_hz, substeps)
        self._buffer, self._trigger = fn.buffer()
        self._args = [np.zeros(fn.nnz_in(i)) for i in range(fn.n_in())]
        self._results = [np.zeros(fn.nnz_out(i)) for i in range(fn.n_out())]
        for i, a in enumerate(self._args):
            self._buffer.set_arg(i, a.data)
        for i, r in enumerate(self._results):
            self._buffer.set_res(i, r.data)

    def __call__(self, chaser: Any, target: Any, command: Any, target_velocity: Any, wind: Any,
                 loop: Any) -> tuple[Any, Any, Any, float]:
        """New chaser and target states (copies), lowest centre heights, least centre distance."""
        for a, v in zip(self._args, (chaser, target, command, target_velocity, wind, loop), strict=True):
            a[:] = v
        self._trigger()
        xc, xt, lowest, gap = self._results
        return xc.copy(), xt.copy(), lowest.copy(), float(gap[0])
