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
this file or numba's user cache). Numba keys its cache index on this file's
timestamp only, so the index key is extended with a digest of the sources of
every module the kernel compiles in, taken when this process imported them:
a process only loads, and only saves, kernels built from the very sources it
runs (a long-lived notebook with older code cannot poison the cache for newer
processes, nor load theirs).
"""
from __future__ import annotations

import hashlib
import sys
from pathlib import Path

import mujoco

from . import simulate
from .. import jit
from ..jit import HAVE_NUMBA

# Every module whose functions are compiled into the kernel (recorded by `jitable`), and the two that build it.
KERNEL_MODULES = tuple(simulate.KERNEL_MODULES) + (jit.__name__, __name__)


def available() -> bool:
    """True when the compiled path can run: numba installed, JIT not disabled, libmujoco bound."""
    if not HAVE_NUMBA:
        return False
    from numba import config
    from ..jit import libmujoco_bound
    return not config.DISABLE_JIT and libmujoco_bound()


def _sources_digest() -> str:
    """sha256 of the kernel modules' sources (as loaded: module __file__) and MuJoCo's version."""
    h = hashlib.sha256()
    for name in KERNEL_MODULES:
        h.update(Path(sys.modules[name].__file__).read_bytes())
    h.update(mujoco.__version__.encode())
    return h.hexdigest()


# Digest of the kernel's sources as imported by this process (simulate imported them all).
SOURCES_DIGEST = None


def key_cache_on_sources(kernel, *extra: str) -> None:
    """Extend a numba kernel's disk-cache key (numba's: the defining file's timestamp) with SOURCES_DIGEST
    and extra digests (another module compiled in), so a process loads only kernels of its own sources."""
    cache_file = getattr(getattr(kernel, "_cache", None), "_cache_file", None)
    if cache_file is not None and hasattr(cache_file, "_source_stamp"):
        cache_file._source_stamp = (cache_file._source_stamp, SOURCES_DIGEST, *extra)
    if cache_file is not None and hasattr(cache_file, "_load_index"):
        cache_file._load_index = _tolerant(cache_file._load_index)


def _tolerant(load_index):
    """numba unpickles an index's overload keys before it compares the stamp, so an index written by other
    sources whose parameter types have since been renamed or removed (a NamedTuple class gone after an
    update) raises AttributeError instead of reading as stale: read it as empty (numba then recompiles and
    rewrites it)."""
    def load():
        try:
            return load_index()
        except Exception:  # noqa: BLE001  (any unreadable index is just not ours)
            return {}
    return load

if jit.enable():
    from numba import njit

    SOURCES_DIGEST = _sources_digest()

    # error_model="numpy": a float division by zero gives IEEE inf/nan instead of raising. Every divisor the
    # kernel meets is validated > 0 (or guarded), so results are bit for bit the same; without the raise
    # branches numba prunes the per-call reference counting of the state arrays passed into the blocks
    # (controller_step: 26 NRT incref/decref calls a period before, none after), which cost ~6 % of the loop.
    @njit(cache=True, nogil=True, error_model="numpy")
    def _kernel(m_addr, d_addr, mj, params, state, noise, out):
        return simulate.closed_loop(m_addr, d_addr, mj, params, state, noise, out)

    key_cache_on_sources(_kernel)


def _arguments(setup: simulate.LoopSetup):
    """(MjData, the kernel's arguments) for one run of a prepared setup."""
    data = mujoco.MjData(setup.model)
    state, out = simulate.new_buffers(setup)
    return data, (setup.model._address, data._address, simulate.mj_views(data), setup.params, state, setup.noise,
                  out)


def load(setup: simulate.LoopSetup) -> None:
    """Load (or compile) the kernel for this setup's argument types now, so that run_compiled only runs it.

    numba does this on the kernel's first call anyway (~0.45 s warm: its CPU target's initialisation and the
    disk cache); doing it first lets api.run start the work it overlaps with the simulation only once the GIL
    is free, and keeps the load out of the simulation's wall time. Once the process has an overload it returns
    at once (a batch worker's next case): the loop's arguments have the same types for every scenario, and a
    setup whose types differed would have numba load its overload on the kernel's first call, as before."""
    if not available() or _kernel.signatures:
        return
    from numba import typeof

    from .. import mjlog
    try:
        _, args = _arguments(setup)
        _kernel.compile(tuple(typeof(a) for a in args))
    finally:
        mjlog.end()  # new_buffers began collecting MuJoCo's warnings for a run: this is none


def run_compiled(setup: simulate.LoopSetup) -> simulate.LoopResult:
    """The compiled closed loop; same inputs and outputs as simulate.run_reference."""
    if not available():
        raise RuntimeError("the compiled loop needs numba with JIT enabled and libmujoco "
                           "(see hapamp_sim.jit); use engine='reference'")
    data, args = _arguments(setup)
    state, out = args[4], args[6]
    try:
        _kernel(*args)
    except BaseException:  # as in simulate.run_reference: stop collecting MuJoCo's warnings on this thread
        from .. import mjlog
        mjlog.end()
        raise
    return simulate.finish(setup, data, *out)
