"""MuJoCo's warnings routed into the project's error path, never to MUJOCO_LOG.TXT or the console.

Without a user handler MuJoCo appends each warning to ``MUJOCO_LOG.TXT`` in
the current folder and prints it. :func:`install` (done when
hapamp_sim.loop.simulate is imported) sets ``mujoco.set_mju_user_warning`` and
turns MuJoCo's own log file and console output off. A warning raised during a
run (between :func:`begin` and :func:`end`, on that thread: MuJoCo calls the
handler on the thread that steps, the compiled kernel included) is collected
and becomes part of the run's SimulationDiverged / SimulationError message (see
simulate.finish), or, for a run that completes, one ``MujocoWarning``; a warning
outside a run is a ``MujocoWarning`` as well (the CLI prints a warning as one line).

MuJoCo's errors (mju_error) are raised by the bindings as ``mujoco.FatalError``
already; the log file is off for them too. MuJoCo warns once per kind per
MjData, so a diverging run yields a handful of lines at most; MAX_KEPT bounds
what is kept.
"""
from __future__ import annotations

import threading
import warnings
from typing import List, Optional

import mujoco

MAX_KEPT = 8

_local = threading.local()
_installed = False


class MujocoWarning(RuntimeWarning):
    """A MuJoCo warning raised outside a hapamp run."""


def _on_warning(message: str) -> None:
    text = " ".join(str(message).split())
    kept: Optional[List[str]] = getattr(_local, "kept", None)
    if kept is None:
        warnings.warn(f"MuJoCo: {text}", MujocoWarning, stacklevel=2)
    elif len(kept) < MAX_KEPT:
        kept.append(text)


def install() -> None:
    """Route MuJoCo's warnings here and switch its log file and console output off (idempotent)."""
    global _installed
    if _installed:
        return
    mujoco.set_mju_user_warning(_on_warning)
    config = getattr(mujoco, "MjLogConfig", None)  # MuJoCo >= 3.4: the log file is a setting as well
    if config is not None:
        try:
            c = config.get()
            c.logto_file = False
            c.logto_console = False
            c.set()
        except Exception:  # noqa: BLE001 - a binding without these fields: the user handler is enough
            pass
    _installed = True


def begin() -> None:
    """Start collecting this thread's MuJoCo warnings (the start of a run)."""
    _local.kept = []


def end() -> List[str]:
    """Stop collecting; return the warnings since begin() (one line each, at most MAX_KEPT)."""
    kept = getattr(_local, "kept", None) or []
    _local.kept = None
    return kept


def warn(said: str) -> None:
    """describe()'s text, if any, as a MujocoWarning (a run that completed despite a MuJoCo warning)."""
    if said:
        warnings.warn(f"MuJoCo warned during the run: {said[len('; MuJoCo warned: '):]}", MujocoWarning,
                      stacklevel=3)


def describe(messages: List[str]) -> str:
    """'' or '; MuJoCo warned: <first> (+N more)', to append to an error message."""
    if not messages:
        return ""
    more = f" (+{len(messages) - 1} more)" if len(messages) > 1 else ""
    return f"; MuJoCo warned: {messages[0].rstrip('.')}{more}"
