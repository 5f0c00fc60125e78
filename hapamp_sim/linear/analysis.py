"""The linear loop's numbers (spec section 9, linear.json): modes, stability, scales and bandwidths.

Modes: the eigenvalues lambda of A; each mode's continuous equivalent s = ln(lambda) / dt. Neutral modes: within
NEUTRAL_TOL of the unit circle, or belonging to the operator's slow mean xbar_m (its largest participation
factor |v_i w_i| is in the xbar state). Their origin: the state with the largest participation. `stable`:
every other mode strictly inside the unit circle. `min_damping_ratio`: min over the other modes of
zeta = -Re(s) / |s| (a mode at lambda = 0, a pure shift, counts as zeta = 1); `slowest_decay_rate_per_s`: min of
-Re(s) over them (1/s; negative when unstable).
At the surface frequency f_s = v / lambda_s: position_scale = |X_m / X_r|, force_scale = |F_m / F_r| (RFOB
estimates), force_phase_deg = arg(F_m / F_r) in [0, 360), all for the surface height under the tip as the
input (the ratios do not depend on the amplitude). Bandwidths: the lowest frequency above F_LOW (0.1 Hz) where
|X_m / X_r| leaves s_x by 3 dB (either way), and where |F_m / F_r| leaves beta by 3 dB or its phase leaves
180 +- 20 deg; 0 when already outside at F_LOW; the Nyquist frequency's value when never (up to it).
"""
from __future__ import annotations

import math

import numpy as np

NEUTRAL_TOL = 1e-6
F_LOW = 0.1
DB3 = 10 ** (3 / 20)
PHASE_TOL_DEG = 20.0


def _values(values):
    from .loop import _nested
    return _nested(values)


def modes(loop):
    """(eigenvalues, participation (n_modes, n_states), right eigenvectors (columns)) of one point's A."""
    lam, V = np.linalg.eig(loop.A)
    W = np.linalg.inv(V)  # rows: left eigenvectors
    P = np.abs(V * W.T)  # P[state, mode]
    P = P / np.maximum(P.sum(axis=0, keepdims=True), 1e-300)
    return lam, P.T, V


def _integrator_origin(loop, v, p):
    """Words for a mode on the unit circle: the joint whose position its eigenvector moves most (m; the
    replica's tip-equivalent r theta), else the states that lead its participation."""
    names = loop.state_names
    # both joints' true positions in metres (x_r = r theta), through the loop's outputs
    pos = {side: abs(loop.C[loop.output_names.index(o)] @ v) for side, o in (("master", "x_m"), ("replica", "x_r"))}
    if pos and max(pos.values()) > 0.0:
        side = max(pos, key=pos.get)
        return f"integrator: the {side}'s position is free (no position feedback holds it; its force loop integrates)"
    lead = [names[j] for j in np.argsort(p)[::-1][:3] if p[j] > 0.05]
    return "integrator on the unit circle: " + ", ".join(lead)


def neutral_and_other(loop):
    """(neutral: list of dicts, other: eigenvalues of the other modes)."""
    lam, P, V = modes(loop)
    names = loop.state_names
    by_origin = {n["state"]: n["origin"] for n in loop.neutral}
    neutral, other = [], []
    for i, l in enumerate(lam):
        top = int(np.argmax(P[i]))
        on_circle = abs(abs(l) - 1.0) <= NEUTRAL_TOL
        if on_circle or names[top] in by_origin:
            if names[top] in by_origin:
                origin = by_origin[names[top]]
            else:
                origin = _integrator_origin(loop, V[:, i], P[i])
            neutral.append({"eigenvalue_re": float(l.real), "eigenvalue_im": float(l.imag),
                            "magnitude": float(abs(l)), "state": names[top], "origin": origin})
        else:
            other.append(l)
    return neutral, np.array(other)


def damping(lam, dt):
    """(zeta, decay rate 1/s) of discrete eigenvalues lam (lambda = 0: zeta 1, decay inf)."""
    lam = np.asarray(lam, dtype=complex)
    zeta = np.ones(lam.shape)
    decay = np.full(lam.shape, np.inf)
    nz = np.abs(lam) > 0.0
    s = np.log(lam[nz]) / dt
    zeta[nz] = -s.real / np.abs(s)
    decay[nz] = -s.real
    return zeta, decay


def scales(loop, f_hz):
    """(position_scale, force_scale, force_phase_deg) at f_hz for the surface input (arrays over a batch)."""
    H = loop.surface_response([f_hz], ("x_m", "x_r", "f_m_hat", "f_r_hat"))[..., 0, :]
    pos = np.abs(H[..., 0] / H[..., 1])
    rf = H[..., 2] / H[..., 3]
    return pos, np.abs(rf), np.degrees(np.angle(rf)) % 360.0


def _crossing(f, bad):
    """Lowest frequency where `bad` (callable on an array of f) becomes true, refined by bisection."""
    b = bad(f)
    if b[0]:
        return 0.0
    idx = np.flatnonzero(b)
    if idx.size == 0:
        return float(f[-1])
    lo, hi = f[idx[0] - 1], f[idx[0]]
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        if bad(np.array([mid]))[0]:
            hi = mid
        else:
            lo = mid
    return float(0.5 * (lo + hi))


