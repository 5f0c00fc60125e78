"""Observers: disturbance observer (DOB, eq. 1) and reaction force observer (RFOB, eq. 2).

Both are a first-order low-pass filter g / (s + g) of a "force input"
    u = K_fn I_ref + M_n g xd            (DOB)
    u = K_fn I_ref + M_n g xd - f_error  (RFOB)
minus M_n g xd, i.e. an estimate of K_fn I - M_n xdd (- f_error) filtered at g.
Discretisation: bilinear (Tustin) at the control period T,
    y_k = a y_{k-1} + b (u_k + u_{k-1}),  a = (2 - g T)/(2 + g T),  b = g T/(2 + g T).

Update order (no algebraic loop): at step k the observers use the velocity
estimate of step k and the current reference I_ref of step k-1 (the one that
was applied during the last period); the controller then computes I_ref of
step k from the new disturbance estimate. With `controller.computation_delay`
the current applied during the last period was I_ref(k-2); the observers still
use I_ref(k-1), as a controller unaware of its own delay would (a modelled
mismatch, not a shortcut).

f_error (RFOB) is the configured friction and gravity model of the actuator,
never the simulated truth:
    f_error = B v + F_c tanh(v / COULOMB_VELOCITY) - F_g cos(theta)
(F_g: tip-equivalent arm gravity, pushing toward the surface, replica only).

State of one observer: (y_{k-1}, u_{k-1}), held by the caller in an array.
"""
from __future__ import annotations

import math
from ..loop.jit import jitable

COULOMB_VELOCITY = 1e-4  # m/s; smooths sign(v) of the Coulomb model around rest


def lowpass_coeffs(cutoff, period):
    """(a, b) of the Tustin low-pass g / (s + g); cutoff rad/s, period s."""
    gt = cutoff * period
    return (2.0 - gt) / (2.0 + gt), gt / (2.0 + gt)


@jitable
def lowpass_step(y_prev, u_prev, u, a, b):
    """One Tustin low-pass step; returns y_k."""
    return a * y_prev + b * (u + u_prev)


@jitable
def f_error_model(v, cos_theta, viscous, coulomb, gravity_force):
    """Friction and gravity model f_error (N) at velocity estimate v (m/s)."""
    f = viscous * v - gravity_force * cos_theta
    if coulomb != 0.0:
        f += coulomb * math.tanh(v / COULOMB_VELOCITY)
    return f


@jitable
def observer_step(state, base, i_prev, v, f_error, mass_n, kf_n, g, a, b):
    """DOB (f_error = 0) or RFOB step.

    state[base], state[base+1]: filter output and input of the previous step (updated in place).
    i_prev: previous current reference (A); v: velocity estimate (m/s);
    mass_n (kg), kf_n (N/A) nominal; g (rad/s) cutoff with Tustin coefficients a, b.
    Returns the force estimate (N): F_dis for the DOB, f_ext for the RFOB.
    """
    mgv = mass_n * g * v
    u = kf_n * i_prev + mgv - f_error
    y = lowpass_step(state[base], state[base + 1], u, a, b)
    state[base] = y
    state[base + 1] = u
    return y - mgv
