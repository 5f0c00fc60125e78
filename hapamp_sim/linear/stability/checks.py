"""`hapamp stability --check`: the predicted boundary, the points picked on both sides of it, their simulation
through the batch runner and each one's outcome."""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from .grid import Axis
from .maps import METRICS

#: `--check`: a run whose contact_lost_fraction is above this counts as "contact lost". The four paper runs
#: hold contact throughout (0 exactly, tests/test_paper.py); an unstable loop chatters and loses it for a large
#: share of the window (tens of percent); 1 % keeps a brief lift-off (one crest) from counting as a failure.
#: stability.json reports the agreement under both this threshold and "any loss" (> 0).
CONTACT_LOST_MAX = 0.01

#: What a check's run shows (phase_of), its map marker and legend text, in the legend's order. The linear model
#: is local to sustained contact (its contact loop) and to the approach (its approach loop); a run fails in
#: one of the two, and which one says which loop the simulation contradicts or confirms.
MARKERS = {
    "held": ("o", "held (contact kept in the window)"),
    "contact lost": ("^", "unstable in contact: contact lost in the window"),
    "diverged in contact": ("x", "unstable in contact: diverged after the platform start"),
    "no start": ("s", "the approach failed: contact never held (no platform start in time)"),
    "diverged in the approach": ("D", "the approach failed: diverged before the start"),
    "undecided": ("*", "invalid or failed run"),
}


def stable_grid(rows, n1: int, n2: int):
    """(n1, n2) int array: 1 stable, 0 unstable, -1 invalid."""
    import numpy as np
    g = -np.ones((n1, n2), int)
    for r in rows:
        if r["valid"]:
            g[r["i"], r["j"]] = 1 if r["stable"] else 0
    return g


def boundary_distance(g, steps: int):
    """(n1, n2) array: for each valid point, the Chebyshev distance in grid steps (1..steps) to the nearest
    valid point of the other class, 0 where there is none that close."""
    import numpy as np

    dist = np.zeros(g.shape, int)
    for cls in (0, 1):
        other = g == (1 - cls)
        reach = other.copy()
        for d in range(1, steps + 1):
            p = np.pad(reach, 1)
            grown = np.zeros_like(reach)
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    grown |= p[1 + di:1 + di + g.shape[0], 1 + dj:1 + dj + g.shape[1]]
            new = grown & ~reach
            dist[(g == cls) & new & (dist == 0)] = d
            reach = grown
    return dist


