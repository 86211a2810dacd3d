"""The driving PD controller the paper initialises GPS and CEM with, and its set point.

States and actions follow :mod:`gps_sumo.envs.observation`; gains are looked up there by feature
name, so features without a gain here (the front vehicle's) get zero gain.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields, replace
from typing import TYPE_CHECKING

import numpy as np

from gps_sumo.envs.observation import (
    DU,
    FRONT_RANGE,
    LANE_KINDS,
    U_ACC,
    U_STEER,
    ObservationLayout,
)
from gps_sumo.errors import ConfigError
from gps_sumo.gps.policy import LinearGaussianPolicy, pd_init
from gps_sumo.scenario.cost_params import CostParams
from gps_sumo.sections import check_in, check_range

if TYPE_CHECKING:
    from gps_sumo.envs.driving_env import DrivingEnv


@dataclass(frozen=True)
class PDGains:
    """Gains of :func:`driving_pd_policy` (normalised action per unit of error).

    ``k_v = 0.25`` gives 1 m/s^2 per m/s of speed error with ``accel_limit = 4 m/s^2``;
    ``k_dy = 0.3`` (per m) and ``k_dphi = 1.5`` (per rad) of steer with ``steer_limit = 0.5 rad``
    and a ~2.7 m wheelbase at ~8 m/s give a closed-loop lateral mode of ~1.1 rad/s with damping
    ~0.7. They keep the car on the road through the junction and roundabout but track loosely
    (cost ~6x the oracle's).

    ``k_gap`` (per m the front vehicle is nearer than ``FRONT_RANGE``, i.e. zero when there is
    none) and ``k_dv_front`` (per m/s it is slower) brake for the front vehicle; only the
    ``lane_keep_follow`` initial controller uses them. 0.03 and 0.15 brake with 3.6 m/s^2 at a
    20 m gap (0.9 normalised) and 0.6 m/s^2 per m/s of closing speed: the lane-keeping PD hits
    the built-in roundabout's slow front vehicle, this one does not.

    ``k_stop`` (per m/s the signals state's ``v_target`` is below ``v_ref``, i.e. zero unless
    the stopping rule says stop) brakes for a red light on top of ``k_v``'s tracking of
    ``v_target``: a proportional controller alone lags the braking profile and creeps over the
    line (measured: 24 of 40 PD starts on the signal task ran the red light with ``k_stop = 0``;
    with 0.1, none, stopping 2.8 m before the line with the default ``cost.stop_margin`` 3 m).

    The gains are those of the **reference vehicle** (``REFERENCE_VEHICLE``: a 2.7 m wheelbase,
    ``steer_limit`` 0.5 rad, ``accel_limit`` 4 m/s^2, every built-in's ego); on another ego
    :meth:`for_vehicle` derives the gains that give the same closed loop. Linearised about the
    lane in arc length ``s`` (the kinematic bicycle, ``dy`` at the car's centre, half a wheelbase
    ahead of the rear axle, ``delta = -steer_limit (k_dy dy + k_dphi dphi)``): ``dphi' =
    delta / L`` and ``dy' = dphi + delta / 2``, so the characteristic polynomial is ``l^2 + (a/2
    + b/L) l + a/L`` with ``a = steer_limit k_dy``, ``b = steer_limit k_dphi``. The reference
    gains give ``a/L = 0.0556 /m^2`` (the lateral error decays over ``1/sqrt(a/L) = 4.2 m``,
    whatever the speed) and damping 0.75; :meth:`for_vehicle` solves for the ``k_dy, k_dphi``
    of the same two coefficients. The speed, front-vehicle and stop gains (m/s^2 per unit of
    error) scale with ``1 / accel_limit``.

    ``lane_change_delay`` (s) is not a gain: the ``lane_change_left`` prior keeps its lane (the
    lane-keeping gains and set point) for that long before it steers to the left lane; 0, the
    default, steers at once. ``lane_change_delays`` (s, default none): GPS then starts one
    ``lane_change_left`` local solution per delay instead (:func:`initial_starts`), and its
    samples choose among them.
    """

    k_dy: float = 0.3  # steer per m of lateral error dy
    k_dphi: float = 1.5  # steer per rad of heading error dphi
    k_v: float = 0.25  # acceleration per m/s of speed error v - v_ref
    k_gap: float = 0.03  # braking per m the front vehicle is nearer (lane_keep_follow)
    k_dv_front: float = 0.15  # braking per m/s the front vehicle is slower (lane_keep_follow)
    k_stop: float = 0.1  # braking per m/s v_target is below v_ref (a red light ahead)
    lane_change_delay: float = 0.0  # s lane_change_left keeps its lane before it steers left
    # one lane_change_left start per delay (s) instead, GPS's samples choosing among them
    lane_change_delays: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        numbers = [(f"pd.{f.name}", getattr(self, f.name)) for f in fields(self)
                   if f.name != "lane_change_delays"]
        numbers += [(f"pd.lane_change_delays[{i}]", d)
                    for i, d in enumerate(self.lane_change_delays)]
        for key, value in numbers:
            if (isinstance(value, bool) or not isinstance(value, int | float)
                    or not math.isfinite(value)):
                raise ConfigError(f"{key}: must be a finite number, got {value!r}")
            # gains oppose the error (the sign is in the policy); 100 saturates any error
            check_in(key, value, 0.0, 100.0)
        if self.lane_change_delays and self.lane_change_delay != 0.0:
            raise ConfigError("pd.lane_change_delays: set it or pd.lane_change_delay, not both")
        if len(set(self.lane_change_delays)) != len(self.lane_change_delays):
            raise ConfigError(f"pd.lane_change_delays: must be distinct, got "
                              f"{list(self.lane_change_delays)}")

    def for_vehicle(self, wheelbase: float, steer_limit: float, accel_limit: float) -> PDGains:
        """These gains (the reference vehicle's) for an ego of this ``wheelbase`` (m),
        ``steer_limit`` (rad) and ``accel_limit`` (m/s^2): the same closed loop (the class
        docstring's two coefficients, and the same m/s^2 per unit of error); the reference
        vehicle gets exactly these."""
        ref = REFERENCE_VEHICLE
        if (wheelbase, steer_limit, accel_limit) == (ref.wheelbase, ref.steer_limit,
                                                     ref.accel_limit):
            return self
        stiffness = ref.steer_limit * self.k_dy / ref.wheelbase  # a / L (1/m^2)
        damping = ref.steer_limit * (self.k_dy / 2 + self.k_dphi / ref.wheelbase)  # a/2 + b/L
        k_dy = stiffness * wheelbase / steer_limit
        k_dphi = (damping - steer_limit * k_dy / 2) * wheelbase / steer_limit
        longitudinal = ref.accel_limit / accel_limit
        return replace(self, k_dy=k_dy, k_dphi=max(k_dphi, 0.0), k_v=self.k_v * longitudinal,
                       k_gap=self.k_gap * longitudinal,
                       k_dv_front=self.k_dv_front * longitudinal,
                       k_stop=self.k_stop * longitudinal)


@dataclass(frozen=True)
class ReferenceVehicle:
    """The ego :class:`PDGains`' numbers are for (``ego.wheelbase``, ``ego.steer_limit``,
    ``ego.accel_limit`` of every built-in)."""

    wheelbase: float = 2.7  # m
    steer_limit: float = 0.5  # rad
    accel_limit: float = 4.0  # m/s^2


REFERENCE_VEHICLE = ReferenceVehicle()


def set_point(layout: ObservationLayout, params: CostParams) -> np.ndarray:
    """The state ``(dx,)`` the controller regulates to: zero lateral and yaw error, ``v = v_ref``,
    and for the front vehicle ``gap = gap_threshold`` (where eq. 12 starts), ``dv_front = 0``,
    ``dlat_front = 0``; the signals state's ``v_target = v_ref``. Any other feature: 0."""
    targets = {"v": params.v_ref, "gap": params.gap_threshold, "v_target": params.v_ref}
    return np.array([float(targets.get(name, 0.0)) for name in layout.names])


INITIAL_CONTROLLERS = ("lane_keep", "lane_change_left", "lane_keep_follow")
# gps.initial_controllers' "auto" (the default): lane_keep_follow where the observation holds the
# front vehicle (the obstacle tasks, the lane layouts, the signals layout: queues at red), the
# paper's lane_keep elsewhere (bench/initial_controller_default.py measured the choice)
AUTO_INITIAL = "auto"
FOLLOW_FEATURES = frozenset({"gap", "dv_front"})
INITIAL_CHOICES = (AUTO_INITIAL, *INITIAL_CONTROLLERS)  # what a setting may name


def check_initial_controller(key: str, name: str) -> None:
    """ConfigError naming ``key`` unless ``name`` is one of :data:`INITIAL_CHOICES`."""
    check_range(name in INITIAL_CHOICES, key, f"must be one of {', '.join(INITIAL_CHOICES)}",
                name)


def resolve_initial_controllers(kinds: Sequence[str], layout: ObservationLayout
                                ) -> tuple[str, ...]:
    """``kinds`` with ``"auto"`` replaced by ``lane_keep_follow`` when ``layout`` has the front
    vehicle's features, ``lane_keep`` otherwise (a duplicate that creates is dropped)."""
    follow = set(layout.names) >= FOLLOW_FEATURES
    out: list[str] = []
    for kind in kinds:
        name = ("lane_keep_follow" if follow else "lane_keep") if kind == AUTO_INITIAL else kind
        if name not in out:
            out.append(name)
    return tuple(out)


def driving_pd_policy(T: int, layout: ObservationLayout, v_ref: float, gains: PDGains,
                      variance: float, lane_target: float | None = None, follow: bool = False,
                      lane_change_after: int = 0) -> LinearGaussianPolicy:
    """PD initialisation ``u_acc = -k_v (v - v_ref)``, ``u_steer = -k_dy dy - k_dphi dphi``;
    with the signals state's ``v_target``, ``u_acc = -k_v (v - v_target) + k_stop (v_target -
    v_ref)``: it brakes for a red light (see :class:`PDGains`).

    ``T`` steps, states of ``layout`` (``dx = layout.dim``), actions ``u = [u_acc, u_steer]``
    (normalised); every other feature gets zero gain. Positive dy / dphi = left of / rotated left
    of the lane, positive steer = left, so steering opposes both. The policy is linear and
    unclipped (the environment clips to [-1, 1]); ``variance`` (normalised action units, e.g.
    0.1: std ~0.32) is the paper's "large" exploration noise.

    ``lane_target`` (m, needs the overtaking layout's ``y_route``): steer to the lane whose
    centre lies that far left of the route's lane instead (``u_steer = -k_dy (y_route -
    lane_target) - k_dphi dphi``): the lane-change prior, which neither times nor ends a pass;
    from step ``lane_change_after`` on (before it: the lane-keeping gains and set point).

    ``follow`` (needs the front vehicle's ``gap`` and ``dv_front``): also brake for it, ``u_acc
    += k_gap (gap - FRONT_RANGE) + k_dv_front dv_front`` (zero without a front vehicle, whose
    features then read ``FRONT_RANGE`` and 0).
    """
    dx = layout.dim
    K = np.zeros((DU, dx))
    K[U_ACC, layout.index("v")] = gains.k_v
    lateral = "dy" if lane_target is None else "y_route"
    K[U_STEER, layout.index(lateral)] = gains.k_dy
    K[U_STEER, layout.index("dphi")] = gains.k_dphi
    x_target = np.zeros(dx)
    x_target[layout.index("v")] = v_ref
    if "v_target" in layout:  # u_acc = -k_v (v - v_target) + k_stop (v_target - v_ref)
        K[U_ACC, layout.index("v_target")] = -(gains.k_v + gains.k_stop)
        x_target[layout.index("v_target")] = v_ref
    if lane_target is not None:
        x_target[layout.index("y_route")] = lane_target
    if follow:
        K[U_ACC, layout.index("gap")] = -gains.k_gap
        K[U_ACC, layout.index("dv_front")] = -gains.k_dv_front
        x_target[layout.index("gap")] = FRONT_RANGE
    policy = pd_init(T, dx, DU, K, variance, x_target)
    if lane_target is None or lane_change_after <= 0:
        return policy
    keep = driving_pd_policy(T, layout, v_ref, gains, variance, follow=follow)
    K_t, k_t = np.array(policy.K), np.array(policy.k)
    K_t[:lane_change_after] = keep.K[:lane_change_after]
    k_t[:lane_change_after] = keep.k[:lane_change_after]
    return LinearGaussianPolicy(K=K_t, k=k_t, cov=policy.cov)


def initial_starts(kinds: Sequence[str], gains: PDGains) -> list[tuple[str, PDGains]]:
    """GPS's local solutions per condition as ``(initial controller, its gains)``: each of
    ``kinds`` once, except ``lane_change_left`` once per ``gains.lane_change_delays`` (in that
    order, each as its ``lane_change_delay``) when there are some."""
    starts: list[tuple[str, PDGains]] = []
    for kind in kinds:
        if kind == "lane_change_left" and gains.lane_change_delays:
            starts += [(kind, replace(gains, lane_change_delay=float(d), lane_change_delays=()))
                       for d in gains.lane_change_delays]
        else:
            starts.append((kind, gains))
    return starts


def left_lane_offset(env: DrivingEnv, condition: int) -> float | None:
    """Offset (m) of the lane left of the route's lane at ``condition``'s base start (None if
    there is none)."""
    cond = env.conditions[condition]
    lanes = env.cosimulation(cond.scenario_index).geometry.lanes
    return lanes.neighbours(cond.base_s, 0.0)[0]


def initial_policies(env: DrivingEnv, gains: PDGains, variance: float,
                     kind: str = "lane_keep") -> list[LinearGaussianPolicy]:
    """The paper's PD initialisation (``kind="lane_keep"``), one per condition of ``env`` (its
    horizon, its scenario's ``v_ref`` and ``gains`` scaled to its ego,
    :meth:`PDGains.for_vehicle`); shared by GPS, CEM and the oracle's warm start.
    ``"lane_change_left"``: the lane-change prior to the lane left of the route's lane, after
    ``gains.lane_change_delay`` s (ConfigError when a condition has none, the state has no
    ``y_route`` or the delay is not shorter than the condition's horizon);
    ``"lane_keep_follow"``: lane keeping that also brakes for the front vehicle (ConfigError
    when the state has no front vehicle)."""
    if kind not in INITIAL_CONTROLLERS:
        raise ConfigError(f"initial controller: unknown {kind!r} "
                          f"(valid: {', '.join(INITIAL_CONTROLLERS)})")
    policies = []
    for c in range(env.num_conditions):
        params = env.cost_params[env.conditions[c].scenario_index]
        target = None
        after = 0
        if kind == "lane_change_left":
            spec = env.specs[env.conditions[c].scenario_index]
            target = left_lane_offset(env, c)
            if target is None or "y_route" not in env.layout:
                raise ConfigError(f"initial controller lane_change_left: condition {c} "
                                  f"({spec.name}) needs a lane to its left and observation: "
                                  f"{' or '.join(LANE_KINDS)}")
            after = round(gains.lane_change_delay / spec.sim.step_length)
            if after >= env.horizon(c):
                raise ConfigError(f"pd.lane_change_delay: {gains.lane_change_delay:g} s is not "
                                  f"shorter than condition {c}'s horizon ({spec.name}: "
                                  f"{env.horizon(c)} steps of {spec.sim.step_length:g} s)")
        if kind == "lane_keep_follow" and not {"gap", "dv_front"} <= set(env.layout.names):
            raise ConfigError("initial controller lane_keep_follow: needs the front vehicle's "
                              "features (the obstacle variant, --obstacle, or mixed_all)")
        ego = env.specs[env.conditions[c].scenario_index].ego
        scaled = gains.for_vehicle(ego.wheelbase, ego.steer_limit, ego.accel_limit)
        policies.append(driving_pd_policy(env.horizon(c), env.layout, params.v_ref, scaled,
                                          variance, target, follow=kind == "lane_keep_follow",
                                          lane_change_after=after))
    return policies
