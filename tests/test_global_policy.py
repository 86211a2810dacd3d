"""The distilled global policy recovers a known linear controller and respects the weights."""

from __future__ import annotations

from typing import Any

import numpy as np

from gps_sumo.nn.global_policy import GlobalPolicy, GlobalPolicyConfig


def test_recovers_a_linear_controller_from_its_actions() -> None:
    rng = np.random.default_rng(0)
    K = np.array([[0.0, 0.0, -0.25], [-0.3, -1.2, 0.0]])
    k = np.array([2.0, 0.0])
    X = rng.normal([0.0, 0.0, 8.0], [0.5, 0.1, 1.0], size=(800, 3))
    U = X @ K.T + k
    P = np.broadcast_to(np.eye(2), (800, 2, 2))
    policy = GlobalPolicy(3, 2, GlobalPolicyConfig(epochs=150, seed=1))
    loss = policy.fit(X, U, P)
    X_test = rng.normal([0.0, 0.0, 8.0], [0.5, 0.1, 1.0], size=(100, 3))
    pred = np.array([policy.act(x) for x in X_test])
    err = np.abs(pred - (X_test @ K.T + k))
    assert loss < 1e-3
    assert err.max() < 0.05


def test_precision_weighting_follows_the_confident_controller() -> None:
    # Two controllers disagree on the same states; the one with 100x precision wins.
    rng = np.random.default_rng(1)
    X = rng.normal(size=(400, 3))
    X2 = np.concatenate([X, X])
    U = np.concatenate([np.full((400, 2), 1.0), np.full((400, 2), -1.0)])
    P = np.concatenate([np.broadcast_to(100 * np.eye(2), (400, 2, 2)),
                        np.broadcast_to(np.eye(2), (400, 2, 2))])
    policy = GlobalPolicy(3, 2, GlobalPolicyConfig(epochs=400, batch_size=800, learning_rate=3e-3))
    policy.fit(X2, U, P)
    expected = (100 * 1.0 + 1 * -1.0) / 101  # weighted mean of the targets
    pred = np.array([policy.act(x) for x in X[:50]])
    np.testing.assert_allclose(pred, expected, atol=0.05)


def test_state_round_trip_is_exact() -> None:
    rng = np.random.default_rng(2)
    X = rng.normal(size=(100, 3))
    policy = GlobalPolicy(3, 2, GlobalPolicyConfig(epochs=5))
    policy.fit(X, X[:, :2], np.broadcast_to(np.eye(2), (100, 2, 2)))
    clone = GlobalPolicy.from_state(policy.state_dict())
    for x in X[:10]:
        np.testing.assert_array_equal(policy.act(x), clone.act(x))


def test_adam_matches_torch_adam_bit_for_bit() -> None:
    import torch
    from torch import nn

    from gps_sumo.nn.adam import Adam

    def train(make_opt: Any) -> list[torch.Tensor]:
        torch.manual_seed(3)
        net = nn.Sequential(nn.Linear(3, 16), nn.Tanh(), nn.Linear(16, 2)).double()
        opt = make_opt(net.parameters())
        gen = torch.Generator().manual_seed(4)
        x = torch.randn(64, 3, generator=gen, dtype=torch.float64)
        y = torch.randn(64, 2, generator=gen, dtype=torch.float64)
        for _ in range(300):
            loss = ((net(x) - y) ** 2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
        return [p.detach().clone() for p in net.parameters()]

    ours = train(lambda ps: Adam(ps, lr=1e-2, weight_decay=1e-3))
    theirs = train(lambda ps: torch.optim.Adam(ps, lr=1e-2, weight_decay=1e-3))
    for a, b in zip(ours, theirs, strict=True):
        assert torch.equal(a, b)
    assert not torch.equal(ours[0], train(lambda ps: Adam(ps, lr=1e-2))[0])  # decay matters
