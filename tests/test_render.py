"""``render_mode="rgb_array"`` on a real SUMO: the frame shows the ego and the traffic where the
simulation state says, rendering changes nothing, and bad use is refused.

Ground truth: the ego's box centre comes from ``info["ego_state"]`` (rear axle) and the vehicle
parameters (:func:`gps_sumo.sim.vehicle.centre_point`), the obstacle's from SUMO itself
(:meth:`gps_sumo.sim.sumo.SumoSimulation.all_vehicles`), never from the renderer's own scene.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import gps_sumo  # noqa: F401  (registers the gymnasium ids)
from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.errors import ConfigError
from gps_sumo.sim.perception import OBSTACLE_ID
from gps_sumo.sim.render import EGO_RGB, FRAME_SIZE, FRAME_VIEW, OBSTACLE_RGB
from gps_sumo.sim.vehicle import centre_point

pytestmark = pytest.mark.sumo


def pd(obs: np.ndarray) -> np.ndarray:
    """Lane keeping at 7 m/s (the PD initial controller's gains)."""
    return np.array([-0.25 * (obs[2] - 7.0), -0.3 * obs[0] - 1.5 * obs[1]], dtype=np.float32)


def blob(frame: np.ndarray, rgb: tuple[int, int, int]) -> tuple[float, float, float, float]:
    """``(row, col, area, axis angle)`` of the pixels of exactly ``rgb``: centroid, count and
    the principal axis (rad CCW from the image's +x, modulo pi) from the second moments."""
    rows, cols = np.nonzero(np.all(frame == np.array(rgb, dtype=np.uint8), axis=2))
    assert len(rows) > 0, f"no pixel of colour {rgb}"
    r, c = rows.mean(), cols.mean()
    dx, dy = cols - c, -(rows - r)  # image y points down; world y up
    angle = 0.5 * math.atan2(2.0 * np.mean(dx * dy), np.mean(dx * dx) - np.mean(dy * dy))
    return float(r), float(c), float(len(rows)), angle


def test_frame_shows_the_ego_and_the_obstacle_where_the_state_says() -> None:
    env = DrivingEnv("junction", obstacle=True, render_mode="rgb_array")
    try:
        obs, _ = env.reset(seed=3, options={"condition": 0})
        for _ in range(46):  # into the turn: the ego heads about -0.7 rad
            obs, _, terminated, truncated, info = env.step(pd(obs))
            assert not (terminated or truncated)
        frame = env.render()
        assert frame.shape == (FRAME_SIZE[1], FRAME_SIZE[0], 3) and frame.dtype == np.uint8
        cosim = env.cosimulation(0)
        state = info["ego_state"]
        centre = centre_point(state, cosim.vehicle)
        scale = FRAME_SIZE[0] / FRAME_VIEW
        renderer = env.renderer(0)

        row, col, area, angle = blob(frame, EGO_RGB)
        want_row, want_col = renderer.world_to_pixel(centre[0], centre[1], tuple(centre))
        assert abs(row - want_row) < 0.75 and abs(col - want_col) < 0.75
        assert abs(want_row - FRAME_SIZE[1] / 2) <= 0.5 and abs(want_col - FRAME_SIZE[0] / 2) <= 0.5
        true_area = cosim.vehicle.length * cosim.vehicle.width * scale**2
        assert abs(area - true_area) < 0.08 * true_area
        assert abs(state[2]) > 0.5  # a heading that is no image axis
        err = (angle - state[2] + math.pi / 2) % math.pi - math.pi / 2
        assert abs(err) < math.radians(2.0)

        boxes = cosim.sim.all_vehicles()
        k = boxes.ids.index(OBSTACLE_ID)
        ox, oy, oh, length, width = boxes.boxes[k]
        row, col, area, angle = blob(frame, OBSTACLE_RGB)
        want_row, want_col = renderer.world_to_pixel(ox, oy, tuple(centre))
        assert abs(row - want_row) < 0.75 and abs(col - want_col) < 0.75
        assert abs(area - length * width * scale**2) < 0.08 * length * width * scale**2
        assert abs((angle - oh + math.pi / 2) % math.pi - math.pi / 2) < math.radians(2.0)
    finally:
        env.close()


def test_rendering_changes_no_trajectory() -> None:
    """The same seed and actions give the same steps whether or not a frame is drawn each step."""
    runs = []
    for mode in (None, "rgb_array"):
        env = gym.make("gps_sumo/Roundabout-v0", render_mode=mode)
        try:
            obs, _ = env.reset(seed=11)
            rows = [obs]
            done = False
            while not done:
                obs, reward, terminated, truncated, info = env.step(pd(obs))
                frame = env.render()
                assert (frame is None) == (mode is None)
                rows.append(np.concatenate([obs, [reward], info["ego_state"]]))
                done = terminated or truncated
            assert "is_success" in info
            runs.append(rows)
        finally:
            env.close()
    assert len(runs[0]) == len(runs[1]) > 10
    for a, b in zip(*runs, strict=True):
        np.testing.assert_array_equal(a, b)


def test_is_success_only_at_the_episode_end_and_matches_the_outcome() -> None:
    env = DrivingEnv("junction")
    try:
        obs, info = env.reset(seed=0, options={"condition": 0})
        assert "is_success" not in info
        done = False
        while not done:  # full left steering: it leaves the road
            obs, _, terminated, truncated, info = env.step(np.array([0.0, 1.0]))
            done = terminated or truncated
            assert ("is_success" in info) == done
        assert info["offroad"] and info["is_success"] is False
        obs, info = env.reset(seed=0, options={"condition": 0})
        done = False
        while not done:
            obs, _, terminated, truncated, info = env.step(pd(obs))
            done = terminated or truncated
        assert truncated and info["is_success"] is True
    finally:
        env.close()


def test_render_refuses_bad_use() -> None:
    with pytest.raises(ConfigError, match="render_mode: unknown value 'rgb'"):
        DrivingEnv("straight", render_mode="rgb")
    env = DrivingEnv("straight", render_mode="rgb_array")
    try:
        with pytest.raises(RuntimeError, match="before reset"):
            env.render()
    finally:
        env.close()
    assert DrivingEnv.metadata["render_modes"] == ["human", "rgb_array"]
