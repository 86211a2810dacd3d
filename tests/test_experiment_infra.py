"""Run folders, metrics CSV, checkpoints, across-seed statistics and learning-curve plots."""

from __future__ import annotations

import csv
import shlex
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.stats import trim_mean

from gps_sumo.errors import ConfigError, GpsSumoError
from gps_sumo.experiment.metrics import REQUIRED_COLUMNS, MetricsWriter, read_metrics
from gps_sumo.experiment.plot import CSV_COLUMNS, discover_runs, plot_learning_curves
from gps_sumo.experiment.run_folder import (
    CHECKPOINT_FILE,
    POLICY_FILE,
    atomic_write_bytes,
    create_run_folder,
    load_run_file,
    read_run_config_file,
    save_run_file,
    write_run_files,
)
from gps_sumo.experiment.stats import (
    bootstrap_ci,
    final_cost,
    final_window_cost,
    interpolate_curves,
    iqm,
    nanmean,
    steps_to_converge,
    steps_to_stay_below,
    steps_to_threshold,
)

COLUMNS = [*REQUIRED_COLUMNS, "kl_step"]


def _row(steps: int, cost: float = 1.0) -> dict[str, float]:
    return {"env_steps": steps, "cost_mean": cost, "cost_std": 0.1, "wall_s": 2.5, "kl_step": 0.2}


# ----------------------------------------------------------------------------- run folders
def test_run_folder_never_overwrites(tmp_path: Path) -> None:
    a = create_run_folder(tmp_path, "intersection", "gps", 3, obstacle=True)
    b = create_run_folder(tmp_path, "intersection", "gps", 3, obstacle=True)
    c = create_run_folder(tmp_path, "intersection", "gps", 3, obstacle=True)
    assert len({a, b, c}) == 3 and all(p.is_dir() for p in (a, b, c))
    assert a.parent == tmp_path / "intersection-obstacle" / "gps"
    assert a.name.startswith("seed3-")
    free = create_run_folder(tmp_path, "intersection", "sac", 0, obstacle=False)
    assert free.parent == tmp_path / "intersection" / "sac"
    with pytest.raises(ConfigError, match="algo"):
        create_run_folder(tmp_path, "intersection", "../x", 0, obstacle=False)


def test_run_files_round_trip(tmp_path: Path) -> None:
    run = create_run_folder(tmp_path, "s", "cem", 1, obstacle=False)
    cfg = {
        "seed": 1,
        "algo": "cem",
        "scenario": "s",
        "obstacle": False,
        "cem": {"population": 4, "std": np.float64(0.5)},
        "out": tmp_path,
        "dims": (3, 2),
    }
    argv = ["gps-sumo", "train", "--name", "a b"]
    write_run_files(run, cfg, argv)
    loaded = read_run_config_file(run)
    assert loaded["cem"] == {"population": 4, "std": 0.5}
    assert loaded["out"] == str(tmp_path) and loaded["dims"] == [3, 2]
    text = (run / "config.yaml").read_text()
    assert text.index("algo:") < text.index("cem:") < text.index("seed:")  # sorted keys
    assert shlex.split((run / "command.txt").read_text()) == argv


def test_load_run_config_errors(tmp_path: Path) -> None:
    with pytest.raises(GpsSumoError, match="does not exist"):
        read_run_config_file(tmp_path / "nope")
    with pytest.raises(GpsSumoError, match="not a run folder"):
        read_run_config_file(tmp_path)
    (tmp_path / "config.yaml").write_text("- a list\n")
    with pytest.raises(GpsSumoError, match="mapping"):
        read_run_config_file(tmp_path)
    (tmp_path / "config.yaml").write_text("a: [\n")
    with pytest.raises(GpsSumoError, match="invalid YAML"):
        read_run_config_file(tmp_path)


