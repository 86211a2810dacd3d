"""State files: a nested tree of plain data as one ``.npz`` archive; nothing is ever unpickled.

A *state tree* is ``None``, ``bool``, ``int``, ``float``, ``str``, ``bytes``, numpy arrays and
scalars (numeric and bool dtypes), and ``list`` / ``tuple`` / ``collections.deque`` / ``dict``
(``str`` keys) of state trees, plus instances of the types registered here (an allow-list:
:func:`register`, :func:`register_dataclass`; each says how it becomes a tree and back).

The file (:func:`save_state`, atomic) is an ``np.savez`` archive: ``manifest`` (uint8, UTF-8
JSON: ``{"format", "version", "kind", "arrays": {name: {"dtype", "shape"}}, "tree"}``) and the
arrays ``a0``, ``a1``, ... the tree points at. :func:`load_state` reads it with
``np.load(allow_pickle=False)`` and checks everything before it builds anything: the format,
version and kind, that the archive holds exactly the arrays the manifest lists with their dtypes
and shapes, every node's tag and fields, and every registered type's own fields. Any problem is
one :class:`StateFileError` line naming the file. Each array keeps its memory layout (its axes'
stride order), and an object or array that appears twice in the tree comes back as one object,
so a restored learner computes bit for bit what the saved one would have.

A file that starts like a pickle (the format before this one) is a :class:`LegacyPickleError`
pointing at ``gps-sumo migrate``; it is never opened as a pickle.
"""

from __future__ import annotations

import collections
import dataclasses
import io
import json
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

import numpy as np

from gps_sumo.errors import GpsSumoError
from gps_sumo.safe_write import atomic_write

__all__ = ["FORMAT", "VERSION", "LegacyPickleError", "StateFileError", "check_keys",
           "decode", "encode", "from_bytes", "load_state", "register", "register_dataclass",
           "save_state", "to_bytes"]

FORMAT = "gps-sumo-state"
VERSION = 1
MANIFEST = "manifest"
MAX_DEPTH = 64  # nesting of the tree (the learners' trees are under 10 deep)
_DTYPES = frozenset({"bool", "int8", "int16", "int32", "int64", "uint8", "uint16", "uint32",
                     "uint64", "float16", "float32", "float64", "complex64", "complex128"})
_ZIP_MAGIC = b"PK\x03\x04"


class StateFileError(GpsSumoError):
    """A state file is unreadable, of another format or kind, or its content is malformed."""


class LegacyPickleError(StateFileError):
    """A file in the old pickle format: converted only by ``gps-sumo migrate --trust-pickles``."""


@dataclasses.dataclass(frozen=True)
class _Codec:
    cls: type
    name: str
    to_tree: Callable[[Any], Any]
    from_tree: Callable[[Any], Any]


_BY_TYPE: dict[type, _Codec] = {}
_BY_NAME: dict[str, _Codec] = {}


def register(cls: type, name: str, to_tree: Callable[[Any], Any],
             from_tree: Callable[[Any], Any]) -> None:
    """Allow ``cls`` in state trees as ``name``: ``to_tree(obj)`` gives a state tree,
    ``from_tree(tree)`` rebuilds the object (raising KeyError, TypeError or ValueError, which
    become a :class:`StateFileError`, on a malformed tree)."""
    if name in _BY_NAME and _BY_NAME[name].cls is not cls:
        raise ValueError(f"state type name {name!r} is taken by {_BY_NAME[name].cls}")
    codec = _Codec(cls, name, to_tree, from_tree)
    _BY_TYPE[cls] = codec
    _BY_NAME[name] = codec


def check_keys(tree: Any, required: set[str] | frozenset[str], optional: frozenset[str] =
               frozenset(), what: str = "state") -> dict[str, Any]:
    """``tree`` as a dict with all ``required`` keys and no keys beyond ``optional``
    (ValueError naming ``what`` and the keys otherwise)."""
    if not isinstance(tree, dict):
        raise ValueError(f"{what}: expected a mapping, got {type(tree).__name__}")
    missing = sorted(set(required) - set(tree))
    unknown = sorted(set(tree) - set(required) - set(optional))
    if missing or unknown:
        raise ValueError(f"{what}: missing keys {missing}, unknown keys {unknown}")
    return tree


