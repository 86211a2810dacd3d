"""The global network's training set in GPS: the observations the driving local controllers
(and, with ``gps.global_rollouts``, the network itself) visited in the last
``gps.global_buffer_iterations`` iterations, re-labelled by the *current* local controllers
every iteration (their mean actions and precisions), optionally with perturbed copies of each
state (``gps.global_augment``, :mod:`gps_sumo.gps.augment`)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from gps_sumo.gps.augment import perturbations, state_spread
from gps_sumo.gps.dynamics import LinearGaussianDynamics
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.learners.local_state import LocalState

# one iteration's visited observations of one local controller: (controller, [X (n, dx)])
Entry = tuple[int, list[np.ndarray]]


@dataclass
class RegressionBuffer:
    """Visited observations per local controller and the regression targets on them.

    ``local``: what the local controllers see of an observation (None: all of it);
    ``clip_targets``: targets clipped to the action bounds [-1, 1] (what the env applies);
    ``augment`` perturbed copies per state, moved by ``augment_scale`` times the controller's
    predicted state spread, each feature's standard deviation capped at ``max_std (m,)`` (the
    local controllers' features; None: uncapped), the moved observations clipped to
    ``bounds = (low, high)`` (each ``(dx,)``: the observation space; None: unclipped);
    ``shuffle`` copies per visited state whose features the local controllers do not see are
    those of random buffered states (their labels, which do not depend on them, the same): the
    network learns that what its teachers ignore does not matter, instead of a correlation of
    a few samples (the junction tasks' foes, whose gaps reach the teachers through
    ``v_target``; needs ``local``)."""

    iterations: int
    local: LocalState | None = None
    clip_targets: bool = False
    augment: int = 0
    augment_scale: float = 1.0
    max_std: np.ndarray | None = None
    bounds: tuple[np.ndarray, np.ndarray] | None = None
    shuffle: int = 0
    entries: list[Entry] = field(default_factory=list)

    def add(self, observed: Sequence[Sequence[np.ndarray]], chosen: Sequence[int]
            ) -> list[Entry]:
        """Add the ``chosen`` local controllers' samples, ``observed[k]``: the whole observations
        ``(n, dx)`` of controller ``k``'s real (not padded) steps, keeping the last
        :attr:`iterations` iterations; returns this iteration's entries (the lists the buffer
        holds, so that the network's own episodes can join them)."""
        added = [(k, list(observed[k])) for k in chosen]
        self.entries.extend(added)
        self.entries = self.entries[-self.iterations * len(added):]
        return added

    def as_target(self, U: np.ndarray) -> np.ndarray:
        """Mean actions ``U (n, du)`` as regression targets (clipped with
        :attr:`clip_targets`)."""
        return np.clip(U, -1.0, 1.0) if self.clip_targets else U

    def targets(self, policies: Sequence[LinearGaussianPolicy],
                dynamics: Sequence[LinearGaussianDynamics | None], rng: np.random.Generator
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The buffered observations ``X (n, dx)`` with the current ``policies``' mean actions
        ``U (n, du)`` and precisions ``P (n, du, du)``, each trajectory followed by its
        :attr:`augment` perturbed copies (drawn from ``rng`` along the spread each controller
        predicts under its latest fitted ``dynamics``), then the :attr:`shuffle` copies of the
        visited states."""
        xs, us, ps = [], [], []
        seen: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []  # the visited states
        spreads: dict[int, np.ndarray] = {}  # local controller -> its state spread (T, m, m)
        for c, trajectories in self.entries:
            policy = policies[c]
            for X in trajectories:
                local = X if self.local is None else self.local.of(X)
                t = np.arange(len(X))
                U, P = policy.regression_targets(local, t)
                xs.append(X)
                us.append(self.as_target(U))
                ps.append(P)
                seen.append((X, us[-1], P))
                if self.augment and c not in spreads:
                    fitted = dynamics[c]
                    assert fitted is not None, "the network is fitted after a GPS iteration"
                    spreads[c] = state_spread(policy, fitted, self.max_std)
                for _ in range(self.augment):
                    delta = perturbations(spreads[c], t, rng, self.augment_scale)
                    moved = X.copy()
                    if self.local is None:
                        moved += delta
                    else:
                        moved[:, self.local.features] += delta
                    if self.bounds is not None:
                        moved = np.clip(moved, *self.bounds)
                    U, P = policy.regression_targets(
                        moved if self.local is None else self.local.of(moved), t)
                    xs.append(moved)
                    us.append(self.as_target(U))
                    ps.append(P)
        if self.shuffle and self.local is not None:
            X_seen, U_seen, P_seen = (np.concatenate(part) for part in zip(*seen, strict=True))
            unseen = np.setdiff1d(np.arange(X_seen.shape[1]), self.local.features)
            for _ in range(self.shuffle):
                mixed = X_seen.copy()
                mixed[:, unseen] = X_seen[rng.integers(len(X_seen), size=len(X_seen))][:, unseen]
                xs.append(mixed)
                us.append(U_seen)
                ps.append(P_seen)
        return np.concatenate(xs), np.concatenate(us), np.concatenate(ps)
