"""The ``rgb_array`` frame of docs/howto/gymnasium_sb3.md and the recorded video of one GPS
evaluation episode.

    .venv/bin/python bench/render_media.py [--run RUN]

1. ``docs/images/rgb_array_junction.png``: the frame ``env.render()`` returns on
   ``gps_sumo/JunctionObstacle-v0`` (``render_mode="rgb_array"``, reset seed 3, condition 0)
   after 46 steps of the lane-keeping PD controller: the ego (red) entering the right turn, the
   obstacle (blue) ahead on the exit, background traffic (white), the reference path (yellow).
2. ``docs/videos/gps_junction_eval.mp4``: ``gps-sumo eval RUN --episodes 1 --video DIR`` of a
   GPS junction run (``--run``; by default one is trained first with ``gps-sumo train --algo
   gps --scenario junction --steps 1000`` into a temporary folder), and the eval JSON beside it
   (``gps_junction_eval.json``: the episode's cost and outcome).

Needs the ``video`` extra (moviepy, imageio-ffmpeg).
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

import gps_sumo  # noqa: F401  (registers the ids)
from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.experiment.evaluate import evaluate_run

REPO = Path(__file__).resolve().parents[1]
FRAME = REPO / "docs" / "images" / "rgb_array_junction.png"
VIDEO = REPO / "docs" / "videos" / "gps_junction_eval.mp4"


def write_frame(path: Path) -> None:
    env = DrivingEnv("junction", obstacle=True, render_mode="rgb_array")
    try:
        obs, _ = env.reset(seed=3, options={"condition": 0})
        for _ in range(46):
            u = [-0.25 * (obs[2] - 7.0), -0.3 * obs[0] - 1.5 * obs[1]]
            obs, *_ = env.step(np.array(u))
        frame = env.render()
    finally:
        env.close()
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(frame).save(path, optimize=True)
    print(path, frame.shape)


def train_gps(out: Path) -> Path:
    done = subprocess.run([sys.executable, "-m", "gps_sumo.cli", "train", "--algo", "gps",
                           "--scenario", "junction", "--steps", "1000", "--out", str(out)],
                          capture_output=True, text=True, check=True)
    return Path(done.stdout.strip().splitlines()[-1])


def write_video(run: Path, path: Path) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        result = evaluate_run(run, 1, 7_000_000, video=Path(tmp) / "videos")
        (video,) = result.pop("videos")
        path.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(video, path)
    result["run"] = run.name
    result["video"] = str(path.relative_to(REPO))
    path.with_suffix(".json").write_text(json.dumps(result, indent=2) + "\n")
    print(path, f"cost {result['cost_mean']:.2f}, success {result['success_rate']}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run", type=Path, help="a GPS junction run folder (default: train one)")
    args = parser.parse_args()
    write_frame(FRAME)
    with tempfile.TemporaryDirectory() as tmp:
        run = args.run or train_gps(Path(tmp))
        write_video(run, VIDEO)


if __name__ == "__main__":
    main()
