"""Print what decides this machine's floating-point results (:mod:`gps_sumo.machine`) and
numpy's BLAS build (``numpy.show_config()``). Read-only: it changes nothing.

    .venv/bin/python scripts/machine_report.py
"""

from __future__ import annotations

import platform
from pathlib import Path


def main() -> None:
    import numpy as np
    import torch

    from gps_sumo.machine import arithmetic

    facts = arithmetic()
    print(f"machine: {platform.machine()}, {facts['cpus']} CPUs, {facts['cpu']}")
    print(f"cpu flags: {' '.join(facts['cpu_flags']) or 'none of interest'}")
    print(f"environment: {facts['environment'] or 'no BLAS/OpenMP variables set'}")
    print(f"numpy {np.__version__}, torch {torch.__version__} "
          f"(cpu capability {facts['torch_cpu_capability']})")
    for lib in facts["blas"]:
        print(f"threadpool: {lib['internal_api']} {lib['version']} "
              f"kernel={lib['architecture']} threads={lib['num_threads']} "
              f"({Path(lib['filepath'] or '').name})")
    np.show_config()


if __name__ == "__main__":
    main()
