"""The paper's driving cost (eq. 11 and 12), defined once: each term gives its value (on arrays
and on plain floats) and its first and second derivatives.

State and action layouts: :mod:`gps_sumo.envs.observation` (``x = [dy, dphi, v]``, with obstacle
``[dy, dphi, v, gap, dv_front, dlat_front]``; ``u = [u_acc, u_steer]`` in [-1, 1] each). The
physical acceleration ``a = u_acc * accel_limit`` and steering angle ``sigma = u_steer *
steer_limit`` are what eq. 11 penalises.

Eq. 11: ``alpha_lat dy^2 + alpha_yaw dphi^2 + alpha_v (v - v_ref)^2 + alpha_acc a^2 +
alpha_steer sigma^2``.
Eq. 12 (only when ``gap < gap_threshold`` and ``|dlat_front| < lane_corridor``):
``beta_gap (gap_threshold - gap) + beta_dv (v - v_front)``; ``v - v_front = -dv_front``.
Eq. 12 is piecewise linear: its derivatives are those of the active piece.
Not in the paper: ``alpha_keep_right y_route^2`` (the overtaking state's offset from the route's
lane), ``alpha_left_edge max(0, y_route - left_edge)^2`` (a wall before the oncoming lanes), the
side term (:class:`~gps_sumo.envs.cost_terms.ProximityTerm` on the four neighbour slots) and
the near term (:class:`~gps_sumo.envs.cost_terms.SquaredProximityTerm` on the passing state's
nearest car); all zero by default and in the paper's states.

Users: the environment's per-step cost (:meth:`DrivingCost.terms_floats`), the GPS trajectory
cost (:class:`DrivingCost` is a :class:`gps_sumo.gps.cost.CostFunction`) and the oracle's exact
model (:mod:`gps_sumo.envs.exact_model`). A new term is one entry in :func:`driving_terms`
(the term kinds: :mod:`gps_sumo.envs.cost_terms`).
Terms on a feature the state does not have (the front vehicle's without obstacle) are zero.

Feature indices: with ``layout=None`` (the default) every term indexes the passing layout,
which is right for the layouts that are its prefixes (``paper`` with or without obstacle,
``overtaking``, ``passing``). Any other layout (``preview``: the paper's features then the
path's heading ahead) must be passed: the terms then look their features up by name in it,
and a term whose feature the layout lacks is zero.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from gps_sumo.envs.cost_terms import (
    CostTerm,
    Derivatives,
    FrontVehicleGate,
    GatedLinearTerm,
    HingeSquaredTerm,
    ProximityTerm,
    QuadraticTerm,
    SquaredProximityTerm,
    TrackingTerm,
)
from gps_sumo.envs.observation import U_ACC, U_STEER, ObservationLayout, observation_layout
from gps_sumo.gps.cost import CostExpansion
from gps_sumo.scenario.cost_params import CostParams

# Every term indexes the passing layout; the paper's and the overtaking layouts are its prefixes.
_LAYOUT = observation_layout(obstacle=True, kind="passing")
# The index of a feature a layout lacks: beyond every state, so its terms are zero.
_ABSENT = 1 << 30


def driving_terms(params: CostParams, layout: ObservationLayout | None = None
                  ) -> tuple[CostTerm, ...]:
    """The terms of eq. 11 and eq. 12, in the order they are summed, on states of ``layout``
    (None: the passing layout and its prefixes). A term on a feature ``layout`` lacks is
    kept (same names) and is zero."""
    if layout is None:
        idx = _LAYOUT.index
    else:
        def idx(name: str) -> int:
            return layout.index(name) if name in layout else _ABSENT
    gate = FrontVehicleGate(idx("gap"), idx("dlat_front"), params.gap_threshold,
                            params.lane_corridor)
    # eq. 11's speed term; with a traffic light in the state it tracks the stopping rule's
    # v_target (v_ref unless the ego must stop: docs/signals.md), so waiting at red is not
    # charged as driving too slowly
    speed: CostTerm = (
        TrackingTerm("speed", params.alpha_v, idx("v"), idx("v_target"))
        if layout is not None and "v_target" in layout
        else QuadraticTerm("speed", params.alpha_v, "x", idx("v"), target=params.v_ref))
    return (
        QuadraticTerm("lateral", params.alpha_lat, "x", idx("dy")),
        QuadraticTerm("yaw", params.alpha_yaw, "x", idx("dphi")),
        speed,
        QuadraticTerm("accel", params.alpha_acc, "u", U_ACC, scale=params.accel_limit),
        QuadraticTerm("steer", params.alpha_steer, "u", U_STEER, scale=params.steer_limit),
        # beta_gap (gap_threshold - gap) and beta_dv (v - v_front) = -beta_dv dv_front
        GatedLinearTerm("front_gap", params.beta_gap, idx("gap"), -1.0, params.gap_threshold,
                        gate),
        GatedLinearTerm("front_speed", params.beta_dv, idx("dv_front"), -1.0, 0.0, gate),
        # not the paper's: back to the route's lane after a lane change (overtaking state only)
        QuadraticTerm("keep_right", params.alpha_keep_right, "x", idx("y_route")),
        # not the paper's: no drifting left beyond the passing lane towards oncoming traffic,
        # which the state does not show (overtaking state only)
        HingeSquaredTerm("left_edge", params.alpha_left_edge, idx("y_route"), params.left_edge),
        # not the paper's: eq. 12's idea for the neighbours ahead and behind in the lanes
        # beside the ego, so that cutting in next to a car costs before it hits (overtaking)
        *(ProximityTerm(f"side_{which}", params.beta_side, idx(f"{which}_gap"),
                        idx(f"{which}_dlat"), params.side_gap, params.lane_corridor)
          for which in ("left_front", "left_rear", "right_front", "right_rear")),
        # not the paper's: the nearest car beside the ego, on the signed centre-to-centre
        # offset that still changes while the cars overlap (passing state only)
        SquaredProximityTerm("near", params.beta_near, idx("near_ds"), idx("near_dlat"),
                             params.near_range, params.lane_corridor, params.near_gradient),
    )


@dataclass(frozen=True)
class DrivingCost:
    """Eq. 11 + eq. 12 with fixed ``params``: per-term values, their sum, and (as a
    :class:`gps_sumo.gps.cost.CostFunction`) the second-order expansion along a trajectory.
    ``cost_terms`` is :func:`driving_terms` of ``params`` and ``layout`` (the state's layout;
    None: the passing layout or one of its prefixes, see the module docstring)."""

    params: CostParams
    layout: ObservationLayout | None = None
    cost_terms: tuple[CostTerm, ...] = field(init=False, repr=False, compare=False)
    _floats: tuple[tuple[str, Callable[[Sequence[float], Sequence[float]], float]], ...] = field(
        init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        terms = driving_terms(self.params, self.layout)
        object.__setattr__(self, "cost_terms", terms)
        object.__setattr__(self, "_floats", tuple((t.name, t.value_floats) for t in terms))

    def terms(self, x: np.ndarray, u: np.ndarray) -> dict[str, np.ndarray]:
        """Each term: ``x (..., dx)``, ``u (..., du)`` -> ``{name: (...)}``."""
        x = np.asarray(x, dtype=float)
        u = np.asarray(u, dtype=float)
        return {t.name: t.value(x, u) for t in self.cost_terms}

    def value(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The per-step cost ``(...)`` (the terms summed in order)."""
        return sum(self.terms(x, u).values())

    def terms_floats(self, x: Sequence[float], u: Sequence[float]) -> dict[str, float]:
        """:meth:`terms` of one state ``x (dx,)`` and action ``u (du,)`` as plain floats (the
        environment's per-step path; the same numbers as :meth:`terms`)."""
        return {name: value(x, u) for name, value in self._floats}

    def __call__(self, X: np.ndarray, U: np.ndarray) -> CostExpansion:
        """Value, gradient and Hessian at ``X (T, dx)``, ``U (T, du)`` (see CostExpansion)."""
        X = np.asarray(X, dtype=float)
        U = np.asarray(U, dtype=float)
        T, dx = X.shape
        d = Derivatives.zeros(T, dx, U.shape[1])
        for term in self.cost_terms:
            term.add_derivatives(X, U, d)
        return CostExpansion(l=self.value(X, U), lx=d.lx, lu=d.lu, lxx=d.lxx, luu=d.luu,
                             lux=d.lux)
