"""One line that says what machine a benchmark ran on (shared by the bench scripts)."""

from __future__ import annotations

import os
import platform

import numpy as np
import scipy


def machine(**versions: str) -> str:
    """CPU, cores, OS and the versions of Python, NumPy, SciPy and any `versions` given."""
    cpu = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            names = [line.split(":", 1)[1].strip() for line in f if line.startswith("model name")]
        cpu = names[0] if names else cpu
    except OSError:
        pass
    extra = "".join(f", {name} {version}" for name, version in versions.items())
    return (
        f"{cpu}, {os.cpu_count()} logical cores; {platform.system()} {platform.release()}; "
        f"Python {platform.python_version()}, NumPy {np.__version__}, SciPy {scipy.__version__}"
        f"{extra}"
    )
