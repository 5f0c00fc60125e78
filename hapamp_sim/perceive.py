"""`hapamp perceive`: the smallest texture that can be felt, directly and through the amplifier (issue 16).

The surface is scaled by a factor a (every height of the profile times a: a sinusoid's or grating's
`surface.amplitude`, each multisine component's amplitude, a random profile's `surface.rms_height`; a flat
surface, a profile file, and any roughness or defect overlay are refused, exit 2). For each of the two
verdicts of results/perception.py the smallest a whose margin is >= 0 is found by bisection in log a:

- amplified: each evaluation is a simulation of the scaled scenario (its amplified margin);
- direct: the ideal 1:1 probe's margin is the closed form on the tip envelope (perception.py docstring), so it
  is evaluated on the base simulation's steady window with the scaled scenario's envelope (no simulation).

The bracket starts from the linear prediction a0 = 10^(-margin / 20) (margins move by 20 log10 a when the felt
amplitude is linear in a) and widens by `STEP` until the margin changes sign; bisection stops when the bracket's
ratio is below 1 + rtol. The gain in detectable amplitude is a_direct / a_amplified.

`bisect_scale` does the same over the common scale s_x = beta (controller.position_scale and force_scale), one
simulation per evaluation: the check of perception.min_position_scale (tests/test_perception.py).
"""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple

from .errors import ScenarioError, SimulationError

#: Bracket widening factor of the bisection (per step) and the most evaluations of one bisection.
STEP = 1.25
MAX_EVALUATIONS = 40


def scale_overrides(scenario, factor: float) -> Dict[str, Any]:
    """--set overrides that scale every height of the scenario's surface by `factor`; ScenarioError (exit 2)
    naming the key for a surface this command cannot scale."""
    d = scenario.data["surface"]
    kind = d["kind"]
    src = scenario.source
    if d.get("defects"):
        raise ScenarioError(src, "surface.defects", "hapamp perceive scales the surface's heights; defects are not "
                                                    "scaled with it: remove them")
    rough = d.get("roughness") or {}
    if rough.get("rms_height"):
        raise ScenarioError(src, "surface.roughness", "hapamp perceive scales the surface's heights; a roughness "
                                                      "overlay is not scaled with it: remove it")
    if kind in ("sinusoid", "grating"):
        return {"surface.amplitude": float(d["amplitude"]) * factor}
    if kind == "multisine":
        return {"surface.components": [dict(c, amplitude=float(c["amplitude"]) * factor) for c in d["components"]]}
    if kind == "random":
        return {"surface.rms_height": float(d["rms_height"]) * factor}
    raise ScenarioError(src, "surface.kind", f"hapamp perceive cannot scale a {kind} surface (sinusoid, grating, "
                                             "multisine or random)")


def _run_context(signals, scenario_data: Mapping):
    """The analysis.Run a perception verdict reads (its window, sample rate, scales), without the full summary."""
    from .results import analysis

    t0 = signals.meta.get("t_steady_start")
    if t0 is None or not math.isfinite(t0):
        raise SimulationError("no steady window: the platform never started")
    w = signals.window(t0)
    return analysis.Run(signals, w, scenario_data, s_x=float(scenario_data["controller"]["position_scale"]),
                        fmin=float(scenario_data["analysis"]["min_peak_frequency"]), fs=analysis.sample_rate(w.t))


def perception_of(signals, scenario_data: Mapping) -> Dict[str, Any]:
    """results.perception.run_perception of a run's signals under the (resolved) scenario data."""
    from .results.perception import run_perception
    return run_perception(_run_context(signals, scenario_data))


def simulate_perception(scenario, engine: str = "auto") -> Tuple[Any, Dict[str, Any]]:
    """(signals, perception block) of one simulation of the scenario."""
    from . import api
    signals, _ = api.simulate_scenario(scenario, engine)
    return signals, perception_of(signals, scenario.data)


def bisect(margin: Callable[[float], Optional[float]], a0: float, rtol: float = 0.01) -> Dict[str, Any]:
    """The smallest a > 0 with margin(a) >= 0 for a margin increasing in a, by bisection in log a from a0.

    Returns {value (None when a margin is None: no data, or no sign change within MAX_EVALUATIONS), reason,
    evaluations: [{factor, margin_db}, ...] in call order}."""
    evals: List[Dict[str, Any]] = []

    def f(a):
        m = margin(a)
        evals.append({"factor": a, "margin_db": m})
        return m

    out = {"value": None, "reason": None, "evaluations": evals}
    a, step = (float(a0) if a0 > 0 and math.isfinite(a0) else 1.0), STEP
    lo = hi = None
    while True:  # widen by STEP, STEP^2, ... until the sign changes, then halve the bracket in log a
        m = f(a)
        if m is None or not math.isfinite(m):
            out["reason"] = ("no verdict at the starting factor (no data)" if len(evals) == 1
                             else f"no verdict at factor {a:.6g} (no data)")
            return out
        if m >= 0:
            hi = a
        else:
            lo = a
        if lo is not None and hi is not None and hi / lo <= 1.0 + rtol:
            break
        if len(evals) >= MAX_EVALUATIONS:
            out["reason"] = f"no bracket within {MAX_EVALUATIONS} evaluations"
            return out
        if lo is None or hi is None:
            a = (hi / step) if lo is None else (lo * step)
            step *= STEP
        else:
            a = math.sqrt(lo * hi)
    out["value"] = math.sqrt(lo * hi)
    out["bracket"] = [lo, hi]
    return out


