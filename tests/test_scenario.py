"""Scenario folders: loading, validation, cached netconvert builds and reference paths."""

from __future__ import annotations

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from gps_sumo.errors import ConfigError, ScenarioError
from gps_sumo.scenario import build as build_mod
from gps_sumo.scenario import (
    build_all,
    build_net,
    builtin_scenarios,
    load_net,
    load_scenario,
    nets_root,
    scenario_reference,
    validate_scenario,
)
from gps_sumo.sim.scenario_geometry import ScenarioGeometry

BUILTINS = ("straight", "junction", "roundabout")


def _copy(name: str, tmp_path: Path) -> Path:
    """A fresh copy of a built-in scenario folder (without its build cache)."""
    dst = tmp_path / name
    shutil.copytree(nets_root() / name, dst, ignore=shutil.ignore_patterns(".build"))
    return dst


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))


def _headings(polyline: np.ndarray, ds: float = 0.5) -> np.ndarray:
    """Unwrapped heading of the polyline resampled every ``ds`` metres."""
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(polyline, axis=0), axis=1))]
    t = np.arange(0.0, s[-1], ds)
    q = np.c_[np.interp(t, s, polyline[:, 0]), np.interp(t, s, polyline[:, 1])]
    d = np.diff(q, axis=0)
    return np.unwrap(np.arctan2(d[:, 1], d[:, 0]))


def _min_radius(polyline: np.ndarray, window_m: float = 2.0, ds: float = 0.5) -> float:
    h = _headings(polyline, ds)
    w = int(window_m / ds)
    curvature = np.abs(h[w:] - h[:-w]) / window_m
    return 1.0 / max(float(curvature.max()), 1e-9)


# --------------------------------------------------------------------------- built-ins


def test_builtin_list() -> None:
    assert set(BUILTINS) <= set(builtin_scenarios())


@pytest.mark.sumo
@pytest.mark.parametrize("name", BUILTINS)
def test_builtin_loads_builds_validates(name: str) -> None:
    spec = load_scenario(name)
    assert spec.name == name and spec.folder == nets_root() / name
    assert spec.routes_file.is_absolute() and spec.routes_file.is_file()
    path = validate_scenario(spec)
    assert path.is_file() and path.name == f"{name}.net.xml"
    assert path.parent.parent == spec.folder / ".build"
    spec.cost_params()  # cost keys are valid CostParams fields


@pytest.mark.sumo
@pytest.mark.parametrize("name", BUILTINS)
def test_reference_is_continuous_and_fits_horizon(name: str) -> None:
    spec = load_scenario(name)
    ref = scenario_reference(spec)
    net = load_net(ref.net_path)
    for a, b in zip(ref.lane_ids, ref.lane_ids[1:], strict=False):
        end = np.asarray(net.getLane(a).getShape()[-1])
        start = np.asarray(net.getLane(b).getShape()[0])
        assert np.linalg.norm(end - start) < 0.05, (a, b)
    assert np.abs(np.diff(_headings(ref.polyline))).max() < 0.2  # no kinks
    assert all(w == pytest.approx(3.2) for w in ref.widths)
    dt = spec.sim.step_length * spec.sim.horizon
    far = spec.ego.start_pos + spec.ego.randomize.pos[1] + dt * spec.ego.randomize.speed[1]
    assert far < ref.length - 20.0


@pytest.mark.sumo
@pytest.mark.parametrize("name", BUILTINS)
def test_lane_starts_match_lane_geometry(name: str) -> None:
    """Each lane starts where the previous ones end along the path the co-simulation uses."""
    spec = load_scenario(name)
    ref = scenario_reference(spec)
    geo = ScenarioGeometry.from_spec(spec)
    assert geo.lane_ids == ref.lane_ids and geo.lane_start_s == ref.lane_start_s
    assert geo.path.length == pytest.approx(ref.length, abs=1e-6)
    net = load_net(ref.net_path)
    for lane_id, s0 in zip(ref.lane_ids, ref.lane_start_s, strict=True):
        start = np.asarray(net.getLane(lane_id).getShape()[0])
        proj = geo.path.project(start, s0)
        assert proj.s == pytest.approx(s0, abs=0.05) and abs(proj.d) < 0.05, lane_id


@pytest.mark.sumo
def test_straight_has_two_lanes_per_direction() -> None:
    spec = load_scenario("straight")
    net = load_net(build_net(spec))
    for edge_id in ("fwd", "bwd"):
        edge = net.getEdge(edge_id)
        assert edge.getLaneNumber() == 2
        assert edge.getLength() == pytest.approx(400.0, abs=1.0)
    assert spec.ego.route == ("fwd",) and spec.ego.lane == 0


