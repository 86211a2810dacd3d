"""The driving cost (eq. 11/12) defined once: its derivatives against finite differences, its
plain-float path against its numpy path, and the observation layout it reads."""

from __future__ import annotations

import numpy as np
import pytest

from gps_sumo.envs.cost import DrivingCost, driving_terms
from gps_sumo.envs.cost_terms import QuadraticTerm
from gps_sumo.envs.observation import Feature, ObservationLayout, observation_layout
from gps_sumo.errors import ConfigError
from gps_sumo.gps.cost import CostExpansion, CostFunction
from gps_sumo.scenario.cost_params import CostParams

PARAMS = CostParams(v_ref=8.0, accel_limit=4.0, steer_limit=0.5)
TERM_NAMES = ["lateral", "yaw", "speed", "accel", "steer", "front_gap", "front_speed",
              "keep_right", "left_edge", "side_left_front", "side_left_rear", "side_right_front",
              "side_right_rear", "near"]


def _fd_expansion(cost: DrivingCost, x: np.ndarray, u: np.ndarray, h: float = 1e-4
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Central differences of ``cost.value`` in ``z = [x, u]``: gradient ``(n,)``, Hessian
    ``(n, n)``."""
    z = np.concatenate([x, u])
    dx, n = len(x), len(z)

    def f(zz: np.ndarray) -> float:
        return float(cost.value(zz[:dx], zz[dx:]))

    eye = h * np.eye(n)
    g = np.array([(f(z + eye[i]) - f(z - eye[i])) / (2 * h) for i in range(n)])
    H = np.array([[(f(z + eye[i] + eye[j]) - f(z + eye[i] - eye[j]) - f(z - eye[i] + eye[j])
                    + f(z - eye[i] - eye[j])) / (4 * h * h) for j in range(n)] for i in range(n)])
    return g, H


def _random_state(rng: np.random.Generator, dx: int, active: bool) -> np.ndarray:
    """A state at least 1 m (gap) / 0.3 m (dlat) away from eq. 12's gate boundary."""
    x = np.array([rng.normal(0, 0.5), rng.normal(0, 0.1), rng.uniform(2, 14)])
    if dx == 3:
        return x
    if active:
        gap, dlat = rng.uniform(1, 19), rng.uniform(-2.3, 2.3)
    elif rng.random() < 0.5:
        gap, dlat = rng.uniform(21, 50), rng.uniform(-2.3, 2.3)  # too far
    else:
        gap, dlat = rng.uniform(1, 19), rng.choice([-1, 1]) * rng.uniform(2.9, 4)  # other lane
    return np.concatenate([x, [gap, rng.normal(0, 3), dlat]])


@pytest.mark.parametrize(("dx", "active"), [(3, False), (6, True), (6, False)])
def test_derivatives_match_finite_differences(dx: int, active: bool) -> None:
    rng = np.random.default_rng(dx + 10 * active)
    params = CostParams(v_ref=7.0, accel_limit=3.0, steer_limit=0.6, alpha_v=0.3, beta_gap=1.5,
                        beta_dv=0.7)
    cost = DrivingCost(params)
    for _ in range(10):
        x = _random_state(rng, dx, active)
        u = rng.uniform(-1, 1, 2)
        e = cost(x[None], u[None])
        g, H = _fd_expansion(cost, x, u)
        assert (e.lx[0, 3:] != 0).any() == active  # eq. 12's gradient only where it applies
        assert e.l[0] == float(cost.value(x, u))
        np.testing.assert_allclose(e.lx[0], g[:dx], atol=1e-6)
        np.testing.assert_allclose(e.lu[0], g[dx:], atol=1e-6)
        np.testing.assert_allclose(e.lxx[0], H[:dx, :dx], atol=1e-4)
        np.testing.assert_allclose(e.luu[0], H[dx:, dx:], atol=1e-4)
        np.testing.assert_allclose(e.lux[0], H[dx:, :dx], atol=1e-4)


def test_expansion_shapes_and_protocol() -> None:
    cost: CostFunction = DrivingCost(PARAMS)
    rng = np.random.default_rng(0)
    X = np.column_stack([rng.normal(size=(7, 3)) + np.array([0, 0, 8]), rng.uniform(0, 40, 7),
                         rng.normal(size=(7, 2))])
    e = cost(X, rng.uniform(-1, 1, (7, 2)))
    assert isinstance(e, CostExpansion)
    assert (e.l.shape, e.lx.shape, e.lu.shape) == ((7,), (7, 6), (7, 2))
    assert (e.lxx.shape, e.luu.shape, e.lux.shape) == ((7, 6, 6), (7, 2, 2), (7, 2, 6))


def test_terms_values_and_their_plain_float_path() -> None:
    cost = DrivingCost(PARAMS)
    x = np.array([0.5, -0.1, 6.0, 12.0, -2.0, 0.5])  # eq. 12 active
    u = np.array([0.5, -0.2])
    terms = cost.terms(x, u)
    assert list(terms) == TERM_NAMES
    expected = {"lateral": 0.25, "yaw": 2.0 * 0.01, "speed": 0.2 * 4.0, "accel": 0.05 * 4.0,
                "steer": 2.0 * 0.01, "front_gap": 8.0, "front_speed": 2.0}
    for name, value in expected.items():
        assert float(terms[name]) == pytest.approx(value, rel=1e-12)
    assert float(cost.value(x, u)) == pytest.approx(sum(expected.values()), rel=1e-12)
    free = cost.terms(x[:3], u)
    assert float(free["front_gap"]) == float(free["front_speed"]) == 0.0
    for name in TERM_NAMES[7:]:  # the paper's states have no y_route or neighbours
        assert float(terms[name]) == 0.0
    rng = np.random.default_rng(1)
    for _ in range(200):
        for dx, active in ((3, False), (6, True), (6, False)):
            x = _random_state(rng, dx, active)
            u = rng.uniform(-1.5, 1.5, 2)
            floats = cost.terms_floats(x.tolist(), u.tolist())
            assert floats == {k: float(v) for k, v in cost.terms(x, u).items()}  # exactly
            assert sum(floats.values()) == float(cost.value(x, u))
    # batched evaluation: (N, T, dx) -> (N, T)
    X = rng.normal(size=(2, 5, 6)) + np.array([0, 0, 8, 15, 0, 0])
    U = rng.uniform(-1, 1, (2, 5, 2))
    assert cost.value(X, U).shape == (2, 5)
    np.testing.assert_array_equal(cost.value(X, U)[1, 3], cost.value(X[1, 3], U[1, 3]))


def test_term_list_is_the_one_place_and_indexes_by_feature_name() -> None:
    terms = driving_terms(PARAMS)
    assert [t.name for t in terms] == TERM_NAMES
    layout = observation_layout(obstacle=True)
    speed = next(t for t in terms if t.name == "speed")
    assert isinstance(speed, QuadraticTerm)
    assert (speed.index, speed.target) == (layout.index("v"), PARAMS.v_ref)
    with pytest.raises(ConfigError, match="'on'"):
        QuadraticTerm("bad", 1.0, "z", 0)  # type: ignore[arg-type]


def test_cost_params_take_the_ego_quantities_without_defaults() -> None:
    with pytest.raises(TypeError):
        CostParams()  # type: ignore[call-arg]
    with pytest.raises(ConfigError, match=r"cost\.steer_limit"):
        CostParams(v_ref=8.0, accel_limit=4.0, steer_limit=0.0)
    with pytest.raises(ConfigError, match=r"cost\.v_ref"):
        CostParams(v_ref=float("nan"), accel_limit=4.0, steer_limit=0.5)


def test_observation_layouts() -> None:
    free, full = observation_layout(False), observation_layout(True)
    assert free.names == ("dy", "dphi", "v")
    assert full.names == ("dy", "dphi", "v", "gap", "dv_front", "dlat_front")
    assert (free.dim, full.dim) == (3, 6)
    assert full.features[:3] == free.features  # the free layout is a prefix
    assert full.index("gap") == 3
    with pytest.raises(ConfigError, match="no feature 'nope'"):
        full.index("nope")
    assert full.low.dtype == full.high.dtype == np.float32
    np.testing.assert_array_equal(full.low, np.array([-20, -np.pi, 0, 0, -40, -2.6], np.float32))
    np.testing.assert_array_equal(full.high, np.array([20, np.pi, 40, 50, 40, 2.6], np.float32))
    np.testing.assert_array_equal(full.scales, [0.5, 0.1, 2.0, 10.0, 2.0, 1.0])
    np.testing.assert_array_equal(free.scales, [0.5, 0.1, 2.0])
    with pytest.raises(ConfigError, match="duplicate"):
        ObservationLayout((Feature("a", 0, 1, 1, ""), Feature("a", 0, 1, 1, "")))


def test_the_left_edge_term_is_a_quadratic_wall_beyond_left_edge() -> None:
    from gps_sumo.envs.cost import _LAYOUT

    params = CostParams(v_ref=8.0, accel_limit=4.0, steer_limit=0.5, alpha_left_edge=5.0,
                        left_edge=3.2)
    cost = DrivingCost(params)
    i = _LAYOUT.index("y_route")
    x = np.zeros(_LAYOUT.dim)
    x[2] = 8.0
    u = np.zeros(2)
    for y_route, expected in ((3.7, 5.0 * 0.5 ** 2), (3.0, 0.0), (-1.0, 0.0)):
        x[i] = y_route
        assert float(cost.terms(x, u)["left_edge"]) == pytest.approx(expected, rel=1e-12)
        assert cost.terms_floats(x.tolist(), u.tolist())["left_edge"] == float(
            cost.terms(x, u)["left_edge"])
        e = cost(x[None], u[None])
        g, H = _fd_expansion(cost, x, u)
        np.testing.assert_allclose(e.lx[0, i], g[i], atol=1e-6)
        np.testing.assert_allclose(e.lxx[0, i, i], H[i, i], atol=1e-3)
        assert e.lxx[0, i, i] == (10.0 if y_route > 3.2 else 0.0)
    # off by default: no derivative at all, and not in the paper's states
    default = DrivingCost(PARAMS)
    x[i] = 4.0
    assert float(default.terms(x, u)["left_edge"]) == 0.0
    assert float(cost.terms(x[:6], u)["left_edge"]) == 0.0
