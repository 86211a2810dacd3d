"""gps-sumo: Guided Policy Search for urban driving in SUMO."""

from gps_sumo.envs.registration import register_envs

__version__ = "0.1.0"

register_envs()
