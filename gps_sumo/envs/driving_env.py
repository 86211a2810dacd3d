"""The gymnasium environment: the paper's state, action and cost on a SUMO co-simulation.

* Observation ``float32 (3,)`` ``[dy, dphi, v]``, with ``obstacle=True`` ``(6,)`` adding
  ``[gap, dv_front, dlat_front]``; a scenario with ``observation: overtaking`` has the 22
  features of the overtaking layout (:mod:`gps_sumo.envs.observation`); clipped to the space.
* Action ``float32 (2,)`` in ``[-1, 1]``: ``[acceleration, steering]`` scaled by the scenario's
  ``ego.accel_limit`` and ``ego.steer_limit``; values outside are clipped, NaN/inf are errors.
* Cost of a step: eq. 11 (+ eq. 12 with the obstacle, :class:`gps_sumo.envs.cost.DrivingCost`)
  of the state before the action and the action, plus ``cost.collision_cost`` on a collision,
  ``cost.offroad_cost`` when the ego's centre leaves the road and ``cost.red_light_cost`` when
  its front bumper crosses a stop line the stopping rule says to stop at (any scenario whose
  route crosses a traffic light, :mod:`gps_sumo.sim.signals`), each charged once at the
  terminating step. ``reward = -cost``.
* ``terminated`` on collision, leaving the road, running a red light or reaching the end of the
  route; ``truncated`` after the scenario's horizon ``sim.horizon`` steps.
* ``observation: auto`` (the default) is the signals state when the ego's route crosses a
  traffic light and the paper's otherwise. A start waits ``sim.warmup`` plus a seeded draw in
  its condition's slice of ``[0, sim.warmup_jitter]`` s (by default a full cycle of the route's
  lights, split into ``sim.phase_slices`` slices), so the conditions together meet every signal
  phase; ``reset(options={"wait_at": f})`` places it at fraction ``f`` of the slice instead.
* ``info["is_success"]`` on the last step of an episode: no collision and still on the road
  (stable-baselines3 logs success rates from it). ``render_mode="rgb_array"``: ``render()``
  returns a top-down frame (:mod:`gps_sumo.sim.render`); ``"human"``: sumo-gui.
* Conditions: each scenario has ``ego.conditions`` start positions times ``sim.phase_slices``
  start conditions (GPS trains one controller each); ``reset(options={"condition": i})``
  picks one, otherwise one is drawn at random.
  A task set (:mod:`gps_sumo.scenario.task_set`, e.g. ``mixed``, ``mixed_all``) concatenates
  its tasks' conditions in the union of their states: a road without lights reads "no light";
  with the obstacle in some tasks, the others read "no front vehicle" (gap 50, 0, 0) on the
  paper and preview states and cost eq. 11 alone.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import gymnasium as gym
import numpy as np

from gps_sumo.envs.cost import DrivingCost
from gps_sumo.envs.feature_map import union_layout
from gps_sumo.envs.observation import (
    DU,
    LANE_KINDS,
    PREVIEW_DISTANCES,
    observation_layout,
    observe,
    observe_values,
)
from gps_sumo.envs.reset_options import parse_reset, shrunk
from gps_sumo.errors import ActionError, ConfigError, EnvStateError, ScenarioError
from gps_sumo.scenario.cost_params import CostParams
from gps_sumo.scenario.demand import empty_network_problem
from gps_sumo.scenario.loader import load_scenario
from gps_sumo.scenario.spec import AUTO, ScenarioSpec
from gps_sumo.scenario.task_set import resolve_tasks, task_names
from gps_sumo.sim.cosim import (
    BLOCKER_ID,
    EGO_ID,
    Cosimulation,
    EgoStart,
    Snapshot,
    phase_slices,
)
from gps_sumo.sim.detection import FRONT_CORRIDOR, FRONT_RANGE
from gps_sumo.sim.perception import OBSTACLE_ID
from gps_sumo.sim.render import BLOCKER_RGB, OBSTACLE_RGB, TRAFFIC_RGB, TopDownRenderer
from gps_sumo.sim.scenario_geometry import ScenarioGeometry
from gps_sumo.sim.sumo import SumoSimulation

GUI_FOLLOW_RADIUS = 30.0  # m around the ego that render_mode="human" shows (the view follows it)


def flatten_config(config: Mapping[str, Any] | None, prefix: str = "") -> dict[str, Any]:
    """``{"sim": {"horizon": 5}}`` or ``{"sim.horizon": 5}`` -> ``{"sim.horizon": 5}``."""
    if config is not None and not isinstance(config, Mapping):
        raise ConfigError(f"config: must be a dict of scenario.yaml keys like "
                          f"{{'sim.horizon': 40}}, got {config!r}"[:200])
    flat: dict[str, Any] = {}
    for key, value in (config or {}).items():
        if not isinstance(key, str):
            raise ConfigError(f"config: keys must be strings like 'sim.horizon', got {key!r}")
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat.update(flatten_config(value, prefix=f"{name}."))
        else:
            flat[name] = value
    return flat


def _is_real(value: Any) -> bool:
    """A real number (Python or numpy, 0-d arrays too); not a bool, complex or string."""
    if isinstance(value, np.ndarray):
        return value.ndim == 0 and value.dtype.kind in "fiu"
    return (isinstance(value, int | float | np.integer | np.floating)
            and not isinstance(value, bool | np.bool_))


def _check_front_detection(spec: ScenarioSpec, params: CostParams) -> None:
    """Eq. 12 can only see what front-vehicle detection reports (within ``FRONT_CORRIDOR``
    laterally, at most, and ``FRONT_RANGE`` ahead, the "no vehicle" gap): refuse costs beyond
    that (the scenario's narrower corridor caps ``lane_corridor`` where its lanes are)."""
    where = spec.folder / "scenario.yaml"
    if params.lane_corridor > FRONT_CORRIDOR:
        raise ConfigError(f"{where}: cost.lane_corridor {params.lane_corridor} exceeds the "
                          f"front-vehicle detection corridor ({FRONT_CORRIDOR} m)")
    if params.gap_threshold >= FRONT_RANGE:
        raise ConfigError(f"{where}: cost.gap_threshold {params.gap_threshold} must be below the "
                          f"front-vehicle range ({FRONT_RANGE} m, the gap reported when none)")


@dataclass(frozen=True)
class Condition:
    """One start condition: which scenario, the base front-bumper arc length, and which of
    the scenario's ``wait_slices`` equal slices of ``[0, sim.warmup_jitter]`` its extra warm-up
    is drawn in (``wait_slice``), so that each condition meets its own part of a signal cycle
    and together they meet all of it."""

    scenario_index: int
    base_s: float
    wait_slice: int = 0
    wait_slices: int = 1


class DrivingEnv(gym.Env):
    """Urban driving in SUMO (see the module docstring for spaces, cost and termination)."""

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 10}

    def __init__(self, scenario: str | Sequence[str] = "straight", obstacle: bool = False,
                 config: Mapping[str, Any] | None = None, backend: str = "libsumo",
                 render_mode: str | None = None, sumo_args: Sequence[str] | None = None,
                 bank_seed: int = 0) -> None:
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ConfigError(f"render_mode: unknown value '{render_mode}' "
                              "(use None, 'human' or 'rgb_array')")
        if isinstance(scenario, os.PathLike):
            scenario = os.fspath(scenario)
        if not isinstance(scenario, str) and not (
                isinstance(scenario, Sequence)
                and all(isinstance(s, str | os.PathLike) for s in scenario) and scenario):
            raise ConfigError(f"scenario: must be a built-in name or a scenario folder path "
                              f"(or a list of them), got {scenario!r}")
        # the tasks: a scenario, a task set (gps_sumo.scenario.task_set) or a list of them, each
        # with or without the obstacle
        tasks = resolve_tasks(scenario, bool(obstacle))
        names = [task.scenario for task in tasks]
        with_obstacle = [bool(task.obstacle) for task in tasks]
        obstacle = any(with_obstacle)  # one state for all: with the front vehicle if any has it
        overrides = flatten_config(config)
        self.specs = [load_scenario(name, overrides) for name in names]
        for spec in self.specs:
            problem = empty_network_problem(spec)
            if problem is not None:
                raise ScenarioError(problem)
        self.obstacle = bool(obstacle)  # the state has the front vehicle's features
        self.with_obstacle = tuple(with_obstacle)
        # the tasks' names (metrics columns, info["scenario"]): straight_obstacle where the set
        # has tasks without the obstacle too
        self.scenario_names = task_names([spec.name for spec in self.specs], with_obstacle)
        self.render_mode = render_mode
        self.cost_params = [spec.cost_params() for spec in self.specs]
        for spec, params in zip(self.specs, self.cost_params, strict=True):
            _check_front_detection(spec, params)
        # a task without the obstacle in the front-vehicle state costs what it costs without
        # it: eq. 11 (its front-vehicle features read "none")
        self.cost_params = [params if ob or not self.obstacle
                            else replace(params, beta_gap=0.0, beta_dv=0.0)
                            for params, ob in zip(self.cost_params, self.with_obstacle,
                                                  strict=True)]
        # observation: auto resolves on the built net (signals when the route crosses a light),
        # and so do the warm-up jitter, its phase slices and the front-vehicle corridor
        self._geometries = [ScenarioGeometry.from_spec(spec) for spec in self.specs]
        # eq. 12 sees only what detection reports: lane_corridor is capped at the corridor of
        # the scenario's lanes (2.6 m on 3.2 m lanes, the default: nothing changes there)
        self.cost_params = [
            replace(params, lane_corridor=min(params.lane_corridor, geometry.front_corridor))
            for params, geometry in zip(self.cost_params, self._geometries, strict=True)]
        self.observations = tuple(
            spec.observation if spec.observation != AUTO
            else "signals" if geometry.signal_stops else "paper"
            for spec, geometry in zip(self.specs, self._geometries, strict=True))
        self.observation_kind = union_layout(self.observations, self.obstacle, names)
        # whether a task's front-vehicle features (if the state has them) read what is ahead: a
        # task without the obstacle in a set with it, on the paper or preview state, reads
        # "none" (its own state has no front vehicle)
        self._front_observed = tuple(
            ob or not self.obstacle or self.observation_kind not in ("paper", "preview")
            for ob in with_obstacle)
        for spec, params in zip(self.specs, self.cost_params, strict=True):
            for key, kinds_with in (("alpha_keep_right", LANE_KINDS),
                                    ("alpha_left_edge", LANE_KINDS), ("beta_side", LANE_KINDS),
                                    ("beta_near", ("passing",))):
                if getattr(params, key) > 0 and self.observation_kind not in kinds_with:
                    raise ConfigError(f"{spec.yaml_path}: cost.{key} needs observation: "
                                      f"{' or '.join(kinds_with)} (its features are in that "
                                      "state only)")
        self.layout = observation_layout(self.obstacle, self.observation_kind)
        self.costs = [DrivingCost(params, self.layout) for params in self.cost_params]
        low, high = self.layout.low, self.layout.high
        self.observation_space = gym.spaces.Box(low, high, dtype=np.float32)
        self._low, self._high = low.astype(float), high.astype(float)
        self._bounds = list(zip(self._low.tolist(), self._high.tolist(), strict=True))
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(DU,), dtype=np.float32)
        slices = [phase_slices(spec, geometry)
                  for spec, geometry in zip(self.specs, self._geometries, strict=True)]
        self.conditions = [Condition(k, spec.ego.start_pos + i * spec.ego.condition_spacing,
                                     j, slices[k])
                           for k, spec in enumerate(self.specs) for i in range(spec.ego.conditions)
                           for j in range(slices[k])]
        self._backend = "traci" if render_mode == "human" else backend
        self._sumo_args = list(sumo_args or [])
        if isinstance(bank_seed, bool) or not isinstance(bank_seed, int | np.integer) or \
                bank_seed < 0:
            raise ConfigError(f"bank_seed: must be an integer >= 0, got {bank_seed!r}")
        # sim.reset: saved: which warm-up runs the resets load (the starts' own seed)
        self.bank_seed = int(bank_seed)
        self._sim: SumoSimulation | None = None
        self._cosims: list[Cosimulation | None] = [None] * len(self.specs)
        self._renderers: list[TopDownRenderer | None] = [None] * len(self.specs)
        self._active: int | None = None
        self._last_obs = np.zeros(self.layout.dim)
        self._last_x: list[float] = self._last_obs.tolist()
        self._horizon = 0
        self._scenario_name = ""
        self._steps = 0
        self._done = True
        self._closed = False  # close() called and no reset() since: render() refuses
        self.condition = 0

    # ---- properties -------------------------------------------------------------------------
    @property
    def num_conditions(self) -> int:
        """Number of distinct start conditions (over all scenarios)."""
        return len(self.conditions)

    def horizon(self, condition: int | None = None) -> int:
        """Steps per episode of a condition's scenario (the current one by default)."""
        cond = self.conditions[self.condition if condition is None else condition]
        return self.specs[cond.scenario_index].sim.horizon

    def cosimulation(self, scenario_index: int) -> Cosimulation:
        """The (lazily built) co-simulation of one scenario; all share one SUMO."""
        if self._sim is None:
            self._sim = SumoSimulation(backend=self._backend, gui=self.render_mode == "human")
        cosim = self._cosims[scenario_index]
        if cosim is None:
            cosim = Cosimulation(self.specs[scenario_index],
                                 obstacle=self.with_obstacle[scenario_index],
                                 geometry=self._geometries[scenario_index],
                                 extra_sumo_args=self._sumo_args, sim=self._sim,
                                 lane_features=self.observation_kind in LANE_KINDS,
                                 heading_preview=PREVIEW_DISTANCES
                                 if self.observation_kind in ("preview", "conflicts") else (),
                                 foe_features=self.observation_kind == "conflicts",
                                 bank_seed=self.bank_seed)
            self._cosims[scenario_index] = cosim
        return cosim

    def draw_start(self, rng: np.random.Generator, condition: int,
                   wait_at: float | None = None, spread: float | None = None
                   ) -> tuple[EgoStart, int]:
        """The randomised start of ``condition`` and a SUMO seed, drawn from ``rng`` (what
        ``reset`` does; ``gymnasium.utils.seeding.np_random(seed)`` reproduces a reset's draw).
        ``wait_at`` in [0, 1] places the extra warm-up in the condition's phase slice instead of
        drawing it (0.5: the slice's centre); ``spread`` in [0, 1] shrinks the ``ego.randomize``
        ranges about their centres to that fraction (0: every start at the centre; the same
        draws, so 1 and None are the scenario's own starts)."""
        cond = self.conditions[condition]
        rnd = self.specs[cond.scenario_index].ego.randomize

        def draw(bounds: tuple[float, float]) -> float:
            return shrunk(rng.uniform(*bounds), bounds, spread)

        start = EgoStart(s=cond.base_s + draw(rnd.pos), lateral=draw(rnd.lateral),
                         heading=draw(rnd.heading), speed=draw(rnd.speed))
        sumo_seed = int(rng.integers(0, 2**31 - 1))
        jitter = self.cosimulation(cond.scenario_index).warmup_jitter
        if jitter > 0:  # drawn last, so a scenario without it draws what it always did
            u = float(rng.uniform(0.0, 1.0)) if wait_at is None else wait_at
            wait = jitter * (cond.wait_slice + u) / cond.wait_slices
            start = replace(start, warmup_extra=float(wait))
        return start, sumo_seed

    # ---- gymnasium API ----------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        self._done, self._active = True, None  # a failed reset leaves no episode to step
        parsed = parse_reset(seed, options, self.num_conditions)
        condition = parsed.condition
        super().reset(seed=seed)
        if condition is None:
            condition = int(self.np_random.integers(self.num_conditions))
        self.condition = int(condition)
        cond = self.conditions[self.condition]
        start, sumo_seed = self.draw_start(self.np_random, self.condition, parsed.wait_at,
                                           parsed.spread)
        self._active = cond.scenario_index
        snap = self.cosimulation(cond.scenario_index).reset(sumo_seed, start)
        if self.render_mode == "human" and self._sim is not None:
            self._sim.gui_follow(EGO_ID, GUI_FOLLOW_RADIUS)
        self._horizon = self.horizon()
        self._scenario_name = self.scenario_names[cond.scenario_index]
        self._steps = 0
        self._done, self._closed = False, False
        obs = observe(snap, self.obstacle, self.observation_kind,
                      self._front_observed[cond.scenario_index])
        self._last_obs = obs
        self._last_x = obs.tolist()
        info = self._info(snap, {}, 0.0, obs)
        spec = self.specs[cond.scenario_index]
        path = self._cosims[cond.scenario_index].path
        # route completion's yardstick: driving at v_ref for the whole horizon, or to the end
        # of the route when that is nearer (rollout.Episode.route_completion)
        route_target = min(spec.ego.v_ref * self._horizon * spec.sim.step_length,
                           max(path.length - 0.5 * spec.ego.length - 1.0 - snap.s, 1e-6))
        info.update(sumo_seed=sumo_seed, start=start, route_target=route_target)
        return self._clip(obs), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self._done or self._active is None:
            raise EnvStateError("step() called before reset() succeeded or after the episode "
                                "ended: call reset()")
        u_acc, u_steer = self._validate_action(action)
        params = self.cost_params[self._active]
        terms = self.costs[self._active].terms_floats(self._last_x, (u_acc, u_steer))
        cost = sum(terms.values())
        snap = self._cosims[self._active].step(u_acc * params.accel_limit,
                                               u_steer * params.steer_limit)
        self._steps += 1
        collision = bool(snap.collided_with)
        terms["collision"] = params.collision_cost if collision else 0.0
        terms["offroad"] = params.offroad_cost if snap.offroad else 0.0
        terms["red_light"] = params.red_light_cost if snap.red_light else 0.0
        terms["give_way"] = params.give_way_cost if snap.failed_to_yield else 0.0
        cost += terms["collision"] + terms["offroad"] + terms["red_light"] + terms["give_way"]
        violation = snap.red_light or snap.failed_to_yield
        terminated = collision or snap.offroad or violation or snap.route_end
        truncated = not terminated and self._steps >= self._horizon
        self._done = terminated or truncated
        self._last_x = x = observe_values(snap, self.obstacle, self.observation_kind,
                                          self._front_observed[self._active])
        self._last_obs = obs = np.array(x)
        info = self._info(snap, terms, cost, obs)
        if self._done:  # SB3 logs success rates from it (rollout.Episode.success: the same rule)
            info["is_success"] = not (collision or snap.offroad or violation)
        return self._clip(x), -cost, terminated, truncated, info

    def render(self) -> np.ndarray | None:
        """``render_mode="rgb_array"``: a top-down ``(480, 480, 3) uint8`` frame of the current
        state centred on the ego (:mod:`gps_sumo.sim.render`; drawn only when asked, so steps
        cost the same). ``"human"``: SUMO runs in sumo-gui (the view follows the ego, see
        ``GUI_FOLLOW_RADIUS``), nothing to return."""
        if self.render_mode != "rgb_array":
            return None
        if self._closed:
            raise EnvStateError("render() called after close()")
        if self._active is None:
            raise RuntimeError("render() called before reset()")
        ego, others = self._cosims[self._active].scene()
        colours = {OBSTACLE_ID: OBSTACLE_RGB, BLOCKER_ID: BLOCKER_RGB}
        traffic = [(box, colours.get(vid, TRAFFIC_RGB)) for vid, box in others]
        return self.renderer(self._active).frame(ego, traffic)

    def renderer(self, scenario_index: int) -> TopDownRenderer:
        """The (lazily built) frame renderer of one scenario."""
        renderer = self._renderers[scenario_index]
        if renderer is None:
            cosim = self.cosimulation(scenario_index)
            renderer = TopDownRenderer(cosim.geometry.net_file, cosim.path.points)
            self._renderers[scenario_index] = renderer
        return renderer

    def close(self) -> None:
        """Stop SUMO; safe to call more than once."""
        if self._sim is not None:
            self._sim.close()
        self._done = True
        self._closed = True

    # ---- helpers ----------------------------------------------------------------------------
    def _validate_action(self, action: Any) -> tuple[float, float]:
        """``(u_acc, u_steer)`` clipped to [-1, 1]; ActionError unless exactly 2 finite real
        numbers: an array of shape (2,) or a list / tuple of 2 (no bools, complex, (1, 2))."""
        if isinstance(action, np.ndarray) and action.shape == (2,) and action.dtype.kind in "fiu":
            a, b = action.tolist()
        elif isinstance(action, list | tuple) and len(action) == 2 and all(
                _is_real(v) for v in action):
            a, b = float(action[0]), float(action[1])
        else:
            shape = getattr(action, "shape", None)
            dtype = getattr(action, "dtype", None)
            what = (f"an array of shape {shape} and dtype {dtype}" if shape is not None
                    else f"{type(action).__name__} {action!r}"[:80])
            raise ActionError(f"action: expected 2 real numbers [accel, steer] (shape (2,)), "
                              f"got {what}")
        a = float(a)
        b = float(b)
        if not (math.isfinite(a) and math.isfinite(b)):
            raise ActionError(f"action: must be finite, got {[a, b]}")
        return (-1.0 if a < -1.0 else (1.0 if a > 1.0 else a),
                -1.0 if b < -1.0 else (1.0 if b > 1.0 else b))

    def _clip(self, obs: np.ndarray | list[float]) -> np.ndarray:
        values = obs.tolist() if isinstance(obs, np.ndarray) else list(obs)
        for k, (lo, hi) in enumerate(self._bounds):
            v = values[k]
            if v < lo:
                values[k] = lo
            elif v > hi:
                values[k] = hi
        return np.array(values, dtype=np.float32)

    def _info(self, snap: Snapshot, terms: dict[str, float], cost: float,
              obs: np.ndarray) -> dict[str, Any]:
        return {
            "scenario": self._scenario_name,
            "condition": self.condition,
            "cost": cost,
            "cost_terms": terms,
            "ego_state": snap.ego.copy(),
            "s": snap.s,
            "time": snap.time,
            "front_vehicle": snap.front.vehicle_id,
            "collision": bool(snap.collided_with),
            "collided_with": snap.collided_with,
            "collision_kinds": snap.collision_kinds,
            "red_light": snap.red_light,
            "failed_to_yield": snap.failed_to_yield,
            "signal": snap.signal,
            "offroad": snap.offroad,
            "route_end": snap.route_end,
            "y_route": snap.y_route,
            "lane": snap.lane,
            "obstacle_gap": snap.obstacle_gap,
            "obs_raw": obs,
        }
