"""The city tutorial's example (docs/tutorials/city_network.md): a real OpenStreetMap-derived
network from the SUMO wheel, taken as it is (gzip-compressed, sidewalks and bike lanes, its own
signal programs). tests/test_docs_commands.py runs the tutorial's commands (new-scenario,
build-nets, train, eval, replay --record) in their short versions."""

from __future__ import annotations

from pathlib import Path

import pytest

from gps_sumo.cli import main
from gps_sumo.errors import GpsSumoError, ScenarioError
from gps_sumo.scenario.examples import EXAMPLES, sumo_home, write_example
from gps_sumo.scenario.loader import load_scenario
from gps_sumo.scenario.reference import load_net, reference_lanes
from gps_sumo.sim.scenario_geometry import ScenarioGeometry

pytestmark = pytest.mark.sumo


@pytest.fixture(scope="module")
def city(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("example") / "city"
    write_example(folder, "ingolstadt")
    return folder


def test_the_example_takes_the_wheel_network_as_it_is(city: Path) -> None:
    source = sumo_home() / EXAMPLES["ingolstadt"].net
    assert (city / source.name).read_bytes() == source.read_bytes()  # copied, not converted
    spec = load_scenario(str(city))
    assert spec.net.file == city / source.name and spec.ego.lane == "auto"
    geometry = ScenarioGeometry.from_spec(spec)
    # ego.lane auto: the rightmost lane passenger cars may use from which the route can be
    # followed; lanes 0 and 1 are a sidewalk and a bike lane, lane 2 cannot follow the route
    first = geometry.lane_ids[0]
    assert first == "29119849#1_3"
    net = load_net(geometry.net_file)
    assert [lane.allows("passenger") for lane in net.getEdge("29119849#1").getLanes()] == [
        False, False, True, True, True]
    with pytest.raises(ScenarioError, match="is not connected"):
        reference_lanes(net, spec.ego.route, 2)
    assert {stop.tls_id for stop in geometry.signal_stops} == {"gneJ21", "335525545"}
    assert geometry.signal_cycle > 0


def test_a_non_empty_folder_is_never_overwritten(city: Path) -> None:
    with pytest.raises(GpsSumoError, match="exists and is not empty"):
        write_example(city, "ingolstadt")


def test_build_nets_summarises_the_permissive_merge(city: Path, capsys: pytest.CaptureFixture[str]
                                                   ) -> None:
    assert main(["build-nets", str(city)]) == 0
    err = capsys.readouterr().err
    assert err.count("warning") == 1 and "signalised junction 'gneJ21'" in err


def test_a_recording_that_starts_mid_demand_replays_in_plain_sumo(city: Path, tmp_path: Path
                                                                  ) -> None:
    """Issue #27 item 6: at the example's 110 s warm-up vehicles are inside junctions when the
    ego enters, and SUMO's fcd-replay segfaulted on some of them (6 of 8 recorded episodes).
    A packaged recording starts every vehicle on a normal lane and plays to its end."""
    import subprocess

    import numpy as np

    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.envs.rollout import run_episode
    from gps_sumo.experiment.recording import ego_rows, package_recording
    from gps_sumo.experiment.replay import fcd_args, vtypes_path, write_vtypes
    from gps_sumo.sim.sumo import sumo_binary
    from gps_sumo.xml_io import parse_xml

    trace = tmp_path / "trace.xml"
    env = DrivingEnv(str(city), config={"sim.horizon": 20, "sim.reset": "cold"},
                     sumo_args=fcd_args(trace))
    try:
        run_episode(env, lambda t, x: np.zeros(2), condition=0, seed=0)
    finally:
        env.close()
    write_vtypes(env.specs, env.obstacle, vtypes_path(trace))
    recording = package_recording(tmp_path, trace, vtypes_path(trace), 0.1,
                                  env.specs[0].additional_files, {})
    first_lanes: dict[str, str] = {}
    for vehicle in parse_xml(tmp_path / "trace.xml").getroot().iter("vehicle"):
        first_lanes.setdefault(vehicle.get("id", ""), vehicle.get("lane", ""))
    assert len(first_lanes) > 20 and not any(lane.startswith(":")
                                              for lane in first_lanes.values())
    assert recording.begin >= 110.0 and len(ego_rows(tmp_path / "trace.xml")) > 1
    done = subprocess.run([sumo_binary(), "-c", str(recording.config)], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-500:]
