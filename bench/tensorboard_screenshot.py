"""A GPS and a SAC run side by side in one TensorBoard, as a screenshot for the docs.

    .venv/bin/python bench/tensorboard_screenshot.py [--sac-steps 4000]

1. Trains ``gps-sumo train --algo gps --scenario junction --steps 1000`` and ``--algo sac
   --steps N --set sac.eval_every=1000`` (so SAC has several points), both with
   ``--tensorboard DIR`` (a temporary folder), one after the other.
2. Starts ``tensorboard --logdir DIR`` on a free local port and takes a screenshot of its
   scalars page (no smoothing) filtered to ``cost_mean`` and ``success_rate`` with headless
   Chromium (software GL: SwiftShader)
   (``apt-get install chromium``), into ``docs/images/tensorboard_gps_sac.png``; the scalars
   it shows are read back from the event files and stored beside it
   (``tensorboard_gps_sac.json``), so the picture's numbers are checkable.
"""

from __future__ import annotations

import argparse
import json
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PNG = REPO / "docs" / "images" / "tensorboard_gps_sac.png"
TAGS = "^cost_mean$|^success_rate$"


def train(algo: str, steps: int, board: Path, out: Path, *extra: str) -> Path:
    cmd = [sys.executable, "-m", "gps_sumo.cli", "train", "--algo", algo, "--scenario",
           "junction", "--steps", str(steps), "--out", str(out), "--tensorboard", str(board),
           *extra]
    done = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return Path(done.stdout.strip().splitlines()[-1])


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def scalars(board: Path) -> dict[str, dict[str, list[list[float]]]]:
    """``{run: {tag: [[env_steps, value], ...]}}`` of the event files under ``board``."""
    from tensorboard.backend.event_processing.event_multiplexer import EventMultiplexer

    mux = EventMultiplexer(size_guidance={"scalars": 0})
    mux.AddRunsFromDirectory(str(board))
    mux.Reload()
    return {run: {tag: [[e.step, round(e.value, 4)] for e in mux.Scalars(run, tag)]
                  for tag in TAGS.replace("^", "").replace("$", "").split("|")}
            for run in sorted(mux.Runs())}


def screenshot(board: Path, png: Path) -> None:
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        sys.exit("needs headless Chromium: apt-get install chromium")
    port = free_port()
    server = subprocess.Popen([sys.executable, "-m", "tensorboard.main", "--logdir", str(board),
                               "--port", str(port), "--host", "127.0.0.1"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        url = f"http://127.0.0.1:{port}"
        for _ in range(120):
            try:
                urllib.request.urlopen(f"{url}/data/runs", timeout=1).read()
                break
            except OSError:
                time.sleep(0.5)
        png.parent.mkdir(parents=True, exist_ok=True)
        subprocess.run([browser, "--headless", "--no-sandbox", "--use-angle=swiftshader",
                        "--enable-unsafe-swiftshader",
                        "--hide-scrollbars", "--window-size=1200,490",
                        "--run-all-compositor-stages-before-draw",
                        "--virtual-time-budget=60000", f"--screenshot={png}",
                        f"{url}/?darkMode=false#scalars&_smoothingWeight=0&tagFilter="
                        f"{urllib.parse.quote(TAGS)}"],
                       check=True, capture_output=True, timeout=180)
    finally:
        server.terminate()
        server.wait(timeout=30)
    print(png)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sac-steps", type=int, default=4000)
    parser.add_argument("--board", type=Path, help="keep the runs and events in this folder "
                        "(trains only when it has no events yet)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        board = (args.board or Path(tmp)) / "board"
        if not any(board.rglob("events.out.tfevents.*")):
            out = board.parent / "runs"
            train("gps", 1000, board, out)
            train("sac", args.sac_steps, board, out, "--set", "sac.eval_every=1000")
        screenshot(board, PNG)
        PNG.with_suffix(".json").write_text(json.dumps(
            {"command": f"python bench/tensorboard_screenshot.py --sac-steps {args.sac_steps}",
             "scalars": scalars(board)}, indent=2) + "\n")


if __name__ == "__main__":
    main()
