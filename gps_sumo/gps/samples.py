"""Fixed-length trajectory batches (the sampler -> GPS data contract)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gps_sumo.errors import ConfigError


@dataclass(frozen=True)
class SampleBatch:
    """N trajectories of exactly T steps from one condition.

    ``X: (N, T+1, dx)`` states x_0..x_T, ``U: (N, T, du)`` applied actions, ``costs: (N, T)``
    per-step costs as charged by the environment, ``terminated_at: (N,)`` int step of an early
    termination (T if none; the sampler pads by holding the terminal state).
    """

    X: np.ndarray
    U: np.ndarray
    costs: np.ndarray
    terminated_at: np.ndarray | None = None

    def __post_init__(self) -> None:
        X = np.asarray(self.X, dtype=float)
        U = np.asarray(self.U, dtype=float)
        costs = np.asarray(self.costs, dtype=float)
        if X.ndim != 3 or U.ndim != 3 or costs.ndim != 2:
            raise ConfigError("SampleBatch: need X (N, T+1, dx), U (N, T, du), costs (N, T)")
        N, T1, _ = X.shape
        if U.shape[:2] != (N, T1 - 1) or costs.shape != (N, T1 - 1):
            raise ConfigError(
                f"SampleBatch: inconsistent shapes X {X.shape}, U {U.shape}, costs {costs.shape}"
            )
        if not (np.all(np.isfinite(X)) and np.all(np.isfinite(U))):
            raise ConfigError("SampleBatch: X and U must be finite")
        term = self.terminated_at
        if term is None:
            term = np.full(N, T1 - 1, dtype=int)
        term = np.asarray(term, dtype=int)
        if term.shape != (N,):
            raise ConfigError(f"SampleBatch: terminated_at must be (N,), got {term.shape}")
        object.__setattr__(self, "X", X)
        object.__setattr__(self, "U", U)
        object.__setattr__(self, "costs", costs)
        object.__setattr__(self, "terminated_at", term)

    @property
    def N(self) -> int:  # noqa: N802
        return self.X.shape[0]

    @property
    def T(self) -> int:  # noqa: N802
        return self.U.shape[1]

    @property
    def dx(self) -> int:
        return self.X.shape[2]

    @property
    def du(self) -> int:
        return self.U.shape[2]

    def valid(self) -> np.ndarray:
        """``(N, T)`` bool: transition t of sample i is real (``t < terminated_at[i]``), not the
        padding that holds a terminated episode's last state."""
        return np.arange(self.T)[None, :] < self.terminated_at[:, None]

    def mean_cost(self) -> float:
        """Monte Carlo estimate of the expected total cost, NaN/inf counted as +inf (worst)."""
        totals = self.costs.sum(axis=1)
        totals = np.where(np.isfinite(totals), totals, np.inf)
        return float(np.mean(totals))

    def mean_cost_se(self) -> float:
        """Standard error of :meth:`mean_cost`: ``std(totals, ddof=1) / sqrt(N)``; 0 for one
        trajectory (no estimate), inf when a total is not finite."""
        totals = self.costs.sum(axis=1)
        if len(totals) < 2:
            return 0.0
        if not np.all(np.isfinite(totals)):
            return float("inf")
        return float(np.std(totals, ddof=1) / np.sqrt(len(totals)))
