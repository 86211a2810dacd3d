"""Screenshots of a run's replay in sumo-gui, rendered offline from an FCD trace.

    python bench/render_replay.py RUN --name junction_turn --at 2.6 --ghosts 0.5
    python bench/render_replay.py --fcd trace.xml --name straight --at 3.0 --view track

1. Records one episode of the run's policy with ``gps-sumo replay RUN --fcd`` (headless
   libsumo; ``--condition``/``--seed`` as there) unless ``--fcd`` names an existing trace
   (its ``*.vtypes.xml`` must lie beside it).
2. Replays the trace in ``sumo-gui`` (``--device.fcd-replay.files``, "real world" scheme)
   through TraCI (``gps_sumo.sim.sumo.SumoSimulation``, the one door to SUMO), with a fixed
   view framing the ego's whole path (``--view path``, default) or one that follows the ego
   (``--view track``). A thin red line marks the path of the ego's
   centre; ``--ghosts DT`` adds the ego's outline every DT seconds (shows the turn's arc).
3. At each ``--at T`` (seconds since the ego's insertion; default three times spread over the
   episode) saves ``OUT/NAME_T.Ts.png``, or ``OUT/NAME.png`` for a single ``--at``
   (``--width`` px wide, cropped to the framing).

It also prints sanity checks of the trace: overlapping vehicle boxes (any pair), the ego's
largest |posLat| (SUMO's map-matching of the ego: its lateral offset from its lane's centre)
and the obstacle's position relative to the ego.

Without a DISPLAY it re-runs itself under ``xvfb-run -a`` (apt-get install xvfb).
``scripts/render_docs_images.sh`` regenerates ``docs/images/`` with this script.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
CANVAS = (1500, 1100)  # sumo-gui window size under Xvfb; the canvas is a bit smaller
XVFB_SCREEN = "1600x1200x24"
TRAIL_COLOR = (255, 40, 40, 200)
GHOST_COLOR = (255, 120, 120, 255)
MAX_PNG_BYTES = 300_000


@dataclass
class Trace:
    """An FCD trace: header facts and every vehicle's rows ``(t, x, y, angle_navi)``."""

    path: Path
    net_file: Path
    step_length: float
    rows: dict[str, list[tuple[float, float, float, float]]] = field(default_factory=dict)
    types: dict[str, str] = field(default_factory=dict)
    lanes: dict[str, list[str]] = field(default_factory=dict)
    pos_lat: dict[str, list[float]] = field(default_factory=dict)

    @property
    def ego(self) -> np.ndarray:
        return np.array(self.rows["ego"], dtype=float)

    def at(self, veh_id: str, t: float) -> tuple[float, float, float] | None:
        for tt, x, y, a in self.rows.get(veh_id, ()):
            if abs(tt - t) < 1e-6:
                return x, y, a
        return None


def parse_trace(path: Path) -> Trace:
    head = path.read_text(encoding="utf-8", errors="replace")[:6000]
    net = re.search(r'<net-file value="([^"]+)"', head)
    step = re.search(r'<step-length value="([^"]+)"', head)
    if net is None:
        sys.exit(f"{path}: no <net-file> in the header comment (not a gps-sumo FCD trace?)")
    trace = Trace(path, Path(net.group(1)), float(step.group(1)) if step else 0.1)
    for ts in ET.parse(path).getroot().iter("timestep"):
        t = round(float(ts.get("time")), 6)
        for v in ts.iter("vehicle"):
            vid = v.get("id")
            trace.rows.setdefault(vid, []).append(
                (t, float(v.get("x")), float(v.get("y")), float(v.get("angle"))))
            trace.types.setdefault(vid, v.get("type", "DEFAULT_VEHTYPE"))
            trace.lanes.setdefault(vid, []).append(v.get("lane", ""))
            trace.pos_lat.setdefault(vid, []).append(float(v.get("posLat", "nan")))
    if "ego" not in trace.rows:
        sys.exit(f"{path}: no vehicle 'ego' in the trace")
    return trace


def vtype_sizes(vtypes_file: Path) -> dict[str, tuple[float, float]]:
    sizes = {"DEFAULT_VEHTYPE": (5.0, 1.8)}
    for vt in ET.parse(vtypes_file).getroot().iter("vType"):
        sizes[vt.get("id")] = (float(vt.get("length", 5.0)), float(vt.get("width", 1.8)))
    return sizes


