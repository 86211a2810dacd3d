"""Learning curves across seeds: discover run folders, aggregate, plot PNG + CSV.

One panel per scenario (``<scenario>[-obstacle]``), one line per algorithm: the across-seed
statistic (IQM or mean) of ``cost_mean`` with a 95% percentile-bootstrap band, against
env_steps on a LOG x-axis (env_steps <= 0 are not drawn but are kept in the CSV). The cost
axis is linear by default (costs may be negative or span orders of magnitude early on:
pass ``yscale='symlog'`` then). Uses matplotlib's Agg canvas directly, never pyplot, so it
does not change the global backend.

Curves are put on a common grid per (scenario, algorithm): the union of the runs' evaluation
env_steps (or, above ``max_grid`` points, ``max_grid`` log-spaced points), interpolated only
inside each run's range (see :func:`gps_sumo.experiment.stats.interpolate_curves`), so
``n_seeds`` can vary along a curve; it is written to the CSV.
"""

from __future__ import annotations

import csv
import io
import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from gps_sumo.errors import GpsSumoError
from gps_sumo.experiment.metrics import METRICS_FILE, read_metrics
from gps_sumo.experiment.run_folder import CONFIG_FILE, atomic_write_bytes, read_run_config_file
from gps_sumo.experiment.stats import bootstrap_ci, interpolate_curves, resolve_stat

__all__ = ["CSV_COLUMNS", "RunInfo", "discover_runs", "plot_learning_curves"]

CSV_COLUMNS = ("scenario", "algo", "env_steps", "stat", "ci_low", "ci_high", "n_seeds")


@dataclass(frozen=True)
class RunInfo:
    """One run folder: ``scenario``/``obstacle``/``algo``/``seed`` from its config.yaml.

    ``scenario`` is the config value's last path component (a name stays a name).
    """

    scenario: str
    obstacle: bool
    algo: str
    seed: int
    path: Path

    @property
    def label(self) -> str:
        """Panel name: ``<scenario>`` or ``<scenario>-obstacle``."""
        return f"{self.scenario}-obstacle" if self.obstacle else self.scenario


def _run_info(run_dir: Path) -> RunInfo:
    cfg = read_run_config_file(run_dir)
    where = run_dir / CONFIG_FILE
    for key in ("scenario", "algo", "seed"):
        if key not in cfg:
            raise GpsSumoError(f"{where}: missing key {key!r}")
    obstacle = cfg.get("obstacle", False)
    if not isinstance(obstacle, bool):
        raise GpsSumoError(f"{where}: key 'obstacle' must be true/false, got {obstacle!r}")
    seed = cfg["seed"]
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise GpsSumoError(f"{where}: key 'seed' must be an integer, got {seed!r}")
    # ``scenario`` may be a scenario folder path: the panel uses its last component.
    scenario = Path(str(cfg["scenario"])).name or str(cfg["scenario"])
    return RunInfo(scenario, obstacle, str(cfg["algo"]), seed, run_dir)


def discover_runs(paths: Iterable[Path], skipped: list[str] | None = None) -> list[RunInfo]:
    """All run folders (dirs holding metrics.csv AND config.yaml) at or below ``paths``.

    Sorted by (panel, algo, seed, path). GpsSumoError if a path does not exist or nothing
    is found, or if a run's config.yaml or metrics.csv is unreadable (not UTF-8, invalid YAML,
    a bad row); with ``skipped`` given, such a run is left out and its one-line error appended
    there instead, so one bad run does not stop the plot of a whole folder.
    """
    paths = [Path(p) for p in paths]
    found: dict[Path, RunInfo] = {}
    bad: dict[Path, str] = {}  # run folder -> why it is left out
    for root in paths:
        if not root.exists():
            raise GpsSumoError(f"{root}: no such file or folder")
        if root.is_file():
            root = root.parent
        candidates = [root / METRICS_FILE, *sorted(root.rglob(METRICS_FILE))]
        for metrics in candidates:
            run_dir = metrics.parent
            if metrics.is_file() and (run_dir / CONFIG_FILE).is_file():
                key = run_dir.resolve()
                if key in found or key in bad:
                    continue
                try:
                    found[key] = _run_info(run_dir)
                    read_metrics(metrics)
                except GpsSumoError as exc:
                    if skipped is None:
                        raise
                    found.pop(key, None)
                    bad[key] = str(exc)
    if skipped is not None:
        skipped.extend(bad.values())
    if not found:
        shown = ", ".join(str(p) for p in paths) or "(no paths)"
        why = f" (skipped {len(bad)}: {next(iter(bad.values()))})" if bad else ""
        raise GpsSumoError(f"no run folders (with {METRICS_FILE} and {CONFIG_FILE}) in "
                           f"{shown}{why}")
    return sorted(found.values(), key=lambda r: (r.label, r.algo, r.seed, str(r.path)))