@pytest.mark.sumo
def test_junction_turn_is_a_smooth_quarter_circle() -> None:
    spec = load_scenario("junction")
    ref = scenario_reference(spec)
    h = _headings(ref.polyline)
    assert abs(abs(h[-1] - h[0]) - math.pi / 2) < 0.1
    assert _min_radius(ref.polyline) >= 8.0
    net = load_net(ref.net_path)
    internal = [lid for lid in ref.lane_ids if lid.startswith(":")]
    assert len(internal) == 1 and net.getLane(internal[0]).getLength() > 15.0
    approach = net.getLane(ref.lane_ids[0]).getLength()
    assert approach >= 80.0 and net.getLane(ref.lane_ids[-1]).getLength() >= 120.0
    # The turn lies inside the horizon at v_ref.
    turn_end = approach + net.getLane(internal[0]).getLength()
    start = spec.ego.start_pos
    travel = spec.sim.horizon * spec.sim.step_length * spec.ego.v_ref
    assert start < approach and start + travel > turn_end


@pytest.mark.sumo
def test_roundabout_path_circulates_and_exits_later() -> None:
    spec = load_scenario("roundabout")
    ref = scenario_reference(spec)
    net = load_net(ref.net_path)
    rings = net.getRoundabouts()
    assert len(rings) == 1
    ring_edges = set(rings[0].getEdges())
    assert len(ring_edges) == 4 and len(rings[0].getNodes()) == 4
    on_ring = [e for e in spec.ego.route if e in ring_edges]
    assert len(on_ring) >= 2  # passes at least one exit before leaving
    h = _headings(ref.polyline) - _headings(ref.polyline)[0]
    # Right into the ring, half a turn counter-clockwise, right out: net heading ~0.
    assert abs(h[-1]) < 0.15 and h.min() < -0.8 and h.max() > 0.8
    assert ref.polyline[-1, 1] > 100.0  # leaves to the north, opposite the entry
    ring_pts = np.concatenate([np.asarray(net.getLane(f"{e}_0").getShape()) for e in on_ring])
    radius = np.linalg.norm(ring_pts, axis=1)
    assert radius.min() >= 20.0 and radius.max() <= 25.0
    assert _min_radius(ref.polyline) >= 8.0


# --------------------------------------------------------------------------- cache


