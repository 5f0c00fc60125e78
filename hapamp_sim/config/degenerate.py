"""Values that validate and run but measure nothing (issue 30): warnings, not errors, that `hapamp validate`
and the start of `hapamp run` print, each naming the key, its unit and the value that would make sense.

Each is a bound derived from the scenario's own numbers (flat resolved values f), sufficient for the run to
be degenerate, never a guess at what the user meant:

- the tip follows the surface: in a trough the surface falls away with acceleration up to
  a_s = sum_i A_i (2 pi v / lambda_i)^2 (a sinusoid or multisine at platform velocity v); the arm presses the
  tip onto it with at most its full actuator force plus its weight at the tip, so it accelerates towards the
  surface at most a_max = (replica.current_limit * replica.force_constant + m g d / r) / m (m = replica.mass,
  the tip-equivalent mass). a_s > a_max: contact is lost in every trough whatever the controller does
  (surface 1 at platform.velocity = 5 m/s: a_s = 2961 m/s^2, a_max = 421 m/s^2; measured contact lost 99.5 %).
  The hint: the velocity v sqrt(a_max / a_s) at which a_s = a_max.
- the texture is measured: its peak-to-peak height h (crest - trough of the lowered surface, roughness and
  defects included) turns the replica's arm by h / replica.arm_radius rad and moves the master by
  controller.position_scale * h; under one encoder count of either, the position signals hold no texture
  (surface.amplitude = 0: the realised position scale is a ratio of noise, 1e12).
- the replica holds its steady contact force: the law's steady force (the SBC's F_op / beta) less the arm's
  weight at the tip must be within replica.current_limit * replica.force_constant; beyond it the replica's
  amplifier saturates for the whole contact and no scale is controlled (controller.force_scale = 1e-9: the SBC
  asks 2.4e9 N; replica.current_limit = 1e-9 A: 8.9e-9 N of 0.78 N; measured force scale 1060).

Light: no numpy beyond what the surface's lowering needs (it is lowered once per check, as validate does).
"""
from __future__ import annotations

import math
from typing import Any, List, Mapping

from .schema import KEY_BY_PATH

__all__ = ["degenerate_warnings"]


def _default(key: str):
    k = KEY_BY_PATH.get(key)
    return None if k is None else k.default


def _changed(f: Mapping[str, Any], key: str) -> bool:
    d = _default(key)
    return d is None or f.get(key) != d


def degenerate_warnings(f: Mapping[str, Any]) -> List[str]:
    """One line per value of the resolved flat scenario f that runs but measures nothing (module docstring)."""
    from ..blocks import surface_checks
    from ..blocks.surface_description import HARMONICS

    out: List[str] = []
    try:
        sp = surface_checks.lowered(f)
    except Exception:  # noqa: BLE001 - a surface the checks refuse is reported there, not here
        return out
    v = float(f["platform.velocity"])
    m = float(f["replica.mass"])
    r_arm = float(f["replica.arm_radius"])
    weight = m * float(f["physics.gravity"]) * float(f["replica.com_distance"]) / r_arm
    push = float(f["replica.current_limit"]) * float(f["replica.force_constant"])

    # the tip follows the surface (harmonic kinds: the bound is closed-form there)
    if sp.kind == HARMONICS and sp.amplitudes:
        a_s = sum(a * (k * v) ** 2 for a, k in zip(sp.amplitudes, sp.wavenumbers))
        a_max = (push + weight) / m
        if a_s > a_max > 0:
            v_ok = v * math.sqrt(a_max / a_s)
            mm = f" ({v!r} meant as mm/s is {v * 1e-3:g} m/s)" if v * 1e-3 <= v_ok else ""
            out.append(f"platform.velocity = {v!r} m/s: the surface falls away in its troughs at up to "
                       f"{a_s:.4g} m/s^2, more than the arm can press the tip down ({a_max:.4g} m/s^2: full "
                       f"actuator force plus its weight, over replica.mass): contact will be lost in every trough "
                       f"and nothing is measured; the arm's force allows following only below {v_ok:.3g} m/s{mm}")

    # the texture is measured by both encoders
    h = float(sp.crest) - float(sp.trough)
    if math.isfinite(h):
        res_r = float(f["replica.encoder_resolution"])
        res_m = float(f["master.encoder_resolution"])
        s_x = float(f["controller.position_scale"])
        counts_r = h / r_arm / res_r
        counts_m = s_x * h / res_m
        if h <= 0.0:
            out.append(f"surface.amplitude = {f.get('surface.amplitude')!r} m: the surface is flat (peak-to-peak "
                       f"0 m): there is no texture to measure and every scale is a ratio of noise; surface 1 is "
                       f"surface.amplitude = 0.3e-3 m (0.3 mm)")
        else:
            for name, counts, key, unit, res, need in (
                    ("replica", counts_r, "replica.encoder_resolution", "rad/count", res_r, h / r_arm),
                    ("master", counts_m, "master.encoder_resolution", "m/count", res_m, s_x * h)):
                if counts < 1.0:
                    d = _default(key)
                    key_named = key if _changed(f, key) else "surface.amplitude"
                    hint = (f"; {key} is in {unit}, the default {d:.4g} gives {need / d:.3g} counts" if d else "")
                    out.append(f"{key_named} = {f.get(key_named)!r} {unit if key_named == key else 'm'}: the "
                               f"texture ({h:.4g} m peak-to-peak) moves the {name} encoder by {counts:.3g} counts "
                               f"(less than one): the {name} position holds no texture{hint}")

    # the replica holds the law's steady contact force
    steady = _steady_force(f)
    if steady is not None and steady - weight > push:
        if _changed(f, "replica.current_limit") and not (f["controller.kind"] == "sbc"
                                                         and _changed(f, "controller.force_scale")
                                                         and float(f["controller.force_scale"]) < 1.0):
            need_i = (steady - weight) / float(f["replica.force_constant"])
            out.append(f"replica.current_limit = {f['replica.current_limit']!r} A: the replica's amplifier gives "
                       f"at most {push:.4g} N at the tip, less than the {steady - weight:.4g} N the law's steady "
                       f"contact force ({steady:.4g} N) needs beyond the arm's weight: it saturates for the whole "
                       f"contact and no scale is controlled; at least {need_i:.3g} A is needed (default "
                       f"{_default('replica.current_limit')!r} A)")
        else:
            beta = float(f["controller.force_scale"])
            f_op = float(f["operator.force"])
            beta_ok = f_op / (push + weight) if push + weight > 0 else math.nan
            out.append(f"controller.force_scale = {beta!r}: the law's steady contact force ({steady:.4g} N, "
                       f"operator.force / beta for the SBC) is beyond what the replica can press "
                       f"({push + weight:.4g} N: replica.current_limit * replica.force_constant plus the arm's "
                       f"weight): it saturates for the whole contact and no scale is controlled; beta is a ratio "
                       f"(the paper's 3), at least {beta_ok:.3g} here")
    return out


def _steady_force(f):
    from .reach_checks import _steady_force as steady
    return steady(f)
