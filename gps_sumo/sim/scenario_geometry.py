"""A scenario's geometry as the co-simulation needs it: the built net, the ego's reference
path with its road margins, where each lane of the route starts and the signalised stop lines
on it (sumolib, no SUMO run)."""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gps_sumo.scenario.build import scenario_reference
from gps_sumo.scenario.reference import load_net
from gps_sumo.scenario.spec import ScenarioSpec
from gps_sumo.sim.detection import FRONT_CORRIDOR, front_corridor
from gps_sumo.sim.foes import FoeLink, foe_links
from gps_sumo.sim.geometry import ReferencePath
from gps_sumo.sim.lanes import LaneLayout
from gps_sumo.sim.signals import SignalStop, signal_stops
from gps_sumo.xml_io import parse_xml

INTERNAL_LANE_EXTRA_MARGIN = 1.5  # m, junction areas are wider than their internal lanes


def _lane_offsets(lane: object) -> tuple[float, ...]:
    """Offsets (m, left +) of the centres of a sumolib lane's edge's lanes from its own centre
    (only its own on a junction's internal lane)."""
    edge = lane.getEdge()
    if edge.getFunction() == "internal":
        return (0.0,)
    centres = []
    right = 0.0
    for other in edge.getLanes():
        centres.append(right + 0.5 * other.getWidth())
        right += other.getWidth()
    own = centres[lane.getIndex()]
    return tuple(c - own for c in centres)


def _lane_spacing(lanes: list[object]) -> float | None:
    """The narrowest distance (m) between the centre of a route lane and that of a neighbouring
    lane of its edge that passenger cars may use (None: no such neighbour on the route)."""
    spacings = []
    for lane in lanes:
        edge_lanes = lane.getEdge().getLanes()
        index = lane.getIndex()
        for j in (index - 1, index + 1):
            if 0 <= j < len(edge_lanes) and edge_lanes[j].allows("passenger"):
                spacings.append(0.5 * (lane.getWidth() + edge_lanes[j].getWidth()))
    return min(spacings, default=None)


def _lane_margins(lane: object) -> tuple[float, float]:
    """(right, left) road margins of a sumolib lane, from the widths of its edge's lanes."""
    edge = lane.getEdge()
    lanes = edge.getLanes()
    index = lane.getIndex()
    width = lane.getWidth()
    right = sum(lanes[j].getWidth() for j in range(index)) + 0.5 * width
    left = sum(lanes[j].getWidth() for j in range(index + 1, len(lanes))) + 0.5 * width
    if edge.getFunction() == "internal":
        right += INTERNAL_LANE_EXTRA_MARGIN
        left += INTERNAL_LANE_EXTRA_MARGIN
    return right, left


def _cycle(net: object, tls_id: str) -> float:
    """The longest program cycle (s, the sum of its phases' durations) of a light in a sumolib
    net read with its programs."""
    programs = net.getTLS(tls_id).getPrograms().values()
    return max((sum(float(p.duration) for p in prog.getPhases()) for prog in programs),
               default=0.0)


def _additional_cycles(files: tuple[Path, ...]) -> dict[str, float]:
    """``{light: cycle (s)}`` of the signal programs in SUMO additional files: per light the
    last program loaded, which SUMO switches to."""
    cycles: dict[str, float] = {}
    for path in files:
        for logic in parse_xml(path).getroot().iter("tlLogic"):
            durations = [float(p.get("duration", "0")) for p in logic.iter("phase")]
            cycles[logic.get("id", "")] = sum(durations)
    return cycles


# link states of a connection where the ego gives way (SUMO's net.xml: m minor, = equal,
# s stop, w all-way stop; a signal's g is a permitted but yielding green)
_YIELD_STATES = frozenset("m=sw")


def _route_yields(net: object, lane_ids: tuple[str, ...]) -> bool:
    """Whether the ego must give way somewhere on its lanes: a connection to the next normal
    lane of minor priority, or under a light whose program ever gives that link a yielding
    green (``g``)."""
    normal = [lane_id for lane_id in lane_ids if not lane_id.startswith(":")]
    for here, there in itertools.pairwise(normal):
        for conn in net.getLane(here).getOutgoing():
            if conn.getToLane().getID() != there:
                continue
            if conn.getTLSID():
                link = conn.getTLLinkIndex()
                programs = net.getTLS(conn.getTLSID()).getPrograms().values()
                if any(ph.state[link] == "g" for prog in programs for ph in prog.getPhases()):
                    return True
            elif conn.getState() in _YIELD_STATES:
                return True
    return False


def _crosses_other_arms(net: object, lane_ids: tuple[str, ...]) -> bool:
    """Whether the ego's path passes a junction that other roads enter (besides its own
    approach and the opposite direction of its exit): where traffic may cross ahead of it."""
    edges = [net.getLane(lane_id).getEdge() for lane_id in lane_ids
             if not lane_id.startswith(":")]
    for here, there in itertools.pairwise(edges):
        node = here.getToNode()
        own = {here.getFromNode().getID(), there.getToNode().getID()}
        if {e.getFromNode().getID() for e in node.getIncoming()} - own:
            return True
    return False