@pytest.mark.sumo
def test_cache_reused_and_rebuilt_on_edit(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    folder = _copy("straight", tmp_path)
    first = build_net(load_scenario(folder))
    mtime = first.stat().st_mtime_ns

    def no_netconvert(*args: object, **kwargs: object) -> None:
        raise AssertionError("netconvert must not run on a cache hit")

    with monkeypatch.context() as m:
        m.setattr(build_mod.subprocess, "run", no_netconvert)
        assert build_net(load_scenario(folder)) == first
    assert first.stat().st_mtime_ns == mtime

    _edit(folder / "straight.nod.xml", 'x="400.0"', 'x="380.0"')
    second = build_net(load_scenario(folder))
    assert second != first and second.parent.name != first.parent.name and second.is_file()
    assert load_net(second).getEdge("fwd").getLength() == pytest.approx(380.0, abs=1.0)


@pytest.mark.sumo
def test_extra_netconvert_args_change_the_hash(tmp_path: Path) -> None:
    folder = _copy("straight", tmp_path)
    a = build_net(load_scenario(folder))
    b = build_net(load_scenario(folder, {"net.netconvert_args": ["--default.speed", "10"]}))
    assert a.parent != b.parent


@pytest.mark.sumo
def test_netconvert_failure_leaves_no_build(tmp_path: Path) -> None:
    folder = _copy("straight", tmp_path)
    _edit(folder / "straight.edg.xml", 'to="B"', 'to="nowhere"')
    with pytest.raises(ScenarioError, match="netconvert failed") as info:
        build_net(load_scenario(folder))
    assert str(folder) in str(info.value) and "\n" not in str(info.value)
    leftovers = list((folder / ".build").iterdir()) if (folder / ".build").exists() else []
    assert leftovers == []


@pytest.mark.sumo
def test_build_all(tmp_path: Path) -> None:
    _copy("straight", tmp_path)
    _copy("junction", tmp_path)
    built = build_all(tmp_path)
    assert [name for name, *_ in built] == ["junction", "straight"]
    assert all(path.is_file() for _, path, *_ in built)
    assert [fresh for _, _, fresh, _ in build_all(tmp_path)] == [False, False]  # cached now
    assert [name for name, *_ in build_all(tmp_path / "junction")] == ["junction"]


def test_nets_env_var(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    _copy("straight", tmp_path)
    monkeypatch.setenv("GPS_SUMO_NETS", str(tmp_path))
    assert builtin_scenarios() == ["straight"]
    assert load_scenario("straight").folder == tmp_path / "straight"


# --------------------------------------------------------------------------- errors


def test_malformed_xml_names_file(tmp_path: Path) -> None:
    folder = _copy("straight", tmp_path)
    _edit(folder / "straight.edg.xml", "</edges>", "</edgs>")
    with pytest.raises(ScenarioError, match=r"straight\.edg\.xml: malformed XML at line \d+"):
        build_net(load_scenario(folder))


def test_missing_scenario_and_yaml_syntax(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="no such"):
        load_scenario(tmp_path / "absent")
    with pytest.raises(ScenarioError, match="built-ins"):
        load_scenario("no_such_scenario")
    folder = _copy("straight", tmp_path)
    _edit(folder / "scenario.yaml", "  horizon: 50", "  horizon: [50")
    with pytest.raises(ScenarioError, match=r"scenario\.yaml: YAML syntax error at line \d+"):
        load_scenario(folder)


def test_missing_source_file(tmp_path: Path) -> None:
    folder = _copy("straight", tmp_path)
    (folder / "straight.rou.xml").unlink()
    with pytest.raises(ScenarioError, match=r"routes: file .*straight\.rou\.xml does not exist"):
        load_scenario(folder)


def test_unknown_yaml_key(tmp_path: Path) -> None:
    folder = _copy("straight", tmp_path)
    _edit(folder / "scenario.yaml", "  wheelbase: 2.7", "  wheelbase: 2.7\n  wheel_base: 2.7")
    with pytest.raises(ConfigError, match=r"scenario\.yaml: unknown key 'ego\.wheel_base'.*v_ref"):
        load_scenario(folder)


def test_overrides_apply_and_unknown_override_fails() -> None:
    spec = load_scenario(
        "straight",
        {"sim.horizon": 80, "ego.v_ref": 10, "cost.alpha_lat": 2, "obstacle.gap": 30,
         "ego.randomize.speed": [7.0, 9.0]},
    )
    assert spec.sim.horizon == 80 and spec.ego.v_ref == 10.0 and spec.obstacle.gap == 30.0
    assert spec.cost["alpha_lat"] == 2.0 and spec.ego.randomize.speed == (7.0, 9.0)
    assert spec.cost_params().v_ref == 10.0
    with pytest.raises(ConfigError, match=r"unknown override key 'sim\.horizn'.*horizon"):
        load_scenario("straight", {"sim.horizn": 80})


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("sim.horizon", -5),
        ("sim.horizon", 2.5),
        ("sim.step_length", 0.0),
        ("ego.randomize.pos", [2.0, -2.0]),
        ("ego.randomize.speed", [-1.0, 2.0]),
        ("ego.v_ref", "fast"),
        ("ego.route", "fwd"),
        ("obstacle.speed_profile", [[1.0, 2.0], [0.5, 3.0]]),
        ("cost.beta_gap", None),
        ("cost.gap_threshold", -1.0),
    ],
)
def test_bad_values_name_the_key(key: str, value: object) -> None:
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        load_scenario("straight", {key: value})


def test_cost_key_outside_costparams() -> None:
    for key in ("cost.v_ref", "cost.alpha_nope"):
        with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
            load_scenario("straight", {key: 1.0})


@pytest.mark.sumo
def test_route_edge_missing() -> None:
    spec = load_scenario("straight", {"ego.route": ["fwd", "nope"]})
    pattern = r"scenario\.yaml: ego\.route: edge 'nope' does not exist"
    with pytest.raises(ScenarioError, match=pattern):
        validate_scenario(spec)


@pytest.mark.sumo
def test_route_not_connected() -> None:
    spec = load_scenario("junction", {"ego.route": ["W_in", "N_in"]})
    with pytest.raises(ScenarioError, match=r"ego\.route: edge 'N_in' is not connected"):
        validate_scenario(spec)


@pytest.mark.sumo
def test_ego_lane_missing() -> None:
    spec = load_scenario("straight", {"ego.lane": 2})
    with pytest.raises(ScenarioError, match=r"ego\.lane: edge 'fwd' has 2 lane\(s\)"):
        validate_scenario(spec)


