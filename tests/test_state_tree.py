"""State files (gps_sumo/state_tree.py): every kind of node comes back equal (arrays with their
dtype, shape and memory layout; shared objects shared), nothing outside the allow-list is
written, and a malformed, foreign, pickled or old-format file is one StateFileError line."""

from __future__ import annotations

import collections
import json
import math
import pickle
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from gps_sumo.state_tree import (
    LegacyPickleError,
    StateFileError,
    encode,
    from_bytes,
    load_state,
    register_dataclass,
    save_state,
    to_bytes,
)


@dataclass(frozen=True)
class Point:
    x: float
    label: str


register_dataclass(Point, "test.Point")


def test_every_node_kind_round_trips(tmp_path: Path) -> None:
    fortran = np.asfortranarray(np.arange(12.0).reshape(3, 4))
    shared = np.arange(5, dtype=np.int32)
    point = Point(1.5, "p")
    tree = {"none": None, "bool": True, "int": -3, "big": 2**100, "nan": math.nan,
            "inf": -math.inf, "str": "ü", "bytes": b"\x00\x01", "scalar": np.float32(2.5),
            "bool_scalar": np.bool_(True), "fortran": fortran, "empty": np.zeros((0, 3)),
            "tuple": (1, (2, "x")), "deque": collections.deque([shared, shared], maxlen=4),
            "list": [point, point], "nested": {"a": {"b": [1.0, None]}}}
    save_state(tmp_path / "s.npz", tree, "test")
    got = load_state(tmp_path / "s.npz", "test")
    assert set(got) == set(tree)
    for key in ("none", "bool", "int", "big", "str", "bytes", "tuple", "nested"):
        assert got[key] == tree[key] and type(got[key]) is type(tree[key]), key
    assert math.isnan(got["nan"]) and got["inf"] == -math.inf
    assert got["scalar"] == np.float32(2.5) and got["scalar"].dtype == np.float32
    assert got["scalar"].shape == () and got["bool_scalar"].dtype == np.bool_
    np.testing.assert_array_equal(got["fortran"], fortran)
    assert got["fortran"].flags.f_contiguous and got["fortran"].strides == fortran.strides
    assert got["empty"].shape == (0, 3)
    assert isinstance(got["deque"], collections.deque) and got["deque"].maxlen == 4
    assert got["deque"][0] is got["deque"][1] and got["deque"][0].dtype == np.int32
    assert got["list"] == [point, point] and got["list"][0] is got["list"][1]
    assert from_bytes(to_bytes(tree, "test"), "test")["big"] == 2**100


@pytest.mark.parametrize("value", [object(), {1: "int key"}, np.array(["text"]),
                                   np.array([None], dtype=object), {1.5}])
def test_values_outside_the_allow_list_are_not_written(value: object) -> None:
    with pytest.raises(TypeError):
        encode({"v": value}, "test")


def _bytes_with(manifest_change: dict, arrays: dict | None = None) -> bytes:
    """A valid file of ``{"a": np.zeros(2)}`` with its manifest changed / arrays replaced."""
    manifest, data = encode({"a": np.zeros(2)}, "test")
    manifest.update(manifest_change)
    import io

    buf = io.BytesIO()
    raw = np.frombuffer(json.dumps(manifest).encode(), dtype=np.uint8)
    np.savez(buf, manifest=raw, **(data if arrays is None else arrays))
    return buf.getvalue()


def _deep(n: int) -> list:
    """A list nested ``n`` deep."""
    tree: list = []
    for _ in range(n):
        tree = [tree]
    return tree


def _raw(manifest: str) -> bytes:
    """A file whose manifest is the text ``manifest``."""
    import io

    buf = io.BytesIO()
    np.savez(buf, manifest=np.frombuffer(manifest.encode(), dtype=np.uint8))
    return buf.getvalue()


@pytest.mark.parametrize(("data", "message"), [
    (b"", "not a gps-sumo state file"),
    (b"PK\x03\x04 not really a zip", "unreadable state file"),
    (pickle.dumps({"a": 1}), "old-format pickle file"),
    (pickle.dumps({"a": 1}, protocol=0), "old-format pickle file"),
    (_bytes_with({"kind": "other"}), "a 'other' file, expected a 'test' file"),
    (_bytes_with({"version": 99}), "format version 99"),
    (_bytes_with({"format": "x"}), "not a gps-sumo-state file"),
    (_bytes_with({"tree": {"$": "eval", "v": "1"}}), "unknown node tag 'eval'"),
    (_bytes_with({"tree": {"$": "obj", "type": "os.system", "n": 1, "v": "ls"}}),
     "unknown state type 'os.system'"),
    (_bytes_with({"tree": {"$": "obj", "type": "test.Point", "n": 1,
                           "v": {"$": "dict", "v": {"x": 1.0}}}}), "test.Point"),
    (_bytes_with({}, {"a0": np.zeros(3)}), "shape [3], the manifest says [2]"),
    (_bytes_with({}, {"a0": np.zeros(2, dtype=np.int8)}), "dtype int8"),
    (_bytes_with({}, {}), "arrays listed but missing ['a0']"),
    (_bytes_with({"tree": _deep(100), "arrays": {}}, {}), "nested deeper than 64"),
    (_raw('{"format": "gps-sumo-state", "version": 1, "kind": "test", "arrays": {}, "tree": '
          + "[" * 100_000 + "]" * 100_000 + "}"), "malformed state file"),
])
def test_malformed_files_are_one_line_errors(tmp_path: Path, data: bytes, message: str) -> None:
    path = tmp_path / "s.npz"
    path.write_bytes(data)
    with pytest.raises(StateFileError) as info:
        load_state(path, "test")
    assert str(info.value).startswith(str(path)) and message in str(info.value)
    assert "\n" not in str(info.value)
    assert isinstance(info.value, LegacyPickleError) == ("pickle" in message)


def test_missing_file_and_folder(tmp_path: Path) -> None:
    with pytest.raises(StateFileError, match="not found"):
        load_state(tmp_path / "none.npz", "test")
    with pytest.raises(StateFileError, match="is a folder"):
        load_state(tmp_path, "test")
