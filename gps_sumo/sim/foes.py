"""What the ego perceives of the traffic that conflicts with its path at junctions.

At each junction on the ego's route, the ego's link (its connection through the junction) has
foe links: the connections SUMO's junction logic says conflict with it (crossing it, turning
across it from the oncoming approach, or merging into the ego's exit lane). Each is a
:class:`FoeLink` with its **conflict point**: where its path through the junction (its internal
lanes) crosses the ego's, or, for a merge, where the two join. :func:`foe_links` reads them
from the built network with sumolib.

Each step :class:`FoeWatch` looks at the vehicles on the foe links' approach lanes and internal
lanes (from SUMO) and gives the nearest ``FOE_SLOTS`` of those that have not passed their
conflict point, nearest to it first, each a :class:`Foe`: its distance to the conflict point
along its own lanes (front bumper, m), its speed, and the ego's distance to the same point
(front bumper, along the ego's path). Conflict points more than ``FOE_RANGE`` ahead of the ego,
or passed by the whole ego, are not watched. An empty slot reads the "none" values
``(FOE_RANGE, 0, FOE_RANGE)``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from gps_sumo.sim.geometry import ReferencePath

FOE_SLOTS = 2  # foes in the state
FOE_RANGE = 100.0  # m: the "none" distance, and how far ahead conflict points are watched
ONCOMING_FOE_ANGLE = 3.0 * math.pi / 4.0  # rad: a foe approaching this far from the ego's heading
NO_FOE = (FOE_RANGE, 0.0, FOE_RANGE)
# SUMO's turn-indicator signal bits (VEH_SIGNAL_BLINKER_RIGHT / _LEFT); SUMO's drivers indicate
# a turn about 100 m before the junction
INDICATOR_RIGHT, INDICATOR_LEFT = 1, 2
# the indicator a turning link's vehicles show, by sumolib's link direction
_DIRECTION_INDICATOR = {"r": INDICATOR_RIGHT, "R": INDICATOR_RIGHT, "l": INDICATOR_LEFT,
                        "L": INDICATOR_LEFT, "t": INDICATOR_LEFT}


@dataclass(frozen=True)
class FoeLink:
    """A link that conflicts with the ego's at a junction: the conflict point at arc length
    ``s_conflict`` of the ego's path; the foe's lanes up to it, ``lanes`` (its approach lane,
    then its internal lanes), each with the foe's distance from that lane's start to the
    conflict point, ``to_conflict`` (m); ``kind``: crossing, oncoming or merging;
    ``s_stop``: the arc length where the ego's lane before that junction ends (its give-way
    line); ``ego_yields``: the junction's logic gives the foe's link priority over the ego's
    (the ego must give way to it: :mod:`gps_sumo.sim.give_way`)."""

    s_conflict: float
    lanes: tuple[str, ...]
    to_conflict: tuple[float, ...]
    kind: str
    s_stop: float = math.inf
    ego_yields: bool = False
    indicator: int = 0  # the indicator its vehicles show (a turn's), 0 for straight on


@dataclass(frozen=True)
class Foe:
    """A vehicle heading for a conflict point with the ego's path (see the module docstring)."""

    vehicle_id: str
    distance: float
    speed: float
    ego_distance: float
    kind: str
    s_stop: float = math.inf  # the ego's give-way line at that junction (FoeLink.s_stop)
    ego_yields: bool = False  # the ego must give way to it (FoeLink.ego_yields)


def _internal_chain(net: Any, via_lane_id: str) -> list[Any]:
    """The internal lanes of a connection, from its first (``via_lane_id``) on."""
    chain = [net.getLane(via_lane_id)]
    while True:  # an internal lane's connection goes on via the next one (internal junctions)
        vias = [c.getViaLaneID() for c in chain[-1].getOutgoing() if c.getViaLaneID()]
        if len(vias) != 1:
            return chain
        chain.append(net.getLane(vias[0]))