def _predict(margin_db: Optional[float]) -> float:
    return 10.0 ** (-margin_db / 20.0) if margin_db is not None and math.isfinite(margin_db) else 1.0


def find_min_amplitudes(scenario, engine: str = "auto", rtol: float = 0.01) -> Dict[str, Any]:
    """The perceive document: the base verdicts, the smallest factor (and amplitude) felt directly and through
    the amplifier, the gain, with every evaluation."""
    scale_overrides(scenario, 1.0)  # refuse an unscalable surface before simulating
    base_signals, base = simulate_perception(scenario, engine)

    def scaled(a):
        return scenario.with_overrides(scale_overrides(scenario, a))

    def direct_margin(a):
        return perception_of(base_signals, scaled(a).data)["direct"]["verdict"]["margin_db"]

    def amplified_margin(a):
        return simulate_perception(scaled(a), engine)[1]["amplified"]["verdict"]["margin_db"]

    m_d, m_a = base["direct"]["verdict"]["margin_db"], base["amplified"]["verdict"]["margin_db"]
    direct = bisect(direct_margin, _predict(m_d), rtol)
    amplified = bisect(amplified_margin, _predict(m_a), rtol)
    surf = scenario.data["surface"]
    key = {"sinusoid": "amplitude", "grating": "amplitude", "random": "rms_height"}.get(surf["kind"])
    base_amp = float(surf[key]) if key else max(float(c["amplitude"]) for c in surf["components"])
    what = f"surface.{key}" if key else "the largest surface.components[].amplitude"

    def amp(r):
        return None if r["value"] is None else r["value"] * base_amp
    gain = (direct["value"] / amplified["value"]) if direct["value"] and amplified["value"] else None
    return {
        "scenario": scenario.name, "amplitude_key": what, "base_amplitude_m": base_amp, "rtol": rtol,
        "assumption": "direct: closed form on the tip envelope of the scaled surface over the base run's window "
                      "(ideal 1:1 probe); amplified: one simulation per evaluation",
        "base": {"direct_margin_db": m_d, "amplified_margin_db": m_a,
                 "direct_channel": base["direct"]["verdict"]["channel"],
                 "amplified_channel": base["amplified"]["verdict"]["channel"],
                 "min_position_scale": base["min_position_scale"]},
        "direct": {"min_factor": direct["value"], "min_amplitude_m": amp(direct),
                   "predicted_factor": _predict(m_d), "reason": direct["reason"],
                   "evaluations": direct["evaluations"]},
        "amplified": {"min_factor": amplified["value"], "min_amplitude_m": amp(amplified),
                      "predicted_factor": _predict(m_a), "reason": amplified["reason"],
                      "evaluations": amplified["evaluations"]},
        "gain": gain, "gain_db": 20.0 * math.log10(gain) if gain else None,
    }


def bisect_scale(scenario, engine: str = "auto", rtol: float = 0.01, s0: Optional[float] = None) -> Dict[str, Any]:
    """The smallest common scale s = s_x = beta whose amplified margin is >= 0, by simulation (bisect)."""
    def margin(s):
        sc = scenario.with_overrides({"controller.position_scale": s, "controller.force_scale": s})
        return simulate_perception(sc, engine)[1]["amplified"]["verdict"]["margin_db"]
    if s0 is None:
        s0 = float(scenario.data["controller"]["position_scale"])
    return bisect(margin, s0, rtol)


def _versions():
    from .version import versions
    return versions()


def write_perceive(out, scenario, doc: Mapping[str, Any], overwrite: bool = False) -> Path:
    """Write the perceive folder atomically (runfolder.publish): scenario.yaml, perceive.json, versions.json."""
    from .results import runfolder
    from .results.analysis import to_jsonable

    out = Path(out).absolute()
    runfolder.check_target(out, overwrite, PERCEIVE)

    def fill(tmp: Path) -> None:
        (tmp / "scenario.yaml").write_text(scenario.to_yaml())
        (tmp / "versions.json").write_text(json.dumps(_versions(), indent=2) + "\n")
        (tmp / "perceive.json").write_text(json.dumps(to_jsonable(doc), indent=2, allow_nan=False) + "\n")

    return runfolder.publish(out, fill, overwrite, PERCEIVE)


def _layout():
    from .results.runfolder import MARKER, Layout
    return Layout("perceive folder", frozenset({MARKER, "scenario.yaml", "versions.json", "perceive.json"}),
                  frozenset(), (MARKER, "scenario.yaml", "perceive.json"), kind="perceive")


PERCEIVE = _layout()
