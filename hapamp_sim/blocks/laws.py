"""Control laws: force (3)(4), position (5) and scaling bilateral control (8)-(17), evaluated per side.

Each side computes its own acceleration reference (m/s^2) from its local signals (x, v, f of its axis)
and the remote signals the channel delivered (the other side's payload x, v, f): `master_law` and
`replica_law`. With the ideal channel both see the same instant, so this equals the central law.

Laws under the sign conventions of docs/contract.md ("Signs"):
- force:    xdd_r = C_f (F_r^ref - f_r),  xdd_m = C_f (-beta f_r - f_m)
            ((4) printed as beta f_r - f_m assumes the opposite master force axis);
- position: xdd_r as force,  xdd_m = C_p(s) (alpha x_r - x_m), alpha = s_x;
- sbc:      common mode  xdd_C = C_f (0 - f_C),  f_C = f_m + beta f_r,
            differential xdd_D = C_p(s) (0 - x_D),  x_D = gamma x_m - alpha x_r,
            alpha = s_x gamma, gamma = M_nr / M_nm, and
            [xdd_m, xdd_r] = S2^-1 [xdd_C, xdd_D] with S2 = [[1, beta], [gamma, -alpha]];
            each side evaluates both modes from its local and remote signals and takes its own row
            of the inverse. `sbc_matrices` computes the inverse in code ('exact') or returns the
            printed (15)(16) coefficients ('as_printed'; replica force term 1/mu instead of gamma/mu).
C_p(s) = K_p + K_d s acts on the position error and the pseudo-derivative velocity error.

Kinds: `KINDS` (scenario name -> LawKind(code, state_size)); the jitable laws choose by the integer code
(numba cannot cache functions passed as arguments). Each kind's state is its own float64 array of
`state_size` per side (0 for the three laws today; an integrator or filter gets its slots there).
Signals it logs: `SIGNALS`. Linear form: `linear_form(lp, side)` beside `master_law`/`replica_law`.
"""
from __future__ import annotations

from typing import NamedTuple

from ..jit import jitable


class LawKind(NamedTuple):
    """code: the integer the jitable laws dispatch on; state_size: float64 slots of its state per side."""

    code: int
    state_size: int


KIND_POSITION, KIND_FORCE, KIND_SBC = 0, 1, 2
#: scenario `controller.kind` -> its law
KINDS = {"position": LawKind(KIND_POSITION, 0), "force": LawKind(KIND_FORCE, 0), "sbc": LawKind(KIND_SBC, 0)}
#: scenario `controller.sbc_inverse`: how `sbc_matrices` gets the inverse of S2
SBC_INVERSES = ("exact", "as_printed")

#: Logged by the laws, master then replica.
SIGNALS = (
    ("xdd_m_ref", "m/s^2", "master acceleration reference"),
    ("xdd_r_ref", "m/s^2", "replica acceleration reference"),
)


class LawParams(NamedTuple):
    """kind: KIND_* code (its state size: KINDS, `state_size`).
    kp (1/s^2), kd (1/s), cf (m/(s^2 N)), f_ref (N), alpha, beta, gamma, and the SBC inverse rows
    (sm_c, sm_d): xdd_m = sm_c xdd_C + sm_d xdd_D, (sr_c, sr_d): xdd_r = sr_c xdd_C + sr_d xdd_D."""

    kind: int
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


def make_params(d) -> LawParams:
    """LawParams from a resolved scenario dict: the `controller` section and the nominal masses (gamma)."""
    c = d["controller"]
    kind = KINDS[c["kind"]]
    gamma = d["replica"]["nominal_mass"] / d["master"]["nominal_mass"]
    sx, beta = c["position_scale"], c["force_scale"]
    alpha = sx * gamma if kind.code == KIND_SBC else sx
    inv = sbc_matrices(alpha, beta, gamma, c["sbc_inverse"])
    return LawParams(
        kind=kind.code, kp=c["kp"], kd=c["kd"], cf=c["cf"],
        f_ref=c["replica_force_reference"], alpha=alpha, beta=beta, gamma=gamma,
        sm_c=float(inv[0, 0]), sm_d=float(inv[0, 1]), sr_c=float(inv[1, 0]), sr_d=float(inv[1, 1]),
    )