def _polyline(lanes: Sequence[Any]) -> np.ndarray:
    """The joined shapes ``(M, 2)`` of consecutive lanes."""
    points: list[tuple[float, float]] = []
    for lane in lanes:
        for x, y, *_ in lane.getShape(includeJunctions=False):
            if not points or math.hypot(x - points[-1][0], y - points[-1][1]) > 1e-9:
                points.append((float(x), float(y)))
    return np.array(points)


def _crossing(a: np.ndarray, b: np.ndarray) -> np.ndarray | None:
    """The first point (along ``a``) where polylines ``a (M, 2)`` and ``b (N, 2)`` cross."""
    for (p, p2), (q, q2) in itertools.product(itertools.pairwise(a), itertools.pairwise(b)):
        r, s = p2 - p, q2 - q
        denom = r[0] * s[1] - r[1] * s[0]
        if abs(denom) < 1e-12:
            continue
        t = ((q - p)[0] * s[1] - (q - p)[1] * s[0]) / denom
        u = ((q - p)[0] * r[1] - (q - p)[1] * r[0]) / denom
        if 0.0 <= t <= 1.0 and 0.0 <= u <= 1.0:
            return p + t * r
    return None


def _closest(a: np.ndarray, b: np.ndarray, step: float = 0.25) -> np.ndarray:
    """The first point of polyline ``a (M, 2)`` (sampled every ``step`` m) nearest to polyline
    ``b (N, 2)``: where a merge meets."""
    path_a, path_b = ReferencePath(a), ReferencePath(b)
    samples = [path_a.point_at(float(s))
               for s in np.append(np.arange(0.0, float(path_a.length), step), path_a.length)]
    distances = [abs(path_b.project(p).d) for p in samples]
    return samples[int(np.argmin(np.round(distances, 6)))]


def _end_heading(lane: Any) -> float:
    """The heading (rad) of a lane's last segment."""
    (x0, y0, *_), (x1, y1, *_) = lane.getShape()[-2:]
    return math.atan2(y1 - y0, x1 - x0)


def _kind(merges: bool, ego_approach: Any, foe_approach: Any) -> str:
    """merging when the paths join rather than cross; else oncoming when the foe approaches
    the junction from the opposite direction (an oncoming left turn), else crossing."""
    if merges:
        return "merging"
    angle = abs(math.remainder(_end_heading(foe_approach) - _end_heading(ego_approach),
                               2.0 * math.pi))
    return "oncoming" if angle > ONCOMING_FOE_ANGLE else "crossing"


def foe_links(net: Any, lane_ids: Sequence[str], path: ReferencePath,
              lane_end_s: Sequence[float] | None = None) -> tuple[FoeLink, ...]:
    """The foe links of every junction passage of a lane sequence (the ego's reference lanes,
    internal ones included) in a sumolib ``net`` read with internal lanes, in path order;
    ``lane_end_s[k]``: the arc length where lane ``k`` ends (the links' ``s_stop``)."""
    out: list[FoeLink] = []
    normal = [k for k, lane_id in enumerate(lane_ids) if not lane_id.startswith(":")]
    for k, k_next in itertools.pairwise(normal):
        ego_conn = next((c for c in net.getLane(lane_ids[k]).getOutgoing()
                         if c.getToLane().getID() == lane_ids[k_next]), None)
        if ego_conn is None or not ego_conn.getViaLaneID():
            continue
        node = ego_conn.getJunction()
        ego_index = node.getLinkIndex(ego_conn)
        if ego_index < 0:
            continue
        ego_line = _polyline([net.getLane(i) for i in lane_ids[k + 1:k_next]])
        for conn in node.getConnections():
            index = node.getLinkIndex(conn)
            if index < 0 or index == ego_index or not conn.getViaLaneID():
                continue
            if not node.areFoes(ego_index, index):
                continue
            chain = _internal_chain(net, conn.getViaLaneID())
            foe_line = _polyline(chain)
            point = _crossing(ego_line, foe_line)
            merges = point is None or conn.getToLane().getID() == lane_ids[k_next]
            if merges:
                point = _closest(ego_line, foe_line)
            s_conflict = path.project(point).s
            along = ReferencePath(foe_line).project(point).s
            approach = conn.getFromLane()
            starts = np.cumsum([0.0, *(lane.getLength() for lane in chain)])
            lanes = (approach.getID(), *(lane.getID() for lane in chain))
            to_conflict = (approach.getLength() + along,
                           *(along - float(start) for start in starts[:-1]))
            out.append(FoeLink(float(s_conflict), lanes, tuple(float(d) for d in to_conflict),
                               _kind(merges, net.getLane(lane_ids[k]), approach),
                               math.inf if lane_end_s is None else float(lane_end_s[k]),
                               # a light decides at a signalised link, not the give-way rule
                               bool(node.forbids(conn, ego_conn)) and not ego_conn.getTLSID(),
                               _DIRECTION_INDICATOR.get(conn.getDirection(), 0)))
    return tuple(sorted(out, key=lambda link: link.s_conflict))