def box_of(x: float, y: float, angle: float, length: float, width: float
           ) -> tuple[float, float, float, float, float]:
    """SUMO front-bumper pose -> ``(cx, cy, heading, length, width)``."""
    from gps_sumo.sim.vehicle import box_from_front_bumper

    cx, cy, heading = box_from_front_bumper(x, y, angle, length)
    return float(cx), float(cy), float(heading), length, width


def outline(box: tuple[float, float, float, float, float]) -> list[tuple[float, float]]:
    from gps_sumo.sim.collision import box_corners

    corners = [tuple(map(float, c)) for c in box_corners(*box)]
    return [*corners, corners[0]]


def sanity_report(trace: Trace, sizes: dict[str, tuple[float, float]]) -> list[str]:
    """Overlapping boxes, the ego's lateral offsets and where the obstacle is."""
    from gps_sumo.sim.collision import boxes_overlap

    by_time: dict[float, list[tuple[str, tuple]]] = {}
    for vid, rows in trace.rows.items():
        size = sizes.get(trace.types[vid], sizes["DEFAULT_VEHTYPE"])
        for t, x, y, a in rows:
            by_time.setdefault(t, []).append((vid, box_of(x, y, a, *size)))
    overlaps: dict[tuple[str, str], list[float]] = {}
    for t, boxes in by_time.items():
        for i in range(len(boxes)):
            for j in range(i + 1, len(boxes)):
                a, b = boxes[i][1], boxes[j][1]
                if math.hypot(a[0] - b[0], a[1] - b[1]) < 0.5 * (math.hypot(a[3], a[4])
                                                                 + math.hypot(b[3], b[4])) \
                        and boxes_overlap(a, b):
                    overlaps.setdefault((boxes[i][0], boxes[j][0]), []).append(t)
    lines = []
    if overlaps:
        for (a, b), ts in sorted(overlaps.items(), key=lambda kv: kv[1][0]):
            lines.append(f"OVERLAP {a} / {b}: {len(ts)} steps, t={ts[0]:.1f}..{ts[-1]:.1f} s")
    else:
        lines.append("no overlapping vehicle boxes in the trace")
    ego = trace.ego
    pos_lat = np.array(trace.pos_lat["ego"])
    k = int(np.nanargmax(np.abs(pos_lat)))
    lines.append(f"ego: {len(ego)} rows, t={ego[0, 0]:.1f}..{ego[-1, 0]:.1f} s; max |posLat| "
                 f"{abs(pos_lat[k]):.2f} m at t={ego[k, 0]:.1f} on {trace.lanes['ego'][k]}; "
                 f"lanes {list(dict.fromkeys(trace.lanes['ego']))}")
    if "obstacle" in trace.rows:
        t0, x0, y0, _ = trace.rows["obstacle"][0]
        ego0 = trace.at("ego", t0)
        ego_times = [r[0] for r in trace.rows["ego"]]
        lane_e = trace.lanes["ego"][ego_times.index(t0)] if t0 in ego_times else "?"
        lane_o = trace.lanes["obstacle"][0]
        if ego0 is not None:
            h = math.radians(90.0 - ego0[2])
            ahead = (x0 - ego0[0]) * math.cos(h) + (y0 - ego0[1]) * math.sin(h)
            lines.append(f"obstacle at t={t0:.1f}: {ahead:.1f} m ahead of the ego (front "
                         f"bumpers), lane {lane_o} (ego {lane_e})")
    return lines


def framing(trace: Trace, margin: float, aspect: float,
            frame: tuple[float, float, float, float] | None = None
            ) -> tuple[float, float, float, float]:
    """Rectangle (x0, y0, x1, y1) around the ego's path (and the obstacle's while the ego is there)
    plus ``margin``, or ``frame``, widened to ``aspect``."""
    if frame is not None:
        x0, y0, x1, y1 = frame
        return _widen(x0, y0, x1, y1, aspect)
    pts = trace.ego[:, 1:3]
    if "obstacle" in trace.rows:  # keep the obstacle in the picture while the ego drives
        obstacle = np.array(trace.rows["obstacle"], dtype=float)
        t_end = trace.ego[-1, 0]
        pts = np.concatenate([pts, obstacle[obstacle[:, 0] <= t_end, 1:3]])
    x0, y0 = pts[:, 0].min() - margin, pts[:, 1].min() - margin
    x1, y1 = pts[:, 0].max() + margin, pts[:, 1].max() + margin
    return _widen(x0, y0, x1, y1, aspect)


