"""Cross-entropy method (CEM) over a flat parameter vector, the paper's derivative-free baseline.

Each generation samples ``population`` parameter vectors from a diagonal Gaussian, evaluates
each with one rollout (the paper: 4 trajectories per update), keeps the lowest-cost
``n_elite = max(1, floor(elite_frac * population))`` samples and refits the Gaussian to them:

    mean <- alpha * elite_mean + (1 - alpha) * mean
    std  <- max(alpha * elite_std + (1 - alpha) * std, min_std)

Scores are COSTS (lower is better). A NaN, +/-inf or ``None`` score ranks as the WORST sample,
never the best, and such samples are never used as elites: if fewer samples than ``n_elite``
have a finite cost only the finite ones are fitted, and if none has, the distribution is left
unchanged for that generation (the generation still counts).

``keep_elite``: when true, :meth:`CEM.ask` replaces the last sample of the population by the
best sample of the previous generation, so it is *re-evaluated* together with the new samples
(still ``population`` rollouts per update) rather than trusted with a stale, possibly lucky,
cost. The best sample therefore survives as long as it keeps winning fresh rollouts.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from gps_sumo.errors import ConfigError
from gps_sumo.sections import check_in

__all__ = ["CEM", "CEMConfig", "CEMHistory", "rank_costs", "run_cem"]


@dataclass(frozen=True)
class CEMConfig:
    """CEM hyper-parameters; ``smoothing`` is alpha in the update rule of the module docstring."""

    population: int = 4  # samples (one rollout each) per generation
    elite_frac: float = 0.5  # share of the population refitted to (at least one)
    # In the normalised search space of gps_sumo.learners.cem.CEMParameterisation a unit moves
    # the action by ~1 (of [-1, 1]): start at 0.1, floor 0.02, and re-evaluate the best (4
    # samples are few).
    init_std: float = 0.1
    min_std: float = 0.02  # floor of the search distribution's std
    smoothing: float = 0.8  # alpha: weight of the elites in the mean and std update
    keep_elite: bool = True  # re-evaluate the last generation's best in the next one
    seed: int = 0

    def __post_init__(self) -> None:
        if not isinstance(self.population, int | np.integer):
            raise ConfigError(f"cem.population: must be an integer, got {self.population!r}")
        check_in("cem.population", self.population, 1, 100_000)
        check_in("cem.elite_frac", self.elite_frac, 0.0, 1.0, lo_open=True)
        # the search space is normalised: a unit of z moves the action by ~1 of [-1, 1]
        check_in("cem.init_std", self.init_std, 0.0, 100.0, lo_open=True)
        check_in("cem.min_std", self.min_std, 0.0, 100.0)
        check_in("cem.smoothing", self.smoothing, 0.0, 1.0, lo_open=True)
        if self.keep_elite and self.population < 2:
            raise ConfigError("cem.keep_elite: needs cem.population >= 2")

    @property
    def n_elite(self) -> int:
        """Number of elites per generation: ``max(1, floor(elite_frac * population))``."""
        return elite_count(self.population, self.elite_frac)


def elite_count(n: int, elite_frac: float) -> int:
    """``max(1, floor(elite_frac * n))`` (a tiny epsilon guards against 0.5*4 = 1.999...)."""
    return max(1, min(n, int(np.floor(elite_frac * n + 1e-9))))


def rank_costs(scores: Sequence[float | None] | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sort order of costs, best first, with NaN/inf/None LAST.

    ``scores (n,)`` -> ``order (n,)`` (indices, best first), ``finite (n,)`` (bool).

    Ties keep their input order (stable sort), so the ranking is deterministic.
    """
    costs = np.array([np.nan if s is None else s for s in scores], dtype=float).reshape(-1)
    finite = np.isfinite(costs)
    key = np.where(finite, costs, np.inf)
    # Lexicographic: all finite before all non-finite, then by cost.
    order = np.lexsort((key, ~finite))
    return order, finite


@dataclass(frozen=True)
class CEMHistory:
    """What :func:`run_cem` saw.

    ``means, stds (iterations + 1, P)`` (row 0 is the start), ``scores (iterations, population)``.
    """

    means: np.ndarray
    stds: np.ndarray
    scores: np.ndarray
    best_params: np.ndarray
    best_score: float


