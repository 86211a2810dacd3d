"""The observation vector (see :mod:`gps_sumo.envs.cost` for the layout) and its bounds."""

from __future__ import annotations

import numpy as np

from gps_sumo.envs.cost import DX_FREE, DX_OBSTACLE
from gps_sumo.sim.cosim import FRONT_CORRIDOR, FRONT_RANGE, Snapshot

OBS_NAMES_FREE = ("dy", "dphi", "v")
OBS_NAMES_OBSTACLE = (*OBS_NAMES_FREE, "gap", "dv_front", "dlat_front")
MAX_LATERAL = 20.0  # m
MAX_SPEED = 40.0  # m/s


def observation_bounds(obstacle: bool) -> tuple[np.ndarray, np.ndarray]:
    """``(low, high)`` float32 arrays of shape ``(dx,)``; observations are clipped to them."""
    low = [-MAX_LATERAL, -np.pi, 0.0]
    high = [MAX_LATERAL, np.pi, MAX_SPEED]
    if obstacle:
        low += [0.0, -MAX_SPEED, -FRONT_CORRIDOR]
        high += [FRONT_RANGE, MAX_SPEED, FRONT_CORRIDOR]
    return np.array(low, dtype=np.float32), np.array(high, dtype=np.float32)


def observe(snap: Snapshot, obstacle: bool) -> np.ndarray:
    """Observation ``(dx,)`` float64 (unclipped) from a co-simulation snapshot."""
    return np.array(observe_values(snap, obstacle))


def observe_values(snap: Snapshot, obstacle: bool) -> list[float]:
    """:func:`observe` as a list of floats (the environment's per-step path)."""
    v = float(snap.ego[3])
    if not obstacle:
        return [snap.dy, snap.dphi, v]
    front = snap.front
    dv = front.speed - v if front.vehicle_id is not None else 0.0
    return [snap.dy, snap.dphi, v, front.gap, dv, front.dlat]


def obs_dim(obstacle: bool) -> int:
    """3 without obstacle, 6 with."""
    return DX_OBSTACLE if obstacle else DX_FREE