def test_run_files_are_state_files_written_atomically(tmp_path: Path) -> None:
    save_run_file(tmp_path, CHECKPOINT_FILE, {"mean": np.arange(3.0), "it": 4})
    save_run_file(tmp_path, CHECKPOINT_FILE, {"mean": np.arange(4.0), "it": 5})  # replaces
    obj = load_run_file(tmp_path, CHECKPOINT_FILE)
    assert obj["it"] == 5 and obj["mean"].tolist() == [0.0, 1.0, 2.0, 3.0]
    assert sorted(p.name for p in tmp_path.iterdir()) == [CHECKPOINT_FILE]  # no temp files
    with pytest.raises(GpsSumoError, match="not found"):
        load_run_file(tmp_path, POLICY_FILE)
    atomic_write_bytes(tmp_path / POLICY_FILE, b"garbage")
    with pytest.raises(GpsSumoError, match="not a gps-sumo state file"):
        load_run_file(tmp_path, POLICY_FILE)


# ----------------------------------------------------------------------------- metrics
def test_metrics_writer_resume_and_header_validation(tmp_path: Path) -> None:
    path = tmp_path / "metrics.csv"
    with MetricsWriter(path, COLUMNS) as w:
        w.write(_row(100, 5.0))
        w.write(_row(200, 4.0))
        assert read_metrics(path)["env_steps"].tolist() == [100, 200]  # flushed per row
    with MetricsWriter(path, COLUMNS) as w:  # resume appends
        w.write(_row(300, 3.0))
    data = read_metrics(path)
    assert data["cost_mean"].tolist() == [5.0, 4.0, 3.0]
    assert path.read_text().splitlines()[0] == ",".join(COLUMNS)
    with pytest.raises(GpsSumoError, match="does not match"):
        MetricsWriter(path, [*REQUIRED_COLUMNS, "alpha"])
    with pytest.raises(ValueError, match="must include"):
        MetricsWriter(tmp_path / "other.csv", ["env_steps", "cost_mean"])
    with MetricsWriter(path, COLUMNS) as w, pytest.raises(ValueError, match="missing columns"):
        w.write({"env_steps": 1})


def test_metrics_truncate_after_and_partial_line(tmp_path: Path) -> None:
    path = tmp_path / "metrics.csv"
    w = MetricsWriter(path, COLUMNS)
    for s in (100, 200, 300, 400):
        w.write(_row(s, float(s)))
    assert w.truncate_after(200) == 2
    w.write(_row(300, -1.0))
    w.close()
    data = read_metrics(path)
    assert data["env_steps"].tolist() == [100, 200, 300]
    assert data["cost_mean"].tolist() == [100.0, 200.0, -1.0]
    with path.open("a") as f:  # simulate a crash mid-row
        f.write("400,1.")
    assert read_metrics(path)["env_steps"].size == 3 + 0  # "400,1." has too few fields: ignored
    with MetricsWriter(path, COLUMNS) as w2:
        w2.write(_row(400, 7.0))
    assert read_metrics(path)["env_steps"].tolist() == [100, 200, 300, 400]
    bare = tmp_path / "bare.csv"
    bare.write_text(",".join(COLUMNS))  # header without newline
    with MetricsWriter(bare, COLUMNS) as w3:
        w3.write(_row(1))
    assert read_metrics(bare)["env_steps"].tolist() == [1]


def test_metrics_nan_round_trip(tmp_path: Path) -> None:
    path = tmp_path / "metrics.csv"
    with MetricsWriter(path, COLUMNS) as w:
        w.write(_row(1, float("nan")))
        w.write(_row(2, 0.1 + 0.2))
    data = read_metrics(path)
    assert np.isnan(data["cost_mean"][0]) and data["cost_mean"][1] == 0.1 + 0.2


def test_read_metrics_errors(tmp_path: Path) -> None:
    with pytest.raises(GpsSumoError, match="not found"):
        read_metrics(tmp_path / "metrics.csv")
    p = tmp_path / "m.csv"
    p.write_text("")
    with pytest.raises(GpsSumoError, match="empty"):
        read_metrics(p)
    p.write_text("env_steps,cost_mean\n1,2\n")
    with pytest.raises(GpsSumoError, match="cost_std, wall_s"):
        read_metrics(p)
    p.write_text("env_steps,cost_mean,cost_std,wall_s\n1,2,3,4\n1,2,3\n")
    with pytest.raises(GpsSumoError, match="line 3: expected 4 fields, got 3"):
        read_metrics(p)
    p.write_text("env_steps,cost_mean,cost_std,wall_s\n1,abc,3,4\n")
    with pytest.raises(GpsSumoError, match="line 2, column cost_mean: not a number 'abc'"):
        read_metrics(p)
    p.write_text("env_steps,cost_mean,cost_std,wall_s\n")
    assert read_metrics(p)["env_steps"].shape == (0,)


