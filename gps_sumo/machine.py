"""What decides this machine's floating-point results, for logs and benchmark files: the CPU
model and its SIMD flags, the BLAS libraries loaded and the kernels they selected
(threadpoolctl), torch's CPU capability, and the BLAS / OpenMP variables the environment sets.
Read-only: nothing here changes a setting."""

from __future__ import annotations

import os
import platform
from pathlib import Path
from typing import Any

SIMD_FLAGS = ("sse4_2", "avx", "avx2", "fma", "avx512f", "avx512_vnni", "amx_tile")
ENV_PREFIXES = ("OPENBLAS_", "MKL_", "ATEN_", "OMP_", "GOTO")


def cpu_model() -> tuple[str, list[str]]:
    """The CPU's model name and its flags of :data:`SIMD_FLAGS` (from /proc/cpuinfo;
    ``platform.processor()`` and no flags where there is none)."""
    fields: dict[str, str] = {}
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.is_file():
        for line in cpuinfo.read_text().splitlines():
            key, _, value = line.partition(":")
            fields.setdefault(key.strip(), value.strip())  # the first CPU's
    model = fields.get("model name") or platform.processor() or platform.machine()
    return model, [f for f in fields.get("flags", "").split() if f in SIMD_FLAGS]


def arithmetic() -> dict[str, Any]:
    """``{"cpu", "cpu_flags", "cpus", "blas": [{internal_api, version, architecture,
    num_threads, filepath}], "torch_cpu_capability", "environment"}``."""
    import scipy.linalg  # noqa: F401  (loads scipy's own OpenBLAS so threadpoolctl lists it)
    import torch
    from threadpoolctl import threadpool_info

    model, flags = cpu_model()
    return {"cpu": model, "cpu_flags": flags, "cpus": os.cpu_count(),
            "blas": [{k: lib.get(k) for k in ("internal_api", "version", "architecture",
                                              "num_threads", "filepath")}
                     for lib in threadpool_info()],
            "torch_cpu_capability": torch.backends.cpu.get_cpu_capability(),
            "environment": {k: v for k, v in os.environ.items() if k.startswith(ENV_PREFIXES)}}