_SINGLE_LANE = LaneLayout.single()


@dataclass(frozen=True)
class ScenarioGeometry:
    """A scenario's built net, the ego's reference lanes and path, and where each lane starts."""

    net_file: Path
    lane_ids: tuple[str, ...]
    lane_start_s: tuple[float, ...]
    lane_edges: tuple[str, ...]
    lane_internal: tuple[bool, ...]
    path: ReferencePath
    lanes: LaneLayout = _SINGLE_LANE
    signal_stops: tuple[SignalStop, ...] = ()
    signal_cycle: float = 0.0  # s, the longest program cycle of the lights on the route
    yields: bool = False  # the ego gives way to other traffic somewhere on its route
    crosses_traffic: bool = False  # its path passes a junction other roads enter
    foe_links: tuple[FoeLink, ...] = ()  # the links that conflict with the ego's, path order
    # m: a vehicle counts as in front within this lateral offset (detection.front_corridor of
    # the route's lanes: FRONT_CORRIDOR on the built-ins' 3.2 m lanes, narrower on narrow ones)
    front_corridor: float = FRONT_CORRIDOR

    @classmethod
    def from_spec(cls, spec: ScenarioSpec) -> ScenarioGeometry:
        """Build (or reuse) the net and turn the ego's :class:`EgoReference` into a
        :class:`ReferencePath` with road margins."""
        ref = scenario_reference(spec)
        net = load_net(ref.net_path)
        lanes = [net.getLane(lane_id) for lane_id in ref.lane_ids]
        path = ReferencePath.from_segments(
            [(np.asarray(lane.getShape(), dtype=float), *_lane_margins(lane)) for lane in lanes])
        # where each lane ends along the path (a stop line, when its link has a light)
        ends = [*ref.lane_start_s[1:], None]
        lane_end_s = [path.project(np.asarray(lane.getShape()[-1][:2], dtype=float),
                                   s_hint=None if end is None else float(end)).s
                      for lane, end in zip(lanes, ends, strict=True)]
        stops = signal_stops(net, ref.lane_ids, lane_end_s)
        overrides = _additional_cycles(spec.additional_files)  # a sumocfg's own programs
        return cls(
            net_file=ref.net_path,
            lane_ids=ref.lane_ids,
            lane_start_s=ref.lane_start_s,
            lane_edges=tuple(lane.getEdge().getID() for lane in lanes),
            lane_internal=tuple(lane.getEdge().getFunction() == "internal" for lane in lanes),
            path=path,
            lanes=LaneLayout(tuple(float(s) for s in ref.lane_start_s),
                             tuple(_lane_offsets(lane) for lane in lanes)),
            signal_stops=stops,
            signal_cycle=max((overrides.get(tls, _cycle(net, tls))
                              for tls in {s.tls_id for s in stops}), default=0.0),
            yields=_route_yields(net, ref.lane_ids),
            crosses_traffic=_crosses_other_arms(net, ref.lane_ids),
            foe_links=foe_links(net, ref.lane_ids, path, lane_end_s),
            front_corridor=front_corridor(_lane_spacing(
                [lane for lane in lanes if lane.getEdge().getFunction() != "internal"])),
        )

    def _normal_lane_at(self, s: float) -> tuple[int, float]:
        """The path's normal lane (its index in ``lane_ids``) a vehicle placed at arc length
        ``s`` goes on, and its position on it (inside a junction: the next normal lane's
        start, as SUMO inserts on normal lanes only)."""
        k = int(np.searchsorted(self.lane_start_s, s, side="right")) - 1
        k = max(k, 0)
        while k < len(self.lane_ids) and self.lane_internal[k]:
            k += 1
        if k >= len(self.lane_ids):
            k = max(i for i, internal in enumerate(self.lane_internal) if not internal)
        return k, max(s - self.lane_start_s[k], 0.0)

    def placed_s(self, s: float) -> float:
        """The arc length where a vehicle asked for at ``s`` is inserted
        (:meth:`route_position`'s place: past a junction's internal lanes when ``s`` is inside
        one)."""
        k, pos = self._normal_lane_at(s)
        return float(self.lane_start_s[k] + pos)

    def route_position(self, s: float, route: tuple[str, ...]) -> tuple[list[str], int, float]:
        """For arc length ``s``: ``(remaining route edges, lane index, position on that edge)``;
        inside a junction the next normal edge's start is used."""
        k, pos = self._normal_lane_at(s)
        edge = self.lane_edges[k]
        lane_index = int(self.lane_ids[k].rsplit("_", 1)[1])
        return list(route[route.index(edge):]), lane_index, pos