def _dedupe_seeds(runs: list[RunInfo]) -> list[RunInfo]:
    """Keep one run per (panel, algo, seed): the last by folder name (newest timestamp)."""
    chosen: dict[tuple[str, str, int], RunInfo] = {}
    for r in sorted(runs, key=lambda r: r.path.name):
        key = (r.label, r.algo, r.seed)
        if key in chosen:
            warnings.warn(
                f"{r.label}/{r.algo} seed {r.seed}: several run folders, using {r.path}",
                stacklevel=3,
            )
        chosen[key] = r
    return list(chosen.values())


def _grid(curves: list[tuple[np.ndarray, np.ndarray]], max_grid: int) -> np.ndarray:
    steps = np.unique(np.concatenate([s for s, _ in curves]))
    steps = steps[np.isfinite(steps)]
    if steps.size <= max_grid:
        return steps
    pos = steps[steps > 0]
    lo = pos.min() if pos.size else 1.0
    grid = np.geomspace(lo, steps.max(), max_grid)
    return np.unique(np.concatenate([steps[steps <= 0], grid]))


def _fmt(x: float) -> str:
    return "nan" if np.isnan(x) else f"{x:.12g}"


def plot_learning_curves(
    runs: list[RunInfo],
    out_png: Path,
    stat: Literal["iqm", "mean"] = "iqm",
    *,
    ci: float = 0.95,
    n_boot: int = 2000,
    seed: int = 0,
    kind: Literal["linear", "step"] = "linear",
    yscale: Literal["linear", "symlog", "log"] = "linear",
    cost_column: str = "cost_mean",
    max_grid: int = 300,
    references: Mapping[str, Mapping[str, float]] | None = None,
    panel_order: Sequence[str] = (),
) -> Path:
    """Write ``out_png`` and ``<png stem>.csv`` beside it; returns the CSV path.

    CSV columns: :data:`CSV_COLUMNS` (``scenario`` is the panel name, with ``-obstacle``); one
    row per (panel, algo, grid point with >= 1 seed). The log x-axis cannot show env_steps = 0,
    so the initial policy's point is drawn at half the first positive step, at a tick labelled
    "0". ``references`` draws dashed horizontal lines, e.g. ``{"junction": {"oracle": 3.2}}``.
    Panels follow ``panel_order`` (names in it without runs are skipped), then the rest sorted.
    """
    if not runs:
        raise GpsSumoError("no runs to plot")
    out_png, out_csv = _outputs(Path(out_png))
    stat_fn = resolve_stat(stat)
    stat_name = stat if isinstance(stat, str) else getattr(stat, "__name__", "stat")
    runs = _dedupe_seeds(list(runs))
    rng = np.random.default_rng(seed)

    labels = {r.label for r in runs}
    panels = [p for p in dict.fromkeys(panel_order) if p in labels]
    panels += sorted(labels - set(panels))
    algos = sorted({r.algo for r in runs})
    colors = {a: f"C{i % 10}" for i, a in enumerate(algos)}
    rows: list[tuple[str, str, float, float, float, float, int]] = []
    ncols = min(3, len(panels))
    nrows = -(-len(panels) // ncols)
    fig = Figure(figsize=(5.0 * ncols, 3.8 * nrows), constrained_layout=True)
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=False).reshape(-1)
    all_steps = np.concatenate([read_metrics(r.path / METRICS_FILE)["env_steps"] for r in runs])
    positive = all_steps[all_steps > 0]
    x_zero = 0.5 * float(positive.min()) if positive.size else 1.0

    for ax, panel in zip(axes, panels, strict=False):
        for algo in algos:
            group = [r for r in runs if r.label == panel and r.algo == algo]
            curves = []
            for r in group:
                data = read_metrics(r.path / METRICS_FILE)
                if cost_column not in data:
                    raise GpsSumoError(f"{r.path / METRICS_FILE}: no column {cost_column!r}")
                if data["env_steps"].size:
                    curves.append((data["env_steps"], data[cost_column]))
            if not curves:
                continue
            grid = _grid(curves, max_grid)
            values = interpolate_curves(curves, grid, kind=kind)
            n = np.sum(~np.isnan(values), axis=0)
            keep = n >= 1
            grid, values, n = grid[keep], values[:, keep], n[keep]
            if grid.size == 0:
                continue
            centre = stat_fn(values, axis=0)
            low, high = bootstrap_ci(values, stat_fn, n_boot=n_boot, ci=ci, rng=rng)
            rows.extend(
                (panel, algo, g, c, lo, hi, int(k))
                for g, c, lo, hi, k in zip(grid, centre, low, high, n, strict=True)
            )
            x = np.where(grid > 0, grid, x_zero)
            shown = grid >= 0
            color = colors[algo]
            ax.plot(x[shown], centre[shown], color=color, label=f"{algo} (n={len(curves)})")
            ax.fill_between(x[shown], low[shown], high[shown], color=color, alpha=0.2, lw=0)
        for k, (name, value) in enumerate((references or {}).get(panel, {}).items()):
            ax.axhline(value, color="k", ls=("--", ":", "-.")[k % 3], lw=1.0,
                       label=f"{name} ({value:.3g})")
        ax.set_xscale("log")
        ax.axvline(x_zero, color="0.6", lw=0.5)
        ticks = [t for t in ax.get_xticks() if t > x_zero * 1.5]
        ax.set_xticks([x_zero, *ticks], ["0", *[f"{t:g}" for t in ticks]])
        ax.set_xlim(x_zero / 1.3, float(all_steps.max()) * 1.3)
        ax.set_yscale(yscale)
        ax.set_title(panel)
        ax.set_xlabel("environment steps")
        ax.set_ylabel(f"{cost_column} ({stat_name.upper()}, {ci:.0%} CI)")
        ax.grid(True, which="both", alpha=0.3)
        if ax.has_data():
            ax.legend(loc="best", fontsize="small")
    for ax in axes[len(panels) :]:
        ax.set_visible(False)
    if not rows:
        raise GpsSumoError("no metrics rows to plot: every run's metrics.csv is empty")
    fig.suptitle(f"Learning curves: {stat_name.upper()} over seeds, {ci:.0%} bootstrap CI")

    image = io.BytesIO()
    fig.savefig(image, format=out_png.suffix[1:].lower(), dpi=120)
    table = io.StringIO(newline="")
    writer = csv.writer(table)
    writer.writerow(CSV_COLUMNS)
    for panel, algo, g, c, lo, hi, k in rows:
        writer.writerow([panel, algo, _fmt(g), _fmt(c), _fmt(lo), _fmt(hi), k])
    for path, data in ((out_png, image.getvalue()), (out_csv, table.getvalue().encode())):
        _check_target(path)  # again: the run may have written the file meanwhile
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            atomic_write_bytes(path, data)  # replaces a link, never writes through it
        except OSError as exc:  # read-only, full disk, a file where a folder should be, ...
            raise GpsSumoError(f"{path}: cannot write the plot ({exc.strerror or exc})") from None
    return out_csv