def register_dataclass(cls: type, name: str) -> type:
    """:func:`register` a dataclass by its ``init`` fields (rebuilt with ``cls(**fields)``, so
    its own validation runs); returns ``cls``."""
    names = frozenset(f.name for f in dataclasses.fields(cls) if f.init)

    def from_tree(tree: Any) -> Any:
        return cls(**check_keys(tree, names, what=name))

    register(cls, name, lambda obj: {n: getattr(obj, n) for n in sorted(names)}, from_tree)
    return cls


# ---------------------------------------------------------------------------- encoding
class _Encoder:
    def __init__(self) -> None:
        self.arrays: dict[str, np.ndarray] = {}
        self.table: dict[str, dict[str, Any]] = {}
        self._memo: dict[int, tuple[Any, Any]] = {}  # id -> (object kept alive, its node)
        self._objects = 0

    def _array(self, a: np.ndarray, tag: str) -> dict[str, Any]:
        if a.dtype.name not in _DTYPES:
            raise TypeError(f"state tree: arrays of dtype {a.dtype} cannot be stored")
        order = [int(i) for i in np.argsort([-abs(s) for s in a.strides], kind="stable")]
        name = f"a{len(self.arrays)}"
        data = a.transpose(order).copy(order="C")  # (ascontiguousarray makes 0-d arrays 1-d)
        self.arrays[name] = data
        self.table[name] = {"dtype": data.dtype.name, "shape": list(data.shape)}
        node: dict[str, Any] = {"$": tag, "id": name}
        if order != sorted(order):
            node["order"] = order
        return node

    def node(self, obj: Any, depth: int = 0) -> Any:
        if depth > MAX_DEPTH:
            raise ValueError(f"state tree: nested deeper than {MAX_DEPTH}")
        if obj is None or isinstance(obj, bool | str):
            return obj
        if isinstance(obj, int | float) and type(obj) in (int, float):
            return obj
        memo = self._memo.get(id(obj))
        if memo is not None:
            return memo[1]
        node = self._new_node(obj, depth)
        if isinstance(obj, np.ndarray) or type(obj) in _BY_TYPE:
            self._memo[id(obj)] = (obj, node)
        return node

    def _new_node(self, obj: Any, depth: int) -> Any:
        d = depth + 1
        if isinstance(obj, np.ndarray):
            return self._array(obj, "array")
        if isinstance(obj, np.generic):
            return self._array(np.asarray(obj), "scalar")
        if isinstance(obj, bytes):
            return self._array(np.frombuffer(obj, dtype=np.uint8), "bytes")
        if type(obj) is list:
            return [self.node(v, d) for v in obj]
        if type(obj) is tuple:
            return {"$": "tuple", "v": [self.node(v, d) for v in obj]}
        if type(obj) is collections.deque:
            return {"$": "deque", "maxlen": obj.maxlen, "v": [self.node(v, d) for v in obj]}
        if type(obj) is dict:
            bad = [k for k in obj if type(k) is not str]
            if bad:
                raise TypeError(f"state tree: dict keys must be str, got {bad[0]!r}")
            return {"$": "dict", "v": {k: self.node(v, d) for k, v in obj.items()}}
        codec = _BY_TYPE.get(type(obj))
        if codec is None:
            raise TypeError(f"state tree: {type(obj).__module__}.{type(obj).__qualname__} is "
                            "not a registered state type")
        self._objects += 1
        return {"$": "obj", "type": codec.name, "n": self._objects,
                "v": self.node(codec.to_tree(obj), d)}


def encode(tree: Any, kind: str) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """``(manifest, arrays)`` of ``tree``; TypeError for a value that is not a state tree."""
    enc = _Encoder()
    root = enc.node(tree)
    return ({"format": FORMAT, "version": VERSION, "kind": kind, "arrays": enc.table,
             "tree": root}, enc.arrays)


def save_state(path: Path, tree: Any, kind: str) -> None:
    """Write ``tree`` to ``path`` atomically (temp file in the same folder + ``os.replace``)."""
    manifest, arrays = encode(tree, kind)
    atomic_write(Path(path), lambda f: _write(f, manifest, arrays))


def _write(f: Any, manifest: dict[str, Any], arrays: dict[str, np.ndarray]) -> None:
    text = json.dumps(manifest, allow_nan=True, separators=(",", ":"))
    np.savez(f, **{MANIFEST: np.frombuffer(text.encode("utf-8"), dtype=np.uint8)}, **arrays)