def pick_checks(rows, n1: int, n2: int, n: int, steps: int = 1) -> List[Dict[str, Any]]:
    """n rows, half stable and half unstable (the extra one stable), among the points `steps` grid steps from
    the boundary (nearer ones when too few are that far), spread evenly along each side."""
    import numpy as np

    g = stable_grid(rows, n1, n2)
    dist = boundary_distance(g, max(steps, 1))
    by_ij = {(r["i"], r["j"]): r for r in rows}
    want = {1: n - n // 2, 0: n // 2}
    out: List[Dict[str, Any]] = []
    for cls in (1, 0):
        cand: List[Tuple[int, int]] = []
        for d in range(steps, 0, -1):  # the stated distance first, then nearer
            cand = [tuple(ij) for ij in np.argwhere((g == cls) & (dist == d))]
            if len(cand) >= want[cls]:
                break
        if not cand:
            continue
        k = want[cls]
        pick = [cand[int(round(x))] for x in np.linspace(0, len(cand) - 1, min(k, len(cand)))]
        out.extend(by_ij[ij] for ij in dict.fromkeys(pick))
    return out


def outcome(rec: Mapping[str, Any], lost_max: float = CONTACT_LOST_MAX) -> str:
    """A batch row's simulated outcome: held, diverged, contact lost (contact_lost_fraction above lost_max, or
    the platform never started), invalid, or failed (another error)."""
    status = rec.get("status")
    if status == "ok":
        lost = rec.get("contact_lost_fraction")
        return "contact lost" if isinstance(lost, (int, float)) and lost > lost_max else "held"
    kind = rec.get("error_kind")
    if kind == "diverged":
        return "diverged"
    if kind == "invalid":
        return "invalid"
    err = str(rec.get("error") or "")
    if kind == "simulation" and ("contact" in err or "never started" in err or "after the run ends" in err):
        # "after the run ends": the steady window (settle_time after the platform start) would begin after
        # the last sample, so the platform started late: the contact took most of the run to hold
        return "contact lost"
    return "failed"


def phase(rec: Mapping[str, Any], lost_max: float = CONTACT_LOST_MAX) -> Optional[str]:
    """Where a batch row's run failed: "contact" (contact lost in the steady window, or diverged after the
    platform start), "approach" (the platform never started, or started too late for a window, or diverged
    before it started: loop/simulate.py BEFORE_START), None for a held, invalid or other failed run."""
    sim = outcome(rec, lost_max)
    err = str(rec.get("error") or "")
    if sim == "diverged":
        from ...loop.simulate import BEFORE_START
        return "approach" if BEFORE_START in err else "contact"
    if sim == "contact lost":
        return "contact" if rec.get("status") == "ok" else "approach"
    return None


def phase_of(check: Mapping[str, Any]) -> str:
    """A checks.csv row's MARKERS key: held, contact lost, diverged in contact, no start, diverged in the
    approach or undecided."""
    sim, where = check.get("simulated"), check.get("phase")
    if sim == "held":
        return "held"
    if sim == "contact lost":
        return "no start" if where == "approach" else "contact lost"
    if sim == "diverged":
        return "diverged in the approach" if where == "approach" else "diverged in contact"
    return "undecided"


def run_checks(scenario_path: str, overrides: Sequence[str], overlays: Sequence[str], axes: Sequence[Axis],
               picks: Sequence[Mapping[str, Any]], out: Path, workers: Optional[int], engine: str = "auto",
               staging: Optional[Path] = None, plugins: Sequence[str] = (), progress: str = "lines"):
    """Simulate the picked points through the batch runner into out (a batch folder); one checks.csv row each.
    The batch's sweep file is written to `staging` (write_stability: its own staging folder, removed whole on
    failure) and deleted after the batch; never beside a folder we did not create. progress: the batch's (a line
    or a bar step per simulated point, batch/progress.py), "none" for nothing."""
    from ...batch import run_batch
    from ...config.yamlio import parse_overrides

    base_set = {k: v for k, (v, _) in parse_overrides(list(overrides)).items()}
    keys = [k for ax in axes for k in ax.keys]
    cases = [{k: p[k] for k in keys} for p in picks]
    sweep = {"name": "stability_checks", "description": "hapamp stability --check: points on both sides of the "
             "predicted boundary", "base": str(Path(scenario_path).absolute()), "cases": cases}
    if base_set:
        sweep["set"] = base_set
    if plugins:  # --plugin: the sweep's own, so that every case has it
        sweep["plugins"] = [str(Path(p).absolute()) for p in plugins]
    if staging is None:
        raise ValueError("run_checks: staging (the folder being written) is required")
    sweep_path = Path(staging) / "checks.sweep.yaml"
    sweep_path.write_text(json.dumps(sweep, indent=1) + "\n")
    try:
        res = run_batch(str(sweep_path), out, workers=workers, engine=engine, progress=progress,
                        overlays=tuple(overlays))
    finally:
        sweep_path.unlink()
    from ...results.metrics import get
    rows = res.rows
    checks = []
    for p in picks:
        match = [r for r in rows if all(_same(r.get(k), p[k]) for k in keys)]
        rec = match[0] if match else {"status": "missing"}
        sim = outcome(rec)
        pred = bool(p["stable"])
        agree = None if sim in ("invalid", "failed") else (pred == (sim == "held"))
        strict = outcome(rec, 0.0)
        agree_any = None if strict in ("invalid", "failed") else (pred == (strict == "held"))
        checks.append({**{k: p[k] for k in keys}, "predicted_stable": pred,
                       **{m: p.get(m) for m in METRICS}, "simulated": sim, "phase": phase(rec), "agree": agree,
                       "simulated_any_loss": strict, "agree_any_loss": agree_any,
                       "contact_lost_fraction": get(rec, "contact_lost_fraction"),
                       "case": rec.get("case"), "error": rec.get("error")})
    return checks


def _same(a, b) -> bool:
    try:
        return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=0.0)
    except (TypeError, ValueError):
        return False