def _widen(x0: float, y0: float, x1: float, y1: float, aspect: float
           ) -> tuple[float, float, float, float]:
    w, h = x1 - x0, y1 - y0
    if w / h < aspect:
        grow = 0.5 * (h * aspect - w)
        x0, x1 = x0 - grow, x1 + grow
    else:
        grow = 0.5 * (w / aspect - h)
        y0, y1 = y0 - grow, y1 + grow
    return x0, y0, x1, y1


def crop_to(png: Path, visible: tuple[tuple[float, float], tuple[float, float]],
            rect: tuple[float, float, float, float], width: int, out: Path) -> None:
    """Crop a canvas screenshot to world rectangle ``rect`` and scale it to ``width`` px."""
    from PIL import Image

    (vx0, vy0), (vx1, vy1) = visible
    with Image.open(png) as im:
        im = im.convert("RGB")
        cw, ch = im.size
        x0, y0, x1, y1 = rect
        box = (round((x0 - vx0) / (vx1 - vx0) * cw), round((vy1 - y1) / (vy1 - vy0) * ch),
               round((x1 - vx0) / (vx1 - vx0) * cw), round((vy1 - y0) / (vy1 - vy0) * ch))
        box = (max(box[0], 0), max(box[1], 0), min(box[2], cw), min(box[3], ch))
        im = im.crop(box)
        height = round(width * im.size[1] / im.size[0])
        im = im.resize((width, height), Image.LANCZOS)
        im.save(out, optimize=True)
        if out.stat().st_size > MAX_PNG_BYTES:  # flat colours: a palette loses nothing visible
            im.quantize(colors=128).save(out, optimize=True)


def record(args: argparse.Namespace, workdir: Path) -> Path:
    fcd = workdir / "trace.xml"
    cmd = [sys.executable, "-m", "gps_sumo.cli", "replay", str(args.run), "--fcd", str(fcd),
           "--condition", str(args.condition), "--seed", str(args.seed)]
    print("+", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True, cwd=REPO)
    return fcd


def render(args: argparse.Namespace, trace: Trace, vtypes: Path, sizes: dict) -> list[Path]:
    from gps_sumo.sim.sumo import SumoSimulation

    ego = trace.ego
    t_first, t_last = float(ego[0, 0]), float(ego[-1, 0])
    duration = t_last - t_first
    times = args.at or [round(duration * f, 1) for f in (0.2, 0.5, 0.8)]
    for t in times:
        if not 0.0 <= t <= duration:
            sys.exit(f"--at {t}: outside the ego's {duration:.1f} s in the trace")
    begin = max(t_first - 1.0, 0.0)
    options = ["-n", str(trace.net_file), "-a", str(vtypes),
               "--device.fcd-replay.files", str(trace.path), "--step-length",
               repr(trace.step_length), "--begin", repr(begin), "--end", repr(t_last + 1.0),
               "--start", "--quit-on-end", "--delay", "0", "--no-step-log", "true",
               "--no-warnings", "true", "--window-size", f"{CANVAS[0]},{CANVAS[1]}"]
    sim = SumoSimulation(backend="traci", gui=True)
    sim.start_with_options(options, str(trace.path))
    written = []
    try:
        sim.gui_scheme(args.scheme)
        aspect = args.aspect
        rect = framing(trace, args.margin, aspect, args.frame)
        if not args.no_trail:
            length = sizes[trace.types["ego"]][0]
            centres = [box_of(x, y, a, length, 1.0)[:2] for _, x, y, a in ego]
            sim.add_polygon("ego_trail", centres, TRAIL_COLOR, line_width=0.25)
        if args.ghosts > 0:
            size = sizes[trace.types["ego"]]
            every = max(1, round(args.ghosts / trace.step_length))
            for k in range(0, len(ego), every):
                _, x, y, a = ego[k]
                sim.add_polygon(f"ego_ghost_{k}", outline(box_of(x, y, a, *size)), GHOST_COLOR,
                                line_width=0.12)
        for t in sorted(times):
            target = round(t_first + t, 6)
            # the view shows the trace row of the previous step, and the picture is taken at
            # the next step: request it when the replayed ego is one row before the target
            while True:
                sim.step()
                if round(sim.time, 6) >= target - 1e-6:
                    break
            pos = sim.front_position("ego") if sim.has_vehicle("ego") else None
            if args.view == "track":
                x, y = pos if pos else trace.at("ego", target)[:2]
                half_w = args.radius
                rect = (x - half_w, y - half_w / aspect, x + half_w, y + half_w / aspect)
            sim.gui_set_boundary(*rect)
            raw = Path(args.tmp) / f"raw_{t:.1f}.png"
            sim.screenshot(raw)
            sim.step()  # the screenshot is taken now
            shown = sim.front_position("ego") if sim.has_vehicle("ego") else None
            visible = sim.gui_boundary()
            sim.step()  # make sure the file is flushed
            out = args.out / (f"{args.name}.png" if len(times) == 1 else
                              f"{args.name}_{t:.1f}s.png")
            crop_to(raw, visible, rect, args.width, out)
            match = _row_time(trace, shown)
            print(f"{out}: t={t:.1f} s after the ego's insertion (sim {target:.1f} s); ego drawn "
                  f"at {shown} = trace row t={match}; {out.stat().st_size // 1000} KB", flush=True)
            written.append(out)
    finally:
        sim.close()
    return written