# ---------------------------------------------------------------------------- decoding
class _Decoder:
    def __init__(self, arrays: dict[str, np.ndarray]) -> None:
        self.arrays = arrays
        self.used: set[str] = set()
        self._cache: dict[Any, Any] = {}

    def _array(self, node: dict[str, Any], tag: str) -> Any:
        check_keys(node, {"$", "id"}, frozenset({"order"}), f"{tag} node")
        name = node["id"]
        if not isinstance(name, str) or name not in self.arrays:
            raise ValueError(f"{tag} node: no array {name!r} in the file")
        key = ("array", name)
        if key in self._cache:
            return self._cache[key]
        data = self.arrays[name]
        self.used.add(name)
        if "order" in node:
            order = node["order"]
            if (not isinstance(order, list) or sorted(order) != list(range(data.ndim))
                    or not all(type(i) is int for i in order)):
                raise ValueError(f"array {name}: bad axis order {order!r}")
            data = data.transpose(np.argsort(order))
        if tag == "scalar":
            if data.ndim != 0:
                raise ValueError(f"scalar {name}: shape {data.shape}, expected ()")
            value = data[()]
        elif tag == "bytes":
            if data.dtype != np.uint8 or data.ndim != 1:
                raise ValueError(f"bytes {name}: {data.dtype} {data.shape}, expected uint8 (n,)")
            value = data.tobytes()
        else:
            value = data
        self._cache[key] = value
        return value

    def node(self, node: Any, depth: int = 0) -> Any:
        if depth > MAX_DEPTH:
            raise ValueError(f"nested deeper than {MAX_DEPTH}")
        if node is None or isinstance(node, bool | int | float | str):
            return node
        d = depth + 1
        if isinstance(node, list):
            return [self.node(v, d) for v in node]
        if not isinstance(node, dict) or not isinstance(node.get("$"), str):
            raise ValueError(f"malformed node {str(node)[:60]!r}")
        tag = node["$"]
        if tag in ("array", "scalar", "bytes"):
            return self._array(node, tag)
        if tag == "tuple":
            check_keys(node, {"$", "v"}, what="tuple node")
            return tuple(self.node(v, d) for v in _list(node["v"], tag))
        if tag == "deque":
            check_keys(node, {"$", "maxlen", "v"}, what="deque node")
            maxlen = node["maxlen"]
            if maxlen is not None and (type(maxlen) is not int or maxlen < 0):
                raise ValueError(f"deque node: bad maxlen {maxlen!r}")
            items = _list(node["v"], tag)
            if maxlen is not None and len(items) > maxlen:
                raise ValueError(f"deque node: {len(items)} items for maxlen {maxlen}")
            return collections.deque((self.node(v, d) for v in items), maxlen)
        if tag == "dict":
            check_keys(node, {"$", "v"}, what="dict node")
            if not isinstance(node["v"], dict):
                raise ValueError("dict node: 'v' is not a mapping")
            return {k: self.node(v, d) for k, v in node["v"].items()}
        if tag == "obj":
            return self._object(node, d)
        raise ValueError(f"unknown node tag {tag!r}")

    def _object(self, node: dict[str, Any], depth: int) -> Any:
        check_keys(node, {"$", "type", "n", "v"}, what="object node")
        codec = _BY_NAME.get(node["type"]) if isinstance(node["type"], str) else None
        if codec is None:
            raise ValueError(f"unknown state type {node['type']!r}")
        key = ("obj", node["n"])
        if key in self._cache:
            return self._cache[key]
        try:
            value = codec.from_tree(self.node(node["v"], depth))
        except GpsSumoError as exc:
            raise ValueError(f"{codec.name}: {exc}") from None
        except (KeyError, TypeError, ValueError, IndexError) as exc:
            raise ValueError(f"{codec.name}: {_why(exc)}") from None
        self._cache[key] = value
        return value


def _list(value: Any, tag: str) -> list[Any]:
    if not isinstance(value, list):
        raise ValueError(f"{tag} node: 'v' is not a list")
    return value


def _why(exc: BaseException) -> str:
    text = str(exc.args[0]) if isinstance(exc, KeyError) and exc.args else str(exc)
    return (text.splitlines() or [type(exc).__name__])[0]