def state_size(lp) -> int:
    """Float64 slots of one side's state of lp's kind, as its KINDS entry declares."""
    return next(k.state_size for k in KINDS.values() if k.code == lp.kind)


def initial_state(lp):
    """One side's law state (state_size(lp) zeros)."""
    import numpy as np
    return np.zeros(state_size(lp))


@jitable
def sbc_modes(lp, x_m, v_m, f_m, x_r, v_r, f_r):
    """SBC mode references (xdd_C, xdd_D) in m/s^2 from both sides' (x, v, f)."""
    a_c = -lp.cf * (f_m + lp.beta * f_r)
    a_d = -(lp.kp * (lp.gamma * x_m - lp.alpha * x_r) + lp.kd * (lp.gamma * v_m - lp.alpha * v_r))
    return a_c, a_d


@jitable
def master_law(lp, s, local, remote):
    """Master acceleration reference (m/s^2). local: the master's (x_m, v_m, f_m); remote: the replica's
    payload (x_r, v_r, f_r) as the channel delivered it; s: the law's master state (updated in place)."""
    x_m, v_m, f_m = local
    x_r, v_r, f_r = remote
    if lp.kind == KIND_SBC:
        a_c, a_d = sbc_modes(lp, x_m, v_m, f_m, x_r, v_r, f_r)
        return lp.sm_c * a_c + lp.sm_d * a_d
    if lp.kind == KIND_FORCE:
        return lp.cf * (-lp.beta * f_r - f_m)
    return lp.kp * (lp.alpha * x_r - x_m) + lp.kd * (lp.alpha * v_r - v_m)


@jitable
def replica_law(lp, s, local, remote):
    """Replica acceleration reference (m/s^2). local: the replica's (x_r, v_r, f_r); remote: the master's
    payload (x_m, v_m, f_m) as delivered; s: the law's replica state (updated in place)."""
    x_r, v_r, f_r = local
    x_m, v_m, f_m = remote
    if lp.kind == KIND_SBC:
        a_c, a_d = sbc_modes(lp, x_m, v_m, f_m, x_r, v_r, f_r)
        return lp.sr_c * a_c + lp.sr_d * a_d
    return lp.cf * (lp.f_ref - f_r)


LAW_INPUTS = ("x_loc", "v_loc", "f_loc", "x_rem", "v_rem", "f_rem")


def linear_form(lp, side: str):
    """Linear form of master_law (side "m") or replica_law ("r"): a gain from (local x, v, f, remote x, v, f)
    to the acceleration reference a (the laws are linear; the constant F_r^ref drops out of deviations).
    Coefficients exactly as the laws evaluate them; lp's fields may be arrays (a batch of one kind)."""
    import numpy as np
    from .linear_form import static
    kind = int(np.max(lp.kind))
    if side == "m":
        xm, vm, fm, xr, vr, fr = LAW_INPUTS
    else:
        xr, vr, fr, xm, vm, fm = LAW_INPUTS
    if kind == KIND_SBC:
        rc, rd = (lp.sm_c, lp.sm_d) if side == "m" else (lp.sr_c, lp.sr_d)
        g = {fm: -lp.cf * rc, fr: -lp.cf * lp.beta * rc,
             xm: -rd * lp.kp * lp.gamma, xr: rd * lp.kp * lp.alpha,
             vm: -rd * lp.kd * lp.gamma, vr: rd * lp.kd * lp.alpha}
    elif side == "r":
        g = {fr: -lp.cf}
    elif kind == KIND_FORCE:
        g = {fr: -lp.cf * lp.beta, fm: -lp.cf}
    else:
        g = {xr: lp.kp * lp.alpha, xm: -lp.kp, vr: lp.kd * lp.alpha, vm: -lp.kd}
    return static(LAW_INPUTS, ("a",), {("a", k): v for k, v in g.items()})