# ----------------------------------------------------------------------------- statistics
def test_iqm_hand_computed() -> None:
    assert iqm(np.arange(1.0, 9.0)) == pytest.approx(4.5)  # mean of 3, 4, 5, 6
    assert iqm([10.0, 1.0, 2.0, 3.0, 1000.0]) == pytest.approx(5.0)  # 2, 3, 10
    x = np.random.default_rng(0).normal(size=(7, 5))
    np.testing.assert_allclose(iqm(x, axis=0), trim_mean(x, 0.25, axis=0))
    np.testing.assert_allclose(iqm(x, axis=1), trim_mean(x, 0.25, axis=1))
    # NaN ignored: same as the IQM of the non-NaN values; all-NaN -> NaN.
    y = np.array([[1.0, np.nan], [2.0, np.nan], [3.0, np.nan], [np.nan, np.nan], [100.0, 5.0]])
    out = iqm(y, axis=0)
    assert out[0] == pytest.approx(2.5) and out[1] == 5.0
    assert np.isnan(iqm(np.full(3, np.nan)))
    assert np.isnan(nanmean(np.full((2, 2), np.nan), axis=0)).all()


def test_bootstrap_ci_coverage() -> None:
    """95% CI of the mean of N(2, 1) from 10 seeds should contain 2 in ~95% of experiments.

    Percentile bootstrap with n = 10 under-covers slightly (about 0.91-0.93), hence the range.
    """
    rng = np.random.default_rng(42)
    reps, hits = 200, 0
    for _ in range(reps):
        sample = rng.normal(2.0, 1.0, size=(10, 1))
        low, high = bootstrap_ci(sample, stat="mean", n_boot=1000, rng=rng)
        hits += int(low[0] <= 2.0 <= high[0])
        assert low[0] <= sample.mean() <= high[0]
    assert 0.88 <= hits / reps <= 0.99


def test_bootstrap_ci_brackets_iqm_and_handles_nan_columns() -> None:
    rng = np.random.default_rng(1)
    vals = rng.normal(size=(5, 4))
    vals[:, 3] = np.nan
    vals[1:, 2] = np.nan  # one seed only
    low, high = bootstrap_ci(vals, stat=iqm, n_boot=500, rng=rng)
    centre = iqm(vals, axis=0)
    assert np.all(low[:2] <= centre[:2]) and np.all(centre[:2] <= high[:2])
    assert low[2] == high[2] == vals[0, 2]
    assert np.isnan(low[3]) and np.isnan(high[3])


def test_interpolate_curves_range_and_kinds() -> None:
    curves = [
        (np.array([0.0, 10.0, 20.0]), np.array([4.0, 2.0, 0.0])),
        (np.array([5.0, 15.0]), np.array([1.0, 3.0])),
    ]
    grid = np.array([0.0, 5.0, 10.0, 15.0, 20.0, 25.0])
    lin = interpolate_curves(curves, grid)
    np.testing.assert_allclose(lin[0], [4, 3, 2, 1, 0, np.nan])
    np.testing.assert_allclose(lin[1], [np.nan, 1, 2, 3, np.nan, np.nan])
    step = interpolate_curves(curves, grid, kind="step")
    np.testing.assert_allclose(step[0], [4, 4, 2, 2, 0, np.nan])
    with pytest.raises(GpsSumoError, match="non-decreasing"):
        interpolate_curves([(np.array([2.0, 1.0]), np.array([0.0, 0.0]))], grid)


def test_steps_to_threshold() -> None:
    s = np.array([10.0, 20.0, 30.0, 40.0])
    assert steps_to_threshold(s, np.array([5.0, np.nan, 2.0, 1.0]), 2.0) == 30.0
    assert np.isnan(steps_to_threshold(s, np.array([5.0, 4.0, 3.0, 3.0]), 1.0))


