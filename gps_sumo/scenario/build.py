"""Cached, atomic netconvert builds of scenario folders, and their validation with sumolib.

The net is a build product at ``<folder>/.build/<hash>/<name>.net.xml``; the hash covers the
plain XML sources, the netconvert arguments and the SUMO version, so editing a source
rebuilds and an unchanged scenario reuses the cache.
"""

from __future__ import annotations

import functools
import hashlib
import itertools
import json
import os
import re
import shutil
import subprocess
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from gps_sumo.errors import ScenarioError
from gps_sumo.scenario.loader import load_scenario, nets_root
from gps_sumo.scenario.netconvert_options import netconvert_args_problem
from gps_sumo.scenario.reference import EgoReference, build_reference, load_net
from gps_sumo.scenario.spec import SCENARIO_FILE, ScenarioSpec
from gps_sumo.xml_io import check_xml

BUILD_DIR = ".build"
BASE_NETCONVERT_ARGS: tuple[str, ...] = (
    "--offset.disable-normalization", "true",
    "--no-turnarounds", "true",
    "--roundabouts.guess", "false",
    "--junctions.corner-detail", "8",
    "--junctions.internal-link-detail", "20",
)
NETCONVERT_TIMEOUT_S = 120


@functools.lru_cache(maxsize=1)
def netconvert_binary() -> str:
    """Path of netconvert: the eclipse-sumo wheel's ``SUMO_HOME/bin`` first, then ``PATH``."""
    try:
        import sumo

        candidate = os.path.join(sumo.SUMO_HOME, "bin", "netconvert")
        if os.access(candidate, os.X_OK):
            return candidate
    except ImportError:
        pass
    found = shutil.which("netconvert")
    if found is None:
        raise ScenarioError(
            "netconvert: not found (install eclipse-sumo or put SUMO's bin on PATH)"
        )
    return found


@functools.lru_cache(maxsize=1)
def sumo_version() -> str:
    """netconvert's version line, e.g. ``Eclipse SUMO netconvert Version 1.28.0``."""
    out = subprocess.run(
        [netconvert_binary(), "--version"], capture_output=True, text=True, timeout=30, check=False
    )
    lines = (out.stdout or out.stderr).strip().splitlines()
    return lines[0] if lines else "unknown"


def _netconvert_args(spec: ScenarioSpec) -> list[str]:
    """Everything but the input and output files; ScenarioError if ``net.netconvert_args`` has
    an option outside the allow-list (a spec built in code skips load_scenario's check)."""
    problem = netconvert_args_problem(spec.net.netconvert_args)
    if problem is not None:
        raise ScenarioError(f"{spec.folder / SCENARIO_FILE}: net.netconvert_args: {problem}")
    return [*BASE_NETCONVERT_ARGS, *spec.net.netconvert_args]


def net_hash(spec: ScenarioSpec) -> str:
    """Hash of the plain sources, the netconvert arguments and the SUMO version."""
    h = hashlib.sha256()
    roles = (("nodes", spec.net.nodes), ("edges", spec.net.edges),
             ("connections", spec.net.connections))
    for role, path in roles:
        h.update(role.encode())
        if path is not None:
            h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    h.update(json.dumps(_netconvert_args(spec)).encode())
    h.update(sumo_version().encode())
    return h.hexdigest()[:16]


def _net_file_name(spec: ScenarioSpec) -> str:
    stem = spec.name if re.fullmatch(r"[A-Za-z0-9_.-]+", spec.name) else spec.folder.name
    return f"{stem}.net.xml"


def net_path(spec: ScenarioSpec) -> Path:
    """Where the cached build of ``spec`` lives (it may not exist yet); ``net.file`` itself
    for a built network."""
    if spec.net.file is not None:
        return spec.net.file
    return spec.folder / BUILD_DIR / net_hash(spec) / _net_file_name(spec)


def _first_error(text: str, returncode: int) -> str:
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    for ln in lines:
        if ln.lower().startswith("error"):
            return ln
    return lines[0] if lines else f"exit code {returncode}"


