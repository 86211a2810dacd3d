"""gymnasium ids, registered on ``import gps_sumo``.

``gps_sumo/{Straight,Junction,Roundabout,Mixed}-v0`` and the obstacle variants
``gps_sumo/{...}Obstacle-v0`` (equivalent to passing ``obstacle=True``). The horizon is the
scenario's ``sim.horizon`` and is enforced by the environment itself (``truncated``).
"""

from __future__ import annotations

import gymnasium as gym

ENTRY_POINT = "gps_sumo.envs.driving_env:DrivingEnv"
SCENARIO_IDS = {"Straight": "straight", "Junction": "junction", "Roundabout": "roundabout",
                "Mixed": "mixed"}


def register_envs() -> None:
    """Register every id (idempotent)."""
    for title, scenario in SCENARIO_IDS.items():
        for suffix, obstacle in (("", False), ("Obstacle", True)):
            env_id = f"gps_sumo/{title}{suffix}-v0"
            if env_id not in gym.registry:
                gym.register(env_id, entry_point=ENTRY_POINT,
                             kwargs={"scenario": scenario, "obstacle": obstacle})
