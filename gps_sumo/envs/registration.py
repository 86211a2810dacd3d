"""gymnasium ids, registered on ``import gps_sumo``.

``gps_sumo/{Straight,Junction,Roundabout,Mixed}-v0`` and the obstacle variants
``gps_sumo/{...}Obstacle-v0`` (equivalent to passing ``obstacle=True``), and
``gps_sumo/MixedAll-v0``: the three scenarios without and with the obstacle in one env. The
horizon is the scenario's ``sim.horizon`` and is enforced by the environment itself
(``truncated``).
``gps_sumo/Scenario-v0`` takes your own folder: ``gym.make("gps_sumo/Scenario-v0",
scenario="path/to/folder", obstacle=False)``.

gymnasium's passive checker wrapper is off for these ids (``disable_env_checker``): after a failed
first ``reset`` (e.g. a misspelt option) it breaks every later ``step`` with a ``TypeError`` of
its own (gymnasium 1.x keeps ``None`` as the reset's data). The tests run gymnasium's full
``check_env`` on the env instead.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym

ENTRY_POINT = "gps_sumo.envs.driving_env:DrivingEnv"
SCENARIO_IDS = {"Straight": "straight", "Junction": "junction", "Roundabout": "roundabout",
                "Mixed": "mixed"}
# the six tasks in one env (it has the obstacle tasks already: no Obstacle variant)
MIXED_ALL_ID = "gps_sumo/MixedAll-v0"


SCENARIO_ENTRY_POINT = "gps_sumo.envs.registration:scenario_env"


def scenario_env(scenario: Any = None, **kwargs: Any) -> Any:
    """The env of a scenario folder (``gps_sumo/Scenario-v0``); ``scenario`` is required."""
    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.errors import ConfigError

    if scenario is None:
        raise ConfigError("gps_sumo/Scenario-v0: pass scenario='path/to/folder' (a folder with "
                          "scenario.yaml) or a built-in name")
    return DrivingEnv(scenario=scenario, **kwargs)


def register_envs() -> None:
    """Register every id (idempotent)."""
    for title, scenario in SCENARIO_IDS.items():
        for suffix, obstacle in (("", False), ("Obstacle", True)):
            env_id = f"gps_sumo/{title}{suffix}-v0"
            if env_id not in gym.registry:
                gym.register(env_id, entry_point=ENTRY_POINT, disable_env_checker=True,
                             kwargs={"scenario": scenario, "obstacle": obstacle})
    if MIXED_ALL_ID not in gym.registry:
        gym.register(MIXED_ALL_ID, entry_point=ENTRY_POINT, disable_env_checker=True,
                     kwargs={"scenario": "mixed_all"})
    if "gps_sumo/Scenario-v0" not in gym.registry:
        gym.register("gps_sumo/Scenario-v0", entry_point=SCENARIO_ENTRY_POINT,
                     disable_env_checker=True)
