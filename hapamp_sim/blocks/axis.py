"""The axis block: one side of the rig as its controller sees it (called once for the master, once for the replica).

Per control period T, in this order (`axis_observe`, then the law, then `axis_current`):
 1. encoder count -> position: master x = count res (m); replica theta = count res (rad), x = r theta
    (m, tip-equivalent);
 2. pseudo-derivative velocity v_k = a v_{k-1} + c (x_k - x_{k-1}) (sensors.py);
 3. DOB of (1): F_dis = LPF_gd[K_fn I_prev + M_n g_d v] - M_n g_d v (observers.py);
 4. RFOB of (2): f = LPF_gr[K_fn I_prev + M_n g_r v - f_error] - M_n g_r v, with the configured
    f_error = B v + F_c tanh(v / v_c) - F_g cos(theta) (F_g, theta: replica only; observers.py);
 5. (after the side's law gave xdd_ref) robust acceleration control:
    I_ref = clip((M_n xdd_ref + F_dis) / K_fn, +-I_max), stored as the next period's I_prev.
The observers use I_ref of the previous period (no algebraic loop). Everything here is nominal or
configured (M_n, K_fn, f_error model): the axis reads only its encoder count and its own currents.

State of one axis (`AX_*` indices into one float64 array of AX_SIZE): previous position, velocity,
DOB (y, u), RFOB (y, u), previous current reference.
Signals it logs: `SIGNALS` (per quantity, master then replica), and the current references `CURRENT_SIGNALS`.
Linear form: `linear_steps(ap, side, theta0)`, the same primitives' linear forms in axis_observe's and
axis_current's order (blocks/linear_form.py composes them).
"""
from __future__ import annotations

import math
from typing import NamedTuple

from ..jit import jitable
from .observers import f_error_model, lowpass_coeffs, observer_step
from .sensors import pseudo_derivative, pseudo_derivative_coeffs

# Axis state layout.
AX_X, AX_V, AX_DOB, AX_RFOB, AX_I = 0, 1, 2, 4, 6  # observers: (y, u) each
AX_SIZE = 7

#: Logged by the axes, in the log's order: each quantity for the master, then the replica.
SIGNALS = (
    ("x_m_enc", "m", "master encoder position (what the controller sees)"),
    ("x_r_enc", "m", "replica encoder position r*theta_enc"),
    ("v_m", "m/s", "master pseudo-derivative velocity"),
    ("v_r", "m/s", "replica pseudo-derivative velocity"),
    ("f_m", "N", "master RFOB reaction force estimate"),
    ("f_r", "N", "replica RFOB reaction force estimate"),
    ("f_dis_m", "N", "master DOB disturbance estimate"),
    ("f_dis_r", "N", "replica DOB disturbance estimate"),
)
#: The axes' current references (logged after the plant's truth, as before the blocks existed).
CURRENT_SIGNALS = (
    ("i_m_ref", "A", "master current reference"),
    ("i_r_ref", "A", "replica current reference"),
)


class AxisParams(NamedTuple):
    """What one side's controller knows (SI units).

    rotary: 0 master slide (x = count res), 1 replica hinge (theta = count res, x = radius theta);
    res (m or rad per count); radius r (m, replica; 1.0 unused on the master).
    Nominal plant: mn (kg), kn (N/A); i_limit (A), the amplifier limit the controller knows.
    f_error model: visc (N s/m), coul (N), grav (N, tip-equivalent; 0 on the master).
    Tustin coefficients for the period T: pd_a, pd_c (velocity, observer.velocity_cutoff);
    g_d, dob_a, dob_b (DOB); g_r, rfob_a, rfob_b (RFOB); cutoffs g in rad/s.
    """

    rotary: int
    res: float
    radius: float
    mn: float
    kn: float
    i_limit: float
    visc: float
    coul: float
    grav: float
    pd_a: float
    pd_c: float
    g_d: float
    dob_a: float
    dob_b: float
    g_r: float
    rfob_a: float
    rfob_b: float


def make_params(d, side: str) -> AxisParams:
    """AxisParams of side 'master' or 'replica' from a resolved scenario dict (its section and `observer`)."""
    s, o = d[side], d["observer"]
    period = d["control_period"]
    pd_a, pd_c = pseudo_derivative_coeffs(o["velocity_cutoff"], period)
    dob_a, dob_b = lowpass_coeffs(o["dob_cutoff"], period)
    rfob_a, rfob_b = lowpass_coeffs(o["rfob_cutoff"], period)
    rotary = side == "replica"
    return AxisParams(
        rotary=1 if rotary else 0, res=s["encoder_resolution"], radius=s["arm_radius"] if rotary else 1.0,
        mn=s["nominal_mass"], kn=s["nominal_force_constant"], i_limit=s["current_limit"],
        visc=s["model_viscous_friction"], coul=s["model_coulomb_friction"],
        grav=s["model_gravity_force"] if rotary else 0.0,
        pd_a=pd_a, pd_c=pd_c, g_d=o["dob_cutoff"], dob_a=dob_a, dob_b=dob_b,
        g_r=o["rfob_cutoff"], rfob_a=rfob_a, rfob_b=rfob_b,
    )


