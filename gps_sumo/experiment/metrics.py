"""``metrics.csv``: one row per evaluation, fixed header, append-only, safe to resume.

The header must contain :data:`REQUIRED_COLUMNS` (``env_steps, cost_mean, cost_std, wall_s``);
algorithms add their own columns after them. Every row is flushed when written, so a crash
loses at most the row being written; an incomplete last line (no newline) is dropped when the
file is reopened for appending, and ignored by :func:`read_metrics` if it does not parse (with a
warning line on stderr: a torn row is never dropped without a word). The file is appended to
with ``O_NOFOLLOW`` and rewritten by atomic replace, never written through a symbolic link; a
full disk or read-only file system is a one-line error naming it.
Values are written with ``repr`` (exact float round-trip); ``nan``/``inf`` are allowed.
"""

from __future__ import annotations

import contextlib
import csv
import io
import math
import sys
from collections.abc import Mapping
from pathlib import Path
from types import TracebackType

import numpy as np

from gps_sumo.errors import GpsSumoError
from gps_sumo.safe_write import DISK_ERRNOS, atomic_write_bytes, disk_error, open_append_nofollow

__all__ = ["METRICS_FILE", "REQUIRED_COLUMNS", "TIMING_COLUMNS", "MetricsWriter", "read_metrics",
           "scaled_differences", "write_metrics"]

METRICS_FILE = "metrics.csv"
REQUIRED_COLUMNS: tuple[str, ...] = ("env_steps", "cost_mean", "cost_std", "wall_s")


def _format(value: float | int) -> str:
    if isinstance(value, bool):
        return str(int(value))
    if isinstance(value, int | np.integer):
        return str(int(value))
    v = float(value)
    if math.isnan(v):
        return "nan"
    return repr(v)


def _split_complete(text: str) -> tuple[str, str]:
    """``text`` -> (complete lines incl. final newline, trailing partial line)."""
    cut = text.rfind("\n") + 1
    return text[:cut], text[cut:]


class MetricsWriter:
    """Append rows to ``path`` (a ``metrics.csv``) with the header ``columns``.

    If ``path`` exists and is non-empty, its header must equal ``columns`` (resume), or be
    ``columns`` less some added since (the file then gains them, ``nan`` in its earlier rows);
    rows are then appended after the existing ones. Use as a context manager or call :meth:`close`.
    """

    def __init__(self, path: Path, columns: list[str]) -> None:
        self.path = Path(path)
        self.columns = list(columns)
        missing = [c for c in REQUIRED_COLUMNS if c not in self.columns]
        if missing:
            raise ValueError(f"metrics columns must include {missing}")
        if len(set(self.columns)) != len(self.columns):
            raise ValueError(f"metrics columns must be unique, got {self.columns}")
        if any(("," in c) or ('"' in c) or not c for c in self.columns):
            raise ValueError(f"metrics column names must be non-empty, without commas: {columns}")
        self._file: io.TextIOWrapper | None = None
        if self.path.exists() and self.path.stat().st_size > 0:
            self._validate_existing()
        else:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            atomic_write_bytes(self.path, (",".join(self.columns) + "\n").encode("utf-8"))
        self._open()

    def _validate_existing(self) -> None:
        text = self.path.read_text(encoding="utf-8")
        complete, partial = _split_complete(text)
        header = complete.split("\n", 1)[0] if complete else partial
        found = header.strip().split(",")
        if _added_columns_only(found, self.columns):
            self._add_columns(found, complete)
            return
        if found != self.columns:
            raise GpsSumoError(
                f"{self.path}: header {','.join(found)!r} does not match the expected "
                f"{','.join(self.columns)!r} (resuming with a different algorithm or config?)"
            )
        if not complete:  # header written without its newline
            atomic_write_bytes(self.path, (header.strip() + "\n").encode("utf-8"))
        elif partial:  # a crash mid-row: drop the incomplete line before appending
            atomic_write_bytes(self.path, complete.encode("utf-8"))

    def _add_columns(self, found: list[str], complete: str) -> None:
        """Rewrite a file written before some of the columns existed (a newer version of a
        learner adds a metric; a run from before it is resumed): the same values, ``nan`` in the
        new columns of the earlier rows; an incomplete last line is dropped."""
        lines = [ln for ln in complete.splitlines()[1:] if ln.strip()]
        old_rows = [dict(zip(found, ln.split(","), strict=True)) for ln in lines]
        new_lines = [",".join(r.get(c, "nan") for c in self.columns) for r in old_rows]
        atomic_write_bytes(self.path, ("\n".join([",".join(self.columns), *new_lines]) + "\n")
                           .encode("utf-8"))

    def _open(self) -> None:
        self._file = open_append_nofollow(self.path)

    def write(self, row: Mapping[str, float | int]) -> None:
        """Append one row; ``row`` must have exactly the writer's columns as keys."""
        if self._file is None:
            raise ValueError(f"{self.path}: MetricsWriter is closed")
        keys = set(row)
        if keys != set(self.columns):
            missing = [c for c in self.columns if c not in keys]
            extra = sorted(keys - set(self.columns))
            raise ValueError(f"metrics row: missing columns {missing}, unknown columns {extra}")
        try:
            self._file.write(",".join(_format(row[c]) for c in self.columns) + "\n")
            self._file.flush()
        except OSError as exc:
            if exc.errno in DISK_ERRNOS:
                raise disk_error(self.path, exc) from None
            raise

    def truncate_after(self, env_steps: float) -> int:
        """Drop rows with ``env_steps`` greater than the given value (resume from a checkpoint).

        Returns the number of rows dropped. The file is rewritten atomically.
        """
        self.close()
        data = read_metrics(self.path)
        keep = data["env_steps"] <= env_steps
        n_drop = int((~keep).sum())
        if n_drop:
            complete, _ = _split_complete(self.path.read_text(encoding="utf-8"))
            lines = complete.splitlines()
            rows = [ln for ln in lines[1:] if ln.strip()]
            if len(rows) != keep.size:  # pragma: no cover - read_metrics parsed the same lines
                raise GpsSumoError(f"{self.path}: changed while truncating")
            kept = [ln for ln, k in zip(rows, keep, strict=True) if k]
            atomic_write_bytes(self.path, ("\n".join([lines[0], *kept]) + "\n").encode("utf-8"))
        self._open()
        return n_drop

    def close(self) -> None:
        """Close the file (idempotent)."""
        if self._file is not None:
            file, self._file = self._file, None
            with contextlib.suppress(OSError):  # a failed flush was reported by write()
                file.close()

    def __enter__(self) -> MetricsWriter:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def read_metrics(path: Path) -> dict[str, np.ndarray]:
    """Column arrays of a ``metrics.csv``: ``{column: (n_rows,) float64}``.

    GpsSumoError if the file is missing, empty, lacks a required column, or has a row with the
    wrong number of fields or a non-numeric value (the message names the line).
    """
    path = Path(path)
    if not path.is_file():
        raise GpsSumoError(f"{path}: metrics file not found")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise GpsSumoError(f"{path}: not UTF-8 text (offset {exc.start})") from None
    except OSError as exc:
        raise GpsSumoError(f"{path}: cannot read ({exc.strerror or exc})") from None
    complete, partial = _split_complete(text)
    lines = complete.splitlines()
    partial_is_header = not lines
    if partial_is_header:
        lines = [partial] if partial.strip() else []
        partial = ""
    if not lines or not lines[0].strip():
        raise GpsSumoError(f"{path}: empty metrics file (no header)")
    columns = next(csv.reader([lines[0]]))
    columns = [c.strip() for c in columns]
    missing = [c for c in REQUIRED_COLUMNS if c not in columns]
    if missing:
        raise GpsSumoError(f"{path}: header lacks required column(s) {', '.join(missing)}")
    rows: list[list[float]] = []

    def parse(lineno: int, line: str) -> list[float]:
        fields = line.split(",")
        if len(fields) != len(columns):
            raise GpsSumoError(
                f"{path} line {lineno}: expected {len(columns)} fields, got {len(fields)}"
            )
        out = []
        for col, field in zip(columns, fields, strict=True):
            try:
                out.append(float(field))
            except ValueError:
                raise GpsSumoError(
                    f"{path} line {lineno}, column {col}: not a number {field!r}"
                ) from None
        return out

    for i, line in enumerate(lines[1:], start=2):
        if line.strip():
            rows.append(parse(i, line))
    if partial.strip():  # a row being written right now: keep it only if it is complete
        try:
            rows.append(parse(len(lines) + 1, partial))
        except GpsSumoError:
            print(f"gps-sumo: warning: {path} line {len(lines) + 1}: an incomplete last row "
                  "(a torn write, or a run writing it now); ignored", file=sys.stderr)
    arr = np.array(rows, dtype=float).reshape(len(rows), len(columns))
    return {c: arr[:, j].copy() for j, c in enumerate(columns)}


