"""STAND-IN for lincore's hapamp_sim.linear.build / build_batch / analyse (issue 12): a toy model.

*** Not the testbed's linearisation. *** It exists only so that the tools (hapamp linear, hapamp stability,
the summary's bandwidth keys) can be written and tested before lincore's real loop is merged; it is removed
by that merge. The tools pick it only when ``hapamp_sim.linear`` has no ``build``.

Toy: x_r follows the surface height h through a forward-Euler first-order lag at the DOB cutoff g_d
(rad/s), x_r[k+1] = (1 - g_d dt) x_r[k] + g_d dt h[k]: stable iff 0 < g_d dt < 2 (closed form);
f_r_hat[k+1] = f_r_hat[k] + g_r dt (K_c (h - x_r) - f_r_hat) with K_c the contact stiffness;
x_m = s_x x_r, f_m_hat = -beta f_r_hat + 0 * F_op.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Sequence, Tuple

STANDIN = True


@dataclass
class LinearLoop:
    """The interface of i12.md: matrices (numpy), dt (s), names, neutral states."""

    A: Any
    B: Any
    C: Any
    D: Any
    dt: float
    state_names: Tuple[str, ...]
    input_names: Tuple[str, ...]
    output_names: Tuple[str, ...]
    neutral: Dict[str, str] = field(default_factory=dict)

    def to_control(self):
        import control
        return control.ss(self.A, self.B, self.C, self.D, self.dt, states=list(self.state_names),
                          inputs=list(self.input_names), outputs=list(self.output_names))


def _flat(values) -> Dict[str, Any]:
    return dict(values.flat) if hasattr(values, "flat") else dict(values)


def build_batch(points: Sequence[Mapping]) -> LinearLoop:
    import numpy as np
    f = [_flat(p) for p in points]
    dt = np.array([v["control_period"] for v in f], float)
    gd = np.array([v["observer.dob_cutoff"] for v in f], float)
    gr = np.array([v["observer.rfob_cutoff"] for v in f], float)
    kc = np.array([v["contact.stiffness"] for v in f], float)
    sx = np.array([v["controller.position_scale"] for v in f], float)
    beta = np.array([v["controller.force_scale"] for v in f], float)
    n = len(f)
    A = np.zeros((n, 2, 2))
    A[:, 0, 0] = 1 - gd * dt
    A[:, 1, 0] = -gr * dt * kc
    A[:, 1, 1] = 1 - gr * dt
    B = np.zeros((n, 2, 2))
    B[:, 0, 0] = gd * dt
    B[:, 1, 0] = gr * dt * kc
    C = np.zeros((n, 4, 2))
    C[:, 0, 0] = sx
    C[:, 1, 0] = 1.0
    C[:, 2, 1] = -beta
    C[:, 3, 1] = 1.0
    D = np.zeros((n, 4, 2))
    return LinearLoop(A, B, C, D, float(dt[0]), ("x_r", "f_r_hat"), ("surface_height", "operator_force"),
                      ("x_m", "x_r", "f_m_hat", "f_r_hat"), {})


def build(values) -> LinearLoop:
    b = build_batch([values])
    return LinearLoop(b.A[0], b.B[0], b.C[0], b.D[0], b.dt, b.state_names, b.input_names, b.output_names,
                      b.neutral)


def analyse(loop: LinearLoop, values) -> Dict[str, Any]:
    """The keys of spec section 9, computed plainly on the toy (no neutral modes)."""
    import math

    import numpy as np
    from .outputs import F_LOW_HZ, ratios, surface_frequency
    from .stability import eig_metrics
    f = _flat(values)
    m = eig_metrics(loop.A[None], loop.dt)
    fs = surface_frequency(f)
    at = {"position_scale": math.nan, "force_scale": math.nan, "force_phase_deg": math.nan}
    if math.isfinite(fs):
        px, pf = ratios(loop, [fs])
        at = {"position_scale": float(abs(px[0])), "force_scale": float(abs(pf[0])),
              "force_phase_deg": float(np.mod(np.degrees(np.angle(pf[0])), 360.0))}
    grid = np.logspace(math.log10(F_LOW_HZ), math.log10(0.45 / loop.dt), 2000)
    px, pf = ratios(loop, grid)
    s_x, beta = float(f["controller.position_scale"]), float(f["controller.force_scale"])
    k = 10 ** (3 / 20)
    out_x = (np.abs(px) > s_x * k) | (np.abs(px) < s_x / k)
    ph = np.mod(np.degrees(np.angle(pf)), 360.0)
    out_f = (np.abs(pf) > beta * k) | (np.abs(pf) < beta / k) | (np.abs(ph - 180.0) > 20.0)
    first = lambda o: (0.0 if o[0] else float(grid[np.argmax(o)])) if o.any() else math.nan  # noqa: E731
    return {"stable": bool(m["stable"][0]), "spectral_radius": float(m["spectral_radius"][0]),
            "neutral_modes": [], "min_damping_ratio": float(m["min_damping_ratio"][0]),
            "slowest_decay_rate_per_s": float(m["slowest_decay_rate_per_s"][0]),
            "at_surface_frequency": at,
            "amplification": {"bandwidth_hz": first(out_x), "force_bandwidth_hz": first(out_f)}}