#: image formats of ``-o`` and how each begins (a file that does not is never written over
#: inside a run folder)
IMAGE_MAGIC: dict[str, tuple[bytes, ...]] = {
    ".png": (b"\x89PNG\r\n\x1a\n",), ".pdf": (b"%PDF-",), ".svg": (b"<?xml", b"<svg")}


def _outputs(out_png: Path) -> tuple[Path, Path]:
    """``(image, csv)`` paths of ``-o``; GpsSumoError for a suffix that is not an image format
    (the CSV takes the image's name with ``.csv``) or a target that is a run's own file."""
    suffix = out_png.suffix.lower()
    if suffix not in IMAGE_MAGIC:
        raise GpsSumoError(f"-o {out_png}: must end in {', '.join(IMAGE_MAGIC)} (the table is "
                           "written beside it as .csv)")
    out_csv = out_png.with_suffix(".csv")
    for path in (out_png, out_csv):
        _check_target(path)
    return out_png, out_csv


def _run_folder_above(path: Path) -> Path | None:
    """The run folder (a folder with config.yaml) ``path`` would be written in, if any."""
    try:
        folder = path.parent.resolve()
    except OSError:
        return None
    for candidate in (folder, *folder.parents):
        if (candidate / CONFIG_FILE).is_file():
            return candidate
    return None


def _is_plot_output(path: Path) -> bool:
    """Whether ``path`` (a regular file) is what a plot writes: an image of its suffix or a CSV
    with :data:`CSV_COLUMNS` as its header."""
    try:
        with path.open("rb") as f:
            head = f.read(256)
    except OSError:
        return False
    if path.suffix.lower() == ".csv":
        return head.split(b"\n", 1)[0].strip() == ",".join(CSV_COLUMNS).encode()
    return head.lstrip().startswith(IMAGE_MAGIC.get(path.suffix.lower(), (b"\0",)))


def _check_target(path: Path) -> None:
    """GpsSumoError if writing ``path`` would replace a run's own file: inside a run folder the
    plot writes only a new file or over an earlier plot (``train --plot`` writes there)."""
    run = _run_folder_above(path)
    if run is None or not (path.exists() or path.is_symlink()):
        return
    if path.is_symlink() or not path.is_file() or not _is_plot_output(path):
        raise GpsSumoError(f"-o: {path} is a file of the run {run}, not an earlier plot: "
                           "the plot never writes over a run's files (choose another -o)")