@pytest.mark.sumo
def test_horizon_beyond_route() -> None:
    spec = load_scenario("straight", {"sim.horizon": 5000})
    with pytest.raises(ScenarioError, match=r"sim\.horizon"):
        validate_scenario(spec)


@pytest.mark.sumo
def test_background_flow_with_unknown_edge(tmp_path: Path) -> None:
    folder = _copy("straight", tmp_path)
    _edit(folder / "straight.rou.xml", 'edges="bwd"', 'edges="bwd_typo"')
    with pytest.raises(ScenarioError, match=r"straight\.rou\.xml: route 'r_bwd': edge 'bwd_typo'"):
        validate_scenario(load_scenario(folder))


def test_obstacle_speed_profile_is_piecewise_linear() -> None:
    obs = load_scenario("straight").obstacle
    assert obs.speed_at(0.0) == pytest.approx(4.0)
    assert obs.speed_at(3.5) == pytest.approx(3.0)
    assert obs.speed_at(100.0) == pytest.approx(2.0)
    # a float (the co-simulation's per-step path) gives np.interp's float, an array its shape
    times = np.linspace(-1.0, 6.0, 71)
    assert [obs.speed_at(float(t)) for t in times] == obs.speed_at(times).tolist()
    assert isinstance(obs.speed_at(1.0), float)
    assert obs.speed_at(times[1:].reshape(7, 10)).shape == (7, 10)


@pytest.mark.sumo
def test_netconvert_resolves() -> None:
    out = subprocess.run([build_mod.netconvert_binary(), "--version"], capture_output=True,
                         text=True, check=False)
    assert out.returncode == 0 and "netconvert" in out.stdout


def _with_sidewalk(tmp_path: Path, lane: str | None) -> Path:
    """The straight road with a 2 m pedestrian-only lane 0 on the ego's edge (as many
    OSM-derived networks have); ``lane`` is written as ``ego.lane`` (None: the key left out)."""
    folder = _copy("straight", tmp_path)
    edges = folder / "straight.edg.xml"
    edges.write_text(edges.read_text().replace(
        '<edge id="fwd" from="A" to="B" priority="2" numLanes="2" speed="13.89" width="3.2"/>',
        '<edge id="fwd" from="A" to="B" priority="2" numLanes="3" speed="13.89" width="3.2">'
        '<lane index="0" allow="pedestrian" width="2.0"/></edge>'))
    yaml_file = folder / "scenario.yaml"
    yaml_file.write_text(yaml_file.read_text().replace(
        "  lane: 0\n", "" if lane is None else f"  lane: {lane}\n", 1))
    return folder


@pytest.mark.sumo
@pytest.mark.parametrize("lane", [None, "auto"])
def test_ego_lane_auto_skips_a_sidewalk(tmp_path: Path, lane: str | None) -> None:
    """The default (``auto``) takes the rightmost lane that allows passenger cars: the ego's
    reference and SUMO's lane for it are fwd_1, not the sidewalk fwd_0."""
    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.sim.cosim import EGO_ID

    folder = _with_sidewalk(tmp_path, lane)
    spec = load_scenario(folder)
    assert spec.ego.lane == "auto"
    assert scenario_reference(spec).lane_ids == ("fwd_1",)
    env = DrivingEnv(str(folder))
    try:
        env.reset(seed=0)
        env.step(np.zeros(2))
        assert env.cosimulation(0).sim.lane_of(EGO_ID) == "fwd_1"
    finally:
        env.close()


@pytest.mark.sumo
def test_an_ego_lane_that_bars_cars_names_the_lanes_that_allow_them(tmp_path: Path) -> None:
    folder = _with_sidewalk(tmp_path, "0")
    with pytest.raises(ScenarioError) as info:
        scenario_reference(load_scenario(folder))
    assert str(info.value) == (
        f"{folder / 'scenario.yaml'}: ego.lane: lane 'fwd_0' does not allow passenger cars (it "
        "allows pedestrian); lanes of 'fwd' that do: 1, 2 (or ego.lane: auto)")
    with pytest.raises(ConfigError, match=r"ego\.lane: must be an integer >= 0 or auto, got 'x'"):
        load_scenario(folder, {"ego.lane": "x"})


