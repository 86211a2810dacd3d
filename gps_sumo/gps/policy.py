"""Time-varying linear-Gaussian policy ``u_t ~ N(K_t x_t + k_t, cov_t)`` and a generic PD
initialisation (the driving one is :func:`gps_sumo.envs.controllers.driving_pd_policy`)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import cholesky, solve_triangular

from gps_sumo.errors import ConfigError


@dataclass(frozen=True, eq=False)
class LinearGaussianPolicy:
    """``K: (T, du, dx)``, ``k: (T, du)``, ``cov: (T, du, du)`` (symmetric positive definite).

    ``chol: (T, du, du)`` lower Cholesky factors and ``inv_cov: (T, du, du)`` are cached.
    """

    K: np.ndarray
    k: np.ndarray
    cov: np.ndarray
    chol: np.ndarray = field(init=False, repr=False, compare=False)
    inv_cov: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        K = np.array(self.K, dtype=float)
        k = np.array(self.k, dtype=float)
        cov = np.array(self.cov, dtype=float)
        if (
            K.ndim != 3
            or k.shape != K.shape[:2]
            or cov.shape != (K.shape[0], K.shape[1], K.shape[1])
        ):
            raise ConfigError(
                f"LinearGaussianPolicy: need K (T,du,dx), k (T,du), cov (T,du,du); "
                f"got {K.shape}, {k.shape}, {cov.shape}"
            )
        if not (np.all(np.isfinite(K)) and np.all(np.isfinite(k)) and np.all(np.isfinite(cov))):
            raise ConfigError("LinearGaussianPolicy: K, k and cov must be finite")
        cov = 0.5 * (cov + np.swapaxes(cov, 1, 2))
        T, du = k.shape
        chol = np.empty_like(cov)
        inv_cov = np.empty_like(cov)
        eye = np.eye(du)
        for t in range(T):
            try:
                chol[t] = cholesky(cov[t], lower=True)
            except np.linalg.LinAlgError as exc:
                raise ConfigError(
                    f"LinearGaussianPolicy: cov[{t}] is not positive definite"
                ) from exc
            linv = solve_triangular(chol[t], eye, lower=True)
            inv_cov[t] = linv.T @ linv
        for name, value in (("K", K), ("k", k), ("cov", cov), ("chol", chol), ("inv_cov", inv_cov)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    @property
    def T(self) -> int:  # noqa: N802
        return self.K.shape[0]

    @property
    def du(self) -> int:
        return self.K.shape[1]

    @property
    def dx(self) -> int:
        return self.K.shape[2]

    def __reduce__(self) -> tuple[object, tuple[object, ...]]:
        """Pickle keeping each array's memory layout: numpy picks its matrix-vector kernel by
        layout, and a policy built from CEM's parameter vector or the LQG solve is not
        C-ordered, so a C-ordered copy would act differently in the last bits (a worker process
        must act exactly as the learner's own policy)."""
        arrays = (self.K, self.k, self.cov, self.chol, self.inv_cov)
        return _restore_policy, tuple(_layout_state(a) for a in arrays)

    def mean_action(self, t: int, x: np.ndarray) -> np.ndarray:
        """Mean action ``(du,)`` at step t for state ``x (dx,)``."""
        return self.K[t] @ np.asarray(x, dtype=float) + self.k[t]

    def regression_targets(self, X: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Mean actions ``U (n, du)`` and precisions ``P (n, du, du)`` at states ``X (n, dx)``
        of time steps ``t (n,)``: what a global policy is regressed onto at those states."""
        return np.einsum("tij,tj->ti", self.K[t], X) + self.k[t], self.inv_cov[t]

    def act(self, t: int, x: np.ndarray, noise: np.ndarray | None = None) -> np.ndarray:
        """Action ``(du,)``: mean plus ``chol_t @ noise`` for standard-normal ``noise (du,)``."""
        u = self.mean_action(t, x)
        if noise is not None:
            u = u + self.chol[t] @ np.asarray(noise, dtype=float)
        return u

    def sample_noise(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """Standard-normal noise ``(n, T, du)`` for :meth:`act`."""
        return rng.standard_normal((n, self.T, self.du))

    def log_prob(self, t: int, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """``log pi_t(u|x)`` for ``x (..., dx)``, ``u (..., du)`` -> ``(...)``."""
        x = np.asarray(x, dtype=float)
        u = np.asarray(u, dtype=float)
        r = u - (x @ self.K[t].T + self.k[t])
        z = solve_triangular(self.chol[t], r.reshape(-1, self.du).T, lower=True).T
        logdet = 2.0 * np.sum(np.log(np.diag(self.chol[t])))
        lp = -0.5 * np.sum(z**2, axis=-1) - 0.5 * logdet - 0.5 * self.du * np.log(2 * np.pi)
        return lp.reshape(r.shape[:-1])

    def to_arrays(self) -> dict[str, np.ndarray]:
        """Arrays for ``np.savez``: keys ``K``, ``k``, ``cov``."""
        return {"K": np.array(self.K), "k": np.array(self.k), "cov": np.array(self.cov)}

    @classmethod
    def from_arrays(cls, arrays: dict[str, np.ndarray]) -> LinearGaussianPolicy:
        """Inverse of :meth:`to_arrays` (also accepts an ``np.load`` result)."""
        return cls(
            K=np.asarray(arrays["K"]), k=np.asarray(arrays["k"]), cov=np.asarray(arrays["cov"])
        )


def _layout_state(a: np.ndarray) -> tuple[np.ndarray, tuple[int, ...]]:
    """A dense array as ``(C-ordered data with its axes by decreasing stride, the axis order)``."""
    order = tuple(int(i) for i in np.argsort([-abs(s) for s in a.strides], kind="stable"))
    return np.ascontiguousarray(a.transpose(order)), order


def _restore_policy(*states: tuple[np.ndarray, tuple[int, ...]]) -> LinearGaussianPolicy:
    """Inverse of :meth:`LinearGaussianPolicy.__reduce__`: the same values and strides."""
    arrays = [data.transpose(np.argsort(order)) for data, order in states]
    policy = object.__new__(LinearGaussianPolicy)
    for name, value in zip(("K", "k", "cov", "chol", "inv_cov"), arrays, strict=True):
        value.setflags(write=False)
        object.__setattr__(policy, name, value)
    return policy


def pd_init(
    T: int, dx: int, du: int, gains: np.ndarray, variance: float, x_target: np.ndarray | None = None
) -> LinearGaussianPolicy:
    """PD-style initial policy ``u = -gains (x - x_target)`` with isotropic ``variance`` (du noise).

    ``gains: (du, dx)``, ``x_target: (dx,)`` (zeros if None). The paper initialises GPS with a PD
    controller of *large* variance so the first samples explore; the variance is in action units.
    """
    gains = np.asarray(gains, dtype=float)
    if gains.shape != (du, dx):
        raise ConfigError(f"pd_init: gains must be ({du}, {dx}), got {gains.shape}")
    if not (np.isfinite(variance) and variance > 0):
        raise ConfigError(f"pd_init: variance must be positive, got {variance!r}")
    x_target = np.zeros(dx) if x_target is None else np.asarray(x_target, dtype=float)
    K = np.broadcast_to(-gains, (T, du, dx))
    k = np.broadcast_to(gains @ x_target, (T, du))
    cov = np.broadcast_to(variance * np.eye(du), (T, du, du))
    return LinearGaussianPolicy(K=K, k=k, cov=cov)


def restrict_policy(policy: LinearGaussianPolicy, features: np.ndarray) -> LinearGaussianPolicy:
    """``policy`` on the state ``x[features]`` only: ``K[:, :, features]`` (the gains of the
    other features dropped), the same ``k`` and ``cov``; ``features (m,)`` indices."""
    return LinearGaussianPolicy(policy.K[:, :, features], policy.k, policy.cov)


def embed_policy(policy: LinearGaussianPolicy, features: np.ndarray, dx: int
                 ) -> LinearGaussianPolicy:
    """A policy of the state ``x[features]`` as one of the whole ``x (dx,)``: zero gains on
    the other features; the same ``k`` and ``cov``."""
    K = np.zeros((policy.T, policy.du, dx))
    K[:, :, features] = policy.K
    return LinearGaussianPolicy(K, policy.k, policy.cov)
