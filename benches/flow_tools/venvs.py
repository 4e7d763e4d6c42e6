"""The machine, its load, the tools' venvs and the child processes that run the workers in them."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

from flow_tools.config import SCRIPT, VENVS


def load_average() -> List[float]:
    return [round(x, 2) for x in os.getloadavg()]


def machine_description() -> Dict[str, Any]:
    """The machine, as the packing benchmark records it (its `compare_tools` package lies beside this one)."""
    from compare_tools.machine import machine_description as describe

    return describe()


def thread_env(threads: int) -> Dict[str, str]:
    env = dict(os.environ)
    for var in ("OMP_NUM_THREADS", "NUMBA_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        env[var] = str(threads)
    return env


def ensure_venv(name: str, requirements: List[str], probe: str, install: bool) -> Optional[Path]:
    """The python of ``target/bench-venvs/NAME`` with ``probe`` importable, created when allowed."""
    venv = VENVS / name
    py = venv / "bin" / "python"
    if py.exists() and subprocess.run([str(py), "-c", f"import {probe}"], capture_output=True).returncode == 0:
        return py
    if not install:
        return None
    print(f"  installing {' '.join(requirements)} into {venv}", flush=True)
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    subprocess.run([str(py), "-m", "pip", "install", "-q", *requirements], check=True)
    return py


def venv_versions(py: Path, modules: Sequence[str]) -> Dict[str, str]:
    code = "import importlib; " + "; ".join(f"print(importlib.import_module('{m}').__version__)" for m in modules)
    out = subprocess.run([str(py), "-c", code], capture_output=True, text=True, check=True).stdout.split()
    return dict(zip(modules, out))


def run_worker(py: Path, flag: str, jobs: List[Dict[str, Any]], workdir: Path, tag: str, threads: int) -> List[Any]:
    spec = workdir / f"{tag}.json"
    spec.write_text(json.dumps({"jobs": jobs}))
    proc = subprocess.run(
        [str(py), str(SCRIPT), flag, str(spec)], env=thread_env(threads), capture_output=True, text=True
    )
    if proc.returncode != 0:
        raise RuntimeError(f"{flag} failed ({proc.returncode}):\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return json.loads((workdir / f"{tag}-out.json").read_text())