@pytest.mark.sumo
def test_a_late_demand_needs_sim_begin(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                       ) -> None:
    """A demand that starts at 500 s: build-nets warns and an env is a one-line error (the ego
    would drive an empty network); with sim.begin the warm-up starts there, the ego is
    inserted at begin + warmup among the traffic, and nothing is warned."""
    from gps_sumo.cli import main
    from gps_sumo.envs.driving_env import DrivingEnv

    folder = _copy("straight", tmp_path)
    routes = folder / "straight.rou.xml"
    assert routes.read_text().count('begin="0"') >= 2
    routes.write_text(routes.read_text().replace('begin="0"', 'begin="500"'))
    assert main(["build-nets", str(folder)]) == 0
    err = capsys.readouterr().err
    assert (f"{folder / 'scenario.yaml'}: warning: the background traffic of straight.rou.xml "
            "departs from 500 s on, but the ego is inserted at sim.begin + sim.warmup = 20 s, "
            "into an empty network: set sim.begin (e.g. 500)") in err
    with pytest.raises(ScenarioError, match=r"inserted at sim\.begin \+ sim\.warmup = 20 s"):
        DrivingEnv(str(folder))
    env = DrivingEnv(str(folder), config={"sim.begin": 490.0})
    try:
        env.reset(seed=0)
        sim = env.cosimulation(0).sim
        assert sim.time == pytest.approx(490.0 + 20.0 + 0.1)  # the warm-up, then one step
        assert len(sim.vehicle_ids()) > 1  # the ego and background traffic
    finally:
        env.close()
    yaml_file = folder / "scenario.yaml"
    _edit(yaml_file, "\nsim:\n", "\nsim:\n  begin: 490.0\n")
    assert main(["build-nets", str(folder)]) == 0
    assert "warning" not in capsys.readouterr().err


def _built_net_folder(tmp_path: Path) -> tuple[Path, Path]:
    """The straight road as a built ``.net.xml`` (the plain folder's own build) in a folder of
    its own: ``(folder, plain folder)``."""
    plain = _copy("straight", tmp_path / "plain")
    net = build_net(load_scenario(plain))
    folder = tmp_path / "built"
    folder.mkdir()
    shutil.copyfile(net, folder / "city.net.xml")
    shutil.copyfile(plain / "straight.rou.xml", folder / "straight.rou.xml")
    text = (plain / "scenario.yaml").read_text()
    start, end = text.index("net:\n"), text.index("routes:")
    (folder / "scenario.yaml").write_text(text[:start] + "net:\n  file: city.net.xml\n"
                                          + text[end:])
    return folder, plain


@pytest.mark.sumo
def test_a_built_network_is_used_as_it_is(tmp_path: Path) -> None:
    """``net.file``: no netconvert (no build cache, the file's bytes unchanged), the same
    reference path and the same episode as the plain folder it was built from."""
    from gps_sumo.envs.driving_env import DrivingEnv

    folder, plain = _built_net_folder(tmp_path)
    before = (folder / "city.net.xml").read_bytes()
    spec = load_scenario(folder)
    assert spec.net.file == folder / "city.net.xml" and spec.net.nodes is None
    assert validate_scenario(spec) == folder / "city.net.xml"
    assert not (folder / ".build").exists()
    assert (folder / "city.net.xml").read_bytes() == before
    assert scenario_reference(spec).lane_ids == scenario_reference(load_scenario(plain)).lane_ids
    observations = []
    for source in (folder, plain):
        env = DrivingEnv(str(source))
        try:
            obs, _ = env.reset(seed=3)
            steps = [env.step(np.array([0.2, 0.0]))[0] for _ in range(5)]
            observations.append(np.array([obs, *steps]))
        finally:
            env.close()
    np.testing.assert_array_equal(observations[0], observations[1])


@pytest.mark.sumo
def test_a_built_network_with_plain_sources_or_not_a_net_is_one_line(tmp_path: Path) -> None:
    folder, _ = _built_net_folder(tmp_path)
    yaml_file = folder / "scenario.yaml"
    _edit(yaml_file, "  file: city.net.xml\n", "  file: city.net.xml\n  nodes: city.net.xml\n")
    with pytest.raises(ConfigError, match=r"net\.file: a built network is used as it is: "
                                          r"leave out net\.nodes"):
        load_scenario(folder)
    _edit(yaml_file, "  file: city.net.xml\n  nodes: city.net.xml\n",
          "  file: straight.rou.xml\n")
    with pytest.raises(ScenarioError, match=r"net\.file: straight\.rou\.xml is not a SUMO "
                                            r"network"):
        build_net(load_scenario(folder))
