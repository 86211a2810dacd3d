"""Scenarios: SUMO plain-XML folders + scenario.yaml, cached netconvert builds, reference paths."""

from gps_sumo.scenario.build import build_all, build_net, scenario_reference, validate_scenario
from gps_sumo.scenario.loader import builtin_scenarios, load_scenario, nets_root
from gps_sumo.scenario.reference import (
    EgoReference,
    lane_widths,
    load_net,
    path_length,
    reference_lanes,
    reference_polyline,
)
from gps_sumo.scenario.spec import (
    EgoSpec,
    NetSpec,
    ObstacleSpec,
    Randomization,
    ScenarioSpec,
    SimSpec,
)

__all__ = [
    "EgoReference",
    "EgoSpec",
    "NetSpec",
    "ObstacleSpec",
    "Randomization",
    "ScenarioSpec",
    "SimSpec",
    "build_all",
    "build_net",
    "builtin_scenarios",
    "lane_widths",
    "load_net",
    "load_scenario",
    "nets_root",
    "path_length",
    "reference_lanes",
    "reference_polyline",
    "scenario_reference",
    "validate_scenario",
]
