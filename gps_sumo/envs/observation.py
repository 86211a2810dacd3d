"""The observation vector, defined once: its features, their bounds and typical scales.

The paper's state (``observation: paper``, the default): without obstacle ``x = [dy, dphi, v]``
(``dx = 3``); with obstacle it adds the front vehicle's ``[gap, dv_front, dlat_front]`` (``dx =
6``). The overtaking state (``observation: overtaking``, ``dx = 22``) adds ``LANE_FEATURES``
after those six: the ego's offset from the route's lane, the obstacle wherever it is, and the
nearest vehicles ahead and behind in the lanes left and right of the ego's. The passing state
(``observation: passing``, ``dx = 25``) adds ``NEAR_FEATURES``: the nearest other car beside or
near the ego with a signed centre-to-centre offset. Each layout is a prefix of the next, so a
feature's index is the same in all. The preview state (``observation:
preview``, not the paper's) is the paper's 3 (6 with obstacle) followed by ``PREVIEW_FEATURES``,
the reference path's heading change over the next ``PREVIEW_DISTANCES`` metres (what tells the
start of a turn from the straight road) and the route's reference speed (what tells one
scenario's speed target from another's, for a network that drives several). It is *not* a
prefix of the overtaking layout, so a reader must look its features up by name (the cost takes
the layout, the PD controller and CEM already do). The signals state (``observation:
signals``, ``dx = 10``; what ``observation: auto`` picks when the ego's route crosses a traffic
light) is the paper's 6 (the front vehicle's whether or not there is an obstacle: queues form
at red lights) followed by ``SIGNAL_FEATURES``, the next light on the route
(:mod:`gps_sumo.sim.signals`). The actions are
``u = [u_acc, u_steer]`` (``du = 2``) in the environment's normalised units ([-1, 1] each).

Everything that reads a state (the cost :mod:`gps_sumo.envs.cost`, the PD controller
:mod:`gps_sumo.envs.controllers`, the gymnasium spaces, CEM's step scales) looks features up
here by name. Adding a feature takes:

1. one :class:`Feature` entry in ``EGO_FEATURES`` or ``FRONT_FEATURES`` (name, bounds, scale);
2. its value in :func:`observe_values` (at the same position).

Nothing else has to change: features without a cost term, a PD gain or a set point in
:func:`gps_sumo.envs.controllers.set_point` get none (zero gain, set point 0); give them one
there if they need it.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from gps_sumo.errors import ConfigError
from gps_sumo.sim.detection import CORRIDOR_MARGIN, FRONT_CORRIDOR, FRONT_RANGE, NEAR_LATERAL
from gps_sumo.sim.foes import FOE_RANGE, FOE_SLOTS, foe_features
from gps_sumo.sim.signals import SIGNAL_RANGE, SIGNAL_TIME_CAP

if TYPE_CHECKING:
    from gps_sumo.sim.cosim import Snapshot

MAX_LATERAL = 20.0  # m
MAX_SPEED = 40.0  # m/s

# The action layout (normalised units).
ACTION_NAMES = ("u_acc", "u_steer")
U_ACC, U_STEER = 0, 1
DU = len(ACTION_NAMES)


@dataclass(frozen=True)
class Feature:
    """One observation feature: its bounds (observations are clipped to ``[low, high]``) and
    ``scale``, the typical magnitude of its deviation from the set point (same units)."""

    name: str
    low: float
    high: float
    scale: float
    doc: str
    # what it reads when there is nothing to see (no vehicle, no light, no foe): also what a
    # network trained with it reads on a road whose env lacks it (gps_sumo.envs.feature_map);
    # None: it has no such value
    none: float | None = None


@dataclass(frozen=True)
class ObservationLayout:
    """An ordered tuple of features: the meaning of each entry of ``x (dx,)``."""

    features: tuple[Feature, ...]

    def __post_init__(self) -> None:
        names = [f.name for f in self.features]
        if len(set(names)) != len(names):
            raise ConfigError(f"ObservationLayout: duplicate feature names in {names}")

    @property
    def names(self) -> tuple[str, ...]:
        """Feature names in order."""
        return tuple(f.name for f in self.features)

    @property
    def dim(self) -> int:
        """``dx``."""
        return len(self.features)

    def index(self, name: str) -> int:
        """Position of feature ``name`` in ``x``; ConfigError if the layout has no such feature."""
        try:
            return self.names.index(name)
        except ValueError:
            raise ConfigError(f"observation: no feature '{name}' "
                              f"(valid: {', '.join(self.names)})") from None

    def __contains__(self, name: object) -> bool:
        return name in self.names

    @property
    def low(self) -> np.ndarray:
        """Lower bounds, float32 ``(dx,)``."""
        return np.array([f.low for f in self.features], dtype=np.float32)

    @property
    def high(self) -> np.ndarray:
        """Upper bounds, float32 ``(dx,)``."""
        return np.array([f.high for f in self.features], dtype=np.float32)

    @property
    def scales(self) -> np.ndarray:
        """Typical deviation of each feature from its set point, float64 ``(dx,)``."""
        return np.array([f.scale for f in self.features], dtype=float)


EGO_FEATURES = (
    Feature("dy", -MAX_LATERAL, MAX_LATERAL, 0.5,
            "signed lateral offset of the ego's centre from the reference (m, left +): the "
            "route's lane, or with ego.reference: nearest_lane the centre of the lane the ego "
            "is in"),
    Feature("dphi", -math.pi, math.pi, 0.1,
            "heading error to the reference path (rad, rotated left +)"),
    Feature("v", 0.0, MAX_SPEED, 2.0, "ego speed (m/s)"),
)
FRONT_FEATURES = (
    Feature("gap", 0.0, FRONT_RANGE, 10.0,
            "bumper-to-bumper distance to the front vehicle along the reference path "
            "(m; FRONT_RANGE when there is none)", none=FRONT_RANGE),
    Feature("dv_front", -MAX_SPEED, MAX_SPEED, 2.0,
            "front vehicle's speed minus the ego's (m/s; 0 when there is none)", none=0.0),
    Feature("dlat_front", -FRONT_CORRIDOR, FRONT_CORRIDOR, 1.0,
            "front vehicle's lateral offset minus the ego's (m; 0 when there is none)",
            none=0.0),
)


def _neighbour_features(prefix: str, what: str, signed: bool = False) -> tuple[Feature, ...]:
    low = -FRONT_RANGE if signed else 0.0
    gap_doc = ("signed bumper-to-bumper distance along the path (m; > 0 ahead, < 0 behind, 0 "
               "alongside; FRONT_RANGE when there is none, ±FRONT_RANGE beyond it)" if signed
               else "bumper-to-bumper distance along the path (m; FRONT_RANGE when there is "
               "none)")
    return (
        Feature(f"{prefix}_gap", low, FRONT_RANGE, 10.0, f"{what}: {gap_doc}", none=FRONT_RANGE),
        Feature(f"{prefix}_dv", -MAX_SPEED, MAX_SPEED, 2.0,
                f"{what}: its speed minus the ego's (m/s; 0 when there is none)", none=0.0),
        Feature(f"{prefix}_dlat", -MAX_LATERAL, MAX_LATERAL, 1.0,
                f"{what}: its lateral offset minus the ego's (m; 0 when there is none)",
                none=0.0),
    )


# The overtaking state (``observation: overtaking``): the paper's 6 features, then these.
LANE_FEATURES = (
    Feature("y_route", -MAX_LATERAL, MAX_LATERAL, 1.0,
            "the ego's lateral offset from the route's lane centre (m, left +; equals dy with "
            "ego.reference: route_lane)"),
    *_neighbour_features("obst", "the obstacle, in any lane", signed=True),
    *_neighbour_features("left_front", "nearest vehicle ahead in the lane left of the ego's"),
    *_neighbour_features("left_rear", "nearest vehicle behind in the lane left of the ego's"),
    *_neighbour_features("right_front", "nearest vehicle ahead in the lane right of the ego's"),
    *_neighbour_features("right_rear", "nearest vehicle behind in the lane right of the ego's"),
)
# The passing state (``observation: passing``): the overtaking layout's 22 features, then these.
# Unlike the neighbour slots (bumper-to-bumper gaps, 0 while the cars overlap), the offset is
# centre to centre, so it keeps changing while a car is alongside: what tells a controller
# that accelerating (or braking) clears it.
NEAR_FEATURES = (
    Feature("near_ds", -FRONT_RANGE, FRONT_RANGE, 5.0,
            "the nearest same-direction vehicle other than the obstacle within "
            f"{NEAR_LATERAL:g} m laterally, in any lane: its centre's arc length minus the "
            "ego's (m, > 0 ahead; signed and centre to centre, so it changes while the two "
            "overlap; FRONT_RANGE when there is none; passing layout only)", none=FRONT_RANGE),
    Feature("near_dv", -MAX_SPEED, MAX_SPEED, 2.0,
            "that vehicle's speed minus the ego's (m/s; 0 when there is none; passing layout "
            "only)", none=0.0),
    Feature("near_dlat", -MAX_LATERAL, MAX_LATERAL, 1.0,
            "that vehicle's lateral offset minus the ego's (m; 0 when there is none; passing "
            "layout only)", none=0.0),
)
# The preview state (``observation: preview``): the paper's 3 (or 6) features, then these.
# m ahead of the ego's arc length. Not the built-ins' lanes: in arc length, like the PD start's
# lateral loop, whose error decays over 4.2 m on any ego and at any speed (PDGains): about one
# and three and a half decay distances ahead. Fixed, so that one network reads the same features
# on every road (the names carry the distances).
PREVIEW_DISTANCES = (5.0, 15.0)
PREVIEW_FEATURES = (
    *(Feature(f"heading_ahead_{d:g}", -math.pi, math.pi, 0.5,
              f"the reference path's heading {d:g} m ahead of the ego's arc length minus its "
              "heading there (rad, wrapped, left +; the turn to come; 0 on a straight road; "
              "preview and conflicts layouts only)")
      for d in PREVIEW_DISTANCES),
    Feature("v_ref", 0.0, MAX_SPEED, 2.0,
            "the route's reference speed, the scenario's ego.v_ref (m/s; the speed the cost "
            "tracks, which differs between scenarios; preview and conflicts layouts only)"),
)
# The signals state (``observation: signals``): the paper's 6 features, then these.
SIGNAL_FEATURES = (
    Feature("signal_distance", 0.0, SIGNAL_RANGE, 10.0,
            "the ego's front bumper to the next stop line of a traffic light on its route, "
            f"along the path (m; {SIGNAL_RANGE:g} when there is none within {SIGNAL_RANGE:g} m; "
            "signals layout only)", none=SIGNAL_RANGE),
    Feature("signal_state", 0.0, 1.0, 0.5,
            "that light's colour for the ego's link: green 0, yellow 0.5, red 1 (off or none: "
            "0; signals layout only)", none=0.0),
    Feature("signal_change", 0.0, SIGNAL_TIME_CAP, 5.0,
            "seconds until that colour changes (exact for a fixed-time program, else the end of "
            f"the current phase; at most and without a light {SIGNAL_TIME_CAP:g}; signals "
            "layout only)", none=SIGNAL_TIME_CAP),
    Feature("v_target", 0.0, MAX_SPEED, 2.0,
            "the speed the cost tracks: v_ref, or while the stopping rule says stop (red, or "
            "yellow early enough) the speed from which braking at cost.stop_decel stops "
            "cost.stop_margin before the line (m/s; docs/signals.md; signals layout only); "
            "in the conflicts layout the lower of that and the give-way rule's, which stops "
            "the same way at a junction's give-way line while the gap to a priority vehicle "
            "is unsafe (docs/junctions.md)"),
)
_ORDINALS = {1: "", 2: "second ", 3: "third ", 4: "fourth "}  # "the [second ]nearest"
# The conflicts state (``observation: conflicts``): the signals state, then per foe slot these
# (gps_sumo.sim.foes: the vehicles heading for a conflict point with the ego's path).
FOE_FEATURES = tuple(
    feature
    for k in range(1, FOE_SLOTS + 1)
    for feature in (
        Feature(f"foe{k}_distance", 0.0, FOE_RANGE, 10.0,
                f"the {_ORDINALS[k]}nearest vehicle heading for a conflict point with the "
                "ego's path at a junction (crossing it, turning across it from the oncoming "
                "approach, or merging into the ego's exit): its front bumper's distance to "
                f"that point along its lanes (m; {FOE_RANGE:g} when there is none; conflicts "
                "layout only)", none=FOE_RANGE),
        Feature(f"foe{k}_speed", 0.0, MAX_SPEED, 2.0,
                "that vehicle's speed (m/s; 0 when there is none; conflicts layout only)",
                none=0.0),
        Feature(f"foe{k}_ego_distance", -FOE_RANGE, FOE_RANGE, 10.0,
                "the ego's front bumper's distance to that conflict point along its path "
                f"(m, negative once past it; {FOE_RANGE:g} when there is none; conflicts "
                "layout only)", none=FOE_RANGE),
    ))
LAYOUTS = ("paper", "overtaking", "passing", "preview", "signals", "conflicts")
# the features a road without them reads as its reference speed, ego.v_ref (without a light the
# stopping rule never lowers v_target)
V_REF_FEATURES = frozenset({"v_ref", "v_target"})
# the layouts that read the lanes beside the ego (Cosimulation(lane_features=True))
LANE_KINDS = ("overtaking", "passing")


@functools.cache
def observation_layout(obstacle: bool, kind: str = "paper") -> ObservationLayout:
    """``kind="paper"``: the 3-feature layout, or with ``obstacle`` the 6-feature one (its
    prefix is the former). ``"overtaking"``: the 22-feature layout (the 6 first, whether or
    not there is an obstacle). ``"preview"``: the paper's layout followed by
    ``PREVIEW_FEATURES`` (6 features, 9 with ``obstacle``). ``"passing"``: the overtaking
    layout followed by ``NEAR_FEATURES`` (25 features). ``"signals"``: the 6-feature layout
    followed by ``SIGNAL_FEATURES`` (10 features, with or without ``obstacle``);
    ``"conflicts"``: the signals layout followed by ``FOE_FEATURES`` and ``PREVIEW_FEATURES``
    (19 features: a junction's turn needs its heading ahead as much as its traffic)."""
    if kind == "overtaking":
        return ObservationLayout(EGO_FEATURES + FRONT_FEATURES + LANE_FEATURES)
    if kind == "passing":
        return ObservationLayout(EGO_FEATURES + FRONT_FEATURES + LANE_FEATURES + NEAR_FEATURES)
    if kind == "signals":
        return ObservationLayout(EGO_FEATURES + FRONT_FEATURES + SIGNAL_FEATURES)
    if kind == "conflicts":
        return ObservationLayout(EGO_FEATURES + FRONT_FEATURES + SIGNAL_FEATURES + FOE_FEATURES
                                 + PREVIEW_FEATURES)
    if kind not in ("paper", "preview"):
        raise ConfigError(f"observation: unknown layout {kind!r} (valid: {', '.join(LAYOUTS)})")
    paper = EGO_FEATURES + (FRONT_FEATURES if obstacle else ())
    return ObservationLayout(paper + (PREVIEW_FEATURES if kind == "preview" else ()))


def observe(snap: Snapshot, obstacle: bool, kind: str = "paper", front_vehicle: bool = True
            ) -> np.ndarray:
    """Observation ``(dx,)`` float64 (unclipped) from a co-simulation snapshot."""
    return np.array(observe_values(snap, obstacle, kind, front_vehicle))


_NONE = (FRONT_RANGE, 0.0, 0.0)
_NO_SIGNAL = (SIGNAL_RANGE, 0.0, SIGNAL_TIME_CAP)


def _preview_values(snap: Snapshot) -> list[float]:
    """``PREVIEW_FEATURES`` of a snapshot taken with the heading ahead."""
    if len(snap.heading_ahead) != len(PREVIEW_DISTANCES):
        raise ValueError("observe_values: the preview and conflicts layouts need a snapshot "
                         "with the heading ahead "
                         "(Cosimulation(heading_preview=PREVIEW_DISTANCES))")
    return [*snap.heading_ahead, snap.v_ref]


def observe_values(snap: Snapshot, obstacle: bool, kind: str = "paper",
                   front_vehicle: bool = True) -> list[float]:
    """:func:`observe` as a list of floats in the layout's order (the environment's per-step
    path, hence plain floats). ``front_vehicle=False``: the front-vehicle features read their
    "none" values whatever is ahead (a task without the obstacle in the front-vehicle state,
    ``mixed_all``; paper and preview layouts)."""
    v = float(snap.ego[3])
    if not obstacle and kind == "paper":
        return [snap.dy, snap.dphi, v]
    if kind == "preview":
        values = observe_values(snap, obstacle, "paper", front_vehicle)
        values.extend(_preview_values(snap))
        return values
    if not front_vehicle:
        if kind != "paper":
            raise ValueError("observe_values: front_vehicle=False needs the paper or preview "
                             "layout")
        return [snap.dy, snap.dphi, v, *_NONE]
    front = snap.front
    dv = front.speed - v if front.vehicle_id is not None else 0.0
    values = [snap.dy, snap.dphi, v, front.gap, dv, front.dlat]
    if kind == "paper":
        return values
    if kind in ("signals", "conflicts"):
        signal = snap.signal
        if signal is None:
            values.extend(_NO_SIGNAL)
            values.append(snap.v_ref)
        else:
            values.extend((signal.distance, signal.state, signal.time_to_change,
                           signal.v_target))
        if snap.give_way is not None:  # waiting for a safe gap (gps_sumo.sim.give_way)
            values[-1] = min(values[-1], snap.give_way.v_target)
        if kind == "conflicts":
            if snap.foes is None:
                raise ValueError("observe_values: the conflicts layout needs a snapshot with "
                                 "foes (Cosimulation(foe_features=True))")
            values.extend(foe_features(snap.foes))
            values.extend(_preview_values(snap))
        return values
    values.append(snap.y_route)
    scene = snap.lanes
    if scene is None:
        raise ValueError(f"observe_values: the {kind} layout needs a snapshot with lanes "
                         "(Cosimulation(lane_features=True))")
    for n in (scene.obstacle, scene.left_front, scene.left_rear, scene.right_front,
              scene.right_rear):
        values.extend(_NONE if n is None else (n.gap, n.dv, n.dlat))
    if kind == "passing":
        near = scene.near
        values.extend(_NONE if near is None else (near.gap, near.dv, near.dlat))
    return values


OBSERVATION_DOC = "docs/observation.md"


def _none(feature: Feature) -> str:
    """The table's *none* column: the value with nothing to see (what a network reads on a road
    that lacks the feature, docs/howto/other_road.md); "v_ref" for the reference speeds."""
    if feature.name in V_REF_FEATURES:
        return "v_ref"
    return "–" if feature.none is None else f"{feature.none:g}"


def observation_markdown() -> str:
    """The observation table of every layout (``docs/observation.md``), from the features."""
    full = observation_layout(True, "passing")
    overtaking = observation_layout(True, "overtaking").dim
    paper6 = observation_layout(True).dim
    lines = ["# The observation table", "",
             "Generated by `python -m gps_sumo.envs.observation` from "
             "`gps_sumo/envs/observation.py`; `tests/test_overtaking.py` fails if this file is "
             "stale. Each layout is a prefix of the next: `observation: paper` (the default) has "
             f"the first 3 features, 6 with the obstacle; `observation: overtaking` the first "
             f"{overtaking} (whether or not there is an obstacle); `observation: passing` all "
             f"{full.dim}. Observations are clipped to [low, high]; *none* values: a gap of "
             f"{FRONT_RANGE:g} m (the detection range), 0 for the relative speed and lateral "
             "offset. The front vehicle is the nearest one ahead that leads the ego within a "
             f"lateral corridor of {FRONT_CORRIDOR:g} m, or, on lanes narrower than 3.2 m, the "
             f"route's narrowest lane spacing less {CORRIDOR_MARGIN:g} m (so a car in the next "
             "lane is not it; `gps_sumo/sim/detection.py`). The *none* column is what a feature "
             "reads with nothing to see, and what a network trained with it reads on a road "
             "whose state lacks it ([Evaluate a network on another road]"
             "(howto/other_road.md)); – : it has none.", "",
             "| # | feature | layouts | low | high | scale | none | meaning |",
             "|---|---|---|---|---|---|---|---|"]
    for i, f in enumerate(full.features):
        where = ("paper, overtaking, passing" if i < 3 else
                 "paper + obstacle, overtaking, passing" if i < paper6 else
                 "overtaking, passing" if i < overtaking else "passing")
        lines.append(f"| {i} | `{f.name}` | {where} | {f.low:g} | {f.high:g} | {f.scale:g} | "
                     f"{_none(f)} | {f.doc} |")
    lines += ["", "## The preview layout", "",
              "`observation: preview` (not the paper's; an option for the global network) is "
              "the paper's features, 3 or 6 with the obstacle, followed by the reference path's "
              "heading change ahead. It is not a prefix of the overtaking layout: the cost, the "
              "PD controller and CEM look its features up by name (the cost terms and PD gains "
              "of these features are zero).", "",
              "| # (no obstacle / obstacle) | feature | low | high | scale | none | meaning |",
              "|---|---|---|---|---|---|---|"]
    for i, f in enumerate(PREVIEW_FEATURES):
        lines.append(f"| {3 + i} / {paper6 + i} | `{f.name}` | {f.low:g} | {f.high:g} | "
                     f"{f.scale:g} | {_none(f)} | {f.doc} |")
    lines += ["", "## The signals layout", "",
              "`observation: signals` (what `observation: auto`, the default, picks when the "
              "ego's route crosses a traffic light; not the paper's) is the paper's 6 features, "
              "the front vehicle's whether or not there is an obstacle (queues form at red "
              "lights), followed by the next traffic light on the route. The cost's speed term "
              "tracks `v_target` instead of `v_ref` in this layout; the stopping rule and the "
              "red-light cost are in [Traffic lights](signals.md).", "",
              "| # | feature | low | high | scale | none | meaning |",
              "|---|---|---|---|---|---|---|"]
    for i, f in enumerate(SIGNAL_FEATURES):
        lines.append(f"| {paper6 + i} | `{f.name}` | {f.low:g} | {f.high:g} | {f.scale:g} | "
                     f"{_none(f)} | {f.doc} |")
    signals = paper6 + len(SIGNAL_FEATURES)
    lines += ["", "## The conflicts layout", "",
              "`observation: conflicts` (the built-in junction tasks'; not the paper's) is the "
              f"signals layout followed by the {FOE_SLOTS} nearest vehicles heading for a "
              "conflict point with the ego's path at a junction, from SUMO's foe links "
              "(`gps_sumo/sim/foes.py`), nearest to its point first, and by the preview's "
              "heading ahead and `v_ref`. `v_target` also follows the give-way rule "
              "([Junctions](junctions.md)).", "",
              "| # | feature | low | high | scale | none | meaning |",
              "|---|---|---|---|---|---|---|"]
    for i, f in enumerate(FOE_FEATURES + PREVIEW_FEATURES):
        lines.append(f"| {signals + i} | `{f.name}` | {f.low:g} | {f.high:g} | {f.scale:g} | "
                     f"{_none(f)} | {f.doc} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    from pathlib import Path

    target = Path(__file__).resolve().parents[2] / OBSERVATION_DOC
    target.write_text(observation_markdown())
    print(target)
