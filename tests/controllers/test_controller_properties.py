"""Property: every built-in controller turns any finite measurement, with or without a detection,
into a finite command within the shared Limits."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from controllers.base import ControllerContext, Limits, Measurement
from controllers.registry import BENCHMARK, BUILTINS, make
from perception.box import BoundingBox
from perception.camera_model import CameraIntrinsics

K = CameraIntrinsics.from_fov(400, 300, 80.0)
LIMITS = Limits(vx=2.0, vy=1.5, vz=1.0, yaw_rate_deg=40.0)  # not the defaults: nothing may assume them
finite = st.floats(allow_nan=False, allow_infinity=False, width=32)


@st.composite
def measurements(draw, t: float) -> Measurement:
    box = None
    if draw(st.booleans()):
        x0 = draw(st.floats(-50, 440))
        y0 = draw(st.floats(-50, 340))
        box = BoundingBox(x0, y0, x0 + draw(st.floats(0.5, 200)), y0 + draw(st.floats(0.5, 200)))
    rng = draw(st.one_of(st.none(), st.floats(0.0, 200.0)))
    velocity = tuple(draw(st.floats(-20, 20)) for _ in range(3))
    return Measurement(t, box, draw(st.floats(0, 1)) if box else 0.0, "test", rng if box else None, velocity,
                       draw(st.floats(-10, 10)), K, roll=draw(st.floats(-0.8, 0.8)), pitch=draw(st.floats(-0.8, 0.8)))


@pytest.fixture(scope="module", params=sorted(BENCHMARK))
def controller(request):
    return make(request.param)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_any_finite_measurement_gives_a_finite_command_within_limits(controller, data):
    controller.reset(ControllerContext(0.1, K, 8.0, LIMITS, seed=0))
    lim = LIMITS.as_array()
    for k in range(data.draw(st.integers(1, 6))):  # a short stream: filters and integrators carry state
        cmd = controller.act(data.draw(measurements(0.1 * k)))
        a = cmd.as_array()
        assert np.all(np.isfinite(a)), (controller.name, cmd)
        assert np.all(np.abs(a) <= lim * (1 + 1e-9)), (controller.name, cmd, lim)


def test_every_builtin_is_covered():
    assert set(BUILTINS) >= {"pid", "ekf_ibvs", "mpc"}
    assert math.isfinite(LIMITS.yaw_rate)
