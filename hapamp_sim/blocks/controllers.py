"""Controllers: force (3)(4), position (5) and scaling bilateral control (8)-(17).

The sampled controller runs every `period` seconds. It reads only the two
encoder counts and its own previous current references; everything it knows
of the plant is nominal (M_n, K_fn) or configured (f_error models).

One control step (`controller_step`), in this order:
 1. encoder counts -> positions x_m (m), x_r = r theta (m);
 2. pseudo-derivative velocities (sensors.py);
 3. DOB and RFOB of each side with the previous current references (observers.py);
 4. control law -> acceleration references xdd_m_ref, xdd_r_ref (m/s^2);
 5. robust acceleration control: I_ref = (M_n xdd_ref + F_dis_hat) / K_fn, clipped
    to the amplifier's current limit, which the controller knows.

Control laws under the sign conventions of the spec (section 2):
- force:    xdd_r = C_f (F_r^ref - f_r),  xdd_m = C_f (-beta f_r - f_m)
            ((4) printed as beta f_r - f_m assumes the opposite master force axis);
- position: xdd_r as force,  xdd_m = C_p(s) (alpha x_r - x_m), alpha = s_x;
- sbc:      common mode  xdd_C = C_f (0 - f_C),  f_C = f_m + beta f_r,
            differential xdd_D = C_p(s) (0 - x_D),  x_D = gamma x_m - alpha x_r,
            alpha = s_x gamma, gamma = M_nr / M_nm, and
            [xdd_m, xdd_r] = S2^-1 [xdd_C, xdd_D] with S2 = [[1, beta], [gamma, -alpha]].
            `sbc_matrices` computes the inverse in code ('exact') or returns the
            printed (15)(16) coefficients ('as_printed'; replica force term 1/mu
            instead of gamma/mu).
C_p(s) = K_p + K_d s acts on the position error and the pseudo-derivative
velocity error.

State (`CS_*` indices into one float64 array): previous encoder positions,
velocity estimates, the four observer filter states and the previous current
references. Outputs (`CO_*` indices): see `OUTPUT_NAMES`.
"""
from __future__ import annotations

import math
from typing import NamedTuple

from .observers import f_error_model, lowpass_coeffs, observer_step
from .sensors import pseudo_derivative, pseudo_derivative_coeffs
from ..loop.jit import jitable

KIND_POSITION, KIND_FORCE, KIND_SBC = 0, 1, 2
KIND_CODES = {"position": KIND_POSITION, "force": KIND_FORCE, "sbc": KIND_SBC}

# Controller state layout.
CS_X_M, CS_X_R, CS_V_M, CS_V_R = 0, 1, 2, 3
CS_DOB_M, CS_RFOB_M, CS_DOB_R, CS_RFOB_R = 4, 6, 8, 10  # each (y, u)
CS_I_M, CS_I_R = 12, 13
CS_SIZE = 14

# Controller outputs.
OUTPUT_NAMES = ("x_m_enc", "x_r_enc", "v_m", "v_r", "f_dis_m", "f_dis_r", "f_m", "f_r",
                "xdd_m_ref", "xdd_r_ref", "i_m_ref", "i_r_ref")
(CO_X_M, CO_X_R, CO_V_M, CO_V_R, CO_FDIS_M, CO_FDIS_R, CO_F_M, CO_F_R,
 CO_A_M, CO_A_R, CO_I_M, CO_I_R) = range(len(OUTPUT_NAMES))
CO_SIZE = len(OUTPUT_NAMES)


class ControllerParams(NamedTuple):
    """Everything the sampled controller knows (SI units, immutable).

    kind: KIND_* code. res_m (m/count), res_r (rad/count), radius r (m).
    Nominal plant: mn_m, mn_r (kg), kn_m, kn_r (N/A); current limits (A).
    f_error models: visc_* (N s/m), coul_* (N), grav_r (N, tip-equivalent).
    Filter coefficients (Tustin) for the period T: pd_a, pd_c (velocity),
    dob_a, dob_b, rfob_a, rfob_b; cutoffs g_d, g_r (rad/s).
    Laws: kp (1/s^2), kd (1/s), cf (m/(s^2 N)), f_ref (N), alpha, beta, gamma,
    and the SBC inverse rows (sm_c, sm_d): xdd_m = sm_c xdd_C + sm_d xdd_D,
    (sr_c, sr_d): xdd_r = sr_c xdd_C + sr_d xdd_D.
    """

    kind: int
    period: float
    res_m: float
    res_r: float
    radius: float
    mn_m: float
    mn_r: float
    kn_m: float
    kn_r: float
    ilim_m: float
    ilim_r: float
    visc_m: float
    coul_m: float
    visc_r: float
    coul_r: float
    grav_r: float
    pd_a: float
    pd_c: float
    g_d: float
    dob_a: float
    dob_b: float
    g_r: float
    rfob_a: float
    rfob_b: float
    kp: float
    kd: float
    cf: float
    f_ref: float
    alpha: float
    beta: float
    gamma: float
    sm_c: float
    sm_d: float
    sr_c: float
    sr_d: float


