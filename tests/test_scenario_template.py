"""The scenario.yaml reference table and template come from the validator's own key tree
(issue 11): the stored doc is current, every key the validator reads is documented with the
default it applies, and a template written by new-scenario loads and builds as its built-in."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from gps_sumo.cli import main
from gps_sumo.scenario.cost_params import CostParams
from gps_sumo.scenario.loader import load_scenario, nets_root
from gps_sumo.scenario.schema import SCHEMA, leaves
from gps_sumo.scenario.spec import BlockerSpec, EgoSpec, ObstacleSpec, Randomization, SimSpec
from gps_sumo.scenario.template import REFERENCE_DOC, defaults, reference_markdown


def test_the_stored_reference_table_is_current() -> None:
    assert REFERENCE_DOC.read_text() == reference_markdown(), (
        "run: python -m gps_sumo.scenario.template")


def test_the_schema_has_exactly_the_spec_fields() -> None:
    def names(cls: type, *skip: str) -> set[str]:
        return {f.name for f in dataclasses.fields(cls)} - set(skip)

    assert set(SCHEMA["ego"]) == names(EgoSpec)
    assert set(SCHEMA["ego"]["randomize"]) == names(Randomization)
    assert set(SCHEMA["sim"]) == names(SimSpec)
    assert set(SCHEMA["obstacle"]) == names(ObstacleSpec)
    assert set(SCHEMA["cost"]) == names(CostParams, "v_ref", "accel_limit", "steer_limit")


def test_the_documented_defaults_are_what_the_validator_applies(tmp_path: Path) -> None:
    """A scenario.yaml with only the required keys loads with every documented default."""
    base = load_scenario("straight")
    folder = tmp_path / "minimal"
    folder.mkdir()
    for path in (base.net.nodes, base.net.edges, base.routes_file):
        (folder / path.name).write_bytes(path.read_bytes())
    (folder / "scenario.yaml").write_text(
        f"net: {{nodes: {base.net.nodes.name}, edges: {base.net.edges.name}}}\n"
        f"routes: {base.routes_file.name}\nego: {{route: [fwd]}}\n")
    spec = load_scenario(folder)
    d = defaults()
    for key, _ in leaves():
        section, _, name = key.rpartition(".")
        if d[key] == "required" or key in ("name", "description") or section == "net":
            continue
        obj = spec.cost_params() if section == "cost" else {
            "": spec, "ego": spec.ego, "ego.randomize": spec.ego.randomize, "sim": spec.sim,
            "obstacle": spec.obstacle, "blocker": BlockerSpec()}[section]
        assert getattr(obj, name) == d[key], key
    assert spec.name == "minimal" and spec.net.connections is None
    assert spec.blocker is None  # an optional section: absent, no blocker


@pytest.mark.sumo
@pytest.mark.parametrize("base", ["straight", "junction", "roundabout", "overtake"])
def test_new_scenario_writes_a_folder_that_loads_as_its_builtin(
        base: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "mine"
    assert main(["new-scenario", str(folder), "--from", base]) == 0
    text = (folder / "scenario.yaml").read_text()
    assert all(f"{key.rpartition('.')[2]}:" in text for key, _ in leaves())  # every key listed
    mine, builtin = load_scenario(folder), load_scenario(nets_root() / base)
    assert mine.name == "mine"
    assert (mine.ego, mine.sim, mine.obstacle, mine.cost_params(), mine.blocker) == (
        builtin.ego, builtin.sim, builtin.obstacle, builtin.cost_params(), builtin.blocker)
    assert main(["build-nets", str(folder)]) == 0
    assert capsys.readouterr().out.splitlines()[-1].startswith("mine: built, validated:")
    assert main(["new-scenario", str(folder)]) == 2  # never overwrites


@pytest.mark.sumo
def test_build_nets_warns_when_the_ego_must_yield_to_traffic_it_cannot_see(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A left turn W_in -> N_out across the oncoming main road (priority) warns; the built-in
    right turn (the oncoming left turners yield to it) does not; the roundabout entry yields to
    the circulating flows."""
    import shutil

    folder = tmp_path / "left"
    shutil.copytree(nets_root() / "junction", folder, ignore=shutil.ignore_patterns(".build"))
    yaml_file = folder / "scenario.yaml"
    yaml_file.write_text(yaml_file.read_text().replace("route: [W_in, S_out]",
                                                       "route: [W_in, N_out]"))
    assert main(["build-nets", str(folder)]) == 0
    err = capsys.readouterr().err
    assert (f"{yaml_file}: warning: at junction 'C' the ego's W_in -> N_out must yield to "
            "1 background flow(s) or trip(s) on 1 connection(s) (E_in -> W_out: 'oncoming'), "
            "which the observation cannot see") in err
    assert "observation: conflicts adds the vehicles heading for" in err
    # with the conflicts state the ego sees them: no warning
    yaml_file.write_text(yaml_file.read_text() + "observation: conflicts\n")
    assert main(["build-nets", str(folder)]) == 0
    assert "warning" not in capsys.readouterr().err
    assert main(["build-nets", str(nets_root() / "junction")]) == 0
    assert "warning" not in capsys.readouterr().err
    assert main(["build-nets", str(nets_root() / "roundabout")]) == 0
    err = capsys.readouterr().err
    assert ("at junction 'R_S' the ego's S_in -> ring_SE must yield to 2 background flow(s) or "
            "trip(s) on 1 connection(s) (ring_WS -> ring_SE: 'west_east', 'north_east')") in err


@pytest.mark.sumo
def test_the_yield_warning_summarises_a_real_demand_and_knows_signals(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """500 trips across the ego's left turn give one short line with the counts (not one
    entry per trip); at a signalised junction the line names the light."""
    import shutil

    folder = tmp_path / "demand"
    shutil.copytree(nets_root() / "junction", folder, ignore=shutil.ignore_patterns(".build"))
    yaml_file = folder / "scenario.yaml"
    yaml_file.write_text(yaml_file.read_text().replace("route: [W_in, S_out]",
                                                       "route: [W_in, N_out]"))
    routes = folder / "junction.rou.xml"
    trips = "".join(f'    <trip id="t{k}" type="car" depart="{k}" from="E_in" to="W_out"/>\n'
                    for k in range(500))
    routes.write_text(routes.read_text().replace("</routes>", trips + "</routes>"))
    assert main(["build-nets", str(folder)]) == 0
    lines = [line for line in capsys.readouterr().err.splitlines() if "warning" in line]
    assert len(lines) == 1 and len(lines[0]) < 500, lines
    assert ("must yield to 501 background flow(s) or trip(s) on 1 connection(s) "
            "(E_in -> W_out: 'oncoming', 't0', 't1' +498 more)") in lines[0]
    nodes = folder / "junction.nod.xml"
    nodes.write_text(nodes.read_text().replace('type="priority"', 'type="traffic_light"'))
    assert main(["build-nets", str(folder)]) == 0
    lines = [line for line in capsys.readouterr().err.splitlines() if "warning" in line]
    assert len(lines) == 1 and "at signalised junction 'C' (traffic light 'C'" in lines[0]
