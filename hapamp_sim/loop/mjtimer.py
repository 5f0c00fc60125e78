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

from ..shared import Held

_LIB = {"slot": None, "looked": False}


def _slot():
    """libmujoco's `mjcb_time` (a ctypes c_void_p living in the library), or None."""
    if not _LIB["looked"]:
        _LIB["looked"] = True
        try:
            from ..jit import libmujoco_path
            _LIB["slot"] = ctypes.c_void_p.in_dll(ctypes.CDLL(libmujoco_path()), "mjcb_time")
        except (RuntimeError, OSError, ValueError):
            _LIB["slot"] = None
    return _LIB["slot"]


def callback():
    """The address in libmujoco's mjcb_time now (None: no callback, MuJoCo's timers do nothing)."""
    slot = _slot()
    return None if slot is None else slot.value


def _clear():
    saved = _slot().value
    _slot().value = None
    return saved


def _restore(saved) -> None:
    _slot().value = saved


_TIMERS_OFF = Held(_clear, _restore)


def off():
    """MuJoCo's timers off (mjcb_time NULL) inside the block; the callback that was set is back after
    (a no-op context where libmujoco cannot be found)."""
    if _slot() is None:
        from contextlib import nullcontext
        return nullcontext()
    return _TIMERS_OFF.held()