def test_steps_to_stay_below() -> None:
    s = np.array([10.0, 20.0, 30.0, 40.0, 50.0])
    # a dip at 20 that does not last: first reached at 20, stays below from 40
    dip = np.array([5.0, 1.0, 3.0, 2.0, 1.5])
    assert steps_to_threshold(s, dip, 2.0) == 20.0
    assert steps_to_stay_below(s, dip, 2.0) == 40.0
    assert steps_to_stay_below(s, np.array([1.0, 1.0, 1.0, 1.0, 1.0]), 2.0) == 10.0
    assert steps_to_stay_below(s, np.array([1.0, np.nan, 1.0, 1.0, 1.0]), 2.0) == 30.0
    assert np.isnan(steps_to_stay_below(s, np.array([1.0, 1.0, 1.0, 1.0, 2.5]), 2.0))
    assert np.isnan(steps_to_stay_below(s[:0], s[:0], 2.0))


def test_final_window_cost_is_the_mean_of_the_last_fraction_of_env_steps() -> None:
    s = np.array([0.0, 100.0, 200.0, 800.0, 900.0, 1000.0])
    c = np.array([9.0, 5.0, 4.0, 3.0, 2.0, 1.0])
    assert final_window_cost(s, c) == pytest.approx(2.0)  # steps >= 800: 3, 2, 1
    assert final_window_cost(s, c, frac=0.05) == pytest.approx(1.0)  # at least the last one
    assert final_window_cost(s, c, frac=1.0) == pytest.approx(c.mean())
    # a non-finite evaluation is skipped, also as the last one (the window ends at 900)
    assert final_window_cost(s, [9.0, 5.0, 4.0, 3.0, 2.0, np.nan]) == pytest.approx(2.5)
    assert np.isnan(final_window_cost(s, np.full(6, np.nan)))
    assert np.isnan(final_window_cost(s[:0], s[:0]))


def test_steps_to_converge_exponential_decay() -> None:
    c_inf, amp, tau, rel = 10.0, 90.0, 2000.0, 0.10
    s = np.arange(0.0, 40_001.0, 50.0)
    cost = c_inf + amp * np.exp(-s / tau)
    final = final_cost(cost)
    # Analytic: c_inf + amp e^{-s/tau} - final <= rel * final.
    s_star = -tau * np.log((rel * final + final - c_inf) / amp)
    got = steps_to_converge(s, cost, rel=rel)
    assert s_star <= got < s_star + 50.0 + 1e-9
    assert got == pytest.approx(-tau * np.log(rel * c_inf / amp), abs=60.0)  # ~4394 steps
    # A noisy tail outside the band means "not converged".
    assert np.isnan(steps_to_converge([1, 2, 3, 4], [1.0, 1.0, 1.0, 2.0], n_final=3))
    assert steps_to_converge([1, 2, 3], [5.0, 5.0, 5.0]) == 1.0


# ----------------------------------------------------------------------------- plots
def _fake_run(
    root: Path, algo: str, seed: int, steps: np.ndarray, cost: np.ndarray, obstacle: bool = False
) -> Path:
    run = create_run_folder(root, "merge", algo, seed, obstacle)
    write_run_files(
        run,
        {"scenario": "merge", "obstacle": obstacle, "algo": algo, "seed": seed},
        ["gps-sumo", "train"],
    )
    with MetricsWriter(run / "metrics.csv", list(REQUIRED_COLUMNS)) as w:
        for st, c in zip(steps, cost, strict=True):
            w.write({"env_steps": int(st), "cost_mean": float(c), "cost_std": 0.0, "wall_s": 1.0})
    return run


