"""Procedural scenarios: ``gps-sumo generate OUT --count N --seed S [--kinds ...]``.

Writes ``OUT/<kind>_<i>/`` scenario folders in the project's format (plain nodes/edges XML that
netconvert builds like every scenario, deterministic flows, a ``scenario.yaml``) and
``OUT/tasks.yaml`` listing them, so ``OUT`` is a task set (:mod:`gps_sumo.scenario.task_set`).
Road ``i`` is drawn from ``numpy.random.default_rng([seed, i])`` alone: the same seed gives the
same folders byte for byte, and a larger ``--count`` only adds roads. Kinds:

* ``curve``: a two-way road with a bend or an S-bend (radii 35-200 m), 1-3 lanes a direction
  of 2.8-3.6 m, traffic in the other lanes and oncoming;
* ``junction``: a 3- or 4-arm priority junction (the ego on the main road, the side roads
  yield), the ego straight on or turning right, with crossing and oncoming traffic;
* ``signal``: the same junction signalised (netconvert's default program; the signals state);
* ``roundabout``: 3-5 arms, ring radius 15-30 m, one ring lane, the ego entering from one arm
  and leaving at another, with circulating traffic from the others;
* ``left_turn`` (only when asked for, ``--kinds ... left_turn``): the priority junction with the
  ego turning left across the oncoming flow it must give way to, in the conflicts state
  (``observation: conflicts``), its starts over a minute of traffic in 8 slices.

Every road also draws its reference speed (6-11 m/s) and its traffic density;
``--obstacle-fraction F`` gives each task the slow front vehicle with probability F (fixed in
``tasks.yaml``).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from gps_sumo.errors import ConfigError

KINDS = ("curve", "junction", "signal", "roundabout", "left_turn")
# what --kinds defaults to: the first four (a seed's default set is the one it was before
# left_turn existed)
DEFAULT_KINDS = KINDS[:4]
# a left turn's starts: the built-in left_turn's minute of traffic in 8 slices (docs/junctions.md)
LEFT_TURN_JITTER_S, LEFT_TURN_SLICES = 60.0, 8
MAX_COUNT = 1000
SHAPE_STEP_M = 3.0  # m between the shape points of a curved edge
CAR = {"vClass": "passenger", "length": "4.5", "width": "1.8", "maxSpeed": "13.89",
       "accel": "2.6", "decel": "4.5", "sigma": "0.5"}


@dataclass
class Road:
    """One generated scenario before it is written: its XML trees and scenario.yaml keys."""

    name: str
    description: str
    nodes: list[dict[str, str]] = field(default_factory=list)
    edges: list[dict[str, str]] = field(default_factory=list)
    roundabouts: list[dict[str, str]] = field(default_factory=list)
    routes: dict[str, list[str]] = field(default_factory=dict)  # route id -> edges
    flows: list[dict[str, str]] = field(default_factory=list)
    scenario: dict[str, Any] = field(default_factory=dict)


def _points(points: Sequence[tuple[float, float]]) -> str:
    return " ".join(f"{x:.2f},{y:.2f}" for x, y in points)


def _flow(road: Road, flow_id: str, route: str, per_hour: float, lane: str = "best") -> None:
    road.flows.append({"id": flow_id, "type": "car", "route": route, "begin": "0", "end": "1e6",
                       "vehsPerHour": f"{per_hour:.0f}", "departLane": lane,
                       "departSpeed": "max"})


def _ego(road: Road, route: list[str], start_pos: float, v_ref: float, horizon: int,
         warmup: float = 20.0) -> None:
    road.scenario = {
        "name": road.name, "description": road.description,
        "net": {"nodes": f"{road.name}.nod.xml", "edges": f"{road.name}.edg.xml"},
        "routes": f"{road.name}.rou.xml",
        "ego": {"route": route, "start_pos": round(start_pos, 1), "v_ref": round(v_ref, 2)},
        "sim": {"horizon": horizon, "warmup": warmup},
    }


def curve_road(name: str, rng: np.random.Generator) -> Road:
    """A two-way road: 50 m straight, a bend or an S-bend, then straight to 300-400 m."""
    lanes, width = int(rng.integers(1, 4)), float(rng.uniform(2.8, 3.6))
    turns = [float(rng.choice([-1, 1])) / float(rng.uniform(35.0, 200.0))]
    if rng.random() < 0.5:  # an S-bend: the opposite curvature after the first
        turns.append(-turns[0] * float(rng.uniform(0.6, 1.4)))
    arc = float(rng.uniform(25.0, 45.0))  # m of each bend
    # the path: heading integrated over arc length, sampled every SHAPE_STEP_M
    x, y, heading, pts = 0.0, 0.0, 0.0, [(0.0, 0.0)]
    profile = [(50.0, 0.0)] + [(arc, k) for k in turns] + [(float(rng.uniform(200, 300)), 0.0)]
    for length, curvature in profile:
        steps = max(1, round(length / SHAPE_STEP_M))
        for _ in range(steps):
            ds = length / steps
            heading += curvature * ds
            x, y = x + ds * math.cos(heading), y + ds * math.sin(heading)
            pts.append((x, y))
    radius_text = " then ".join(f"{abs(1 / k):.0f} m to the {'left' if k > 0 else 'right'}"
                                for k in turns)
    road = Road(name, f"A generated two-way road, {lanes} lane(s) of {width:.2f} m a direction: "
                      f"50 m straight, a bend of {radius_text} ({arc:.0f} m each), then "
                      "straight. Traffic in the ego's other lanes and oncoming.")
    road.nodes = [{"id": "A", "x": "0.00", "y": "0.00", "type": "dead_end"},
                  {"id": "B", "x": f"{x:.2f}", "y": f"{y:.2f}", "type": "dead_end"}]
    common = {"priority": "2", "numLanes": str(lanes), "speed": "13.89", "width": f"{width:.2f}"}
    road.edges = [{"id": "fwd", "from": "A", "to": "B", **common, "shape": _points(pts)},
                  {"id": "bwd", "from": "B", "to": "A", **common, "shape": _points(pts[::-1])}]
    road.routes = {"r_fwd": ["fwd"], "r_bwd": ["bwd"]}
    density = float(rng.uniform(0.5, 1.5))
    if lanes > 1:
        _flow(road, "fwd_left", "r_fwd", 400 * density, lane=str(lanes - 1))
    _flow(road, "oncoming", "r_bwd", 600 * density)
    _ego(road, ["fwd"], 30.0, float(rng.uniform(6.0, 11.0)), 60)
    return road


def _junction(road: Road, arms: Sequence[str], lanes: int, width: float,
              length: dict[str, float], node_type: str) -> None:
    """The nodes and edges of a junction at the origin with ``arms`` (S and N the main road
    of ``lanes`` lanes, the side arms one lane), each arm ``length[arm]`` m long."""
    unit = {"S": (0, -1), "N": (0, 1), "E": (1, 0), "W": (-1, 0)}
    road.nodes = [{"id": "C", "x": "0.00", "y": "0.00", "type": node_type}]
    for a in arms:
        ux, uy = unit[a]
        road.nodes.append({"id": a, "x": f"{ux * length[a]:.2f}", "y": f"{uy * length[a]:.2f}",
                           "type": "dead_end"})
        main = a in ("S", "N")
        for edge_id, frm, to in ((f"{a}_in", a, "C"), (f"{a}_out", "C", a)):
            road.edges.append({"id": edge_id, "from": frm, "to": to,
                               "priority": "2" if main else "1",
                               "numLanes": str(lanes if main else 1), "speed": "13.89",
                               "width": f"{width:.2f}"})


def _crossing_flows(road: Road, side: Sequence[str], density: float) -> None:
    """A flow from each side arm across the main road (or into it, on a 3-arm junction)."""
    for a in side:
        other = "W" if a == "E" else "E"
        target = f"{other}_out" if other in side else "N_out" if a == "W" else "S_out"
        road.routes[f"r_cross_{a}"] = [f"{a}_in", target]
        _flow(road, f"crossing_{a}", f"r_cross_{a}", 250 * density)


def junction_road(name: str, rng: np.random.Generator, signalised: bool = False) -> Road:
    """A 3- or 4-arm junction at the origin, the ego northbound on the main road (S -> N)."""
    four_arms = rng.random() < 0.6
    arms = ["S", "N", "E", "W"] if four_arms else ["S", "N", str(rng.choice(["E", "W"]))]
    lanes, width = int(rng.integers(1, 3)), float(rng.uniform(3.0, 3.6))
    length = {a: float(rng.uniform(110.0, 160.0)) for a in arms}
    road = Road(name, "")
    _junction(road, arms, lanes, width, length, "traffic_light" if signalised else "priority")
    side = [a for a in arms if a in ("E", "W")]
    right = "E" in side and rng.random() < 0.4  # S -> E is the right turn
    exit_edge = "E_out" if right else "N_out"
    density = float(rng.uniform(0.5, 1.5))
    road.routes = {"r_oncoming": ["N_in", "S_out"]}
    _flow(road, "oncoming", "r_oncoming", 400 * density)
    _crossing_flows(road, side, density)
    kind = "signalised" if signalised else "priority (the side roads yield)"
    road.description = (f"A generated {len(arms)}-arm {kind} junction, {lanes} lane(s) of "
                        f"{width:.2f} m on the main road; the ego drives north and "
                        f"{'turns right' if right else 'goes straight on'}; oncoming and "
                        "crossing traffic.")
    start = length["S"] - float(rng.uniform(20.0, 35.0))
    _ego(road, ["S_in", exit_edge], start, float(rng.uniform(6.0, 10.0)), 70,
         warmup=30.0 if signalised else 20.0)
    return road


def left_turn_road(name: str, rng: np.random.Generator) -> Road:
    """A 3- or 4-arm priority junction, the ego northbound on the main road turning left
    (S -> W) across the oncoming flow it must give way to; the conflicts state, and starts
    over a minute of the traffic in 8 slices, as the built-in ``left_turn``."""
    arms = ["S", "N", "W", "E"] if rng.random() < 0.6 else ["S", "N", "W"]
    lanes, width = int(rng.integers(1, 3)), float(rng.uniform(3.0, 3.6))
    length = {a: float(rng.uniform(110.0, 160.0)) for a in arms}
    road = Road(name, "")
    _junction(road, arms, lanes, width, length, "priority")
    density = float(rng.uniform(0.5, 1.5))
    # oncoming: straight on, and turning right into the ego's exit
    road.routes = {"r_oncoming": ["N_in", "S_out"], "r_oncoming_right": ["N_in", "W_out"]}
    _flow(road, "oncoming", "r_oncoming", 360 * density)
    _flow(road, "oncoming_right", "r_oncoming_right", 120 * density)
    _crossing_flows(road, [a for a in arms if a in ("E", "W")], 0.5 * density)
    road.description = (f"A generated {len(arms)}-arm priority junction, {lanes} lane(s) of "
                        f"{width:.2f} m on the main road; the ego drives north and turns left "
                        "across the oncoming flow, which has priority (it must give way), and "
                        "side roads that yield to both.")
    start = length["S"] - float(rng.uniform(20.0, 35.0))
    _ego(road, ["S_in", "W_out"], start, float(rng.uniform(6.0, 10.0)), 100, warmup=30.0)
    road.scenario["observation"] = "conflicts"
    road.scenario["sim"].update(warmup_jitter=LEFT_TURN_JITTER_S, phase_slices=LEFT_TURN_SLICES)
    return road


def roundabout_road(name: str, rng: np.random.Generator) -> Road:
    """A one-lane roundabout of 3-5 arms, counter-clockwise, the ego entering from arm 0."""
    n = int(rng.integers(3, 6))
    radius, width = float(rng.uniform(15.0, 30.0)), float(rng.uniform(3.0, 3.6))
    angles = [-math.pi / 2 + 2 * math.pi * k / n + float(rng.uniform(-0.15, 0.15))
              for k in range(n)]
    arm = float(rng.uniform(90.0, 120.0))
    road = Road(name, "")
    for k, a in enumerate(angles):
        road.nodes.append({"id": f"R{k}", "x": f"{radius * math.cos(a):.2f}",
                           "y": f"{radius * math.sin(a):.2f}", "type": "priority",
                           "radius": f"{min(8.0, 0.4 * radius):.1f}"})
        road.nodes.append({"id": f"O{k}", "x": f"{(radius + arm) * math.cos(a):.2f}",
                           "y": f"{(radius + arm) * math.sin(a):.2f}", "type": "dead_end"})
        road.edges += [{"id": f"A{k}_in", "from": f"O{k}", "to": f"R{k}", "priority": "1",
                        "numLanes": "1", "speed": "13.89", "width": f"{width:.2f}"},
                       {"id": f"A{k}_out", "from": f"R{k}", "to": f"O{k}", "priority": "1",
                        "numLanes": "1", "speed": "13.89", "width": f"{width:.2f}"}]
    for k in range(n):
        a0, a1 = angles[k], angles[(k + 1) % n] + (2 * math.pi if k == n - 1 else 0.0)
        steps = max(2, round(radius * (a1 - a0) / SHAPE_STEP_M))
        pts = [(radius * math.cos(a0 + (a1 - a0) * j / steps),
                radius * math.sin(a0 + (a1 - a0) * j / steps)) for j in range(steps + 1)]
        road.edges.append({"id": f"ring{k}", "from": f"R{k}", "to": f"R{(k + 1) % n}",
                           "priority": "2", "numLanes": "1", "speed": "8.33",
                           "width": f"{width:.2f}", "shape": _points(pts)})
    road.roundabouts = [{"nodes": " ".join(f"R{k}" for k in range(n)),
                         "edges": " ".join(f"ring{k}" for k in range(n))}]
    leave = int(rng.integers(1, n))  # the ego's exit arm
    density = float(rng.uniform(0.5, 1.5))
    for k in range(1, n):  # circulating traffic from every other arm, to the next-but-one arm
        out = (k + 2) % n
        ring = [f"ring{j % n}" for j in range(k, k + (out - k) % n)]
        road.routes[f"r_{k}"] = [f"A{k}_in", *ring, f"A{out}_out"]
        _flow(road, f"from_{k}", f"r_{k}", 250 * density)
    road.description = (f"A generated one-lane roundabout of {n} arms, ring radius "
                        f"{radius:.1f} m; the ego enters from arm 0 and leaves at arm {leave}; "
                        "circulating traffic from the other arms.")
    route = ["A0_in", *[f"ring{j}" for j in range(leave)], f"A{leave}_out"]
    _ego(road, route, arm - float(rng.uniform(12.0, 25.0)), float(rng.uniform(6.0, 9.0)),
         110, warmup=30.0)
    return road


def signal_road(name: str, rng: np.random.Generator) -> Road:
    """:func:`junction_road`, signalised."""
    return junction_road(name, rng, signalised=True)


MAKERS = {"curve": curve_road, "junction": junction_road, "signal": signal_road,
          "roundabout": roundabout_road, "left_turn": left_turn_road}


def draw_road(seed: int, index: int, kinds: Sequence[str]) -> Road:
    """Road ``index`` of a set: its kind and everything else from ``default_rng([seed, index])``."""
    rng = np.random.default_rng([seed, index])
    kind = str(kinds[int(rng.integers(len(kinds)))])
    return MAKERS[kind](f"{kind}_{index:03d}", rng)


def _write_xml(path: Path, root: ET.Element) -> None:
    ET.indent(root)
    ET.ElementTree(root).write(path, encoding="UTF-8", xml_declaration=True)


def write_road(road: Road, folder: Path) -> None:
    """The scenario folder of ``road`` (nodes, edges, routes, scenario.yaml)."""
    folder.mkdir(parents=True)
    nodes = ET.Element("nodes")
    for node in road.nodes:
        ET.SubElement(nodes, "node", node)
    _write_xml(folder / f"{road.name}.nod.xml", nodes)
    edges = ET.Element("edges")
    for edge in road.edges:
        ET.SubElement(edges, "edge", edge)
    for roundabout in road.roundabouts:
        ET.SubElement(edges, "roundabout", roundabout)
    _write_xml(folder / f"{road.name}.edg.xml", edges)
    routes = ET.Element("routes")
    ET.SubElement(routes, "vType", {"id": "car", **CAR})
    for route_id, route_edges in road.routes.items():
        ET.SubElement(routes, "route", {"id": route_id, "edges": " ".join(route_edges)})
    for flow in road.flows:
        ET.SubElement(routes, "flow", flow)
    _write_xml(folder / f"{road.name}.rou.xml", routes)
    (folder / "scenario.yaml").write_text(
        "# generated by gps-sumo generate (gps_sumo/scenario/generate.py)\n"
        + yaml.safe_dump(road.scenario, sort_keys=False, width=100))


def check_request(count: int, kinds: Sequence[str], obstacle_fraction: float | None) -> None:
    """One-line ConfigErrors for bad ``generate`` options."""
    if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_COUNT:
        raise ConfigError(f"--count: an integer in [1, {MAX_COUNT}], got {count!r}")
    unknown = [k for k in kinds if k not in KINDS]
    if unknown or not kinds:
        raise ConfigError(f"--kinds: from {', '.join(KINDS)}, got {list(kinds)}")
    if obstacle_fraction is not None and not 0.0 <= obstacle_fraction <= 1.0:
        raise ConfigError(f"--obstacle-fraction: in [0, 1], got {obstacle_fraction}")


def generate(out: Path, count: int, seed: int, kinds: Sequence[str] = DEFAULT_KINDS,
             obstacle_fraction: float | None = None, validate: bool = True) -> list[Path]:
    """Write ``count`` generated scenario folders and their ``tasks.yaml`` into the new (or
    empty) folder ``out``, all or nothing; each is built and validated like any scenario
    (netconvert, the ego's route) unless ``validate`` is False. Returns the folders."""
    from gps_sumo.errors import check_in
    from gps_sumo.safe_write import staged_folder
    from gps_sumo.scenario.template import check_new_folder

    check_request(count, kinds, obstacle_fraction)
    check_in("--seed", seed, 0, 2**31 - 1)
    check_new_folder(Path(out))
    roads = [draw_road(seed, i, kinds) for i in range(count)]
    flags = np.random.default_rng([seed, MAX_COUNT]).random(count)
    with staged_folder(Path(out)) as stage:
        for road in roads:
            write_road(road, stage / road.name)
        tasks: list[Any] = [road.name if obstacle_fraction is None else
                            {"scenario": road.name, "obstacle": bool(flag < obstacle_fraction)}
                            for road, flag in zip(roads, flags, strict=True)]
        (stage / "tasks.yaml").write_text(
            f"# generated by: gps-sumo generate OUT --count {count} --seed {seed} --kinds "
            f"{' '.join(kinds)}" + ("" if obstacle_fraction is None else
                                    f" --obstacle-fraction {obstacle_fraction:g}") + "\n"
            + yaml.safe_dump({"description": f"{count} generated roads (seed {seed})",
                              "tasks": tasks}, sort_keys=False))
        if validate:
            from gps_sumo.scenario.build import validate_scenario
            from gps_sumo.scenario.loader import load_scenario

            for road in roads:
                validate_scenario(load_scenario(stage / road.name))
    return [Path(out) / road.name for road in roads]
