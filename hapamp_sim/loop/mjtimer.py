"""MuJoCo's profiling timers off while a closed loop runs.

mj_step times each of its stages through the global callback `mjcb_time` when one is set. The mujoco Python
bindings set it at import to a clock of their own, so that `MjData.timer` reads in Python (google-deepmind/
mujoco issue #2354); `mujoco.set_mjcb_time(None)` puts that clock back rather than clearing it. Each call is a
clock_gettime, a dozen or more per step: on this project's paper scenario they were ~30 % of the closed loop
(perf: `__vdso_clock_gettime` under mj_fwdPosition, mj_collision, mj_EulerSkip; the loop 1.44x faster without).

The closed loops never read `MjData.timer`, so `off()` sets `mjcb_time` to NULL in libmujoco for the run and
puts back whatever was there. It is process-global state, so nested runs and runs on several threads are
counted: the first one in turns the timers off, the last one out restores the callback. The timers record
durations only: the physics is the same to the bit (tests/test_fastloop.py). Where libmujoco cannot be found
(`jit.libmujoco_path`), nothing changes.
"""
from __future__ import annotations

import ctypes
import threading
from contextlib import contextmanager

_LOCK = threading.Lock()
_STATE = {"depth": 0, "saved": None, "slot": None, "looked": False}


def _slot():
    """libmujoco's `mjcb_time` (a ctypes c_void_p living in the library), or None."""
    if not _STATE["looked"]:
        _STATE["looked"] = True
        try:
            from .jit import libmujoco_path
            _STATE["slot"] = ctypes.c_void_p.in_dll(ctypes.CDLL(libmujoco_path()), "mjcb_time")
        except (RuntimeError, OSError, ValueError):
            _STATE["slot"] = None
    return _STATE["slot"]


def callback():
    """The address in libmujoco's mjcb_time now (None: no callback, MuJoCo's timers do nothing)."""
    slot = _slot()
    return None if slot is None else slot.value


@contextmanager
def off():
    """MuJoCo's timers off (mjcb_time NULL) inside the block; the callback that was set is back after."""
    slot = _slot()
    if slot is None:
        yield
        return
    with _LOCK:
        if _STATE["depth"] == 0:
            _STATE["saved"] = slot.value
            slot.value = None
        _STATE["depth"] += 1
    try:
        yield
    finally:
        with _LOCK:
            _STATE["depth"] -= 1
            if _STATE["depth"] == 0:
                slot.value = _STATE["saved"]
                _STATE["saved"] = None
