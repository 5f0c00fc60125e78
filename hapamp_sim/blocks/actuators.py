"""Actuators: from the controller's current references to the amplifier input.

The amplifier is modelled in MuJoCo (models/*.xml, hapamp_sim/model.py):
saturation at the current limit (ctrlrange) and an optional first-order lag
(actuator dynamics filterexact, time constant `amplifier_time_constant`); the
actuator gear is the true force or torque constant, so ctrl is a current in A.

Here: the optional one-sample computation delay (the reference computed at
step k is applied at step k+1) and the current actually flowing, for logging (SIGNALS).

Parameters: `ActuatorParams` per side, from the master / replica section (current_limit), the
controller's computation_delay and the model (the lag's act address). State: one float64 array
of ACT_SIZE per side (`initial_state`): ACT_I_PREV, the previous period's current reference (A).
Linear forms: `linear_form(delayed)` (z^-1 with the delay) beside `amplifier_input`, `lag_linear_form(tau, h)`
(MuJoCo's filterexact at the physics step) for the amplifier lag.
"""
from __future__ import annotations

from typing import NamedTuple

from ..jit import jitable

#: Logged by the actuators.
SIGNALS = (
    ("i_m", "A", "master current applied"),
    ("i_r", "A", "replica current applied"),
)

ACT_I_PREV = 0
ACT_SIZE = 1


class ActuatorParams(NamedTuple):
    """delayed (0/1): the one-period computation delay; i_limit (A): the amplifier's saturation;
    actadr: MuJoCo act address of the amplifier lag's state, -1 without a lag."""

    delayed: int
    i_limit: float
    actadr: int


def make_params(d, side: str, actadr: int) -> ActuatorParams:
    """ActuatorParams of side 'master' or 'replica' of a resolved scenario; actadr from the built model."""
    return ActuatorParams(delayed=1 if d["controller"]["computation_delay"] else 0,
                          i_limit=d[side]["current_limit"], actadr=int(actadr))


def initial_state():
    """One side's actuator state at rest (no previous current reference: 0 A)."""
    import numpy as np
    return np.zeros(ACT_SIZE)


@jitable
def amplifier_input(ap, s, i_ref):
    """Current sent to the amplifier (A) this period; s (ACT_SIZE) keeps i_ref for the next period."""
    u = s[ACT_I_PREV] if ap.delayed else i_ref
    s[ACT_I_PREV] = i_ref
    return u


@jitable
def applied_current(ap, ctrl, act):
    """Current flowing (A): the amplifier state act[ap.actadr] with lag, else the saturated input ctrl."""
    if ap.actadr >= 0:
        return act[ap.actadr]
    limit = ap.i_limit
    return limit if ctrl > limit else (-limit if ctrl < -limit else ctrl)


def linear_form(delayed):
    """Linear form of amplifier_input: u = i_ref (no delay) or u_k = i_ref_{k-1} (state i_prev)."""
    from .linear_form import form, static
    if int(delayed):
        return form(("i_prev",), ("i_ref",), ("u",), B={("i_prev", "i_ref"): 1.0}, C={("u", "i_prev"): 1.0})
    return static(("i_ref",), ("u",), {("u", "i_ref"): 1.0})


def lag_linear_form(tau, h):
    """The amplifier (MuJoCo actuator dynamics) over one physics step h (s): the current that makes the force.

    tau > 0 (dyntype filterexact): act' = act + (ctrl - act)(1 - exp(-h / tau)), the exact discretisation of
    act_dot = (ctrl - act) / tau for ctrl held over the step; the force of the step uses act before the
    update (MuJoCo's default actearly = false). State act; input ctrl; output i (= act).
    tau = 0: i = ctrl (no state). The saturation (ctrlrange) is left out: linear inside the limit.
    https://mujoco.readthedocs.io/en/stable/XMLreference.html#actuator-general-dyntype
    """
    import numpy as np
    from .linear_form import form, static
    if np.all(np.asarray(tau) == 0.0):
        return static(("ctrl",), ("i",), {("i", "ctrl"): 1.0})
    g = 1.0 - np.exp(-h / np.asarray(tau, dtype=float))
    return form(("act",), ("ctrl",), ("i",), A={("act", "act"): 1.0 - g}, B={("act", "ctrl"): g},
                C={("i", "act"): 1.0})
