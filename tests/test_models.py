"""The physics functions: correct, and usable on NumPy arrays and CasADi symbols alike."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from flightopt.models import drag, gravity, rocket
from flightopt.problems.landing_cases import CASES


def test_3d_thrust_direction_is_the_corrected_unit_vector():
    """MODELS.md §1: (cos φ sin θ, sin φ, cos φ cos θ), φ elevation, θ azimuth from +z."""
    phi, theta = np.meshgrid(np.linspace(-1.5, 1.5, 7), np.linspace(-3, 3, 9))
    ex, ey, ez = rocket.thrust_direction_3d(phi, theta)
    np.testing.assert_allclose(ex**2 + ey**2 + ez**2, 1.0, rtol=1e-15)
    np.testing.assert_allclose(np.arcsin(ey), phi, atol=1e-12)  # elevation above x–z
    assert rocket.thrust_direction_3d(0.0, 0.0) == pytest.approx((0.0, 0.0, 1.0))
    assert rocket.thrust_direction_3d(0.0, np.pi / 2) == pytest.approx((1.0, 0.0, 0.0))


def test_3d_reduces_to_2d_in_the_x_y_plane():
    ax3, ay3, az3 = rocket.acceleration_3d(2.0, 0.5, 1000.0, 0.3, np.pi / 2, 9.81)
    ax2, ay2 = rocket.acceleration_2d(2.0, 0.5, 1000.0, 0.3, 9.81)
    assert (ax3, ay3) == pytest.approx((ax2, ay2))
    assert az3 == pytest.approx(0.0, abs=1e-12)


def test_drag_opposes_motion_vector_and_per_component():
    v = (3.0, -4.0)
    fx, fy = drag.force_vector(v, 0.0, 2.0)
    assert np.hypot(fx, fy) == pytest.approx(drag.magnitude(5.0, 0.0, 2.0))  # c v² = 50
    assert fx * v[1] - fy * v[0] == pytest.approx(0.0)  # parallel to v
    assert fx * v[0] + fy * v[1] < 0
    assert drag.force_per_component(v, 0.0, 2.0) == pytest.approx((-18.0, 32.0))
    assert drag.force_1d(-10.0, 1000.0, 1e-4, 1e-3) == pytest.approx(1e-2 * np.exp(-1))


def test_inverse_square_gravity():
    assert gravity.inverse_square(0.0, 9.81, 6.4e6) == 9.81
    assert gravity.inverse_square(6.4e6, 9.81, 6.4e6) == pytest.approx(9.81 / 4)
    assert np.all(gravity.constant(np.arange(3.0), 9.81) == 9.81)


def test_models_evaluate_on_casadi_symbols():
    """Collocation (a later issue) builds its NLP from these same functions."""
    m, u, phi, theta, vx, vy, h = (
        ca.SX.sym(n) for n in ("m", "u", "phi", "theta", "vx", "vy", "h")
    )
    acc = rocket.acceleration_3d(
        m,
        u,
        1000.0,
        phi,
        theta,
        gravity.inverse_square(h, 9.81, 6e6),
        drag.force_vector((vx, vy, 0 * vx), h, 0.1, 1e-4),
    )
    f = ca.Function("f", [m, u, phi, theta, vx, vy, h], list(acc))
    args = (2.0, 0.5, 0.3, 1.2, 10.0, -20.0, 500.0)
    numeric = rocket.acceleration_3d(
        2.0,
        0.5,
        1000.0,
        0.3,
        1.2,
        gravity.inverse_square(500.0, 9.81, 6e6),
        drag.force_vector((10.0, -20.0, 0.0), 500.0, 0.1, 1e-4),
    )
    assert [float(x) for x in f(*args)] == pytest.approx(list(numeric), rel=1e-14)


def test_soft_landing_rhs_on_casadi_symbols_matches_numpy():
    problem = CASES[0].problem
    y, v, p = ca.SX.sym("y"), ca.SX.sym("v"), ca.SX.sym("p")
    rhs = ca.Function("rhs", [y, v, p], list(problem.rhs(0.0, (y, v, p), 0.01)))
    state = (1000.0, -50.0, 0.1)
    assert [float(x) for x in rhs(*state)] == pytest.approx(
        [float(x) for x in problem.rhs(0.0, state, 0.01)], rel=1e-15
    )
