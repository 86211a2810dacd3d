"""Kinematic bicycle model of the ego (pure numpy).

The reference point is the centre of the rear axle. World frame: x east, y north (SUMO's frame),
heading ``psi`` in radians counter-clockwise from east. Inputs: acceleration ``a`` (m/s^2) and
front-wheel steering angle ``delta`` (rad), both bounded. Speed never goes negative (no reverse).

Integration is exact for inputs held over a step: with constant steering the path is a circle
of radius ``wheelbase / tan(delta)`` (a straight line for ``delta = 0``) parametrised by arc
length, and the arc length of a step is the exact integral of the piecewise-linear speed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True)
class VehicleParams:
    """Geometry and input bounds of the ego (m, m, m, m/s^2, rad). Overhangs are symmetric
    front/rear. No defaults: the scenario's ego (:class:`gps_sumo.scenario.spec.EgoSpec`) owns
    them."""

    length: float
    width: float
    wheelbase: float
    accel_limit: float
    steer_limit: float

    @property
    def overhang(self) -> float:
        """Distance from an axle to the nearer bumper (m)."""
        return 0.5 * (self.length - self.wheelbase)


def step_bicycle(state: np.ndarray, accel: float, steer: float, dt: float,
                 params: VehicleParams) -> np.ndarray:
    """Advance ``state (4,) = [x, y, psi, v]`` by ``dt`` with inputs clipped to their bounds."""
    x, y, psi, v = (float(s) for s in state)
    return np.array(step_bicycle_floats((x, y, psi, v), float(accel), float(steer), dt, params))


def step_bicycle_floats(state: tuple[float, float, float, float], accel: float, steer: float,
                        dt: float, params: VehicleParams) -> tuple[float, float, float, float]:
    """:func:`step_bicycle` on plain floats (the co-simulation's hot path)."""
    x, y, psi, v = state
    lim = params.accel_limit
    a = -lim if accel < -lim else (lim if accel > lim else accel)
    lim = params.steer_limit
    delta = -lim if steer < -lim else (lim if steer > lim else steer)
    v_next = v + a * dt
    if v_next < 0.0:  # stops inside the step
        t_stop = v / -a if a < 0 else 0.0
        ds = 0.5 * v * t_stop
        v_next = 0.0
    else:
        ds = 0.5 * (v + v_next) * dt
    curvature = math.tan(delta) / params.wheelbase
    dpsi = ds * curvature
    if abs(dpsi) < 1e-9:
        x += ds * math.cos(psi)
        y += ds * math.sin(psi)
    else:
        radius = 1.0 / curvature
        x += radius * (math.sin(psi + dpsi) - math.sin(psi))
        y -= radius * (math.cos(psi + dpsi) - math.cos(psi))
    return x, y, psi + dpsi, v_next


def centre_point(state: np.ndarray, params: VehicleParams) -> np.ndarray:
    """Geometric centre of the body ``(2,)`` from a rear-axle state ``(4,)``."""
    offset = 0.5 * params.length - params.overhang
    return state[:2] + offset * np.array([np.cos(state[2]), np.sin(state[2])])


def front_bumper(state: np.ndarray, params: VehicleParams) -> np.ndarray:
    """Front-bumper centre ``(2,)`` (the point SUMO's ``moveToXY`` places)."""
    offset = params.wheelbase + params.overhang
    return state[:2] + offset * np.array([np.cos(state[2]), np.sin(state[2])])


def rear_axle_from_front_bumper(front: np.ndarray, psi: float, params: VehicleParams) -> np.ndarray:
    """Inverse of :func:`front_bumper`: rear-axle point ``(2,)`` of a body at heading ``psi``."""
    offset = params.wheelbase + params.overhang
    return np.asarray(front, dtype=float) - offset * np.array([np.cos(psi), np.sin(psi)])


def psi_to_navigation_deg(psi: float) -> float:
    """Heading (rad, CCW from east) to SUMO's angle (deg, clockwise from north) in [0, 360)."""
    return (90.0 - math.degrees(psi)) % 360.0


def box_from_front_bumper(
    x: ArrayLike, y: ArrayLike, angle_deg: ArrayLike, length: ArrayLike
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """SUMO's vehicle position (front-bumper centre) and angle (deg, clockwise from north) to the
    box centre and heading (rad, CCW from east, not wrapped): ``(cx, cy, heading)``, each of the
    inputs' broadcast shape (scalars give 0-d arrays)."""
    heading = np.radians(90.0 - np.asarray(angle_deg, dtype=float))
    half = 0.5 * np.asarray(length, dtype=float)
    return x - half * np.cos(heading), y - half * np.sin(heading), heading


def wrap_angle(angle: float | np.ndarray) -> float | np.ndarray:
    """Wrap to (-pi, pi] (plain Python for a float, the hot path; numpy for arrays)."""
    if isinstance(angle, float | int):
        wrapped = (angle + math.pi) % (2 * math.pi) - math.pi
        return math.pi if wrapped == -math.pi else wrapped
    wrapped = np.mod(np.asarray(angle) + np.pi, 2 * np.pi) - np.pi
    wrapped = np.where(wrapped == -np.pi, np.pi, wrapped)
    return float(wrapped) if np.ndim(wrapped) == 0 else wrapped
