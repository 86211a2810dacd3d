"""Adam with L2 weight decay, the same arithmetic as ``torch.optim.Adam`` on CPU, bit for bit.

``torch.optim.Adam(...)`` imports ``torch._dynamo`` on construction (its methods are wrapped by
``torch._disable_dynamo``), about 1.3 s of a 10 s ``gps-sumo train`` on this project's machines;
the distilled policy needs none of that. This is torch's single-tensor path
(``torch/optim/adam.py: _single_tensor_adam``, the one CPU tensors take: no amsgrad, no
maximize, no decoupled decay); ``tests/test_global_policy.py`` checks it against torch's.
"""

from __future__ import annotations

from collections.abc import Iterable

import torch


class Adam:
    """``step()`` / ``zero_grad()`` over ``params`` like ``torch.optim.Adam(params, lr,
    betas, eps, weight_decay)``."""

    def __init__(self, params: Iterable[torch.Tensor], lr: float = 1e-3,
                 betas: tuple[float, float] = (0.9, 0.999), eps: float = 1e-8,
                 weight_decay: float = 0.0) -> None:
        self.params = [p for p in params if p.requires_grad]
        self.lr, (self.beta1, self.beta2), self.eps = float(lr), map(float, betas), float(eps)
        self.weight_decay = float(weight_decay)
        self.steps = 0
        self.exp_avg = [torch.zeros_like(p, memory_format=torch.preserve_format)
                        for p in self.params]
        self.exp_avg_sq = [torch.zeros_like(p, memory_format=torch.preserve_format)
                           for p in self.params]
        # torch keeps each parameter's step count in a float32 tensor and reads it with .item()
        self._step_t = torch.tensor(0.0, dtype=torch.float32)

    def zero_grad(self) -> None:
        """Drop the gradients (``set_to_none=True``, torch's default)."""
        for p in self.params:
            p.grad = None

    @torch.no_grad()
    def step(self) -> None:
        """One Adam update of every parameter that has a gradient."""
        self._step_t += 1
        step = self._step_t.item()
        beta1, beta2, lr, eps = self.beta1, self.beta2, self.lr, self.eps
        bias_correction1 = 1 - beta1**step
        bias_correction2 = 1 - beta2**step
        step_size = lr / bias_correction1
        bias_correction2_sqrt = bias_correction2**0.5
        for p, exp_avg, exp_avg_sq in zip(self.params, self.exp_avg, self.exp_avg_sq,
                                          strict=True):
            grad = p.grad
            if grad is None:
                continue
            if self.weight_decay != 0:
                grad = grad.add(p, alpha=self.weight_decay)
            exp_avg.lerp_(grad, 1 - beta1)
            exp_avg_sq.mul_(beta2).addcmul_(grad, grad, value=1 - beta2)
            denom = (exp_avg_sq.sqrt() / bias_correction2_sqrt).add_(eps)
            p.addcdiv_(exp_avg, denom, value=-step_size)
