"""``gps-sumo eval`` (``--video`` too) / ``replay`` on a tiny real GPS run (Straight, 100 env
steps)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from xml.etree import ElementTree as ET

import numpy as np
import pytest
import yaml

import gps_sumo.experiment.evaluate
from gps_sumo.cli import main
from gps_sumo.envs.rollout import evaluation_starts
from gps_sumo.experiment.config import load_run_config
from gps_sumo.experiment.evaluate import evaluate_run, load_run_policy, policy_act_for
from gps_sumo.experiment.intervals import wilson_interval
from gps_sumo.experiment.metrics import read_metrics
from gps_sumo.experiment.replay import vtypes_path
from gps_sumo.experiment.run_folder import BEST_POLICY_FILE, load_run_file

pytestmark = pytest.mark.sumo


@pytest.fixture(scope="module")
def gps_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A GPS run trained in a subprocess (one round: a policy.npz exists)."""
    out_root = tmp_path_factory.mktemp("runs")
    out = subprocess.run([sys.executable, "-m", "gps_sumo.cli", "train", "--algo", "gps",
                          "--steps", "100", "--set", "eval.episodes=1", "--out", str(out_root)],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    return Path(out.stdout.strip().splitlines()[-1])


def test_eval_is_deterministic_and_depends_on_the_seed(gps_run: Path) -> None:
    a = evaluate_run(gps_run, 2, 7_000_000)
    b = evaluate_run(gps_run, 2, 7_000_000)
    c = evaluate_run(gps_run, 2, 7_000_001)
    assert a == b
    assert a["cost_mean"] != c["cost_mean"]
    assert a["algo"] == "gps" and a["scenario"] == "straight" and a["obstacle"] is False
    assert a["episodes"] == 2 and a["episodes_per_condition"] == 2 and a["held_out"] is True
    assert len(a["per_condition_cost"]) == 1
    for key in ("success_rate", "collision_rate", "offroad_rate"):
        assert 0.0 <= a[key] <= 1.0
    assert evaluate_run(gps_run, 1, 100_000)["held_out"] is False  # the training eval seed
    intervals = a["intervals"]
    assert set(intervals) == {"cost_mean", "success_rate", "collision_rate", "offroad_rate",
                              "red_light_rate", "failed_to_yield_rate", "lane_change_rate",
                              "driving_score"}  # no overtake rate without the obstacle
    for key, (low, high) in intervals.items():
        assert low <= a[key] <= high, key
    assert intervals["collision_rate"] == list(wilson_interval(round(2 * a["collision_rate"]), 2))
    assert set(a["infractions"]) == {"collision_obstacle", "collision_blocker",
                                     "collision_traffic", "collision_rear_end", "collision_side",
                                     "collision_oncoming", "offroad", "red_light",
                                     "failed_to_yield"}
    assert a["infractions"]["offroad"] == round(2 * a["offroad_rate"])
    assert a["infractions"]["red_light"] == round(2 * a["red_light_rate"]) == 0  # no signal
    assert a["infractions"]["failed_to_yield"] == a["failed_to_yield_rate"] == 0  # no give-way


def test_eval_defaults_to_100_episodes_per_scenario(gps_run: Path) -> None:
    result = evaluate_run(gps_run, None, 7_000_000)
    assert result["episodes"] == result["episodes_per_condition"] == 100  # one condition
    assert result["per_condition_cost"] == [result["cost_mean"]]
    low, high = result["intervals"]["collision_rate"]
    assert high < 0.05 if result["collision_rate"] == 0.0 else low < result["collision_rate"]


def test_eval_cli_prints_json(gps_run: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["eval", str(gps_run), "--episodes", "1", "--seed", "5"]) == 0
    out = capsys.readouterr().out
    assert yaml.safe_load(out)["eval_seed"] == 5  # JSON is YAML


def direct_frames(run: Path, seed: int, k: int) -> list[np.ndarray]:
    """The frames of evaluation episode ``k`` drawn directly: reset, then after every step."""
    config, payload = load_run_policy(run)
    env = config.make_env(render_mode="rgb_array")
    try:
        condition, reset_seed = evaluation_starts(env.num_conditions, 2, seed)[k]
        act = policy_act_for(config, payload, env)(condition)
        _, info = env.reset(seed=reset_seed, options={"condition": condition})
        frames, t, done = [env.render()], 0, False
        while not done:
            u = np.clip(np.asarray(act(t, info["obs_raw"]), dtype=float), -1.0, 1.0)
            _, _, terminated, truncated, info = env.step(u)
            frames.append(env.render())
            t += 1
            done = terminated or truncated
    finally:
        env.close()
    return frames


def test_eval_video_records_every_episode_and_changes_no_number(
        gps_run: Path, tmp_path: Path) -> None:
    pytest.importorskip("moviepy", reason="the 'video' extra (moviepy) is not installed")
    iio = pytest.importorskip("imageio.v3", reason="the 'video' extra (imageio) is not installed")
    plain = evaluate_run(gps_run, 2, 7_000_000)
    recorded = evaluate_run(gps_run, 2, 7_000_000, video=tmp_path / "videos")
    videos = recorded.pop("videos")
    assert recorded == plain
    assert videos == [str(tmp_path / "videos" / f"gps-straight-episode-{k}.mp4") for k in (0, 1)]
    for k, path in enumerate(videos):
        decoded = iio.imread(path)
        want = direct_frames(gps_run, 7_000_000, k)
        # moviepy's MP4 may drop the last frame; H.264 is lossy: compare with a tolerance
        assert len(want) - 1 <= len(decoded) <= len(want)
        assert decoded.shape[1:] == want[0].shape
        for j in (0, len(decoded) // 2, len(decoded) - 1):
            err = np.abs(decoded[j].astype(float) - want[j].astype(float)).mean()
            other = np.abs(decoded[j].astype(float) - want[-1 - j].astype(float)).mean()
            assert err < 1.5 and (j == len(want) - 1 - j or err < other), (path, j, err, other)


def test_eval_video_without_moviepy_is_a_one_line_error(
        gps_run: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setitem(sys.modules, "moviepy", None)  # import moviepy -> ImportError
    _one_line_error(capsys, ["eval", str(gps_run), "--episodes", "1", "--video",
                             str(tmp_path / "v")], "pip install 'gps-sumo[video]'")
    assert not (tmp_path / "v").exists()
    (tmp_path / "file").write_text("x")
    monkeypatch.delitem(sys.modules, "moviepy")
    _one_line_error(capsys, ["eval", str(gps_run), "--video", str(tmp_path / "file")],
                    "not a folder")
    assert gps_sumo.experiment.evaluate.POLICY_FILE == "policy.npz"


def _one_line_error(capsys: pytest.CaptureFixture[str], argv: list[str], match: str) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.count("\n") == 1, err
    assert err.startswith("gps-sumo: error: ") and match in err, err


def test_eval_bad_run_paths_give_one_line_errors(tmp_path: Path, gps_run: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    _one_line_error(capsys, ["eval", str(tmp_path / "missing")], "does not exist")
    _one_line_error(capsys, ["eval", str(tmp_path)], "not a run folder")
    no_policy = tmp_path / "run"
    no_policy.mkdir()
    (no_policy / "config.yaml").write_text((gps_run / "config.yaml").read_text())
    _one_line_error(capsys, ["eval", str(no_policy)], "no policy.npz")
    (no_policy / "policy.npz").write_bytes(b"not a state file")
    _one_line_error(capsys, ["eval", str(no_policy)], "not a gps-sumo state file")
    _one_line_error(capsys, ["eval", str(gps_run), "--episodes", "0"], "--episodes")


def test_replay_records_an_fcd_trace_with_the_ego(gps_run: Path, tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    fcd = tmp_path / "trace.xml"
    assert main(["replay", str(gps_run), "--fcd", str(fcd), "--seed", "3"]) == 0
    assert capsys.readouterr().out.strip() == str(fcd)
    root = ET.parse(fcd).getroot()
    assert root.tag == "fcd-export"
    ego = [v for ts in root.iter("timestep") for v in ts.iter("vehicle") if v.get("id") == "ego"]
    assert len(ego) >= 10
    assert {"x", "y", "angle", "speed", "lane", "pos", "posLat", "type"} <= set(ego[0].attrib)
    types = {t.get("id") for t in ET.parse(vtypes_path(fcd)).getroot().iter("vType")}
    used = {v.get("type") for v in root.iter("vehicle")}
    assert used <= types  # the trace can be replayed with --device.fcd-replay.files


def test_replay_errors(gps_run: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                       capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    _one_line_error(capsys, ["replay", str(gps_run)], "xvfb-run -a")
    _one_line_error(capsys, ["replay", str(gps_run), "--condition", "3", "--fcd",
                             str(tmp_path / "t.xml")], "--condition")
    # --fcd into a folder that does not exist yet creates it
    assert main(["replay", str(gps_run), "--fcd", str(tmp_path / "new" / "t.xml")]) == 0
    assert (tmp_path / "new" / "t.xml").is_file()
    assert (tmp_path / "new" / "t.vtypes.xml").is_file()


@pytest.mark.sumo
def test_the_best_round_is_exported_and_eval_says_which_policy_it_used(tmp_path: Path) -> None:
    """A run whose curve goes down and up again (junction with the obstacle, seed 1: best at
    round 2 of 4): ``policy_best.npz`` holds the round with the lowest training-evaluation
    cost, and evaluated on the training starts it gives exactly that row's cost, while
    ``--policy local`` gives the last row's."""
    out = subprocess.run([sys.executable, "-m", "gps_sumo.cli", "train", "--algo", "gps",
                          "--scenario", "junction", "--obstacle", "--steps", "800", "--seed",
                          "1", "--set", "eval.episodes=2", "--set", "gps.global_policy=false",
                          "--out", str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    run = Path(out.stdout.strip().splitlines()[-1])
    costs = read_metrics(run / "metrics.csv")["cost_mean"]
    best = int(np.argmin(costs))
    assert 0 < best < len(costs) - 1, costs  # the case this test is about
    saved = load_run_file(run, BEST_POLICY_FILE)
    assert saved["round"] == best and saved["train_eval_cost"] == costs[best]
    config = load_run_config(run)
    at_best = evaluate_run(run, config.eval.episodes, config.eval.seed, policy="best")
    last = evaluate_run(run, config.eval.episodes, config.eval.seed)
    assert at_best["cost_mean"] == costs[best] and last["cost_mean"] == costs[-1]
    assert at_best["policy"] == "best" and at_best["policy_round"] == best
    assert "policy" not in last  # the default, the last round's policy.npz