# lane -> (id, front-bumper pos, speed, indicator bits)
LaneVehicles = Callable[[str], Sequence[tuple[str, float, float, int]]]


class FoeWatch:
    """The foes heading for the ego's conflict points, step by step (module docstring).
    ``links`` from :func:`foe_links`; ``ego_length`` (m) tells when the ego has passed a
    point."""

    def __init__(self, links: tuple[FoeLink, ...], ego_length: float,
                 slots: int = FOE_SLOTS) -> None:
        self.links = links
        self.ego_length = ego_length
        self.slots = slots

    def observe(self, lane_vehicles: LaneVehicles, s_front: float, every: bool = False
                ) -> tuple[Foe, ...]:
        """The nearest foes (at most ``slots``) for an ego whose front bumper is at
        ``s_front``, each vehicle once, at its nearest conflict point; with ``every``, each
        vehicle at each of its conflict points, all of them (what the give-way rule reads).
        ``lane_vehicles(lane)`` gives ``(id, front-bumper position, speed, indicator)`` of the
        vehicles on a lane (SUMO's). On a link's approach lane, which its vehicles share with
        the lane's other links, a vehicle counts for the links its indicator agrees with: a
        turn's when it shows that turn's, straight on's when it shows none (so a driver who
        has not yet indicated counts as going straight on); on a link's internal lanes every
        vehicle counts."""
        pairs: list[Foe] = []
        for link in self.links:
            ego_distance = link.s_conflict - s_front
            if ego_distance > FOE_RANGE or ego_distance < -self.ego_length:
                continue
            for k, (lane, to_conflict) in enumerate(zip(link.lanes, link.to_conflict,
                                                        strict=True)):
                for vehicle_id, pos, speed, indicator in lane_vehicles(lane):
                    if k == 0 and indicator != link.indicator:
                        continue  # it indicates another link of its lane
                    distance = to_conflict - pos
                    if distance < 0.0 or distance > FOE_RANGE:
                        continue  # passed the point (its front), or too far to matter yet
                    pairs.append(Foe(vehicle_id, distance, speed, ego_distance, link.kind,
                                     link.s_stop, link.ego_yields))
        pairs.sort(key=lambda f: (f.distance, f.vehicle_id, f.ego_distance))
        return tuple(pairs) if every else nearest_per_vehicle(pairs, self.slots)


def nearest_per_vehicle(pairs: Sequence[Foe], slots: int = FOE_SLOTS) -> tuple[Foe, ...]:
    """Each vehicle of ``pairs`` (sorted nearest first, :meth:`FoeWatch.observe` with
    ``every``) once, at its nearest conflict point; the first ``slots``."""
    best: dict[str, Foe] = {}
    for foe in pairs:
        best.setdefault(foe.vehicle_id, foe)
    return tuple(list(best.values())[:slots])


def foe_features(foes: Sequence[Foe], slots: int = FOE_SLOTS) -> list[float]:
    """``[distance, speed, ego_distance] * slots`` of ``foes``, empty slots "none"."""
    values: list[float] = []
    for k in range(slots):
        values.extend((foes[k].distance, foes[k].speed, foes[k].ego_distance)
                      if k < len(foes) else NO_FOE)
    return values
