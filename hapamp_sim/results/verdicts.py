"""What this run shows against each claim it is checked on (issue 30): report.md and the `hapamp run` console
open with it, the paper's claim beside it, never in its place.

:func:`run_verdicts` reads a run's summary (summary.json) and its resolved scenario, and returns

- ``conditions``: what makes the run say less than it seems, FIRST: contact lost for more than
  CONTACT_LOST_MAX of the steady window, the values that run but measure nothing (config.degenerate: a texture
  below one encoder count, a replica that saturates, a velocity the tip cannot follow), a window too short for
  a metric (the ISO parameters, a defect: every true defect's reason); each one line;
- ``claims``: one per claim of the paper's Section V for this law (Figs. 9-11): {claim, paper, value (this
  run's number, with its unit), verdict (HELD, NOT_HELD or CANNOT_SAY), reason}.

Tolerances (a choice, stated in each reason): a realised scale holds within SCALE_TOLERANCE of its target
(the paper reads its scales off time plots at about that precision); the force phase within PHASE_TOLERANCE_DEG
of 180 deg (the same band the linear model's force bandwidth uses, amplification.force_bandwidth_hz); the
master's position peak at the surface frequency within one frequency bin 1 / T of the window (the spectrum's
resolution). A claim reads CANNOT_SAY when the run is degenerate (a condition other than a too-short window
for a spatial metric) or its number is null (the reason says why).
"""
from __future__ import annotations

import math
from typing import Any, Dict, List, Mapping

from . import metrics

__all__ = ["run_verdicts", "HELD", "NOT_HELD", "CANNOT_SAY", "CONTACT_LOST_MAX", "SCALE_TOLERANCE",
           "PHASE_TOLERANCE_DEG", "verdict_lines"]

HELD, NOT_HELD, CANNOT_SAY = "held", "not held", "cannot say"
#: Contact lost over more than this share of the window: the run did not test the claims (they assume contact).
CONTACT_LOST_MAX = 0.01
#: A realised scale within this fraction of its target holds.
SCALE_TOLERANCE = 0.10
#: The force phase within this many degrees of 180 holds.
PHASE_TOLERANCE_DEG = 20.0


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _flat_scenario(scenario_data: Mapping) -> Dict[str, Any]:
    from ..dotted import flatten
    return flatten(dict(scenario_data))


def conditions(summary: Mapping, scenario_data: Mapping) -> List[Dict[str, Any]]:
    """[{text, degenerate}]: what this run cannot show, most serious first (module docstring)."""
    g = lambda k: metrics.get(summary, k)  # noqa: E731
    out: List[Dict[str, Any]] = []
    lost = g("contact_lost_fraction")
    if _finite(lost) and lost > CONTACT_LOST_MAX:
        out.append({"degenerate": True, "text": f"contact lost {100 * lost:.3g} % of the steady window (more than "
                    f"{100 * CONTACT_LOST_MAX:g} %): the tip did not stay on the surface, so this run does not test "
                    "the claims below"})
    try:
        from ..config.degenerate import degenerate_warnings
        for line in degenerate_warnings(_flat_scenario(scenario_data)):
            out.append({"degenerate": True, "text": line})
    except (KeyError, TypeError, ValueError, ArithmeticError):  # a hand-edited scenario.yaml lacking keys
        pass
    if not _finite(g("surface_frequency_hz")):
        out.append({"degenerate": False, "text": f"the surface ({g('surface_kind')}) has no characteristic "
                    "frequency: the scales and phases at it are null"})
    why = g("spatial.reason")
    if isinstance(why, str) and why.startswith("no ISO parameters"):
        out.append({"degenerate": False, "text": "window too short for the ISO parameters: " +
                    why[len("no ISO parameters: "):]})
    for t in g("defects.truth") or []:
        r = t.get("reason") if isinstance(t, Mapping) else None
        if isinstance(r, str):  # not found (why, with the run length that would), or found with a biased height
            out.append({"degenerate": False, "text": f"the {t.get('kind')} at "
                        f"{metrics.fmt(t.get('position'), 'mm', 1e3)}: {r}"})
    return out


def _scale_claim(name, value, target, paper, want_held=True):
    """A scale claim: held when |value / target - 1| <= SCALE_TOLERANCE (want_held False: the paper says it is
    missed, so it holds when the scale is outside the band)."""
    if not (_finite(value) and _finite(target) and target != 0):
        return None, "the realised scale is null (no surface frequency, or no spectrum at it)"
    err = value / target - 1.0
    inside = abs(err) <= SCALE_TOLERANCE
    how = f"{100 * err:+.3g} % from the target {target:.4g} (band +-{100 * SCALE_TOLERANCE:g} %)"
    return (inside if want_held else not inside), how


