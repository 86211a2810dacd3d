"""SAC's checkpoint without pickle: the SB3 model file read with nothing unpickled, and the
replay buffer as arrays.

``model.save`` writes a zip whose ``data`` JSON holds some fields cloudpickled (the policy
class, the spaces, the learning-rate schedule, the last observation, the episode buffers).
:func:`load_model` never lets SB3 unpickle them: every such field is given through
``custom_objects``, from the fresh model the learner built for this run (its own class, its env's
spaces, its schedule; SB3 resets the last observation on load and rebuilds the schedule
anyway), and SB3 reads the ``.pth`` weights with ``torch.load(weights_only=True)``. The replay
buffer (``model.save`` leaves it out) is stored as its filled rows
(:func:`buffer_arrays`) and written back into the loaded model's empty buffer of the same size
(:func:`restore_buffer`).
"""

from __future__ import annotations

import io
import json
import pickle
import zipfile
from typing import Any

import numpy as np

from gps_sumo.errors import GpsSumoError

__all__ = ["buffer_arrays", "load_model", "restore_buffer"]

_BUFFER_ARRAYS = ("observations", "next_observations", "actions", "rewards", "dones",
                  "timeouts")
SERIALIZED = ":serialized:"  # SB3's marker of a cloudpickled field


def _serialized_fields(model_zip: bytes) -> list[str]:
    """The top-level ``data`` fields SB3 would unpickle (a dict with ``:serialized:``)."""
    try:
        with zipfile.ZipFile(io.BytesIO(model_zip)) as archive:
            data = json.loads(archive.read("data").decode("utf-8"))
    except (zipfile.BadZipFile, KeyError, ValueError, UnicodeDecodeError) as exc:
        raise GpsSumoError(f"SAC checkpoint: not an SB3 model file ({exc})") from None
    if not isinstance(data, dict):
        raise GpsSumoError("SAC checkpoint: its model data is not a mapping")
    return [k for k, v in data.items() if isinstance(v, dict) and SERIALIZED in v]


def load_model(model_zip: bytes, fresh: Any, env: Any) -> Any:
    """The SAC model of ``model_zip`` (bytes of ``model.save``) on ``env``, every pickled field
    replaced by ``fresh``'s (a model built by this run's settings); nothing is unpickled."""
    from stable_baselines3 import SAC

    custom = {name: getattr(fresh, name, None) for name in _serialized_fields(model_zip)}
    try:
        return SAC.load(io.BytesIO(model_zip), env=env, device="cpu", custom_objects=custom)
    except pickle.UnpicklingError:  # torch's own text would say how to load it unsafely
        raise GpsSumoError("SAC checkpoint: its weights hold objects beyond tensors and plain "
                           "data, which gps-sumo never loads") from None
    except Exception as exc:  # SB3 and torch raise many kinds
        first = str(exc).splitlines()[0] if str(exc) else ""
        raise GpsSumoError(f"SAC checkpoint: cannot load its model ({type(exc).__name__}: "
                           f"{first})") from None


def buffer_arrays(buffer: Any) -> dict[str, Any]:
    """The filled rows of an SB3 ``ReplayBuffer``: ``{name: (n, n_envs, ...) array}`` for its
    arrays, plus ``pos``, ``full`` and ``size`` (its capacity)."""
    n = buffer.buffer_size if buffer.full else buffer.pos
    arrays = {name: np.ascontiguousarray(getattr(buffer, name)[:n])
              for name in _BUFFER_ARRAYS if getattr(buffer, name, None) is not None}
    return {"arrays": arrays, "pos": int(buffer.pos), "full": bool(buffer.full),
            "size": int(buffer.buffer_size)}


def restore_buffer(buffer: Any, state: Any) -> None:
    """Write :func:`buffer_arrays` back into an empty buffer of the same capacity (one-line
    GpsSumoError if they do not fit)."""
    try:
        size, pos, full, arrays = state["size"], state["pos"], state["full"], state["arrays"]
    except (KeyError, TypeError) as exc:
        raise GpsSumoError(f"SAC checkpoint: bad replay buffer ({exc})") from None
    if size != buffer.buffer_size or not isinstance(arrays, dict):
        raise GpsSumoError(f"SAC checkpoint: a replay buffer of {size} rows, this run's holds "
                           f"{buffer.buffer_size}")
    if type(pos) is not int or not 0 <= pos < max(size, 1) + 1 or type(full) is not bool:
        raise GpsSumoError("SAC checkpoint: bad replay buffer position")
    n = size if full else pos
    for name, value in arrays.items():
        target = getattr(buffer, name, None) if name in _BUFFER_ARRAYS else None
        if (target is None or not isinstance(value, np.ndarray)
                or value.shape != (n, *target.shape[1:])):
            raise GpsSumoError(f"SAC checkpoint: replay buffer {name!r} does not fit this run")
        target[:n] = value
    buffer.pos, buffer.full = pos, full
