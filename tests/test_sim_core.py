"""Pure-numpy co-simulation pieces: bicycle model, reference-path geometry, box collisions."""

from __future__ import annotations

import numpy as np
import pytest

from gps_sumo.interp import interp_scalar
from gps_sumo.sim.collision import box_corners, boxes_overlap, overlaps_any
from gps_sumo.sim.geometry import ReferencePath
from gps_sumo.sim.vehicle import (
    VehicleParams,
    box_from_front_bumper,
    front_bumper,
    psi_to_navigation_deg,
    rear_axle_from_front_bumper,
    step_bicycle,
    wrap_angle,
)

PARAMS = VehicleParams(length=4.5, width=1.8, wheelbase=2.7, accel_limit=4.0, steer_limit=0.5)


def test_bicycle_constant_steer_follows_closed_form_circle() -> None:
    delta, v, dt = 0.2, 6.0, 0.1
    radius = PARAMS.wheelbase / np.tan(delta)
    state = np.array([0.0, 0.0, 0.0, v])
    centre = np.array([0.0, radius])  # left turn: centre to the left of the start pose
    for k in range(1, 301):
        state = step_bicycle(state, 0.0, delta, dt, PARAMS)
        t = k * dt
        angle = v * t / radius
        expected = centre + radius * np.array([np.sin(angle), -np.cos(angle)])
        np.testing.assert_allclose(state[:2], expected, atol=1e-9)
        assert wrap_angle(state[2] - angle) == pytest.approx(0.0, abs=1e-9)


def test_bicycle_accelerating_straight_matches_kinematics_and_stops_at_zero() -> None:
    state = np.array([1.0, 2.0, np.pi / 2, 2.0])
    for _ in range(10):
        state = step_bicycle(state, 1.0, 0.0, 0.1, PARAMS)
    assert state[3] == pytest.approx(3.0)
    assert state[1] - 2.0 == pytest.approx(2.0 * 1.0 + 0.5 * 1.0 * 1.0)
    assert state[0] == pytest.approx(1.0)
    for _ in range(30):  # braking never reverses
        state = step_bicycle(state, -4.0, 0.0, 0.1, PARAMS)
    assert state[3] == 0.0
    stop_y = 2.0 + 2.5 + 3.0**2 / (2 * 4.0)
    assert state[1] == pytest.approx(stop_y)


def test_bicycle_clips_inputs_to_bounds() -> None:
    s0 = np.array([0.0, 0.0, 0.0, 5.0])
    a = step_bicycle(s0, 100.0, 3.0, 0.1, PARAMS)
    b = step_bicycle(s0, PARAMS.accel_limit, PARAMS.steer_limit, 0.1, PARAMS)
    np.testing.assert_allclose(a, b)


def test_navigation_angle_and_bumper_round_trip() -> None:
    assert psi_to_navigation_deg(0.0) == pytest.approx(90.0)  # east
    assert psi_to_navigation_deg(np.pi / 2) == pytest.approx(0.0)  # north
    state = np.array([3.0, -4.0, 0.7, 1.0])
    front = front_bumper(state, PARAMS)
    assert np.hypot(*(front - state[:2])) == pytest.approx(PARAMS.wheelbase + PARAMS.overhang)
    np.testing.assert_allclose(rear_axle_from_front_bumper(front, 0.7, PARAMS), state[:2])


def test_interp_scalar_is_np_interp_to_the_bit() -> None:
    rng = np.random.default_rng(3)
    xs = np.cumsum(rng.uniform(0.1, 2.0, 12))
    fs = rng.normal(0.0, 3.0, 12)
    queries = [*rng.uniform(xs[0] - 1.0, xs[-1] + 1.0, 500), *xs]  # the knots and both ends too
    for x in queries:
        assert interp_scalar(float(x), xs.tolist(), fs.tolist()) == float(np.interp(x, xs, fs))


def test_straight_path_signs() -> None:
    path = ReferencePath(np.array([[0.0, 0.0], [100.0, 0.0]]))
    left = path.project(np.array([30.0, 2.0]))
    right = path.project(np.array([30.0, -1.5]))
    assert (left.s, left.d) == pytest.approx((30.0, 2.0))
    assert right.d == pytest.approx(-1.5)
    assert wrap_angle(0.1 - path.project(np.array([30.0, 0.0])).heading) == pytest.approx(0.1)


