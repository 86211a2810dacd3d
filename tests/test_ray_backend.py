"""The Ray backend of the bench job pool (``bench/common.run_jobs(..., backend="ray")``): the same
tiny GPS and CEM jobs run through the local backend and through a small real local Ray
(``ray.init(num_cpus=2)``, started by the backend itself as ``--backend ray`` without an address
does) store identical config.yaml files and the same metrics apart from timings (same seed, same
costs); a second call skips them. Without the ``ray`` package the backend fails with one line."""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "bench"))

import common  # noqa: E402
import jobs  # noqa: E402
import ray_backend  # noqa: E402


def _jobs(base: Path) -> list[jobs.Job]:
    return [
        jobs.Job("gps", "straight", False, 0, 100, base / "results" / "gps", base / "runs",
                   ("eval.episodes=1",)),
        jobs.Job("cem", "straight", False, 0, 100, base / "results" / "cem", base / "runs"),
    ]


def _metrics_without_timings(path: Path) -> list[dict[str, str]]:
    """metrics.csv rows without the wall-clock columns (``wall_s``, ``sample_s``, ...)."""
    with path.open(newline="") as f:
        return [{k: v for k, v in row.items() if not k.endswith("_s")} for row in csv.DictReader(f)]


@pytest.fixture
def ray_module(monkeypatch: pytest.MonkeyPatch):
    """The ray module (skip without it); Ray is shut down afterwards whatever happened."""
    ray = pytest.importorskip(
        "ray", reason="the 'ray' package is not installed (pip install 'gps-sumo[ray]')")
    pytest.importorskip("libsumo")
    monkeypatch.delenv("RAY_ADDRESS", raising=False)  # a local Ray, never someone's cluster
    if ray.is_initialized():
        ray.shutdown()
    yield ray
    if ray.is_initialized():
        ray.shutdown()


@pytest.mark.sumo
@pytest.mark.slow
def test_ray_backend_matches_local_backend(tmp_path: Path, ray_module, capsys) -> None:
    local_jobs, ray_jobs = _jobs(tmp_path / "local"), _jobs(tmp_path / "ray")
    local = common.run_jobs(local_jobs, 2, backend="local")
    assert [r.status for r in local] == ["done", "done"], [r.message for r in local]

    remote = common.run_jobs(ray_jobs, 2, backend="ray")  # starts ray.init(num_cpus=2) itself
    assert sorted(r.status for r in remote) == ["done", "done"], [r.message for r in remote]
    err = capsys.readouterr().err
    assert "ray: started a local Ray: 1 node(s), 2 CPU(s)" in err
    assert not ray_module.is_initialized(), "the backend shuts down the Ray it started"

    for lj, rj in zip(local_jobs, ray_jobs, strict=True):
        assert (lj.dest / "config.yaml").read_bytes() == (rj.dest / "config.yaml").read_bytes()
        lm, rm = (_metrics_without_timings(j.dest / "metrics.csv") for j in (lj, rj))
        assert len(lm) >= 2 and lm == rm, rj.label
        assert [r["cost_mean"] for r in lm] == [r["cost_mean"] for r in rm]
        info = json.loads((rj.dest / jobs.RUN_INFO_FILE).read_text())
        assert info["backend"] == "ray" and info["command"][:2] == ["gps_sumo.cli", "train"]
        assert not Path(info["source_run"]).exists(), "the node's temporary run folder is removed"
        assert sorted(p.name for p in rj.dest.iterdir()) == sorted(
            p.name for p in lj.dest.iterdir())
        assert (rj.runs_dir / "logs" / (rj.label.replace("/", "_") + ".log")).is_file()
    assert not list((tmp_path / "ray" / "results").glob(".*tmp*")), "no temporary leftovers"

    again = common.run_jobs(ray_jobs, 2, backend="ray")  # cached: Ray is not even started
    assert [r.status for r in again] == ["cached", "cached"]
    assert "0 job(s) to run, 2 cached" in capsys.readouterr().err


def test_ray_missing_is_one_clear_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    with pytest.raises(SystemExit) as exc:
        common.run_jobs(_jobs(tmp_path), 2, backend="ray")
    assert str(exc.value) == "--backend ray needs the 'ray' package: pip install 'gps-sumo[ray]'"
    assert not (tmp_path / "results").exists()


def test_bench_scripts_take_the_backend_options() -> None:
    import gps_benchmark
    import paper_comparison

    args = paper_comparison.build_parser().parse_args(
        ["--backend", "ray", "--ray-address", "auto", "--jobs", "8"])
    assert (args.backend, args.ray_address, args.jobs) == ("ray", "auto", 8)
    assert paper_comparison.build_parser().parse_args([]).backend == "local"
    with pytest.raises(SystemExit):  # gps_benchmark builds its parser in main()
        gps_benchmark.main(["--backend", "nope"])
    assert ray_backend.runtime_env()["working_dir"] == str(jobs.REPO)