def s2_matrix(alpha, beta, gamma):
    """Second-order standardisation matrix S2 of (8), mass-normalised: [[1, beta], [gamma, -alpha]]."""
    import numpy as np
    return np.array([[1.0, beta], [gamma, -alpha]])


def sbc_matrices(alpha, beta, gamma, inverse="exact"):
    """2x2 matrix mapping [xdd_C, xdd_D] to [xdd_m, xdd_r].

    exact: numpy's inverse of S2 (replica force term gamma/mu);
    as_printed: the coefficients of (15)(16) as printed, [[alpha, beta], [1, -1]] / mu, mu = alpha + beta gamma.
    """
    import numpy as np
    if inverse == "exact":
        return np.linalg.inv(s2_matrix(alpha, beta, gamma))
    if inverse == "as_printed":
        mu = alpha + beta * gamma
        return np.array([[alpha / mu, beta / mu], [1.0 / mu, -1.0 / mu]])
    raise ValueError(f"unknown SBC inverse {inverse!r}")


def make_params(d) -> ControllerParams:
    """ControllerParams from a resolved scenario dict (nominal and configured values only)."""
    c, o, m, r = d["controller"], d["observer"], d["master"], d["replica"]
    period = d["control_period"]
    kind = KIND_CODES[c["kind"]]
    gamma = r["nominal_mass"] / m["nominal_mass"]
    sx, beta = c["position_scale"], c["force_scale"]
    alpha = sx * gamma if kind == KIND_SBC else sx
    inv = sbc_matrices(alpha, beta, gamma, c["sbc_inverse"])
    pd_a, pd_c = pseudo_derivative_coeffs(o["velocity_cutoff"], period)
    dob_a, dob_b = lowpass_coeffs(o["dob_cutoff"], period)
    rfob_a, rfob_b = lowpass_coeffs(o["rfob_cutoff"], period)
    return ControllerParams(
        kind=kind, period=period, res_m=m["encoder_resolution"], res_r=r["encoder_resolution"],
        radius=r["arm_radius"], mn_m=m["nominal_mass"], mn_r=r["nominal_mass"],
        kn_m=m["nominal_force_constant"], kn_r=r["nominal_force_constant"],
        ilim_m=m["current_limit"], ilim_r=r["current_limit"],
        visc_m=m["model_viscous_friction"], coul_m=m["model_coulomb_friction"],
        visc_r=r["model_viscous_friction"], coul_r=r["model_coulomb_friction"],
        grav_r=r["model_gravity_force"],
        pd_a=pd_a, pd_c=pd_c, g_d=o["dob_cutoff"], dob_a=dob_a, dob_b=dob_b,
        g_r=o["rfob_cutoff"], rfob_a=rfob_a, rfob_b=rfob_b,
        kp=c["kp"], kd=c["kd"], cf=c["cf"], f_ref=c["replica_force_reference"],
        alpha=alpha, beta=beta, gamma=gamma,
        sm_c=float(inv[0, 0]), sm_d=float(inv[0, 1]), sr_c=float(inv[1, 0]), sr_d=float(inv[1, 1]),
    )


def initial_state():
    """Controller state at rest with zero encoder readings and zero currents."""
    import numpy as np
    return np.zeros(CS_SIZE)