def initial_state():
    """Axis state at rest: zero reading, zero velocity, observers and current at zero."""
    import numpy as np
    return np.zeros(AX_SIZE)


@jitable
def clip(x, lim):
    """x limited to [-lim, lim]."""
    return lim if x > lim else (-lim if x < -lim else x)


@jitable
def axis_sense(ap, s, count):
    """Steps 1-3: count -> (x (m), theta (rad; x on the master), v (m/s), F_dis (N)); updates s."""
    theta = count * ap.res
    x = ap.radius * theta if ap.rotary else theta
    v = pseudo_derivative(x, s[AX_X], s[AX_V], ap.pd_a, ap.pd_c)
    s[AX_X] = x
    s[AX_V] = v
    fdis = observer_step(s, AX_DOB, s[AX_I], v, 0.0, ap.mn, ap.kn, ap.g_d, ap.dob_a, ap.dob_b)
    return x, theta, v, fdis


@jitable
def axis_reaction(ap, s, theta, v):
    """Step 4: the RFOB's reaction force estimate f (N) with the configured f_error model; updates s."""
    # LLVM computes the cosine on both axes and selects: theta * rotary (1 or 0: theta itself, or 0) makes the
    # linear axis's cos(0), libm's short path, not a full cosine of the master's position thrown away
    c = math.cos(theta * ap.rotary)
    ferr = f_error_model(v, c if ap.rotary else 0.0, ap.visc, ap.coul, ap.grav)
    return observer_step(s, AX_RFOB, s[AX_I], v, ferr, ap.mn, ap.kn, ap.g_r, ap.rfob_a, ap.rfob_b)


@jitable
def axis_observe(ap, s, count):
    """Steps 1-4 of one period: count -> (x (m), v (m/s), F_dis (N), f (N)); updates s."""
    x, theta, v, fdis = axis_sense(ap, s, count)
    f = axis_reaction(ap, s, theta, v)
    return x, v, fdis, f


@jitable
def axis_current(ap, s, a, fdis):
    """Step 5: acceleration reference a (m/s^2) -> current reference (A), kept in s as the next I_prev."""
    i = clip((ap.mn * a + fdis) / ap.kn, ap.i_limit)
    s[AX_I] = i
    return i


def linear_steps(ap, side: str, theta0=0.0, enc_in=None):
    """The axis as linear steps (blocks/linear_form.Step), in axis_sense/axis_reaction/axis_current's order.

    Signals (side = "m" or "r"): reads `enc_in` (default `{side}.enc_in`; the true position: m on the master, rad on the replica),
    `{side}.a` (the law's acceleration reference); gives `{side}.x` (m), `{side}.theta`, `{side}.v` (m/s),
    `{side}.fdis`, `{side}.f` (N), `{side}.i` (A). Returns (observe_steps, current_steps): the law goes
    between them. The previous current reference is a state read at the start (observers) and written by
    the current step (out ... update). The clip is left out (linear: inside the current limit);
    the RFOB's f_error enters as its viscous term and the gravity term's slope F_g sin(theta0) (rotary).
    """
    from .linear_form import Step, form, static
    from .observers import observer_linear_form
    from .sensors import encoder_linear_form, pseudo_derivative_linear_form
    import numpy as np
    rot = int(np.max(ap.rotary))  # a structure flag: the same over a batch
    hold = form(("i_prev",), ("i",), ("i_prev",), B={("i_prev", "i"): 1.0}, C={("i_prev", "i_prev"): 1.0})
    pos = static(("theta",), ("x",), {("x", "theta"): ap.radius if rot else 1.0})
    e_th = ap.grav * np.sin(theta0) if rot else 0.0
    q = side + "."
    enc_in = enc_in or q + "enc_in"
    observe = [
        Step(hold, q + "ax.", {}, {"i_prev": q + "i_prev"}, "out"),
        Step(encoder_linear_form(), q + "enc.", {"x": enc_in}, {"x_enc": q + "theta"}),
        Step(pos, q + "pos.", {"theta": q + "theta"}, {"x": q + "x"}),
        Step(pseudo_derivative_linear_form(ap.pd_a, ap.pd_c), q + "pd.", {"x": q + "x"}, {"v": q + "v"}),
        Step(observer_linear_form(ap.mn, ap.kn, ap.g_d, ap.dob_a, ap.dob_b), q + "dob.",
             {"i_prev": q + "i_prev", "v": q + "v", "theta": q + "theta"}, {"f": q + "fdis"}),
        Step(observer_linear_form(ap.mn, ap.kn, ap.g_r, ap.rfob_a, ap.rfob_b, ap.visc, e_th), q + "rfob.",
             {"i_prev": q + "i_prev", "v": q + "v", "theta": q + "theta"}, {"f": q + "f"}),
    ]
    cur = static(("a", "fdis"), ("i",), {("i", "a"): ap.mn / ap.kn, ("i", "fdis"): 1.0 / ap.kn})
    current = [
        Step(cur, q + "cur.", {"a": q + "a", "fdis": q + "fdis"}, {"i": q + "i"}),
        Step(hold, q + "ax.", {"i": q + "i"}, {}, "update"),
    ]
    return observe, current
