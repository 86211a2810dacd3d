"""The ego's reference path: lane sequence (with junction lanes) and its centreline polyline."""

from __future__ import annotations

import functools
import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import sumolib

from gps_sumo.errors import ScenarioError

_DUPLICATE_TOL = 1e-3  # m: consecutive points closer than this are merged
_MAX_VIA_CHAIN = 16


@functools.lru_cache(maxsize=16)
def _load_net(path: str) -> Any:
    return sumolib.net.readNet(path, withInternal=True, withPrograms=True)


def load_net(net_path: str | Path) -> Any:
    """The sumolib net of ``net_path`` with internal lanes, cached per resolved path."""
    return _load_net(str(Path(net_path).resolve()))


def _pick(connections: list[Any], lane_index: int) -> Any:
    """The connection whose target lane index is closest to ``lane_index``."""
    return min(connections, key=lambda c: (abs(c.getToLane().getIndex() - lane_index),
                                           c.getToLane().getIndex()))


EGO_CLASS = "passenger"  # the SUMO vehicle class the ego drives as
AUTO_LANE = "auto"


def _lane_classes(lane: Any) -> str:
    """What a lane allows, for an error message: e.g. ``pedestrian``."""
    allowed = sorted(lane.getPermissions())
    return ", ".join(allowed) if 0 < len(allowed) <= 4 else "other classes" if allowed else \
        "no vehicle class"


def reference_lanes(net: Any, route_edges: Sequence[str], lane_index: int | str) -> list[str]:
    """Lane ids followed from ``lane_index`` of the first edge, internal lanes included;
    ``"auto"``: the rightmost lane of the first edge that allows passenger cars and from which
    the route can be followed. A lane that does not allow passenger cars is a ScenarioError
    naming the ones that do."""
    if not route_edges:
        raise ScenarioError("ego.route: must not be empty")
    for edge_id in route_edges:
        if not net.hasEdge(edge_id):
            raise ScenarioError(f"ego.route: edge '{edge_id}' does not exist in the network")
    first = net.getEdge(route_edges[0])
    usable = [lane.getIndex() for lane in first.getLanes() if lane.allows(EGO_CLASS)]
    if lane_index == AUTO_LANE:
        if not usable:
            raise ScenarioError(f"ego.lane: auto: no lane of edge '{first.getID()}' allows "
                                f"{EGO_CLASS} cars")
        problem: ScenarioError | None = None
        for index in usable:  # rightmost first
            try:
                return reference_lanes(net, route_edges, index)
            except ScenarioError as exc:
                problem = problem or exc
        assert problem is not None
        raise problem
    if isinstance(lane_index, bool) or not isinstance(lane_index, int) or not (
            0 <= lane_index < first.getLaneNumber()):
        raise ScenarioError(
            f"ego.lane: edge '{first.getID()}' has {first.getLaneNumber()} lane(s), "
            f"no lane {lane_index}"
        )
    lane = first.getLane(lane_index)
    if not lane.allows(EGO_CLASS):
        raise ScenarioError(
            f"ego.lane: lane '{lane.getID()}' does not allow {EGO_CLASS} cars (it allows "
            f"{_lane_classes(lane)}); lanes of '{first.getID()}' that do: "
            f"{', '.join(map(str, usable)) or 'none'} (or ego.lane: auto)")
    lanes = [lane.getID()]
    for prev_id, next_id in itertools.pairwise(route_edges):
        conns = [c for c in lane.getOutgoing() if c.getTo().getID() == next_id]
        if not conns:
            reason = (
                f"lane '{lane.getID()}' has no connection to it"
                if any(e.getID() == next_id for e in net.getEdge(prev_id).getOutgoing())
                else f"it does not follow edge '{prev_id}'"
            )
            raise ScenarioError(f"ego.route: edge '{next_id}' is not connected: {reason}")
        conn = _pick(conns, lane.getIndex())
        via = conn.getViaLaneID()
        for _ in range(_MAX_VIA_CHAIN):
            if not via:
                break
            lanes.append(via)
            via_conns = [c for c in net.getLane(via).getOutgoing() if c.getTo().getID() == next_id]
            via = via_conns[0].getViaLaneID() if via_conns else ""
        lane = conn.getToLane()
        lanes.append(lane.getID())
    return lanes


def reference_polyline(net: Any, lane_ids: Sequence[str]) -> np.ndarray:
    """Concatenated lane shapes ``(M, 2)`` with consecutive duplicate points removed."""
    points = np.concatenate([np.asarray(net.getLane(lid).getShape(), float)[:, :2]
                             for lid in lane_ids])
    keep = np.ones(len(points), dtype=bool)
    keep[1:] = np.linalg.norm(np.diff(points, axis=0), axis=1) > _DUPLICATE_TOL
    return points[keep]


def lane_widths(net: Any, lane_ids: Sequence[str]) -> list[float]:
    """Width (m) of each lane of ``lane_ids``."""
    return [float(net.getLane(lid).getWidth()) for lid in lane_ids]


def path_length(polyline: np.ndarray) -> float:
    """Arc length (m) of a polyline ``(M, 2)``."""
    return float(np.linalg.norm(np.diff(polyline, axis=0), axis=1).sum())


def lane_start_offsets(net: Any, lane_ids: Sequence[str]) -> list[float]:
    """Arc length (m) at which each lane of ``lane_ids`` starts: the summed shape lengths of the
    lanes before it."""
    lengths = [path_length(np.asarray(net.getLane(lid).getShape(), float)[:, :2])
               for lid in lane_ids]
    return [0.0, *itertools.accumulate(lengths[:-1])]


@dataclass(frozen=True, eq=False)
class EgoReference:
    """The ego's reference: lane ids (junction lanes included), centreline ``polyline (M, 2)``,
    lane widths and where each lane starts along it (``lane_start_s``, m)."""

    net_path: Path
    lane_ids: tuple[str, ...]
    polyline: np.ndarray
    widths: tuple[float, ...]
    lane_start_s: tuple[float, ...]

    @property
    def length(self) -> float:
        """Arc length (m) of the centreline."""
        return path_length(self.polyline)


def build_reference(
    net_path: str | Path, route_edges: Sequence[str], lane_index: int | str
) -> EgoReference:
    """:class:`EgoReference` of a route in the (built) net at ``net_path``."""
    net = load_net(net_path)
    lanes = reference_lanes(net, route_edges, lane_index)
    return EgoReference(
        net_path=Path(net_path),
        lane_ids=tuple(lanes),
        polyline=reference_polyline(net, lanes),
        widths=tuple(lane_widths(net, lanes)),
        lane_start_s=tuple(lane_start_offsets(net, lanes)),
    )