def build_net(spec: ScenarioSpec) -> Path:
    """The built ``.net.xml`` of ``spec``, running netconvert only when the cache misses."""
    for path in spec.input_files:
        check_xml(path)
    if spec.net.file is not None:  # a built network, as it is
        if check_xml(spec.net.file).getroot().tag != "net":
            raise ScenarioError(f"{spec.folder / SCENARIO_FILE}: net.file: "
                                f"{spec.net.file.name} is not a SUMO network (its root "
                                "element is not <net>)")
        return spec.net.file
    target = net_path(spec)
    if target.is_file():
        return target
    build_root = target.parent.parent
    build_root.mkdir(parents=True, exist_ok=True)
    if target.parent.exists():  # a broken leftover without its net
        shutil.rmtree(target.parent, ignore_errors=True)
    tmp = Path(tempfile.mkdtemp(prefix=".tmp-", dir=build_root))
    try:
        cmd = [netconvert_binary(), "--node-files", str(spec.net.nodes),
               "--edge-files", str(spec.net.edges)]
        if spec.net.connections is not None:
            cmd += ["--connection-files", str(spec.net.connections)]
        cmd += ["--output-file", str(tmp / target.name), *_netconvert_args(spec)]
        try:
            out = subprocess.run(cmd, capture_output=True, text=True,
                                 timeout=NETCONVERT_TIMEOUT_S, check=False)
        except subprocess.TimeoutExpired:
            raise ScenarioError(
                f"{spec.folder}: netconvert timed out after {NETCONVERT_TIMEOUT_S} s"
            ) from None
        if out.returncode != 0 or not (tmp / target.name).is_file():
            reason = _first_error(out.stderr + "\n" + out.stdout, out.returncode)
            raise ScenarioError(f"{spec.folder}: netconvert failed: {reason}")
        (tmp / "netconvert.log").write_text(out.stderr)
        try:
            os.replace(tmp, target.parent)
        except OSError:
            if not target.is_file():  # not a concurrent build of the same hash
                raise
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return target


def _route_edges(elem: ET.Element, routes: dict[str, list[str]]) -> list[list[str]]:
    """Edge lists a routes-file element refers to (each list must be connected)."""
    found: list[list[str]] = []
    if elem.get("edges"):
        found.append(elem.get("edges", "").split())
    if elem.tag in ("vehicle", "flow") and elem.get("route") is not None:
        found.append(routes.get(elem.get("route", ""), []))
    for child in elem.findall("route"):
        found.append(child.get("edges", "").split())
    return found


def _check_routes_file(spec: ScenarioSpec, net: Any) -> None:
    path = spec.routes_file
    root = check_xml(path).getroot()
    vtypes = {e.get("id") for e in root.iter("vType")}
    routes = {e.get("id", ""): e.get("edges", "").split() for e in root.findall("route")}

    def fail(elem: ET.Element, problem: str) -> ScenarioError:
        return ScenarioError(f"{path}: {elem.tag} '{elem.get('id', '?')}': {problem}")

    for elem in root:
        if elem.tag not in ("route", "vehicle", "flow", "trip"):
            continue
        route_ref = elem.get("route") if elem.tag in ("vehicle", "flow") else None
        if route_ref and route_ref not in routes:
            raise fail(elem, f"route '{route_ref}' is not defined")
        vtype = elem.get("type")
        if vtype and vtype not in vtypes and not vtype.startswith("DEFAULT_"):
            raise fail(elem, f"vType '{vtype}' is not defined")
        for edges in _route_edges(elem, routes):
            for edge in edges:
                if not net.hasEdge(edge):
                    raise fail(elem, f"edge '{edge}' does not exist in the network")
            for a, b in itertools.pairwise(edges):
                if net.getEdge(b) not in net.getEdge(a).getOutgoing():
                    raise fail(elem, f"edge '{b}' does not follow edge '{a}'")
        if elem.get("from") and elem.get("to"):
            ends = [elem.get("from", ""), *elem.get("via", "").split(), elem.get("to", "")]
            for edge in ends:
                if not net.hasEdge(edge):
                    raise fail(elem, f"edge '{edge}' does not exist in the network")
            for a, b in itertools.pairwise(ends):
                if net.getShortestPath(net.getEdge(a), net.getEdge(b))[0] is None:
                    raise fail(elem, f"no path from edge '{a}' to edge '{b}'")