@jitable
def control_law(p, x_m, x_r, v_m, v_r, f_m, f_r):
    """Acceleration references (xdd_m_ref, xdd_r_ref) in m/s^2 of the configured law."""
    if p.kind == KIND_SBC:
        a_c = -p.cf * (f_m + p.beta * f_r)
        a_d = -(p.kp * (p.gamma * x_m - p.alpha * x_r) + p.kd * (p.gamma * v_m - p.alpha * v_r))
        return p.sm_c * a_c + p.sm_d * a_d, p.sr_c * a_c + p.sr_d * a_d
    a_r = p.cf * (p.f_ref - f_r)
    if p.kind == KIND_FORCE:
        a_m = p.cf * (-p.beta * f_r - f_m)
    else:
        a_m = p.kp * (p.alpha * x_r - x_m) + p.kd * (p.alpha * v_r - v_m)
    return a_m, a_r


@jitable
def _clip(x, lim):
    return lim if x > lim else (-lim if x < -lim else x)


@jitable
def sense_axes(p, cs, count_m, count_r):
    """Encoder counts -> (x_m, x_r (m, tip-equivalent), theta (rad), v_m, v_r (m/s, pseudo-derivative),
    fdis_m, fdis_r (N, DOB)); updates cs. Shared by controller_step and the identification rig."""
    x_m = count_m * p.res_m
    theta = count_r * p.res_r
    x_r = p.radius * theta
    v_m = pseudo_derivative(x_m, cs[CS_X_M], cs[CS_V_M], p.pd_a, p.pd_c)
    v_r = pseudo_derivative(x_r, cs[CS_X_R], cs[CS_V_R], p.pd_a, p.pd_c)
    cs[CS_X_M] = x_m
    cs[CS_X_R] = x_r
    cs[CS_V_M] = v_m
    cs[CS_V_R] = v_r
    fdis_m = observer_step(cs, CS_DOB_M, cs[CS_I_M], v_m, 0.0, p.mn_m, p.kn_m, p.g_d, p.dob_a, p.dob_b)
    fdis_r = observer_step(cs, CS_DOB_R, cs[CS_I_R], v_r, 0.0, p.mn_r, p.kn_r, p.g_d, p.dob_a, p.dob_b)
    return x_m, x_r, theta, v_m, v_r, fdis_m, fdis_r


@jitable
def current_references(p, cs, a_m, a_r, fdis_m, fdis_r):
    """Acceleration references (m/s^2) -> current references (A), I = (M_n a + F_dis) / K_fn clipped at the
    limits; stored in cs as the next step's previous currents."""
    i_m = _clip((p.mn_m * a_m + fdis_m) / p.kn_m, p.ilim_m)
    i_r = _clip((p.mn_r * a_r + fdis_r) / p.kn_r, p.ilim_r)
    cs[CS_I_M] = i_m
    cs[CS_I_R] = i_r
    return i_m, i_r


@jitable
def controller_step(p, cs, count_m, count_r, out):
    """One sampled control step from encoder counts to current references.

    p: ControllerParams; cs: state array (CS_SIZE, updated in place);
    count_m, count_r: encoder counts; out: output array (CO_SIZE) written in place.
    """
    x_m, x_r, theta, v_m, v_r, fdis_m, fdis_r = sense_axes(p, cs, count_m, count_r)
    i_m_prev = cs[CS_I_M]
    i_r_prev = cs[CS_I_R]
    ferr_m = f_error_model(v_m, 0.0, p.visc_m, p.coul_m, 0.0)
    ferr_r = f_error_model(v_r, math.cos(theta), p.visc_r, p.coul_r, p.grav_r)
    f_m = observer_step(cs, CS_RFOB_M, i_m_prev, v_m, ferr_m, p.mn_m, p.kn_m, p.g_r, p.rfob_a, p.rfob_b)
    f_r = observer_step(cs, CS_RFOB_R, i_r_prev, v_r, ferr_r, p.mn_r, p.kn_r, p.g_r, p.rfob_a, p.rfob_b)
    a_m, a_r = control_law(p, x_m, x_r, v_m, v_r, f_m, f_r)
    i_m, i_r = current_references(p, cs, a_m, a_r, fdis_m, fdis_r)
    out[CO_X_M] = x_m
    out[CO_X_R] = x_r
    out[CO_V_M] = v_m
    out[CO_V_R] = v_r
    out[CO_FDIS_M] = fdis_m
    out[CO_FDIS_R] = fdis_r
    out[CO_F_M] = f_m
    out[CO_F_R] = f_r
    out[CO_A_M] = a_m
    out[CO_A_R] = a_r
    out[CO_I_M] = i_m
    out[CO_I_R] = i_r
