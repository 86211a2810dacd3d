"""stable-baselines3's standard paths on the registered ids, as a new user writes them:
``make_vec_env`` (Subproc with the defaults, which ask for ``render_mode="rgb_array"``, and
Dummy), ``Monitor``, ``evaluate_policy``, ``VecNormalize``, ``EvalCallback`` and the
``is_success`` info SB3 logs success rates from; short PPO and SAC runs (tiny budgets).

Ground truth: episodes run in this process by a plain :class:`DrivingEnv` with the seeds SB3
gives its workers (``seed + rank``, later resets unseeded). One SUMO per process: every env
made here in-process is closed before the next one starts.

SubprocVecEnv's workers (forkserver) re-import the main *script*, whose ``import gps_sumo``
registers the ids; under pytest (or in a notebook) the main module is not ours, so the
in-process tests name the ids ``"gps_sumo:gps_sumo/..."`` (gymnasium imports the module first)
and the make_vec_env snippet of docs/howto/gymnasium_sb3.md runs as a script in a subprocess.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

import gps_sumo  # noqa: F401  (registers the gymnasium ids)
from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.sim.render import FRAME_SIZE

pytestmark = [pytest.mark.sumo, pytest.mark.slow]
REPO = Path(__file__).resolve().parents[1]
SNIPPET = """
import numpy as np
import gps_sumo
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import SubprocVecEnv

if __name__ == "__main__":
    venv = make_vec_env("gps_sumo/Junction-v0", n_envs=2, vec_env_cls=SubprocVecEnv)
    obs = venv.reset()
    frames = venv.get_images()
    venv.step(np.zeros((2, 2), dtype=np.float32))
    print(venv.render_mode, obs.shape, [f.shape for f in frames])
    venv.close()
"""


class ZeroPolicy:
    """Anything with SB3's ``predict``: always ``[0, 0]`` (coast straight on)."""

    def predict(self, obs: np.ndarray, state: object = None, episode_start: object = None,
                deterministic: bool = True) -> tuple[np.ndarray, None]:
        return np.zeros((len(obs), 2), dtype=np.float32), None


def direct_returns(scenario: str, seed: int, episodes: int) -> tuple[list[float], list[int]]:
    """Returns and lengths of zero-action episodes: the first reset seeded, then unseeded."""
    env = DrivingEnv(scenario)
    returns, lengths = [], []
    try:
        for k in range(episodes):
            env.reset(seed=seed if k == 0 else None)
            total, steps, done = 0.0, 0, False
            while not done:
                _, reward, terminated, truncated, _ = env.step(np.zeros(2))
                total += reward
                steps += 1
                done = terminated or truncated
            returns.append(total)
            lengths.append(steps)
    finally:
        env.close()
    return returns, lengths


def test_the_readme_snippet_runs_as_a_script(tmp_path: Path) -> None:
    script = tmp_path / "snippet.py"
    script.write_text(textwrap.dedent(SNIPPET))
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          timeout=120, cwd=tmp_path, env={"PYTHONPATH": str(REPO), "PATH": ""})
    assert done.returncode == 0, done.stderr[-2000:]
    w, h = FRAME_SIZE
    frames = f"[({h}, {w}, 3), ({h}, {w}, 3)]"
    assert done.stdout.strip().splitlines()[-1] == f"rgb_array (2, 3) {frames}"


def test_evaluate_policy_matches_direct_episodes() -> None:
    venv = make_vec_env("gps_sumo:gps_sumo/Junction-v0", n_envs=1, vec_env_cls=SubprocVecEnv,
                        seed=7, env_kwargs={"render_mode": None})
    try:
        returns, lengths = evaluate_policy(ZeroPolicy(), venv, n_eval_episodes=3,
                                           return_episode_rewards=True)
    finally:
        venv.close()
    want_returns, want_lengths = direct_returns("junction", 7, 3)
    assert lengths == want_lengths
    np.testing.assert_allclose(returns, want_returns, rtol=1e-6)  # Monitor rounds to 1e-6


def test_ppo_with_vecnormalize_and_evalcallback_logs_success(tmp_path) -> None:
    train = VecNormalize(make_vec_env("gps_sumo:gps_sumo/Straight-v0", n_envs=2,
                                      vec_env_cls=SubprocVecEnv, seed=0))
    evaluation = VecNormalize(make_vec_env("gps_sumo:gps_sumo/Straight-v0", n_envs=1,
                                           vec_env_cls=SubprocVecEnv, seed=100),
                              training=False, norm_reward=False)
    try:
        callback = EvalCallback(evaluation, n_eval_episodes=2, eval_freq=32,
                                log_path=str(tmp_path), verbose=0)
        model = PPO("MlpPolicy", train, n_steps=32, batch_size=32, n_epochs=1, seed=0,
                    policy_kwargs={"net_arch": [16]}, device="cpu")
        model.learn(total_timesteps=64, callback=callback)
        assert model.num_timesteps == 64
        # one evaluation (at 64 steps), whose successes SB3 read from info["is_success"]
        assert np.array(callback.evaluations_successes).shape == (1, 2)
        stored = np.load(tmp_path / "evaluations.npz")
        assert stored["successes"].shape == (1, 2)
        assert set(np.unique(stored["successes"])) <= {0.0, 1.0}
    finally:
        train.close()
        evaluation.close()


def test_sac_on_a_dummy_vec_env_logs_episodes_and_success() -> None:
    venv = make_vec_env("gps_sumo/Straight-v0", n_envs=1, vec_env_cls=DummyVecEnv, seed=0,
                        env_kwargs={"render_mode": None})
    try:
        model = SAC("MlpPolicy", venv, learning_starts=20, batch_size=16, seed=0,
                    policy_kwargs={"net_arch": [16]}, device="cpu")
        model.learn(total_timesteps=150)
        finished = len(model.ep_info_buffer)
        assert finished >= 2  # episodes last at most sim.horizon (50) steps
        assert len(model.ep_success_buffer) == finished
        mean, _ = evaluate_policy(model, venv, n_eval_episodes=1)
        assert np.isfinite(mean)
    finally:
        venv.close()
