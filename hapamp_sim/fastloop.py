"""The compiled closed loop: `simulate.closed_loop` compiled by numba.

The kernel is the very source of the reference path (`simulate.closed_loop` and
the `jitable` per-step functions it calls); numba compiles it into one machine
code loop that calls libmujoco's `mj_step` through the MjModel/MjData addresses
(`jit.physics_step`) and writes into numpy views of qpos, qvel, ctrl,
qfrc_applied, act and sensordata. Nothing returns to Python per step.

Why this route rather than an `mjcb_control` callback: the callback is
process-global state inside MuJoCo, and a Python loop around mj_step would
still cost a Python round trip per step; a compiled loop owns the whole
experiment, needs no global state and is a plain function call.

Compiled code is cached on disk (numba `cache=True`, in `__pycache__` next to
this file or numba's user cache). Numba only checks this file's timestamp, so
a stamp of the sources of every module the kernel compiles in is kept beside
the cache; when any of them changes, the cache is flushed and rebuilt.
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

import mujoco

from . import simulate
from .jit import HAVE_NUMBA

# Every module whose functions are compiled into the kernel.
KERNEL_MODULES = ("simulate", "controllers", "observers", "sensors", "plant", "contact", "surface", "operator",
                  "actuators", "jit", "fastloop")


def available() -> bool:
    """True when numba is installed, so the compiled path can run."""
    return HAVE_NUMBA


def _sources_digest() -> str:
    here = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for name in KERNEL_MODULES:
        h.update((here / f"{name}.py").read_bytes())
    h.update(mujoco.__version__.encode())
    return h.hexdigest()


if HAVE_NUMBA:
    from numba import njit

    @njit(cache=True, nogil=True)
    def _kernel(m_addr, d_addr, qpos, qvel, ctrl, qfrc, act, sensordata, cp, pp, op, lp, noise_m, noise_r, cs,
                co, pf, log, t_log, status):
        return simulate.closed_loop(m_addr, d_addr, qpos, qvel, ctrl, qfrc, act, sensordata, cp, pp, op, lp,
                                    noise_m, noise_r, cs, co, pf, log, t_log, status)

    def _refresh_cache() -> None:
        """Flush numba's cache of the kernel if any kernel source changed since it was written."""
        cache = getattr(_kernel, "_cache", None)
        path = getattr(cache, "_cache_path", None)
        if not path:
            return
        stamp = Path(path) / "hapamp_kernel.sha256"
        digest = _sources_digest()
        try:
            if stamp.read_text() == digest:
                return
        except OSError:
            pass
        cache.flush()
        try:
            os.makedirs(path, exist_ok=True)
            stamp.write_text(digest)
        except OSError:
            pass  # read-only install: numba then compiles in memory each process

    _refresh_cache()


def run_compiled(setup: simulate.LoopSetup) -> simulate.LoopResult:
    """The compiled closed loop; same inputs and outputs as simulate.run_reference."""
    if not HAVE_NUMBA:
        raise RuntimeError("the compiled loop needs numba (pip install numba)")
    data = mujoco.MjData(setup.model)
    cs, co, pf, log, t_log, status = simulate.new_buffers(setup)
    _kernel(setup.model._address, data._address, data.qpos, data.qvel, data.ctrl, data.qfrc_applied, data.act,
            data.sensordata, setup.cp, setup.pp, setup.op, setup.lp, setup.noise_m, setup.noise_r, cs, co, pf, log,
            t_log, status)
    return simulate.finish(setup, log, t_log, status)