def bandwidths(loop, sx, beta, n=400):
    """(bandwidth_hz, force_bandwidth_hz) of one point (spec section 9)."""
    nyq = 0.5 / loop.dt
    f = np.geomspace(F_LOW, nyq * 0.999, n)

    def pos_bad(ff):
        H = loop.surface_response(ff, ("x_m", "x_r"))
        r = np.abs(H[..., 0] / H[..., 1])
        return (r > sx * DB3) | (r < sx / DB3)

    def force_bad(ff):
        H = loop.surface_response(ff, ("f_m_hat", "f_r_hat"))
        rf = H[..., 0] / H[..., 1]
        mag = np.abs(rf)
        ph = np.degrees(np.angle(rf)) % 360.0
        return (mag > beta * DB3) | (mag < beta / DB3) | (np.abs(ph - 180.0) > PHASE_TOL_DEG)

    return _crossing(f, pos_bad), _crossing(f, force_bad)


def mode_metrics(loop) -> dict:
    """Vectorised over a batch: {stable, spectral_radius, min_damping_ratio, slowest_decay_rate_per_s,
    n_neutral} as arrays of the batch shape (floats / bools), neutral modes excluded as in neutral_and_other
    (on the unit circle within NEUTRAL_TOL, or led by a state of loop.neutral)."""
    lam, V = np.linalg.eig(loop.A)
    W = np.linalg.inv(V)
    P = np.abs(V * np.swapaxes(W, -1, -2))  # [..., state, mode]
    top = np.argmax(P, axis=-2)  # [..., mode]
    by_origin = np.zeros(len(loop.state_names), dtype=bool)
    for n in loop.neutral:
        by_origin[loop.state_names.index(n["state"])] = True
    neutral = (np.abs(np.abs(lam) - 1.0) <= NEUTRAL_TOL) | by_origin[top]
    zeta = np.ones(lam.shape)
    decay = np.full(lam.shape, np.inf)
    nz = np.abs(lam) > 0.0
    s = np.log(np.where(nz, lam, 1.0)) / loop.dt
    absS = np.abs(s)
    zeta = np.where(nz, -s.real / np.where(absS > 0, absS, 1.0), 1.0)
    zeta = np.where(nz & (absS == 0), 0.0, zeta)
    decay = np.where(nz, -s.real, np.inf)
    other = ~neutral
    return {
        "stable": np.all(np.where(other, np.abs(lam) < 1.0, True), axis=-1),
        "spectral_radius": np.max(np.abs(lam), axis=-1),
        "min_damping_ratio": np.min(np.where(other, zeta, np.inf), axis=-1),
        "slowest_decay_rate_per_s": np.min(np.where(other, decay, np.inf), axis=-1),
        "n_neutral": np.sum(neutral, axis=-1),
    }


def _mode_numbers(loop) -> dict:
    neutral, other = neutral_and_other(loop)
    zeta, decay = damping(other, loop.dt)
    return {
        "stable": bool(np.all(np.abs(other) < 1.0)),
        "spectral_radius": float(np.max(np.abs(np.linalg.eigvals(loop.A)))),
        "neutral_modes": neutral,
        "min_damping_ratio": float(np.min(zeta)) if zeta.size else 1.0,
        "slowest_decay_rate_per_s": float(np.min(decay)) if decay.size else math.inf,
    }


def analyse(loop, values) -> dict:
    """The linear.json numbers of one point (spec section 9) for the resolved scenario `values`.

    The modes' numbers are the given loop's (the steady contact, as `build` makes it by default). The
    experiment first runs the approach (the tip in the air): its loop's numbers are under `approach`, and
    `stable` is true only when both are (`stable_in_contact` is the contact loop's alone): the printed SBC
    inverse, raised observer cutoffs or amplifier lag destabilise the approach on the paper's gains while the
    stiff contact loop stays stable, and the simulation then never holds contact."""
    from .loop import build
    d = _values(values)
    if loop.shape:
        raise ValueError("analyse: one point (index a batch first)")
    out = _mode_numbers(loop)
    out["operating_point"] = loop.structure.get("operating_point", "contact")
    out["n_states"] = len(loop.state_names)
    out["approximations"] = list(loop.approximations)
    if out["operating_point"] == "contact":
        appr = _mode_numbers(build(d, "approach"))
        out["stable_in_contact"] = out["stable"]
        out["approach"] = appr
        out["stable"] = bool(out["stable"] and appr["stable"])
    from ..blocks import surface as surf
    f_s = surf.temporal_frequency(surf.params(d), d["platform"]["velocity"])
    if math.isfinite(f_s):
        pos, fs, ph = scales(loop, f_s)
        out["at_surface_frequency"] = {"frequency_hz": f_s, "position_scale": float(pos),
                                       "force_scale": float(fs), "force_phase_deg": float(ph)}
    bw, fbw = bandwidths(loop, d["controller"]["position_scale"], d["controller"]["force_scale"])
    out["amplification"] = {"bandwidth_hz": bw, "force_bandwidth_hz": fbw}
    return out