def _check_lengths(spec: ScenarioSpec, ref: EgoReference) -> None:
    """The ego fits behind its start and the episode (ego and obstacle) ends before the path."""
    ego, sim, obs = spec.ego, spec.sim, spec.obstacle
    src = spec.yaml_path
    if ego.start_pos + ego.randomize.pos[0] < ego.length:
        raise ScenarioError(
            f"{src}: ego.start_pos: {ego.start_pos:g} + randomize.pos lo "
            f"{ego.randomize.pos[0]:g} puts the ego's rear before the path start"
        )
    duration = sim.horizon * sim.step_length
    start = ego.start_pos + (ego.conditions - 1) * ego.condition_spacing + ego.randomize.pos[1]
    v_max = max(ego.v_ref, ego.randomize.speed[1])
    ego_end = start + duration * v_max
    v_obs = max(v for _, v in obs.speed_profile)
    obs_end = start + obs.gap + obs.length + duration * v_obs
    if max(ego_end, obs_end) <= ref.length:
        return
    terms = (f"ego.start_pos {ego.start_pos:g} + (ego.conditions - 1) {ego.conditions - 1} x "
             f"ego.condition_spacing {ego.condition_spacing:g} + ego.randomize.pos hi "
             f"{ego.randomize.pos[1]:g}")
    if ego_end >= obs_end:
        driven = (f"sim.horizon {sim.horizon} x sim.step_length {sim.step_length:g} s x "
                  f"{v_max:g} m/s (the larger of ego.v_ref {ego.v_ref:g} and "
                  f"ego.randomize.speed hi {ego.randomize.speed[1]:g})")
    else:
        driven = (f"obstacle.gap {obs.gap:g} + obstacle.length {obs.length:g} + sim.horizon "
                  f"{sim.horizon} x sim.step_length {sim.step_length:g} s x {v_obs:g} m/s "
                  f"(obstacle.speed_profile's top speed)")
    raise ScenarioError(
        f"{src}: the episode needs {max(ego_end, obs_end):.1f} m of reference path = {terms} + "
        f"{driven}, but ego.route {list(ego.route)} gives {ref.length:.1f} m: lower one of "
        "these or lengthen the route")


def scenario_reference(spec: ScenarioSpec) -> EgoReference:
    """Build the net and return the ego's :class:`EgoReference`."""
    path = build_net(spec)
    try:
        return build_reference(path, spec.ego.route, spec.ego.lane)
    except ScenarioError as exc:
        raise ScenarioError(f"{spec.yaml_path}: {exc}") from None


def validate_scenario(spec: ScenarioSpec) -> Path:
    """Build the net and check the ego route, lane, lengths and background routes against it."""
    ref = scenario_reference(spec)
    _check_lengths(spec, ref)
    _check_routes_file(spec, load_net(ref.net_path))
    return ref.net_path


def scenario_folders(root: Path | None = None) -> list[Path]:
    """``root`` itself if it is a scenario folder, a task set's scenarios
    (:mod:`gps_sumo.scenario.task_set`), else its scenario sub-folders (default: the
    built-ins); ScenarioError if there is none or ``root`` does not exist."""
    from gps_sumo.scenario.task_set import load_task_set, task_set_file

    root = nets_root() if root is None else Path(root)
    if (root / SCENARIO_FILE).is_file():
        return [root]
    tasks = task_set_file(root)
    if tasks is not None:
        folders = [nets_root() / t.scenario if not Path(t.scenario).is_absolute()
                   else Path(t.scenario) for t in load_task_set(tasks)]
        return list(dict.fromkeys(folders))
    if not root.is_dir():
        raise ScenarioError(f"{root}: no such folder")
    folders = sorted(p for p in root.iterdir() if (p / SCENARIO_FILE).is_file())
    if not folders:
        raise ScenarioError(f"{root}: no {SCENARIO_FILE} in it nor in its sub-folders")
    return folders


def build_all(root: Path | None = None) -> list[tuple[str, Path, bool, list[str]]]:
    """Build and validate ``root`` (a scenario folder) or every scenario folder under it
    (default: the built-ins): ``[(name, net path, built now (False: cached), warnings)]``;
    warnings: junctions where the ego must yield to traffic it cannot observe
    (:func:`gps_sumo.scenario.conflicts.unseen_priority_conflicts`), and an ego inserted
    before any background traffic departs (:func:`gps_sumo.scenario.demand.empty_network_problem`;
    an error when an env is made)."""
    from gps_sumo.scenario.conflicts import unseen_priority_conflicts
    from gps_sumo.scenario.demand import empty_network_problem

    results = []
    for folder in scenario_folders(root):
        spec = load_scenario(folder)
        for path in spec.input_files:
            check_xml(path)
        cached = net_path(spec).is_file()
        path = validate_scenario(spec)
        ref = scenario_reference(spec)
        warnings = ([] if spec.observation == "conflicts"  # the state sees them
                    else unseen_priority_conflicts(spec, ref, load_net(ref.net_path)))
        empty = empty_network_problem(spec)
        if empty is not None:
            warnings.append(empty.replace(": the background traffic", ": warning: the "
                                          "background traffic", 1))
        results.append((spec.name, path, not cached, warnings))
    return results