class CEM:
    """Diagonal-Gaussian CEM with an ask/tell interface.

    ``mean0 (P,)``; ``std0 (P,)``, a float, or ``None`` for ``config.init_std``.
    """

    def __init__(
        self,
        config: CEMConfig,
        mean0: np.ndarray | Sequence[float],
        std0: np.ndarray | Sequence[float] | float | None = None,
    ) -> None:
        self.config = config
        mean = np.array(mean0, dtype=float).reshape(-1)
        if mean.size == 0 or not np.all(np.isfinite(mean)):
            raise ConfigError("cem.mean0: must be a non-empty vector of finite numbers")
        std_in = config.init_std if std0 is None else std0
        std = np.broadcast_to(np.asarray(std_in, dtype=float), mean.shape).copy()
        if not (np.all(np.isfinite(std)) and np.all(std > 0)):
            raise ConfigError(f"cem.std0: must be positive and finite, shape {mean.shape}")
        self._mean = mean
        self._std = np.maximum(std, config.min_std)
        self.iteration = 0
        self._best_params: np.ndarray | None = None
        self._best_score = float("inf")
        self._last_elite: np.ndarray | None = None
        self._rng = np.random.default_rng(config.seed)

    # ----------------------------------------------------------------------------- properties
    @property
    def n_params(self) -> int:
        """P, the length of the parameter vector."""
        return self._mean.size

    @property
    def mean(self) -> np.ndarray:
        """Current distribution mean ``(P,)`` (a copy)."""
        return self._mean.copy()

    @property
    def std(self) -> np.ndarray:
        """Current per-parameter standard deviation ``(P,)`` (a copy), always >= ``min_std``."""
        return self._std.copy()

    @property
    def best_params(self) -> np.ndarray | None:
        """Lowest-cost sample ever evaluated ``(P,)``, or None before the first finite cost."""
        return None if self._best_params is None else self._best_params.copy()

    @property
    def best_score(self) -> float:
        """Cost of :attr:`best_params` (``inf`` before the first finite cost)."""
        return self._best_score

    # ----------------------------------------------------------------------------- ask / tell
    def ask(self, rng: np.random.Generator | None = None) -> np.ndarray:
        """Sample a generation ``(population, P)``; ``rng=None`` uses the seeded internal one."""
        rng = self._rng if rng is None else rng
        pop = self.config.population
        samples = self._mean + self._std * rng.standard_normal((pop, self.n_params))
        if self.config.keep_elite and self._last_elite is not None:
            samples[-1] = self._last_elite
        return samples

    def tell(
        self,
        params: np.ndarray,
        scores: Sequence[float | None] | np.ndarray,
    ) -> np.ndarray:
        """Refit to the elites of ``params (n, P)`` given their COSTS ``scores (n,)``.

        Returns the indices of the elites used (best first; empty if no cost was finite).
        """
        params = np.asarray(params, dtype=float)
        if params.ndim != 2 or params.shape[1] != self.n_params:
            raise ValueError(f"params must have shape (n, {self.n_params}), got {params.shape}")
        order, finite = rank_costs(scores)
        if order.size != params.shape[0]:
            raise ValueError(f"got {params.shape[0]} parameter rows but {order.size} scores")
        costs = np.array([np.nan if s is None else s for s in scores], dtype=float).reshape(-1)
        self.iteration += 1
        n_elite = min(elite_count(params.shape[0], self.config.elite_frac), int(finite.sum()))
        elite_idx = order[:n_elite]
        if n_elite == 0:
            self._last_elite = None
            return elite_idx
        elites = params[elite_idx]
        best = elite_idx[0]
        self._last_elite = params[best].copy()
        if costs[best] < self._best_score:
            self._best_score = float(costs[best])
            self._best_params = params[best].copy()
        alpha = self.config.smoothing
        self._mean = alpha * elites.mean(axis=0) + (1.0 - alpha) * self._mean
        std = alpha * elites.std(axis=0) + (1.0 - alpha) * self._std
        self._std = np.maximum(std, self.config.min_std)
        return elite_idx

    # ----------------------------------------------------------------------------- checkpoints
    def state_dict(self) -> dict[str, Any]:
        """Plain-data snapshot (numpy arrays, numbers, the RNG state dict) for checkpoints."""
        return {
            "mean": self._mean.copy(),
            "std": self._std.copy(),
            "iteration": int(self.iteration),
            "best_params": None if self._best_params is None else self._best_params.copy(),
            "best_score": float(self._best_score),
            "last_elite": None if self._last_elite is None else self._last_elite.copy(),
            "rng_state": self._rng.bit_generator.state,
        }

    @classmethod
    def from_state(cls, config: CEMConfig, state: dict[str, Any]) -> CEM:
        """Rebuild a :class:`CEM` from :meth:`state_dict`; continues exactly where it stopped."""
        try:
            cem = cls(config, state["mean"], np.maximum(state["std"], 1e-300))
            cem._std = np.array(state["std"], dtype=float)
            cem.iteration = int(state["iteration"])
            bp = state["best_params"]
            cem._best_params = None if bp is None else np.array(bp, dtype=float)
            cem._best_score = float(state["best_score"])
            le = state["last_elite"]
            cem._last_elite = None if le is None else np.array(le, dtype=float)
            cem._rng.bit_generator.state = state["rng_state"]
        except KeyError as exc:
            raise ConfigError(f"cem checkpoint: missing key {exc.args[0]!r}") from None
        if cem._std.shape != cem._mean.shape:
            raise ConfigError("cem checkpoint: 'std' and 'mean' have different shapes")
        return cem


def run_cem(
    objective: Callable[[np.ndarray], float],
    config: CEMConfig,
    mean0: np.ndarray | Sequence[float],
    std0: np.ndarray | Sequence[float] | float | None,
    iterations: int,
    rng: np.random.Generator | None = None,
) -> CEMHistory:
    """Minimise ``objective(params (P,)) -> cost`` for ``iterations`` generations (tests, toys).

    ``rng=None`` uses the CEM's internal generator seeded by ``config.seed``.
    """
    cem = CEM(config, mean0, std0)
    means, stds, all_scores = [cem.mean], [cem.std], []
    for _ in range(iterations):
        params = cem.ask(rng)
        scores = np.array([objective(p) for p in params], dtype=float)
        cem.tell(params, scores)
        means.append(cem.mean)
        stds.append(cem.std)
        all_scores.append(scores)
    best = cem.best_params
    return CEMHistory(
        means=np.array(means),
        stds=np.array(stds),
        scores=np.array(all_scores).reshape(iterations, config.population),
        best_params=cem.mean if best is None else best,
        best_score=cem.best_score,
    )