def test_arc_path_lateral_and_heading_are_continuous() -> None:
    radius = 15.0
    theta = np.linspace(-np.pi / 2, 0.0, 40)  # quarter circle, counter-clockwise (left turn)
    arc = np.stack([radius * np.cos(theta), radius * np.sin(theta) + radius], axis=1)
    pts = np.concatenate([[[-30.0, 0.0]], arc, [[radius, radius + 30.0]]])
    pts[1:41, 0] += 0.0
    path = ReferencePath(pts, resolution=0.5)
    # a point inside the turn (towards the centre) is on the left
    inner = path.project(np.array([0.0, 2.0]))
    assert inner.d == pytest.approx(2.0, abs=0.05)
    # heading along the path rises smoothly from 0 to pi/2, no jumps
    s = np.linspace(0, path.length, 2000)
    h = path.heading_at(s)
    assert h[0] == pytest.approx(0.0, abs=1e-9) and h[-1] == pytest.approx(np.pi / 2, abs=1e-9)
    assert np.max(np.abs(np.diff(h))) < 0.01
    # dy and dphi along a slightly offset track are continuous
    ds, dys, dphis = [], [], []
    s_hint = None
    for si in np.linspace(1.0, path.length - 1.0, 500):
        p = path.point_at(si)
        hd = float(path.heading_at(si))
        q = p + 0.7 * np.array([-np.sin(hd), np.cos(hd)])
        proj = path.project(q, s_hint)
        dphi = wrap_angle(hd + 0.05 - proj.heading)
        s_hint = proj.s
        ds.append(proj.s)
        dys.append(proj.d)
        dphis.append(dphi)
    assert np.all(np.diff(ds) > 0)
    assert np.max(np.abs(np.diff(dys))) < 0.05
    assert np.max(np.abs(np.diff(dphis))) < 0.02
    np.testing.assert_allclose(dys, 0.7, atol=0.05)


def test_windowed_projection_stays_on_the_near_branch_of_a_loop() -> None:
    theta = np.linspace(0, 2 * np.pi * 0.95, 400)
    ring = 20.0 * np.stack([np.cos(theta), np.sin(theta)], axis=1)
    path = ReferencePath(ring)
    p = ring[10] * 1.02
    near = path.project(p, s_hint=path.s[10])
    assert near.s == pytest.approx(path.s[10], abs=1.0)
    assert near.d < 0  # outside a counter-clockwise ring is on the right


def test_from_segments_keeps_margins_per_piece() -> None:
    a = np.array([[0.0, 0.0], [10.0, 0.0]])
    b = np.array([[10.0, 0.0], [20.0, 0.0]])
    path = ReferencePath.from_segments([(a, 1.0, 5.0), (b, 2.0, 3.0)], resolution=1.0)
    assert path.length == pytest.approx(20.0)
    assert path.margins_at(5.0) == (1.0, 5.0)
    assert path.margins_at(15.0) == (2.0, 3.0)


@pytest.mark.parametrize(
    ("other", "expected"),
    [
        ((4.0, 0.0, 0.0, 4.5, 1.8), True),  # rear-end overlap
        ((4.6, 0.0, 0.0, 4.5, 1.8), False),  # just apart
        ((0.0, 1.7, 0.0, 4.5, 1.8), True),  # side overlap across lanes
        ((0.0, 1.9, 0.0, 4.5, 1.8), False),  # side by side, no overlap
        ((0.0, 0.0, np.pi / 2, 4.5, 1.8), True),  # crossing at right angle
        ((4.0, 3.0, np.pi / 4, 4.5, 1.8), False),  # diagonal near miss (AABB would overlap)
        ((2.9, 1.9, np.pi / 4, 4.5, 1.8), True),  # diagonal corner hit
    ],
)
def test_box_overlap_cases(other: tuple[float, ...], expected: bool) -> None:
    ego = (0.0, 0.0, 0.0, 4.5, 1.8)
    assert boxes_overlap(ego, other) is expected
    assert boxes_overlap(other, ego) is expected


def test_overlaps_any_matches_pairwise_and_corner_geometry() -> None:
    rng = np.random.default_rng(0)
    ego = (0.0, 0.0, 0.3, 4.5, 1.8)
    n = 200
    others = np.column_stack([rng.uniform(-6, 6, n), rng.uniform(-6, 6, n),
                              rng.uniform(-np.pi, np.pi, n), np.full(n, 4.5), np.full(n, 1.8)])
    vec = overlaps_any(ego, others)
    pair = [boxes_overlap(ego, tuple(o)) for o in others]
    assert vec.tolist() == pair
    assert 0 < vec.sum() < 200
    # a box whose corner lies inside the ego always overlaps
    corners = box_corners(*ego)
    assert np.allclose(np.mean(corners, axis=0), [0.0, 0.0])
    inside = (corners[0][0] * 0.95, corners[0][1] * 0.95, 1.0, 4.5, 1.8)
    assert boxes_overlap(ego, inside)


def test_box_from_front_bumper_north_east_and_arrays() -> None:
    # SUMO angle 0 = north: a 4 m car with its front bumper at (10, 20) is centred at (10, 18)
    cx, cy, h = box_from_front_bumper(10.0, 20.0, 0.0, 4.0)
    assert (float(cx), float(cy)) == pytest.approx((10.0, 18.0)) and h == pytest.approx(np.pi / 2)
    # angle 90 = east, vectorised over several vehicles
    cx, cy, h = box_from_front_bumper(np.array([0.0, 5.0]), np.array([0.0, 1.0]),
                                      np.array([90.0, 90.0]), np.array([4.0, 6.0]))
    np.testing.assert_allclose(cx, [-2.0, 2.0], atol=1e-12)
    np.testing.assert_allclose(cy, [0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(h, [0.0, 0.0], atol=1e-12)
