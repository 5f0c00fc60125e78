"""Compilation support for the per-step functions.

`jitable` marks a plain per-step function (sensors, observers, controllers,
plant, the closed loop itself) as compilable by numba: called from Python it is
the unchanged Python function (the reference path), called from compiled code
numba compiles it into the caller. Without numba installed it is a no-op.

`physics_step(model, data)` advances MuJoCo by one step: from Python it is
`mujoco.mj_step(model, data)`; in compiled code `model` and `data` are the
integer addresses of the C structs (`MjModel._address`, `MjData._address`) and
it calls `mj_step` in libmujoco directly, resolved by symbol name at load time
so the compiled code can be cached on disk.
"""
from __future__ import annotations

import ctypes
import glob
import os

import mujoco

try:
    import numba  # noqa: F401
    from numba.extending import register_jitable
    HAVE_NUMBA = True
except ImportError:  # the reference path does not need numba
    HAVE_NUMBA = False


#: Modules (dotted names) that define a `jitable` function, in the order they were first seen. The compiled
#: kernel's disk cache is keyed on their sources (fastloop), so a new block module cannot be left off by hand.
JITABLE_MODULES: list = []


def jitable(fn):
    """Mark fn as compilable into numba code; fn itself is returned unchanged. Records fn's module."""
    if fn.__module__ not in JITABLE_MODULES:
        JITABLE_MODULES.append(fn.__module__)
    return register_jitable(fn) if HAVE_NUMBA else fn


def physics_step(model, data):
    """One MuJoCo step (reference path: the Python bindings)."""
    mujoco.mj_step(model, data)


def libmujoco_path() -> str:
    """The libmujoco shared library of the imported mujoco package, checked to be that very version.

    Candidates next to the package are tried, those naming mujoco.__version__ first; the one
    whose mj_version() equals the bindings' is taken (a stale library of another version
    would have another struct layout). Raises RuntimeError when none matches.
    """
    here = os.path.dirname(mujoco.__file__)
    found = (glob.glob(os.path.join(here, "libmujoco.so*")) + glob.glob(os.path.join(here, "libmujoco*.dylib"))
             + glob.glob(os.path.join(here, "mujoco.dll")))
    found.sort(key=lambda f: (mujoco.__version__ not in os.path.basename(f), f))
    for path in found:
        try:
            if ctypes.CDLL(path).mj_version() == mujoco.mj_version():
                return path
        except (OSError, AttributeError):
            continue
    raise RuntimeError(f"no libmujoco of version {mujoco.__version__} next to {mujoco.__file__}")


_LIBMUJOCO = None


def libmujoco_bound() -> bool:
    """True once libmujoco's symbols are loaded for compiled code (done at import when possible)."""
    return _LIBMUJOCO is not None


if HAVE_NUMBA:
    import llvmlite.binding as _llvm
    from llvmlite import ir as _ir
    from numba import types as _types
    from numba.core import cgutils as _cgutils
    from numba.extending import intrinsic as _intrinsic
    from numba.extending import overload as _overload

    try:
        _LIBMUJOCO = libmujoco_path()
        _llvm.load_library_permanently(_LIBMUJOCO)
    except (RuntimeError, OSError):  # e.g. a mujoco build that keeps the library elsewhere
        _LIBMUJOCO = None  # the reference path still works; fastloop.available() says no

    @_intrinsic
    def _mj_step_c(typingctx, model_addr, data_addr):
        """Call `void mj_step(const mjModel*, mjData*)` by symbol name."""
        sig = _types.void(_types.intp, _types.intp)

        def codegen(context, builder, signature, args):
            ptr = _ir.IntType(8).as_pointer()
            fnty = _ir.FunctionType(_ir.VoidType(), [ptr, ptr])
            fn = _cgutils.get_or_insert_function(builder.module, fnty, "mj_step")
            builder.call(fn, [builder.inttoptr(args[0], ptr), builder.inttoptr(args[1], ptr)])
            return context.get_dummy_value()

        return sig, codegen

    @_overload(physics_step)
    def _physics_step_compiled(model, data):
        if isinstance(model, _types.Integer) and isinstance(data, _types.Integer):
            return lambda model, data: _mj_step_c(model, data)
        return None
