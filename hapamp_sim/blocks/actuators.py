"""Actuators: from the controller's current references to the amplifier input.

The amplifier is modelled in MuJoCo (models/*.xml, hapamp_sim/model.py):
saturation at the current limit (ctrlrange) and an optional first-order lag
(actuator dynamics filterexact, time constant `amplifier_time_constant`); the
actuator gear is the true force or torque constant, so ctrl is a current in A.

Here: the optional one-sample computation delay (the reference computed at
step k is applied at step k+1) and the current actually flowing, for logging (SIGNALS).
Linear form: `linear_form(...)` (z^-1 with the delay, the lag's pole) goes beside `amplifier_input`.
"""
from __future__ import annotations
from ..loop.jit import jitable

#: Logged by the actuators.
SIGNALS = (
    ("i_m", "A", "master current applied"),
    ("i_r", "A", "replica current applied"),
)


@jitable
def amplifier_input(i_ref, i_ref_prev, delayed):
    """Current sent to the amplifier (A) this period."""
    return i_ref_prev if delayed else i_ref


@jitable
def applied_current(ctrl, act, has_lag, limit):
    """Current flowing (A): the amplifier state with lag, else the saturated input."""
    if has_lag:
        return act
    return limit if ctrl > limit else (-limit if ctrl < -limit else ctrl)
