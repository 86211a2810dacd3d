"""The keys of ``scenario.yaml``: the one tree the validator (:mod:`gps_sumo.scenario.spec`)
checks keys against and the reference table / template (:mod:`gps_sumo.scenario.template`) is
generated from. A leaf is a :class:`Key` (its type and meaning), a section a dict. Defaults
are not repeated here: they are the spec dataclasses' field defaults."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Key:
    """One scenario.yaml value: its type as users write it, what it means, whether required."""

    type: str
    meaning: str
    required: bool = False


RANGE = "[lo, hi]"
SCHEMA: dict[str, Any] = {
    "name": Key("string", "the scenario's name (runs/<name>/...), 1 to 100 characters"),
    "description": Key("string", "free text for people; not used by the code"),
    "observation": Key("auto, paper, overtaking, passing, preview, signals or conflicts",
                       "the state: "
                       "auto (default) signals when the ego's route crosses a traffic light, "
                       "else paper; paper the paper's 3 features, 6 with the obstacle; "
                       "overtaking the first 22 of the observation table (the paper's 6, the "
                       "ego's offset from the route lane, the obstacle wherever it is, and the "
                       "nearest vehicles ahead and behind in the lanes left and right); passing "
                       "all 25 (the overtaking state and the nearest car beside the ego, centre "
                       "to centre); preview the paper's 3 (or 6) and the path's heading change "
                       "5 m and 15 m ahead; signals the paper's 6 (the front vehicle's whether "
                       "or not there is an obstacle) and the next traffic light on the route: "
                       "its distance, colour, time to change and the target speed of the "
                       "stopping rule (docs/signals.md); conflicts the signals state, the "
                       "2 nearest vehicles heading for a conflict point with the ego's path at "
                       "a junction and the preview's heading ahead and v_ref, with the "
                       "give-way rule in v_target (docs/junctions.md)"),
    "net": {
        "file": Key("file or null", "a built SUMO network (*.net.xml, e.g. from OpenStreetMap) "
                    "used as it is: no netconvert, its speeds, connections and signal plans "
                    "unchanged; then leave out nodes, edges, connections and netconvert_args"),
        "nodes": Key("file", "SUMO plain-XML nodes (*.nod.xml), relative to the folder "
                     "(required unless net.file)", True),
        "edges": Key("file", "SUMO plain-XML edges (*.edg.xml; required unless net.file)",
                     True),
        "connections": Key("file or null", "SUMO plain-XML connections (*.con.xml); null: "
                           "netconvert guesses them"),
        "netconvert_args": Key("list of strings", "extra netconvert arguments, after the "
                               "project's own (offsets kept, no turnarounds, no roundabout "
                               "guess); only long options that shape the network, none that "
                               "names a file (docs/security.md)"),
    },
    "routes": Key("file", "background traffic: vTypes and flows/vehicles (*.rou.xml), "
                  "without the ego (required unless sumocfg)", True),
    "sumocfg": Key("file or null", "a SUMO config (*.sumocfg) whose net-file, route-files "
                   "(one file), additional-files (signal programs and other definitions; "
                   "none that names a file, such as a detector's output) and begin the "
                   "scenario takes, paths relative to the config; then leave out net and "
                   "routes (sim.begin, when given, wins over its begin). Its other options "
                   "are not applied"),
    "ego": {
        "route": Key("list of edge ids", "the ego's edges in order (each must follow the "
                     "previous one)", True),
        "lane": Key("integer >= 0 or auto", "lane index on the route's FIRST edge (0 = "
                    "rightmost); auto (the default): the rightmost lane that allows passenger "
                    "cars and from which the route can be followed (a sidewalk or bus lane 0 "
                    "is skipped). Later lanes follow that lane's connections, so a left turn "
                    "needs the left lane. The reference path is these lanes plus the "
                    "junctions' internal lanes"),
        "start_pos": Key("number >= 0 (m)", "the front bumper's start, metres along the "
                         "reference path (condition 0)"),
        "v_ref": Key("number > 0 (m/s)", "reference speed of the cost (eq. 11)"),
        "length": Key("number > 0 (m)", "ego length"),
        "width": Key("number > 0 (m)", "ego width"),
        "wheelbase": Key("number > 0 (m), <= length", "bicycle-model wheelbase"),
        "accel_limit": Key("number > 0 (m/s^2)", "acceleration of action u_acc = 1"),
        "steer_limit": Key("number in (0, 1.5] (rad)", "steering angle of action u_steer = 1"),
        "randomize": {
            "pos": Key(f"{RANGE} (m)", "uniform offset added to the start position"),
            "lateral": Key(f"{RANGE} (m)", "uniform lateral offset of the start (left > 0)"),
            "heading": Key(f"{RANGE} (rad)", "uniform heading offset of the start"),
            "speed": Key(f"{RANGE} (m/s), lo >= 0", "uniform start speed (absolute)"),
        },
        "conditions": Key("integer >= 1", "start conditions (GPS trains one local controller "
                          "each), condition i starts at start_pos + i * condition_spacing"),
        "condition_spacing": Key("number >= 0 (m)", "distance between successive conditions' "
                                 "starts"),
        "reference": Key("route_lane or nearest_lane", "what dy and dphi are measured to: "
                         "route_lane (default, the paper) the route's lane ('lane' above) "
                         "throughout; nearest_lane the centre of the same-direction lane of the "
                         "current edge the ego is in (switching with lane_hysteresis), so "
                         "driving in another lane is not a lateral error"),
        "lane_hysteresis": Key("number in [0, 1.5] (m)", "nearest_lane: the reference lane "
                               "switches once the ego's centre is this far past the boundary "
                               "between two lanes"),
    },
    "sim": {
        "step_length": Key("number > 0 (s)", "SUMO step and control period"),
        "horizon": Key("integer >= 1", "steps per episode (truncated after); the route must "
                       "hold horizon x step_length x the fastest start speed"),
        "warmup": Key("number >= 0 (s)", "SUMO time before the ego is inserted (traffic "
                      "fills the roads)"),
        "ego_clearance": Key("number >= 0 (m)", "background vehicles this close to the ego's "
                             "(and obstacle's) start are removed at insertion"),
        "begin": Key("number >= 0 (s)", "SUMO time at which the warm-up starts; the ego is "
                     "inserted at begin + warmup. A real demand often starts late (25200 is "
                     "7:00): an ego inserted before any traffic departs is an error"),
        "warmup_jitter": Key("number >= 0 (s) or auto", "extra warm-up drawn per start, "
                             "uniformly in [0, warmup_jitter] from the reset's seed, so "
                             "episodes meet every signal phase and other gaps in the traffic; "
                             "auto (default): the longest cycle of the traffic lights on the "
                             "ego's route, 0 when it crosses none"),
        "phase_slices": Key("integer >= 1 or auto", "start conditions per ego condition, "
                            "each drawing its extra warm-up in its own equal slice of "
                            "[0, warmup_jitter] (GPS trains one local controller per slice, at "
                            "its centre; together they meet every phase); auto (default): "
                            "ceil(warmup_jitter / 15 s), 1 without jitter"),
        "reset": Key("auto, cold or saved", "cold re-simulates the warm-up on every reset; "
                     "saved loads a warmed-up SUMO state (one bank of reset_runs warm-up runs, "
                     "saved each second across warmup_jitter; the extra warm-up rounds down to "
                     "a whole second); auto (default): saved when warmup >= 60 s, cold below "
                     "(docs/reproducibility.md)"),
        "reset_runs": Key("integer >= 1", "reset: saved: the warm-up runs in the bank (a "
                          "reset's SUMO seed picks one; each is simulated once per process, on "
                          "first use)"),
    },
    "obstacle": {
        "gap": Key("number > 0 (m)", "obstacle variant: the front vehicle's rear this far "
                   "ahead of the ego's front bumper, on the ego's path"),
        "speed_profile": Key("list of [t s, speed m/s]", "the front vehicle's speed, "
                             "piecewise linear in time since insertion, held after the last "
                             "point; times strictly increasing"),
        "length": Key("number > 0 (m)", "front vehicle length"),
        "width": Key("number > 0 (m)", "front vehicle width"),
    },
    "blocker": {
        "lane": Key("integer >= 0", "obstacle variant, optional section (absent or null: no "
                    "blocker): a scripted vehicle on this lane of the ego's edge"),
        "gap": Key("number (m)", "its front this far ahead of the ego's front bumper at "
                   "insertion (negative: behind)"),
        "speed_profile": Key("list of [t s, speed m/s]", "its speed as the obstacle's; SUMO "
                             "does not brake it for the ego (an unsafe gap stays unsafe)"),
        "length": Key("number > 0 (m)", "blocker length"),
        "width": Key("number > 0 (m)", "blocker width"),
    },
    "cost": {
        "alpha_lat": Key("number >= 0", "eq. 11 weight of dy^2 (lateral error, m)"),
        "alpha_yaw": Key("number >= 0", "eq. 11 weight of dphi^2 (heading error, rad)"),
        "alpha_v": Key("number >= 0", "eq. 11 weight of (v - v_ref)^2"),
        "alpha_acc": Key("number >= 0", "eq. 11 weight of u_acc^2 (normalised action)"),
        "alpha_steer": Key("number >= 0", "eq. 11 weight of u_steer^2"),
        "beta_gap": Key("number >= 0", "eq. 12 weight of (gap_threshold - gap)"),
        "beta_dv": Key("number >= 0", "eq. 12 weight of (v - v_front)"),
        "gap_threshold": Key("number > 0 (m), < 50", "eq. 12 applies when the front vehicle "
                             "is closer than this"),
        "lane_corridor": Key("number > 0 (m), <= 2.6", "... and within this lateral offset "
                             "(the front vehicle counts as in the ego's lane); capped at the "
                             "route's front-vehicle corridor: the narrowest spacing of "
                             "neighbouring lane centres less 0.6 m, where that is below 2.6 "
                             "(lanes narrower than 3.2 m)"),
        "alpha_keep_right": Key("number >= 0", "weight of y_route^2, the ego's offset (m) from "
                                "the route's lane: rewards returning to it after a lane "
                                "change (default 0; needs observation: overtaking or passing)"),
        "alpha_left_edge": Key("number >= 0", "weight of max(0, y_route - left_edge)^2: "
                               "drifting left beyond left_edge, e.g. over the passing lane's "
                               "centre towards oncoming traffic, the state does not show "
                               "(default 0; needs observation: overtaking or passing)"),
        "left_edge": Key("number > 0 (m)", "where the left-edge term starts, as y_route (the "
                         "offset from the route's lane; 3.2: the centre of the lane beside it "
                         "on this project's 3.2 m lanes)"),
        "beta_side": Key("number >= 0", "weight of the side term: for each neighbour ahead and "
                         "behind in the lanes beside the ego, beta_side (1 - gap/side_gap) "
                         "(1 - |dlat|/lane_corridor) while both are positive (near, and "
                         "laterally in the ego's way); default 0; needs observation: "
                         "overtaking or passing"),
        "side_gap": Key("number > 0 (m)", "range of the side term along the road"),
        "beta_near": Key("number >= 0", "weight of the near term: beta_near ((1 - |near_ds|/"
                         "near_range) (1 - |near_dlat|/lane_corridor))^2 while both are "
                         "positive, on the nearest car beside the ego and its signed centre-to-"
                         "centre offset near_ds (which, unlike a gap, changes while the cars "
                         "overlap); default 0; needs observation: passing"),
        "near_range": Key("number > 0 (m)", "range of the near term along the road"),
        "near_gradient": Key("along or full", "what the LQG sees of the near term: along "
                             "(default) its exact expansion along the road with the lateral "
                             "overlap held fixed, as eq. 12's lane gate (clearing the car means "
                             "moving along the road); full also its lateral gradient "
                             "(Gauss-Newton)"),
        "collision_cost": Key("number >= 0", "charged once on the step that collides"),
        "offroad_cost": Key("number >= 0", "charged once on the step that leaves the road"),
        "red_light_cost": Key("number >= 0", "charged once on the step whose front bumper "
                              "crosses a stop line while the stopping rule says stop (red, or "
                              "yellow early enough to stop); the episode ends there "
                              "(docs/signals.md)"),
        "give_way_cost": Key("number >= 0", "charged once on the step whose front bumper "
                             "crosses a give-way line while the give-way rule says wait (a "
                             "priority vehicle's gap is unsafe; conflicts state only); the "
                             "episode ends there (docs/junctions.md)"),
        "stop_decel": Key("number > 0 (m/s^2), <= ego.accel_limit", "the stopping rule's "
                          "target speed brakes at this rate to the stop line (signals state)"),
        "stop_margin": Key("number >= 0 (m)", "... and stops this far before it"),
    },
}


def leaves(tree: dict[str, Any] | None = None, prefix: str = "") -> list[tuple[str, Key]]:
    """``[(dotted key, Key)]`` in file order."""
    out: list[tuple[str, Key]] = []
    for name, node in (SCHEMA if tree is None else tree).items():
        if isinstance(node, dict):
            out.extend(leaves(node, f"{prefix}{name}."))
        else:
            out.append((f"{prefix}{name}", node))
    return out
