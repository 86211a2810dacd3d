"""What GPS's local controllers see: all of the observation, or some of its features (GPS's
*state* vs the network's *observation*, ``gps.local_state`` / ``gps.local_features``).

The local controllers (their samples' dynamics fit, cost and LQR) then work on ``x[features]``;
everything that meets the env (sampling, evaluation, the exported ``policy.npz``) uses them
embedded in the whole observation, with zero gains on the other features.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gps_sumo.envs.cost import DrivingCost
from gps_sumo.envs.observation import (
    FOE_FEATURES,
    SIGNAL_FEATURES,
    ObservationLayout,
    observation_layout,
)
from gps_sumo.gps.policy import LinearGaussianPolicy, embed_policy, restrict_policy
from gps_sumo.scenario.cost_params import CostParams
from gps_sumo.sections import check_range

LOCAL_STATES = ("auto", "observation", "paper", "driving")
# what the "driving" local state leaves out: the traffic at junctions and the light's own
# features (its v_target stays: the cost tracks it)
_NOT_DRIVING = frozenset(f.name for f in FOE_FEATURES) | frozenset(
    f.name for f in SIGNAL_FEATURES if f.name != "v_target")


@dataclass(frozen=True)
class LocalState:
    """The local controllers' features of an observation layout: ``layout`` (theirs) and
    ``features (m,)``, its indices in the observation of ``dx`` features."""

    layout: ObservationLayout
    features: np.ndarray
    dx: int

    def restrict(self, policy: LinearGaussianPolicy) -> LinearGaussianPolicy:
        """A policy of the whole observation on the local state (the other gains dropped)."""
        return restrict_policy(policy, self.features)

    def embed(self, policy: LinearGaussianPolicy) -> LinearGaussianPolicy:
        """A local controller as a policy of the whole observation."""
        return embed_policy(policy, self.features, self.dx)

    def of(self, X: np.ndarray) -> np.ndarray:
        """The local states ``(..., m)`` of observations ``X (..., dx)``."""
        return X[..., self.features]


def local_state(observation: ObservationLayout, obstacle: bool, kind: str,
                features: Sequence[str], costs: Sequence[CostParams]) -> LocalState | None:
    """The local state of ``gps.local_state`` (``kind``) / ``gps.local_features`` on an env's
    ``observation`` layout; None when the controllers see all of it. ConfigError (naming the
    setting) when it leaves out a feature any of the ``costs`` reads."""
    if kind == "paper":
        layout = observation_layout(obstacle, "paper")
    elif kind == "driving":
        layout = ObservationLayout(tuple(f for f in observation.features
                                         if f.name not in _NOT_DRIVING))
    elif features:
        layout = ObservationLayout(tuple(observation.features[observation.index(name)]
                                         for name in features))
    else:
        return None
    if layout.names == observation.names:
        return None
    state = LocalState(layout, np.array([observation.index(n) for n in layout.names]),
                       observation.dim)
    for params in costs:
        check_range(same_cost_on(state.features, DrivingCost(params, observation),
                                 DrivingCost(params, layout)),
                    "gps.local_features" if features else "gps.local_state",
                    "leaves out features the scenario's cost reads (keep the paper's state and "
                    "the features of the cost's extra terms)", list(layout.names))
    return state


def same_cost_on(features: np.ndarray, cost: DrivingCost, local: DrivingCost,
                 samples: int = 256) -> bool:
    """Whether ``local`` (a cost on the states ``x[features]``) equals ``cost`` (on ``x`` of
    ``cost.layout``) at random states within the layout's bounds: what the local controllers
    are optimised for is what the env charges."""
    layout = cost.layout
    assert layout is not None
    rng = np.random.default_rng(0)
    low, high = layout.low.astype(float), layout.high.astype(float)
    X = low + (high - low) * rng.uniform(size=(samples, layout.dim))
    U = rng.uniform(-1.0, 1.0, size=(samples, 2))
    return bool(np.allclose(cost.value(X, U), local.value(X[:, features], U), rtol=1e-12,
                            atol=0.0))