def claims(summary: Mapping, scenario_data: Mapping, degenerate: bool = False) -> List[Dict[str, Any]]:
    """The claims of the paper's Section V for this run's law, each judged on this run (module docstring)."""
    g = lambda k: metrics.get(summary, k)  # noqa: E731
    kind = g("controller")
    s_x, beta = g("position_scale_target"), g("force_scale_target")
    f_s, win = g("surface_frequency_hz"), g("window_duration_s")
    rows = []

    def add(claim, paper, value, result):
        held, how = result
        if degenerate:
            verdict, how = CANNOT_SAY, "the run is degenerate (see above)" + (f"; measured: {how}" if held is not None
                                                                              else "")
        elif held is None:
            verdict = CANNOT_SAY
        else:
            verdict = HELD if held else NOT_HELD
        rows.append({"claim": claim, "paper": paper, "value": value, "verdict": verdict, "reason": how})

    ps, fs_, ph = g("position_scale_realized"), g("force_scale_realized"), g("force_phase_deg")
    ps_t = f"abs(X_m / X_r) = {metrics.fmt(ps)}"
    fs_t = f"abs(F_m / F_r) = {metrics.fmt(fs_)}"

    def phase():
        if not _finite(ph):
            return None, "the force phase is null (no surface frequency)"
        d = abs((ph - 180.0 + 180.0) % 360.0 - 180.0)
        return d <= PHASE_TOLERANCE_DEG, f"{d:.3g} deg from 180 (band +-{PHASE_TOLERANCE_DEG:g} deg)"

    def peak(want_at=True):
        fp = g("master.position.peak_frequency_hz")
        if not (_finite(fp) and _finite(f_s) and _finite(win) and win > 0):
            return None, "no surface frequency or no master position peak"
        at = abs(fp - f_s) <= 1.0 / win
        how = f"peak at {fp:.4g} Hz, surface {f_s:.4g} Hz (one bin: {1.0 / win:.3g} Hz)"
        return (at if want_at else not at), how

    if kind == "sbc":
        add("position scaled by s_x", "Fig. 11a: x_m = 3 x_r", ps_t, _scale_claim("position", ps, s_x, ""))
        add("force scaled by beta", "Fig. 11b: f_m = -3 f_r", fs_t, _scale_claim("force", fs_, beta, ""))
        add("force in antiphase (180 deg)", "Fig. 11b: phase 180 deg", f"{metrics.fmt(ph, 'deg')}", phase())
        add("master position peak at the surface frequency", "Figs. 11c, 12",
            f"{metrics.fmt(g('master.position.peak_frequency_hz'), 'Hz')}", peak())
    elif kind == "position":
        add("position scaled by s_x", "Fig. 10a: amplified position reproduced", ps_t,
            _scale_claim("position", ps, s_x, ""))
        add("force NOT scaled by beta (only partly)", "Fig. 10b: force only partly reproduced", fs_t,
            _scale_claim("force", fs_, beta, "", want_held=False))
        add("master position peak at the surface frequency", "Fig. 10c",
            f"{metrics.fmt(g('master.position.peak_frequency_hz'), 'Hz')}", peak())
    elif kind == "force":
        add("force scaled by beta", "Fig. 9b: force reproduced", fs_t, _scale_claim("force", fs_, beta, ""))
        add("position NOT scaled by s_x", "Fig. 9a: position not reproduced", ps_t,
            _scale_claim("position", ps, s_x, "", want_held=False))
        add("surface frequency not the master position's peak", "Fig. 9c: 0.5 Hz not prominent in the FFT",
            f"{metrics.fmt(g('master.position.peak_frequency_hz'), 'Hz')}", peak(want_at=False))
    return rows


def run_verdicts(summary: Mapping, scenario_data: Mapping) -> Dict[str, Any]:
    """{conditions: [{text, degenerate}], degenerate: bool, claims: [...]} of one run (module docstring)."""
    cond = conditions(summary, scenario_data)
    degenerate = any(c["degenerate"] for c in cond)
    return {"conditions": cond, "degenerate": degenerate,
            "claims": claims(summary, scenario_data, degenerate)}


def verdict_lines(summary: Mapping, scenario_data: Mapping) -> List[str]:
    """Plain lines for the console: the conditions first, then one line per claim."""
    cond = conditions(summary, scenario_data)
    lines = [("DEGENERATE RUN: " if c["degenerate"] else "note: ") + c["text"] for c in cond]
    for c in claims(summary, scenario_data, any(c["degenerate"] for c in cond)):
        lines.append(f"{c['verdict']}: {c['claim']}: {c['value']} ({c['reason']}); paper {c['paper']}")
    return lines
