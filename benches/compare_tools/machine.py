"""The machine, its load, and the environment of single-threaded child processes."""

from __future__ import annotations

import os
import platform
import resource
import time
from pathlib import Path
from typing import Any, Dict, List


def load_average() -> List[float]:
    return [round(x, 2) for x in os.getloadavg()]


def wait_for_quiet(threshold: float, max_wait_s: float) -> Dict[str, Any]:
    """Sleep while the 1-minute load average is above ``threshold`` (at most ``max_wait_s``)."""
    start = time.monotonic()
    first = load_average()
    while os.getloadavg()[0] > threshold and time.monotonic() - start < max_wait_s:
        print(f"  load average {load_average()} above {threshold}: waiting", flush=True)
        time.sleep(30)
    return {
        "load_before_wait": first,
        "load_at_start": load_average(),
        "waited_s": round(time.monotonic() - start, 1),
        "quiet": os.getloadavg()[0] <= threshold,
    }


def machine_description() -> Dict[str, Any]:
    cpu = platform.processor() or "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = None
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal"):
                mem = f"{int(line.split()[1]) / 2**20:.1f} GiB"
    except OSError:
        pass
    return {
        "cpu": cpu,
        "logical_cpus": os.cpu_count(),
        "memory": mem,
        "os": platform.platform(),
        "python": platform.python_version(),
    }


def _child_cpu_s() -> float:
    u = resource.getrusage(resource.RUSAGE_CHILDREN)
    return u.ru_utime + u.ru_stime


def single_thread_env() -> Dict[str, str]:
    env = dict(os.environ)
    for var in ("OMP_NUM_THREADS", "NUMBA_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        env[var] = "1"
    return env