def _added_columns_only(found: list[str], columns: list[str]) -> bool:
    """Whether ``columns`` are ``found`` with new ones inserted (same order, none removed)."""
    it = iter(columns)
    return len(found) < len(columns) and all(c in it for c in found)


def write_metrics(path: Path, columns: list[str], rows: list[Mapping[str, float | int]]) -> None:
    """(Re)write ``path`` atomically with ``columns`` and ``rows`` (formatted as
    :class:`MetricsWriter` does: the same rows give the same bytes)."""
    # a column a row lacks (rows checkpointed before the column existed) is written as nan
    lines = [",".join(columns),
             *(",".join(_format(r.get(c, math.nan)) for c in columns) for r in rows)]
    atomic_write_bytes(Path(path), ("\n".join(lines) + "\n").encode("utf-8"))


# Columns that are wall-clock times: they differ on every run and are never compared.
TIMING_COLUMNS: frozenset[str] = frozenset(
    {"wall_s", "sample_s", "fit_s", "opt_s", "global_s", "fps", "eval_s"})


def scaled_differences(now: Mapping[str, np.ndarray],
                       reference: Mapping[str, np.ndarray]) -> dict[str, float]:
    """How far ``now`` is from ``reference`` (two :func:`read_metrics` tables), per column of
    ``reference`` that is not in :data:`TIMING_COLUMNS`::

        d = max_rows |now - reference| / max_rows |reference|      (0.0 where equal)

    Scaling by the column's largest value keeps a near-zero entry from inflating ``d``. NaNs
    must sit in the same rows; a missing column, another row count or a NaN mismatch is
    ``inf``, as is any difference in a column that is all zeros. Returns ``{column: d}``.
    """
    out: dict[str, float] = {}
    for column, ref in reference.items():
        if column in TIMING_COLUMNS:
            continue
        got = now.get(column)
        if got is None or got.shape != ref.shape or not np.array_equal(np.isnan(got),
                                                                       np.isnan(ref)):
            out[column] = math.inf
            continue
        ok = ~np.isnan(ref)
        diff = float(np.max(np.abs(got[ok] - ref[ok]), initial=0.0))
        scale = float(np.max(np.abs(ref[ok]), initial=0.0))
        out[column] = 0.0 if diff == 0.0 else (diff / scale if scale > 0 else math.inf)
    return out