def test_plot_learning_curves_png_and_csv(tmp_path: Path) -> None:
    steps = np.array([100, 200, 400, 800])
    _fake_run(tmp_path / "runs", "gps", 0, steps, np.array([10.0, 6.0, 3.0, 2.0]))
    _fake_run(tmp_path / "runs", "gps", 1, steps, np.array([12.0, 8.0, 5.0, 4.0]))
    _fake_run(tmp_path / "runs", "cem", 0, steps[:3], np.array([20.0, 19.0, 18.0]), obstacle=True)
    (tmp_path / "runs" / "stray").mkdir()  # not a run folder: ignored
    runs = discover_runs([tmp_path / "runs"])
    assert [(r.label, r.algo, r.seed) for r in runs] == [
        ("merge", "gps", 0),
        ("merge", "gps", 1),
        ("merge-obstacle", "cem", 0),
    ]
    out_png = tmp_path / "fig" / "curves.png"
    out_csv = plot_learning_curves(runs, out_png, stat="mean", n_boot=200)
    assert out_csv == tmp_path / "fig" / "curves.csv"
    data = out_png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 1000
    with out_csv.open() as f:
        rows = list(csv.DictReader(f))
    assert tuple(rows[0].keys()) == CSV_COLUMNS
    gps = [r for r in rows if r["algo"] == "gps"]
    cem = [r for r in rows if r["algo"] == "cem"]
    assert len(gps) == 4 and len(cem) == 3 and len(rows) == 7
    assert {r["scenario"] for r in gps} == {"merge"}
    assert {r["scenario"] for r in cem} == {"merge-obstacle"}
    assert [float(r["env_steps"]) for r in gps] == [100, 200, 400, 800]
    assert [float(r["stat"]) for r in gps] == [11.0, 7.0, 4.0, 3.0]
    assert all(int(r["n_seeds"]) == 2 for r in gps) and all(r["n_seeds"] == "1" for r in cem)
    for r in gps:
        assert float(r["ci_low"]) <= float(r["stat"]) <= float(r["ci_high"])
    # The IQM variant works too (with 2 seeds it equals the mean).
    out2 = plot_learning_curves(runs, tmp_path / "iqm.png", stat="iqm", n_boot=100)
    with out2.open() as f:
        assert [float(r["stat"]) for r in csv.DictReader(f)][:1] == [11.0]
    # Panels (and CSV rows) follow panel_order; names without runs are skipped.
    out3 = plot_learning_curves(runs, tmp_path / "ordered.png", n_boot=10,
                                panel_order=["nowhere", "merge-obstacle"])
    with out3.open() as f:
        names = [r["scenario"] for r in csv.DictReader(f)]
    assert names == ["merge-obstacle"] * 3 + ["merge"] * 4


def test_discover_runs_errors(tmp_path: Path) -> None:
    with pytest.raises(GpsSumoError, match="no run folders"):
        discover_runs([tmp_path])
    with pytest.raises(GpsSumoError, match="no such file"):
        discover_runs([tmp_path / "missing"])
    run = tmp_path / "r"
    run.mkdir()
    (run / "config.yaml").write_text(yaml.safe_dump({"scenario": "s", "seed": 0}))
    (run / "metrics.csv").write_text(",".join(REQUIRED_COLUMNS) + "\n")
    with pytest.raises(GpsSumoError, match="missing key 'algo'"):
        discover_runs([tmp_path])
    with pytest.raises(GpsSumoError, match="no runs to plot"):
        plot_learning_curves([], tmp_path / "x.png")


def test_metrics_writer_adds_columns_a_newer_version_writes(tmp_path: Path) -> None:
    """A file from before a column existed gains it on resume: the same values, nan in the new
    column of its earlier rows (and an incomplete last line dropped); a removed or renamed
    column is still a mismatch."""
    path = tmp_path / "metrics.csv"
    old = [c for c in COLUMNS if c != "cost_std"]
    assert len(old) == len(COLUMNS) - 1
    path.write_text(",".join(old) + "\n" + ",".join("1" if c == "env_steps" else "2.5" for c in old)
                    + "\n" + "7,8")  # a crash mid-row
    with MetricsWriter(path, COLUMNS) as w:
        w.write(_row(300, 3.0))
    lines = path.read_text().splitlines()
    assert lines[0] == ",".join(COLUMNS) and len(lines) == 3
    data = read_metrics(path)
    assert data["env_steps"].tolist() == [1, 300]
    assert np.isnan(data["cost_std"][0]) and data["cost_mean"][0] == 2.5
    with pytest.raises(GpsSumoError, match="does not match"):  # kl_step gone, alpha new
        MetricsWriter(path, [*REQUIRED_COLUMNS, "alpha"])
