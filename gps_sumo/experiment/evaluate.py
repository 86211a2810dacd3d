"""``gps-sumo eval RUN``: the saved policy of a run on held-out starts, as a JSON-able summary.

The run's ``config.yaml`` rebuilds the env (scenario, obstacle, ``env`` overrides) and its
``policy.npz`` the policy, which acts with its mean (GPS/CEM: ``u_t = K_t x + k_t``) or
deterministic (SAC: ``tanh`` of the actor's mean) action from
``evaluation_starts(num_conditions, episodes, seed)``. Use a ``seed`` other than the run's
``eval.seed`` (the training-time evaluation starts): the CLI default, 7_000_000, is; the summary
says whether the starts were ``held_out``. Same run + episodes + seed -> the same numbers.

``success_rate`` is the fraction of episodes without a collision and without leaving the road.
The scenario horizons (``sim.horizon``) end BEFORE the end of the route by design, so a success
means "reached the horizon (or the route end) without incident", not "arrived".

``policy="global"`` (``gps-sumo eval RUN --policy global``) evaluates GPS's global network,
``RUN/global_policy.pt`` (:func:`gps_sumo.nn.global_policy.load_global_policy`), instead of the
default ``"local"`` policy of ``policy.npz``: one network for every condition, acting on the
observation alone. A run without that file (CEM, SAC, ``gps.global_policy: false``) is a
one-line error.

**Zero-shot** (``gps-sumo eval RUN --policy global --scenario FOLDER [--obstacle]``; a SAC
run's own policy, a network too, without ``--policy global``): the run's network on another
scenario (a built-in name or a folder, with ``--set`` scenario
overrides), its inputs matched by feature name (:mod:`gps_sumo.envs.feature_map`): a feature
the road lacks reads its "none" value, and the JSON names them (``filled_features``). When the
road's own observation (``observation: auto``) lacks a feature that has no "none" value (the
preview's heading ahead, say), the env takes the first layout that has them, else it is a
one-line error. The run's own ``env`` overrides are for its own roads and are not applied.

``video`` (``gps-sumo eval RUN --video DIR``) records every evaluation episode as
``DIR/<algo>-<scenario>-episode-<k>.mp4`` through ``gymnasium.wrappers.RecordVideo`` on the
``rgb_array`` frames (the ``video`` extra: moviepy + imageio-ffmpeg); drawing frames changes no
trajectory, so the numbers are those of a run without it.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from gps_sumo.envs.rollout import ActFn, evaluate, evaluation_starts
from gps_sumo.errors import GpsSumoError
from gps_sumo.experiment.config import RunConfig, load_run_config
from gps_sumo.experiment.intervals import default_episodes_per_condition, evaluation_intervals
from gps_sumo.experiment.run_folder import (
    BEST_POLICY_FILE,
    CONFIG_FILE,
    GLOBAL_POLICY_FILE,
    LEGACY_FILES,
    POLICY_FILE,
    load_run_file,
)

POLICY_CHOICES = ("local", "best", "global")
# the file each local choice reads: the last round's controllers, or the best round's
LOCAL_POLICY_FILES = {"local": POLICY_FILE, "best": BEST_POLICY_FILE}
HELD_OUT_SEED = 7_000_000  # the default starts of gps-sumo eval: never a training-time start


def load_run_policy(run_dir: Path, policy: str = "local") -> tuple[RunConfig, dict[str, Any]]:
    """``(config, policy payload)`` of a run folder; GpsSumoError (one line) if it is not a run
    folder, has no policy yet, or the policy file is unreadable. ``policy="global"`` reads no
    ``policy.npz`` (the payload is ``{}``: the network is ``global_policy.pt``); ``"best"``
    reads ``policy_best.npz``, the best round's (by the training evaluation). The payload's
    ``algo`` (the learner that wrote it) is checked: a ``config.yaml`` that names another one
    gives a warning, and the policy file's own learner reads and labels it
    (:func:`payload_algo`)."""
    run_dir = Path(run_dir)
    config = load_run_config(run_dir)
    if policy == "global":
        return config, {}
    name = LOCAL_POLICY_FILES.get(policy, POLICY_FILE)
    path = run_dir / name
    if not path.is_file() and not (run_dir / LEGACY_FILES.get(name, name)).is_file():
        raise GpsSumoError(f"{run_dir}: no {name} yet" + (
            " (the run has not finished its first learning round)" if policy == "local" else
            " (written by runs since gps-sumo exports the best round; use --policy local)"))
    payload = load_run_file(run_dir, name)
    if not isinstance(payload, dict) or "kind" not in payload:
        raise GpsSumoError(f"{path}: not a policy file (no 'kind')")
    algo = payload_algo(config, payload, path)
    if algo != config.algo:
        print(f"gps-sumo: warning: {run_dir / CONFIG_FILE} says algo {config.algo!r}, but "
              f"{path} was written by {algo!r}: evaluated and labelled as {algo!r}",
              file=sys.stderr)
    return config, payload


def payload_algo(config: RunConfig, payload: Mapping[str, Any], path: Path) -> str:
    """The learner that wrote a policy payload (its ``algo``; ``config.algo`` when absent)."""
    from gps_sumo.learners import TRAINERS

    algo = payload.get("algo", config.algo)
    if algo not in TRAINERS:
        raise GpsSumoError(f"{path}: written by an unknown learner {algo!r}")
    return str(algo)


def policy_act_for(config: RunConfig, payload: Mapping[str, Any], env: Any
                   ) -> Callable[[int], ActFn]:
    """``act_for(condition) -> act(t, x_raw) -> u`` of a run's policy payload on ``env`` (the
    learner that wrote it reads it: ``TRAINERS[payload's algo].act_for_payload``)."""
    from gps_sumo.learners import TRAINERS

    return TRAINERS[payload_algo(config, payload, Path(POLICY_FILE))].act_for_payload(payload,
                                                                                    env)


def global_policy_file(run_dir: Path) -> Path:
    """``RUN/global_policy.pt``; a one-line GpsSumoError if the run has none."""
    path = Path(run_dir) / GLOBAL_POLICY_FILE
    if not path.is_file():
        raise GpsSumoError(f"{run_dir}: no {GLOBAL_POLICY_FILE} (this run has no global "
                           "network: only GPS with gps.global_policy on writes one); use "
                           "--policy local")
    return path


def check_policy_choice(run_dir: Path, policy: str) -> None:
    """One-line errors for a bad ``--policy`` (before SUMO starts)."""
    if policy not in POLICY_CHOICES:
        raise GpsSumoError(f"--policy: one of {', '.join(POLICY_CHOICES)}, got {policy!r}")
    if policy == "global":
        global_policy_file(run_dir)


def global_act_for(run_dir: Path, env: Any, zero_shot: bool = False) -> Callable[[int], ActFn]:
    """``act_for`` of the run's ``global_policy.pt`` (the same network for every condition),
    checked against the env's observation layout (the run's own env: the same names in the same
    order; ``zero_shot``: matched by name, :meth:`DeployedGlobalPolicy.inputs_from`); one-line
    GpsSumoError without it."""
    from gps_sumo.nn.global_policy import load_global_policy

    path = global_policy_file(run_dir)
    policy = load_global_policy(path)
    names = tuple(env.layout.names)
    if not zero_shot:
        if policy.observation_names != names:
            raise GpsSumoError(f"{path}: the network expects observations "
                               f"{list(policy.observation_names)}, the run's env gives "
                               f"{list(names)}")
        return lambda condition: (lambda t, x: policy.act(x))
    acts = [policy.on_env(env, k) for k in range(len(env.specs))]
    return lambda condition: (lambda t, x, act=acts[env.conditions[condition].scenario_index]:
                              act(x))


def zero_shot_env(names: Sequence[str], scenario: str, obstacle: bool,
                  overrides: Mapping[str, Any] | None = None, **kwargs: Any) -> Any:
    """The env of a zero-shot evaluation of a policy on features ``names``: ``scenario``
    (``obstacle``, ``overrides``) with an observation that gives every one of them that has no
    "none" value (the scenario's own when it does; see the module docstring); one-line
    GpsSumoError otherwise."""
    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.envs.feature_map import FeatureMap, fillable, layouts_with

    overrides = dict(overrides or {})
    env = DrivingEnv(scenario=scenario, obstacle=obstacle, config=overrides, **kwargs)
    needs = [name for name in names if name not in env.layout and not fillable(name)]
    kinds = layouts_with(needs, env.obstacle)
    if needs and "observation" not in overrides and kinds:
        env.close()
        env = DrivingEnv(scenario=scenario, obstacle=obstacle,
                         config={**overrides, "observation": kinds[0]}, **kwargs)
    try:
        for params in env.cost_params:  # a one-line error now, not mid-evaluation
            FeatureMap.build(names, env.layout, params.v_ref, what="the policy")
    except GpsSumoError:
        env.close()
        raise
    return env


def policy_feature_names(run_dir: Path, config: RunConfig, payload: Mapping[str, Any],
                         network: Any = None) -> tuple[str, ...]:
    """The features a run's policy acts on, for another road: those of ``network`` (its loaded
    ``global_policy.pt``, for ``--policy global``), else of a learner's payload whose policy is
    a network on the observation (``drives_any_road``: SAC); a one-line GpsSumoError for
    per-condition controllers."""
    from gps_sumo.learners import TRAINERS

    if network is not None:
        return tuple(network.observation_names)
    algo = payload_algo(config, payload, Path(POLICY_FILE))
    if not getattr(TRAINERS[algo], "drives_any_road", False):
        raise GpsSumoError(f"--scenario: {algo}'s policy is one controller per start condition "
                           "of its own roads; only a network drives another road (GPS: "
                           "--policy global)")
    names = payload.get("observation_names")
    if names is None:
        raise GpsSumoError(f"{run_dir}: its {algo} policy file names no observation features "
                           "(written before gps-sumo stored them): it cannot drive another "
                           "road")
    return tuple(str(n) for n in names)


def run_act_for(run_dir: Path, config: RunConfig, payload: Mapping[str, Any], env: Any,
                policy: str = "local", zero_shot: bool = False) -> Callable[[int], ActFn]:
    """``act_for`` of the run's ``policy``: "local" (``policy.npz``, per condition) or
    "global" (``global_policy.pt``; ``zero_shot``: on another scenario's env)."""
    check_policy_choice(run_dir, policy)
    if policy == "global":
        return global_act_for(run_dir, env, zero_shot)
    return policy_act_for(config, payload, env)


def evaluate_run(run_dir: Path, episodes: int | None, seed: int,
                 video: Path | None = None, policy: str = "local", scenario: str | None = None,
                 obstacle: bool = False, overrides: Mapping[str, Any] | None = None
                 ) -> dict[str, Any]:
    """Evaluate a run's saved policy on ``episodes`` held-out starts per condition (None: enough
    for at least 100 per scenario, :func:`default_episodes_per_condition`); with ``scenario``,
    the run's network zero-shot on that scenario (``obstacle``, ``overrides``: the module
    docstring), the JSON's ``scenario``/``obstacle`` then that road's, with ``trained_on``,
    ``zero_shot`` and ``filled_features``.

    Returns ``{run, algo, scenario, obstacle, env_steps, eval_seed, held_out,
    episodes_per_condition[, policy (when "global")], episodes, cost_mean, cost_std,
    success_rate, collision_rate, offroad_rate, per_condition_cost, lane_change_rate,
    overtake_rate, intervals}`` (``episodes`` in total; ``env_steps`` of the saved policy when
    the file records it, else null; ``intervals``: 95% Wilson intervals of the rates and a
    bootstrap interval of ``cost_mean``, :func:`evaluation_intervals`), plus ``videos`` (the
    MP4 paths) with ``video``.
    """
    if episodes is not None and (isinstance(episodes, bool) or not isinstance(episodes, int)
                                 or episodes < 1):
        raise GpsSumoError(f"--episodes: must be a positive integer, got {episodes!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise GpsSumoError(f"--seed: must be a non-negative integer, got {seed!r}")
    if scenario is None and (obstacle or overrides):
        raise GpsSumoError("--obstacle and --set go with --scenario (the run's own scenario "
                           "is evaluated as it trained)")
    check_policy_choice(run_dir, policy)
    config, payload = load_run_policy(run_dir, policy)
    network = None  # the run's global_policy.pt, read once here
    if policy == "global":
        from gps_sumo.nn.global_policy import load_global_policy

        network = load_global_policy(global_policy_file(run_dir))
    global_meta: dict[str, Any] = {} if network is None else network.meta
    # the features a zero-shot policy reads (on the run's own scenario: None, checked as it is)
    names = (None if scenario is None
             else policy_feature_names(run_dir, config, payload, network))
    algo = (payload_algo(config, payload, Path(POLICY_FILE)) if policy != "global"
            else str(global_meta.get("algo", "gps")))  # only GPS writes the network
    # saved warm-ups (sim.reset) of these starts' own, so held-out starts share none with training
    render_mode = None if video is None else "rgb_array"
    if scenario is None:
        env = config.make_env(render_mode=render_mode,
                              bank_seed=seed if seed != config.eval.seed else config.seed)
    else:  # another road: its starts share nothing with training's
        assert names is not None
        env = zero_shot_env(names, scenario, obstacle, overrides, render_mode=render_mode,
                            bank_seed=seed)
    recorder = None
    try:
        act_for = run_act_for(run_dir, config, payload, env, policy, scenario is not None)
        if episodes is None:
            episodes = default_episodes_per_condition(
                [cond.scenario_index for cond in env.conditions])
        starts = evaluation_starts(env.num_conditions, episodes, seed)
        if video is not None:
            recorder = _recorder(env, Path(video), f"{algo}-{config.scenario_label}")
        summary, _ = evaluate(env if recorder is None else recorder, act_for, starts)
        if recorder is not None:
            recorder.close()  # writes the last video
    except OSError as exc:  # the video folder: full disk, file too large, read-only, ...
        if video is None:
            raise
        raise GpsSumoError(f"--video {video}: cannot write the videos ({exc.strerror or exc})"
                           ) from None
    finally:
        if recorder is not None:
            with contextlib.suppress(Exception):  # closed above unless it failed
                recorder.close()
        env.close()
    env_steps = payload.get("env_steps") if policy != "global" else global_meta.get("env_steps")
    zero_shot = {} if names is None else {
        "trained_on": {"scenario": config.scenario, "obstacle": config.obstacle},
        "zero_shot": True, "observation": env.observation_kind,
        "filled_features": filled_features(names, env)}
    return {
        "run": str(run_dir),
        "algo": algo,
        "scenario": config.scenario if scenario is None else scenario,
        "obstacle": config.obstacle if scenario is None else bool(obstacle),
        **zero_shot,
        "env_steps": None if env_steps is None else int(env_steps),
        "eval_seed": seed,
        "held_out": seed != config.eval.seed or scenario is not None,
        "episodes_per_condition": episodes,
        **({} if policy == "local" else {"policy": policy}),
        **({} if policy != "best" else {"policy_round": int(payload["round"]),
                                        "policy_train_eval_cost": payload["train_eval_cost"]}),
        **summary.as_dict(),
        "intervals": evaluation_intervals(summary),
        **({} if recorder is None else {"videos": [
            str(Path(video) / f"{recorder.name_prefix}-episode-{k}.mp4")
            for k in range(summary.episodes)]}),
    }


def filled_features(names: Sequence[str], env: Any) -> dict[str, dict[str, float]]:
    """Per scenario of ``env``, the features of ``names`` it reads as constants (zero-shot)."""
    from gps_sumo.envs.feature_map import FeatureMap

    return {spec.name: FeatureMap.build(names, env.layout, params.v_ref).filled
            for spec, params in zip(env.specs, env.cost_params, strict=True)}


def _recorder(env: Any, folder: Path, prefix: str) -> Any:
    """``RecordVideo`` of every episode of ``env`` into ``folder``; a one-line error without
    moviepy (the ``video`` extra) or when ``folder`` is a file."""
    import gymnasium as gym

    if folder.exists() and not folder.is_dir():
        raise GpsSumoError(f"--video {folder}: exists and is not a folder")
    existing = next(p for p in (folder, *folder.absolute().parents) if p.exists())
    if not existing.is_dir() or not os.access(existing, os.W_OK | os.X_OK):
        raise GpsSumoError(f"--video {folder}: cannot write there ({existing} is "
                           f"{'not a folder' if not existing.is_dir() else 'not writable'})")
    try:
        import moviepy  # noqa: F401  (RecordVideo's writer)
    except ImportError as exc:
        raise GpsSumoError(f"--video: needs moviepy ({exc}); install the extra: "
                           "pip install 'gps-sumo[video]'") from exc
    return gym.wrappers.RecordVideo(env, str(folder), episode_trigger=lambda _: True,
                                    name_prefix=prefix, disable_logger=True)