def _row_time(trace: Trace, pos: tuple[float, float] | None) -> str:
    if pos is None:
        return "none"
    ego = trace.ego
    d = np.hypot(ego[:, 1] - pos[0], ego[:, 2] - pos[1])
    k = int(np.argmin(d))
    return f"{ego[k, 0] - ego[0, 0]:.1f} s (off by {d[k]:.2f} m)"


def _frame(text: str) -> tuple[float, float, float, float]:
    try:
        x0, y0, x1, y1 = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X0,Y0,X1,Y1, got {text!r}") from None
    if not (x1 > x0 and y1 > y0):
        raise argparse.ArgumentTypeError(f"expected X0 < X1 and Y0 < Y1, got {text!r}")
    return x0, y0, x1, y1


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run", nargs="?", type=Path, help="run folder (unless --fcd)")
    p.add_argument("--fcd", type=Path, help="an existing trace instead of recording one")
    p.add_argument("--condition", type=int, default=0)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, default=REPO / "docs" / "images")
    p.add_argument("--name", help="file name prefix (default: the trace's or run's name)")
    p.add_argument("--at", type=float, action="append",
                   help="seconds after the ego's insertion (repeatable)")
    p.add_argument("--view", choices=("path", "track"), default="path")
    p.add_argument("--margin", type=float, default=10.0, help="m around the ego's path")
    p.add_argument("--frame", type=_frame, help="X0,Y0,X1,Y1: the world rectangle to show "
                   "(widened to --aspect) instead of the ego's path plus --margin")
    p.add_argument("--radius", type=float, default=25.0, help="--view track: half width (m)")
    p.add_argument("--aspect", type=float, default=4 / 3, help="width / height of the image")
    p.add_argument("--width", type=int, default=800, help="image width in pixels")
    p.add_argument("--ghosts", type=float, default=0.0,
                   help="draw the ego's outline every this many seconds (0: none)")
    p.add_argument("--no-trail", action="store_true", help="no line along the ego's path")
    p.add_argument("--scheme", default="real world", help="sumo-gui colour scheme")
    p.add_argument("--keep-trace", type=Path, help="copy the recorded trace here")
    args = p.parse_args(argv)
    if args.run is None and args.fcd is None:
        p.error("give a run folder or --fcd TRACE")
    if not os.environ.get("DISPLAY"):
        xvfb = shutil.which("xvfb-run")
        if xvfb is None:
            sys.exit("no DISPLAY and no xvfb-run: apt-get install xvfb, or run with a display")
        cmd = [xvfb, "-a", "-s", f"-screen 0 {XVFB_SCREEN}", sys.executable,
               str(Path(__file__).resolve()), *(sys.argv[1:] if argv is None else argv)]
        return subprocess.call(cmd)
    args.out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="render_replay_") as tmp:
        args.tmp = tmp
        fcd = args.fcd.resolve() if args.fcd else record(args, Path(tmp))
        vtypes = fcd.with_name(fcd.stem + ".vtypes.xml")
        if not vtypes.is_file():
            sys.exit(f"{vtypes}: missing (gps-sumo replay --fcd writes it beside the trace)")
        if args.keep_trace:
            shutil.copy(fcd, args.keep_trace)
            shutil.copy(vtypes, args.keep_trace.with_name(args.keep_trace.stem + ".vtypes.xml"))
        trace = parse_trace(fcd)
        if args.name is None:
            args.name = trace.net_file.stem.replace(".net", "") if args.fcd is None else fcd.stem
        sizes = vtype_sizes(vtypes)
        for line in sanity_report(trace, sizes):
            print(line, flush=True)
        render(args, trace, vtypes, sizes)
    return 0


if __name__ == "__main__":
    sys.exit(main())