def decode(manifest: Any, arrays: dict[str, np.ndarray], kind: str) -> Any:
    """The tree of a :func:`encode` result; ValueError (one line) if anything is off."""
    check_keys(manifest, {"format", "version", "kind", "arrays", "tree"}, what="manifest")
    if manifest["format"] != FORMAT:
        raise ValueError(f"not a {FORMAT} file (format {manifest['format']!r})")
    if manifest["version"] != VERSION:
        raise ValueError(f"format version {manifest['version']!r}; this gps-sumo reads "
                         f"version {VERSION}")
    if manifest["kind"] != kind:
        raise ValueError(f"a {manifest['kind']!r} file, expected a {kind!r} file")
    table = manifest["arrays"]
    if not isinstance(table, dict):
        raise ValueError("manifest: 'arrays' is not a mapping")
    missing, unknown = sorted(set(table) - set(arrays)), sorted(set(arrays) - set(table))
    if missing or unknown:
        raise ValueError(f"arrays listed but missing {missing[:5]}, present but not listed "
                         f"{unknown[:5]}")
    for name, spec in table.items():
        a = arrays[name]
        check_keys(spec, {"dtype", "shape"}, what=f"array {name}")
        if a.dtype.name not in _DTYPES or a.dtype.name != spec["dtype"]:
            raise ValueError(f"array {name}: dtype {a.dtype}, the manifest says "
                             f"{spec['dtype']!r}")
        if list(a.shape) != spec["shape"]:
            raise ValueError(f"array {name}: shape {list(a.shape)}, the manifest says "
                             f"{spec['shape']!r}")
    dec = _Decoder(arrays)
    tree = dec.node(manifest["tree"])
    if dec.used != set(arrays):
        raise ValueError(f"arrays not used by the tree: {sorted(set(arrays) - dec.used)[:5]}")
    return tree


def load_state(path: Path, kind: str) -> Any:
    """The tree stored in ``path`` by :func:`save_state` with the same ``kind``.

    :class:`StateFileError` (one line, naming the file) if it is missing, not such a file, or
    malformed; :class:`LegacyPickleError` if it is an old pickle file (never unpickled).
    """
    path = Path(path)
    try:
        with path.open("rb") as f:
            return _read(f, str(path), f"gps-sumo migrate {path.parent} --trust-pickles", kind)
    except FileNotFoundError:
        raise StateFileError(f"{path}: not found") from None
    except IsADirectoryError:
        raise StateFileError(f"{path}: is a folder, not a state file") from None
    except PermissionError as exc:
        raise StateFileError(f"{path}: unreadable state file ({_why(exc)})") from None


def from_bytes(data: bytes, kind: str, name: str = "state bytes") -> Any:
    """:func:`load_state` of the bytes :func:`to_bytes` gives."""
    return _read(io.BytesIO(data), name, "gps-sumo migrate", kind)


def _read(f: IO[bytes], name: str, migrate: str, kind: str) -> Any:
    """The tree of the state file open as ``f`` (called ``name`` in errors)."""
    try:
        head = f.read(4)
        if head[:1] == b"\x80" or (head and head[:1] in b"(}]" and head != _ZIP_MAGIC):
            raise LegacyPickleError(
                f"{name}: an old-format pickle file, which gps-sumo no longer opens "
                f"(unpickling a file runs code from it); convert the run once with '{migrate}' "
                "if you trust where it came from")
        if head != _ZIP_MAGIC:
            raise StateFileError(f"{name}: not a gps-sumo state file (not an .npz archive)")
        f.seek(0)
        with np.load(f, allow_pickle=False) as npz:
            names = list(npz.files)
            if MANIFEST not in names:
                raise StateFileError(f"{name}: not a gps-sumo state file (no manifest)")
            arrays = {n: npz[n] for n in names if n != MANIFEST}
            raw = npz[MANIFEST]
    except (FileNotFoundError, IsADirectoryError, PermissionError):
        raise
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as exc:
        raise StateFileError(f"{name}: unreadable state file ({_why(exc)})") from None
    try:
        if raw.dtype != np.uint8 or raw.ndim != 1:
            raise ValueError("the manifest is not a UTF-8 byte array")
        manifest = json.loads(raw.tobytes().decode("utf-8"))
        return decode(manifest, arrays, kind)
    except (ValueError, TypeError, RecursionError, UnicodeDecodeError) as exc:
        raise StateFileError(f"{name}: malformed state file ({_why(exc)})") from None


def to_bytes(tree: Any, kind: str) -> bytes:
    """The bytes :func:`save_state` would write (for tests and in-memory copies)."""
    buf = io.BytesIO()
    _write(buf, *encode(tree, kind))
    return buf.getvalue()
