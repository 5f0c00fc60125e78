"""Operator: the hand on the master (docs/contract.md, "One experiment").

impedance (default):  f_h = F_op(t) - K_h (x_m - xbar_m) - B_h xd_m
constant_force:       f_h = F_op(t)
F_op ramps linearly from 0 to the pressing force over `ramp_time`; xbar_m is a
slow mean of x_m, d xbar/dt = (x_m - xbar) / tau_h, integrated exactly over each
physics step. f_h acts on the master along +x (the push direction), so the
master's reaction force is f_m^ext = -f_h. The hand is part of the plant: it
uses the true master position and velocity.

State: one float64 array of OP_SIZE (`initial_state`): OP_XBAR, xbar_m (m), set to the master's start
position by the loop. Signals it logs: SIGNALS.
Linear form: `linear_form(p)` (K_h, B_h, the mean's pole) beside `hand_force` and `mean_update`.
"""
from __future__ import annotations

import math
from typing import NamedTuple
from ..loop.jit import jitable

#: The operator models (scenario `operator.model`), in the order the docs list them; make_params decodes them.
MODELS = ("impedance", "constant_force")

#: Logged by the operator.
SIGNALS = (
    ("f_h", "N", "operator force on the master, +x push"),
    ("f_m_true", "N", "true master reaction force, -f_h"),
)


OP_XBAR = 0
OP_SIZE = 1


class OperatorParams(NamedTuple):
    """impedance: 1 or 0; force (N), ramp_time (s), stiffness (N/m), damping (N s/m);
    mean_gain = 1 - exp(-h / tau_h) for the physics step h."""

    impedance: int
    force: float
    ramp_time: float
    stiffness: float
    damping: float
    mean_gain: float


def make_params(d) -> OperatorParams:
    o = d["operator"]
    if o["model"] not in MODELS:
        raise ValueError(f"unknown operator model {o['model']!r}")
    return OperatorParams(
        impedance=1 if o["model"] == "impedance" else 0, force=o["force"], ramp_time=o["ramp_time"],
        stiffness=o["stiffness"], damping=o["damping"],
        mean_gain=1.0 - math.exp(-d["timestep"] / o["mean_time_constant"]),
    )


def initial_state():
    """The operator's state (OP_SIZE): the loop sets xbar to the master's start position."""
    import numpy as np
    return np.zeros(OP_SIZE)


@jitable
def pressing_force(t, force, ramp_time):
    """F_op(t) in N."""
    if ramp_time <= 0.0 or t >= ramp_time:
        return force
    return force * t / ramp_time


@jitable
def hand_force(p, t, x_m, xd_m, xbar):
    """f_h (N) on the master at time t (s), true position x_m (m), velocity xd_m (m/s)."""
    f = pressing_force(t, p.force, p.ramp_time)
    if p.impedance:
        f -= p.stiffness * (x_m - xbar) + p.damping * xd_m
    return f


@jitable
def mean_update(p, s, x_m):
    """Advance xbar_m = s[OP_XBAR] over one physics step (exact for x_m held over the step)."""
    xbar = s[OP_XBAR]
    s[OP_XBAR] = xbar + p.mean_gain * (x_m - xbar)


def linear_form(p):
    """Linear form of hand_force and mean_update over one physics step (exact: both are linear).

    State xbar (m); inputs x_m (m), v_m (m/s), f_op (N, the pressing force's deviation); output f_h (N):
    f_h = f_op - K_h (x_m - xbar) - B_h v_m (impedance; f_op alone for constant_force), with xbar before the
    update; xbar' = xbar + g (x_m - xbar), g = 1 - exp(-h / tau_h) (mean_gain).
    """
    import numpy as np
    from .linear_form import form
    imp = np.asarray(p.impedance, dtype=float)
    return form(("xbar",), ("x_m", "v_m", "f_op"), ("f_h",),
                A={("xbar", "xbar"): 1.0 - p.mean_gain}, B={("xbar", "x_m"): p.mean_gain},
                C={("f_h", "xbar"): imp * p.stiffness},
                D={("f_h", "f_op"): 1.0, ("f_h", "x_m"): -imp * p.stiffness, ("f_h", "v_m"): -imp * p.damping})
