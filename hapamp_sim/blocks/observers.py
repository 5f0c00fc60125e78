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
from ..jit import jitable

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


def observer_linear_form(mass_n, kf_n, g, a, b, f_error_v=0.0, f_error_theta=0.0):
    """Linear form of observer_step (exact for a linear f_error): states y (filter output), u (its input),
    both of the previous step; inputs i_prev (A), v (m/s), theta (rad); output the estimate f (N).

    u_k = K_fn i_prev + (M_n g - e_v) v_k - e_th theta_k,  y_k = a y_{k-1} + b (u_k + u_{k-1}),
    f_k = y_k - M_n g v_k,  with f_error linearised as e_v v + e_th theta (e_v: the viscous model term;
    e_th: F_g sin(theta_0), the arm-gravity model's slope at the operating angle; Coulomb dropped).
    """
    from .linear_form import form
    mg = mass_n * g
    gu = {"i_prev": kf_n, "v": mg - f_error_v, "theta": -f_error_theta}  # du / d(input)
    B = {("u", k): v for k, v in gu.items()}
    B.update({("y", k): b * v for k, v in gu.items()})
    D = {("f", k): b * v for k, v in gu.items()}
    D[("f", "v")] = D[("f", "v")] - mg
    return form(("y", "u"), ("i_prev", "v", "theta"), ("f",),
                A={("y", "y"): a, ("y", "u"): b}, B=B, C={("f", "y"): a, ("f", "u"): b}, D=D)


def check(f, err) -> None:
    """Raise err(key, message) for a cutoff (observer.*_cutoff, rad/s) not below the Nyquist rate
    pi / control_period (the scenario's flat values f)."""
    dt = f["control_period"]
    nyquist = math.pi / dt
    for key in ("observer.dob_cutoff", "observer.rfob_cutoff", "observer.velocity_cutoff"):
        if f[key] >= nyquist:
            raise err(key, f"{f[key]!r} rad/s must be below the Nyquist rate pi / control_period = "
                           f"{nyquist:.6g} rad/s")
