"""A global neural-network policy distilled from GPS's local controllers (torch, CPU).

The paper's optional supervised step: after each GPS iteration, a time-invariant MLP
``u = f(x)`` is regressed onto the local linear-Gaussian controllers' mean actions
``K_t x + k_t`` at the visited states, each residual weighted by the controller's precision
``C_t^{-1}`` (confident controllers pull harder), as in cbfinn/gps's policy optimisation. States are
kept in a buffer and re-labelled by the *current* controllers every iteration.

It sees only the observation (no time index, no curvature preview), so on the turns it can only
react; the gap to the local controllers is reported, not hidden.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from gps_sumo.errors import ConfigError
from gps_sumo.nn.adam import Adam


@dataclass(frozen=True)
class GlobalPolicyConfig:
    """MLP size and the regression's optimiser settings."""

    hidden: tuple[int, ...] = (64, 64)
    epochs: int = 200
    batch_size: int = 256
    learning_rate: float = 1e-3
    weight_decay: float = 1e-5
    seed: int = 0

    def __post_init__(self) -> None:
        if self.epochs < 1 or self.batch_size < 1 or self.learning_rate <= 0:
            raise ConfigError("global_policy: epochs, batch_size and learning_rate must be > 0")


class GlobalPolicy:
    """MLP ``(dx,) -> (du,)`` with input standardisation, fitted by precision-weighted MSE."""

    def __init__(self, dx: int, du: int, config: GlobalPolicyConfig | None = None) -> None:
        self.dx, self.du = dx, du
        self.config = config or GlobalPolicyConfig()
        torch.manual_seed(self.config.seed)
        layers: list[nn.Module] = []
        width = dx
        for h in self.config.hidden:
            layers += [nn.Linear(width, h), nn.Tanh()]
            width = h
        layers.append(nn.Linear(width, du))
        self.net = nn.Sequential(*layers).double()
        self.x_mean = np.zeros(dx)
        self.x_std = np.ones(dx)
        self._generator = torch.Generator().manual_seed(self.config.seed)

    def fit(self, X: np.ndarray, U: np.ndarray, precision: np.ndarray) -> float:
        """Regress on ``X (n, dx)``, targets ``U (n, du)``, weights ``precision (n, du, du)``;
        returns the final weighted loss (mean over points)."""
        X = np.asarray(X, dtype=float)
        if len(X) == 0:
            raise ConfigError("global_policy: no training points")
        self.x_mean = X.mean(axis=0)
        self.x_std = np.maximum(X.std(axis=0), 1e-3)
        xs = torch.from_numpy((X - self.x_mean) / self.x_std)
        us = torch.from_numpy(np.asarray(U, dtype=float))
        # normalise the weights so the loss scale does not depend on the controllers' variance
        P = np.asarray(precision, dtype=float)
        P = P / max(float(np.mean(np.trace(P, axis1=1, axis2=2))) / self.du, 1e-12)
        ps = torch.from_numpy(P)
        opt = Adam(self.net.parameters(), lr=self.config.learning_rate,
                   weight_decay=self.config.weight_decay)
        n = len(xs)
        threads = torch.get_num_threads()
        torch.set_num_threads(1)  # a tiny MLP: threads only add overhead (restored below)
        try:
            self._train(xs, us, ps, opt, n)
        finally:
            torch.set_num_threads(threads)
        with torch.no_grad():
            r = self.net(xs) - us
            return float(torch.einsum("ni,nij,nj->n", r, ps, r).mean())

    def _train(self, xs: torch.Tensor, us: torch.Tensor, ps: torch.Tensor,
               opt: Adam, n: int) -> None:
        for _ in range(self.config.epochs):
            order = torch.randperm(n, generator=self._generator)
            for start in range(0, n, self.config.batch_size):
                idx = order[start:start + self.config.batch_size]
                r = self.net(xs[idx]) - us[idx]
                loss = torch.einsum("ni,nij,nj->n", r, ps[idx], r).mean()
                opt.zero_grad()
                loss.backward()
                opt.step()

    def act(self, x: np.ndarray) -> np.ndarray:
        """Action ``(du,)`` for one observation ``x (dx,)``."""
        z = torch.from_numpy((np.asarray(x, dtype=float) - self.x_mean) / self.x_std)
        with torch.no_grad():
            return self.net(z[None])[0].numpy()

    def state_dict(self) -> dict[str, object]:
        """Plain picklable state."""
        return {"dx": self.dx, "du": self.du, "config": self.config,
                "weights": {k: v.clone() for k, v in self.net.state_dict().items()},
                "x_mean": self.x_mean, "x_std": self.x_std,
                "generator": self._generator.get_state()}

    @classmethod
    def from_state(cls, state: dict[str, object]) -> GlobalPolicy:
        """Inverse of :meth:`state_dict`."""
        obj = cls(int(state["dx"]), int(state["du"]), state["config"])  # type: ignore[arg-type]
        obj.net.load_state_dict(state["weights"])  # type: ignore[arg-type]
        obj.x_mean = np.asarray(state["x_mean"])
        obj.x_std = np.asarray(state["x_std"])
        obj._generator.set_state(state["generator"])  # type: ignore[arg-type]
        return obj
