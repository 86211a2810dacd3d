"""Print what decides this machine's floating-point results: the CPU model and flags that
matter for kernel choice, numpy's BLAS build (``numpy.show_config()``), the BLAS kernels
selected at run time (threadpoolctl), torch's CPU capability, and any OPENBLAS_* / MKL_* /
ATEN_* variables the environment sets. Read-only: it changes nothing.

    .venv/bin/python scripts/machine_report.py
"""

from __future__ import annotations

import os
import platform
from pathlib import Path


def cpu_model() -> tuple[str, list[str]]:
    """The CPU's model name and its SIMD flags of interest (from /proc/cpuinfo)."""
    model, flags = platform.processor() or "unknown", []
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.is_file():
        for line in cpuinfo.read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() == "model name" and model in ("unknown", platform.processor()):
                model = value.strip()
            elif key.strip() == "flags" and not flags:
                wanted = ("sse4_2", "avx", "avx2", "fma", "avx512f", "avx512_vnni", "amx_tile")
                flags = [f for f in value.split() if f in wanted]
    return model, flags


def main() -> None:
    import numpy as np
    import scipy.linalg  # noqa: F401  (loads scipy's own OpenBLAS so threadpoolctl lists it)
    import torch
    from threadpoolctl import threadpool_info

    model, flags = cpu_model()
    print(f"machine: {platform.machine()}, {os.cpu_count()} CPUs, {model}")
    print(f"cpu flags: {' '.join(flags) or 'none of interest'}")
    env = {k: v for k, v in os.environ.items() if k.startswith(("OPENBLAS_", "MKL_", "ATEN_",
                                                                "OMP_", "GOTO"))}
    print(f"environment: {env or 'no BLAS/OpenMP variables set'}")
    print(f"numpy {np.__version__}, torch {torch.__version__} "
          f"(cpu capability {torch.backends.cpu.get_cpu_capability()})")
    for lib in threadpool_info():
        print(f"threadpool: {lib.get('internal_api')} {lib.get('version')} "
              f"kernel={lib.get('architecture')} threads={lib.get('num_threads')} "
              f"({Path(lib.get('filepath', '')).name})")
    np.show_config()


if __name__ == "__main__":
    main()
