"""`hapamp stability`: a stability metric of the linear loop over a 2-D grid of scenario keys (spec 9).

    hapamp stability SCENARIO --grid KEY=START:STOP:N --grid KEY=[log:]START:STOP:N [--metric M]
                     [--check N] [--check-steps K] --out DIR

An axis may set several keys to the same values, joined by commas (``observer.dob_cutoff,observer.rfob_cutoff=
log:100:1000:30``: both cutoffs together, as a sweep's paired section values do). Each grid point is resolved
through ``Scenario.with_overrides`` (auto keys re-derived, every check applied): a point that does not
resolve is recorded as invalid (its reason in stability.csv), the others go on. The valid points are built
in groups of one structure (hapamp_sim.linear.build_batch) and their modes computed at once
(numpy.linalg.eigvals over the stack).

The metrics are hapamp_sim.linear.analysis.mode_metrics's (the one definition, also linear.json's), computed
for two loops per point: the steady contact and the approach (the tip in the air, the loop the experiment runs
first). ``stable`` is true when both loops are (docs/linear-model.md: an extension of spec 9); each metric has
a ``_contact`` and an ``_approach`` column, and the plain column is the contact loop's (the map colours the
contact loop's metric unless ``loop="approach"``, and draws the ``stable`` boundary of both loops).
``spectral_radius`` is over all modes (spec 9), so a neutral integrator shows as 1 (or round-off above it);
``largest_other_modulus`` leaves the neutral modes out, and the map of ``spectral_radius`` shows it.

Outputs (DIR, written whole or not at all; only a complete folder of this kind is ever replaced):
``stability.csv`` (one row per point: both axes' keys, valid, stable, the metrics, each per loop, why invalid),
``stability.json`` (the grid, counts, check agreement), ``figures/map.png`` (the metric, the boundary
stable/unstable drawn, invalid points grey, the checks marked), with ``--check N``: ``checks/`` (a batch
folder: the N simulations, hapamp_sim.batch) and ``checks.csv`` (keys, predicted stable, simulated outcome:
held, diverged or contact lost, agree).
"""
from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from ..errors import HapampError
from ..results.runfolder import FIGURES, MARKER, Layout

METRICS = ("min_damping_ratio", "spectral_radius", "slowest_decay_rate_per_s", "largest_other_modulus")
#: The two loops of every point (hapamp_sim.linear.build's operating points).
LOOPS = ("contact", "approach")
#: Most grid points one map may have (N1 * N2): 40,000 points take about 4 min on 2 cores.
MAX_POINTS = 40_000
#: `--check`: a run whose contact_lost_fraction is above this counts as "contact lost". The four paper runs
#: hold contact throughout (0 exactly, tests/test_paper.py); an unstable loop chatters and loses it for a large
#: share of the window (tens of percent); 1 % keeps a brief lift-off (one crest) from counting as a failure.
#: stability.json reports the agreement under both this threshold and "any loss" (> 0).
CONTACT_LOST_MAX = 0.01


class GridError(HapampError):
    """A bad --grid / --check option (the CLI: exit 2, one line naming the option)."""


def _batch_marker_ok(path: Path) -> Optional[str]:
    from ..batch.folder import read_marker
    return None if read_marker(path) is not None else "not a hapamp batch folder"


STABILITY = Layout("stability folder",
                   frozenset({MARKER, "scenario.yaml", "versions.json", "stability.csv", "stability.json",
                              "checks.csv"}),
                   frozenset({"map.png"}), (MARKER, "scenario.yaml", "stability.csv", "stability.json"),
                   kind="stability", subfolders={"checks": _batch_marker_ok})


# --------------------------------------------------------------------------- the grid
@dataclass(frozen=True)
class Axis:
    """One --grid axis: the keys it sets (all to the same value), its values, log spacing, the text given."""

    keys: Tuple[str, ...]
    values: Tuple[float, ...]
    log: bool
    text: str

    @property
    def label(self) -> str:
        return ",".join(self.keys)


def parse_grid(text: str) -> Axis:
    """KEY[,KEY...]=[log:]START:STOP:N -> Axis; GridError naming --grid and what is wrong."""
    import numpy as np
    from ..config.schema import KEY_BY_PATH
    from ..config.yamlio import did_you_mean

    opt = f"--grid {text!r}" if len(text) < 120 else f"--grid {text[:100]!r}..."
    if "=" not in text:
        raise GridError(f"{opt}: expected KEY=START:STOP:N or KEY=log:START:STOP:N")
    lhs, rhs = text.split("=", 1)
    keys = tuple(k.strip() for k in lhs.split(","))
    for k in keys:
        if not k:
            raise GridError(f"{opt}: an empty key")
        spec = KEY_BY_PATH.get(k)
        if spec is None:
            raise GridError(f"{opt}: {k!r} is not a scenario key{did_you_mean(k)}")
        if spec.type not in ("float", "int"):
            raise GridError(f"{opt}: {k} is not numeric (it is a {spec.type} key)")
    if len(set(keys)) != len(keys):
        raise GridError(f"{opt}: a key is repeated")
    parts = rhs.strip().split(":")
    log = parts[0].strip().lower() == "log"
    if log:
        parts = parts[1:]
    if len(parts) != 3:
        raise GridError(f"{opt}: expected START:STOP:N after '=' (log:START:STOP:N for log spacing)")
    try:
        start, stop = float(parts[0]), float(parts[1])
    except ValueError:
        raise GridError(f"{opt}: START and STOP must be numbers, got {parts[0]!r} and {parts[1]!r}") from None
    try:
        n = int(parts[2])
    except ValueError:
        raise GridError(f"{opt}: N must be an integer, got {parts[2]!r}") from None
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise GridError(f"{opt}: START and STOP must be finite")
    if n < 2:
        raise GridError(f"{opt}: N must be at least 2, got {n}")
    if n > MAX_POINTS:
        raise GridError(f"{opt}: N = {n} is above the limit of {MAX_POINTS} points")
    if start == stop:
        raise GridError(f"{opt}: START and STOP are equal")
    if log:
        if start <= 0 or stop <= 0:
            raise GridError(f"{opt}: log spacing needs START > 0 and STOP > 0")
        vals = np.geomspace(start, stop, n)
    else:
        vals = np.linspace(start, stop, n)
    if any(KEY_BY_PATH[k].type == "int" for k in keys):
        vals = np.round(vals)
        if len(set(vals.tolist())) < n:
            raise GridError(f"{opt}: an integer key, and N = {n} values between {start:g} and {stop:g} repeat "
                            "after rounding")
    return Axis(keys, tuple(float(v) for v in vals), log, text)


def check_grids(axes: Sequence[Axis]) -> None:
    """Two axes, no key on both, N1 * N2 within MAX_POINTS (GridError naming --grid)."""
    if len(axes) != 2:
        raise GridError(f"--grid: give exactly two (a 2-D map), got {len(axes)}")
    both = set(axes[0].keys) & set(axes[1].keys)
    if both:
        raise GridError(f"--grid: {sorted(both)[0]} is on both axes")
    n = len(axes[0].values) * len(axes[1].values)
    if n > MAX_POINTS:
        raise GridError(f"--grid: {len(axes[0].values)} x {len(axes[1].values)} = {n} points is above the limit "
                        f"of {MAX_POINTS}")


def _int_or_float(key: str, v: float):
    from ..config.schema import KEY_BY_PATH
    return int(v) if KEY_BY_PATH[key].type == "int" else float(v)


def overrides_at(axes: Sequence[Axis], i: int, j: int) -> Dict[str, Any]:
    """The scenario overrides of grid point (i, j)."""
    out: Dict[str, Any] = {}
    for ax, k in ((axes[0], i), (axes[1], j)):
        for key in ax.keys:
            out[key] = _int_or_float(key, ax.values[k])
    return out


# --------------------------------------------------------------------------- modes and metrics
def structure_key(values: Mapping[str, Any]) -> tuple:
    """Points of one key build in one batch (hapamp_sim.linear.loop.structure_key: one definition)."""
    from .loop import structure_key as key
    return key(values)


def _core():
    from .outputs import core
    return core()


def compute_map(scenario, axes: Sequence[Axis]) -> List[Dict[str, Any]]:
    """One row per grid point (i over axes[0], j over axes[1]): overrides, valid, error, stable, the metrics."""
    import numpy as np
    from ..errors import ScenarioError

    n1, n2 = len(axes[0].values), len(axes[1].values)
    rows: List[Dict[str, Any]] = []
    groups: Dict[tuple, List[int]] = {}
    flats: List[Optional[Dict[str, Any]]] = []
    for i in range(n1):
        for j in range(n2):
            ov = overrides_at(axes, i, j)
            row = {"i": i, "j": j, **ov, "valid": False, "stable": None, **{m: None for m in METRICS},
                   "error": None}
            try:
                flat = scenario.with_overrides(ov).flat
            except ScenarioError as e:
                row["error"] = e.message if getattr(e, "key", None) is None else f"{e.key}: {e.message}"
                flat = None
            rows.append(row)
            flats.append(flat)
            if flat is not None:
                groups.setdefault(structure_key(flat), []).append(len(rows) - 1)
    c = _core()
    for idx in groups.values():
        pts = [flats[k] for k in idx]
        per_op = []  # the metrics of both loops (contact; approach: the tip in the air)
        ok = np.ones(len(idx), bool)
        for op in LOOPS:
            m, good = _group_metrics(c, pts, op, rows, idx)
            ok &= good
            per_op.append((op, m))
        for n, k in enumerate(idx):
            if not ok[n]:
                continue
            r = rows[k]
            r["valid"] = True
            for op, m in per_op:
                r[f"stable_{op}"] = bool(m["stable"][n])
                for key in METRICS:
                    v = float(m[key][n])
                    r[f"{key}_{op}"] = v if math.isfinite(v) else None
            r["stable"] = r["stable_contact"] and r["stable_approach"]  # the experiment must survive both
            for key in METRICS:
                r[key] = r[f"{key}_contact"]
    return rows


def _group_metrics(c, pts, op: str, rows, idx):
    """(metrics arrays over the group, which points built) for one operating point: one batch, or point by
    point when the batch is refused (the refusal recorded on the point's row)."""
    import numpy as np

    from .analysis import mode_metrics
    kw = {"operating_point": op}
    good = np.ones(len(pts), bool)
    try:
        loop = c.build_batch(pts, **kw)
        A = np.asarray(loop.A, float)
    except Exception:  # noqa: BLE001 - one point the model refuses: build them one by one, record which
        mats, loop = [], None
        for n, p in enumerate(pts):
            try:
                one = c.build(p, **kw)
                mats.append(np.asarray(one.A, float))
                loop = one
            except Exception as e:  # noqa: BLE001 - recorded per point, the map goes on
                good[n] = False
                rows[idx[n]]["error"] = f"linear model ({op}): {type(e).__name__}: {e}"
        if loop is None:
            return {k: np.full(len(pts), np.nan) for k in ("stable", *METRICS)}, good
        A = np.stack(mats)
    m = mode_metrics(SimpleNamespace(A=A, dt=loop.dt, state_names=tuple(loop.state_names),
                                     neutral=list(loop.neutral or [])))
    if not good.all():  # re-spread over the group's points, NaN where a point did not build
        full = {k: np.full(len(pts), np.nan) for k in ("stable", *METRICS)}
        for k in full:
            full[k][good] = np.asarray(m[k], float)
        m = full
    return m, good


# --------------------------------------------------------------------------- boundary and checks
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
    if kind == "simulation" and ("contact" in err or "never started" in err):
        return "contact lost"
    return "failed"


def run_checks(scenario_path: str, overrides: Sequence[str], overlays: Sequence[str], axes: Sequence[Axis],
               picks: Sequence[Mapping[str, Any]], out: Path, workers: Optional[int], engine: str = "auto",
               staging: Optional[Path] = None):
    """Simulate the picked points through the batch runner into out (a batch folder); one checks.csv row each.
    The batch's sweep file is written to `staging` (write_stability: its own staging folder, removed whole on
    failure) and deleted after the batch; never beside a folder we did not create."""
    from ..batch import run_batch
    from ..config.yamlio import parse_overrides

    base_set = {k: v for k, (v, _) in parse_overrides(list(overrides)).items()}
    keys = [k for ax in axes for k in ax.keys]
    cases = [{k: p[k] for k in keys} for p in picks]
    sweep = {"name": "stability_checks", "description": "hapamp stability --check: points on both sides of the "
             "predicted boundary", "base": str(Path(scenario_path).absolute()), "cases": cases}
    if base_set:
        sweep["set"] = base_set
    if staging is None:
        raise ValueError("run_checks: staging (the folder being written) is required")
    sweep_path = Path(staging) / "checks.sweep.yaml"
    sweep_path.write_text(json.dumps(sweep, indent=1) + "\n")
    try:
        res = run_batch(str(sweep_path), out, workers=workers, engine=engine, progress="lines",
                        overlays=tuple(overlays))
    finally:
        sweep_path.unlink()
    from ..results.metrics import get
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
                       **{m: p.get(m) for m in METRICS}, "simulated": sim, "agree": agree,
                       "simulated_any_loss": strict, "agree_any_loss": agree_any,
                       "contact_lost_fraction": get(rec, "contact_lost_fraction"),
                       "case": rec.get("case"), "error": rec.get("error")})
    return checks


def _same(a, b) -> bool:
    try:
        return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=0.0)
    except (TypeError, ValueError):
        return False


# --------------------------------------------------------------------------- files
def csv_text(rows: Sequence[Mapping[str, Any]], columns: Sequence[str]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(columns), lineterminator="\n", extrasaction="ignore")
    w.writeheader()
    for r in rows:
        w.writerow({k: _cell(r.get(k)) for k in columns})
    return buf.getvalue()


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ""
    return v


def map_columns(axes: Sequence[Axis]) -> List[str]:
    per_loop = [f"{m}_{op}" for op in LOOPS for m in METRICS]
    return [k for ax in axes for k in ax.keys] + ["valid", "stable", "stable_contact", "stable_approach", *METRICS,
                                                  *per_loop, "error"]


def map_figure(rows, axes: Sequence[Axis], metric: str, title: str, path, checks=(), loop: str = "contact") -> None:
    """figures/map.png: one loop's metric over the grid (the contact loop's by default; spectral_radius drawn
    as largest_other_modulus, the neutral modes left out), the `stable` boundary of both loops (black),
    invalid points grey, the checks marked (circle held, x diverged, triangle contact lost; green agrees, red
    does not)."""
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    n1, n2 = len(axes[0].values), len(axes[1].values)
    x, y = np.array(axes[0].values), np.array(axes[1].values)
    shown_key = "largest_other_modulus" if metric == "spectral_radius" else metric
    col = f"{shown_key}_{loop}"
    val = np.full((n1, n2), np.nan)
    for r in rows:
        if r["valid"] and r.get(col) is not None:
            val[r["i"], r["j"]] = r[col]
    g = stable_grid(rows, n1, n2)
    fig = Figure(figsize=(7.5, 5.8))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    shown = val.copy()
    if metric == "min_damping_ratio":
        shown = np.clip(shown, -0.2, 0.5)
        cmap = "RdYlGn"
    elif shown_key == "largest_other_modulus":
        cmap = "RdYlGn_r"
    else:
        shown = np.clip(shown, None, np.nanpercentile(shown, 95) if np.isfinite(shown).any() else None)
        cmap = "RdYlGn"
    norm = None
    if shown_key != "largest_other_modulus" and np.isfinite(shown).any() and np.nanmin(shown) < 0 < np.nanmax(shown):
        from matplotlib.colors import TwoSlopeNorm
        norm = TwoSlopeNorm(vcenter=0.0, vmin=float(np.nanmin(shown)), vmax=float(np.nanmax(shown)))  # 0: white
    elif shown_key == "largest_other_modulus" and np.isfinite(shown).any() and np.nanmin(shown) < 1 < np.nanmax(shown):
        from matplotlib.colors import TwoSlopeNorm
        norm = TwoSlopeNorm(vcenter=1.0, vmin=float(np.nanmin(shown)), vmax=float(np.nanmax(shown)))
    mesh = ax.pcolormesh(x, y, shown.T, shading="nearest", cmap=cmap, norm=norm)
    label = (f"{shown_key} ({loop} loop; spectral radius without the neutral modes)" if shown_key != metric
             else f"{metric} ({loop} loop)")
    fig.colorbar(mesh, ax=ax, label=label + (" (clipped to [-0.2, 0.5])" if metric == "min_damping_ratio" else ""))
    if (g == -1).any():
        inv = np.where(g == -1, 1.0, np.nan)
        ax.pcolormesh(x, y, inv.T, shading="nearest", cmap="Greys", vmin=0, vmax=2)
    if (g == 1).any() and (g == 0).any():
        ax.contour(x, y, np.where(g >= 0, g, np.nan).T.astype(float), levels=[0.5], colors="k", linewidths=1.8)
    gc = np.full((n1, n2), np.nan)  # the steady-contact loop alone, where the model has two operating points
    for r in rows:
        if r["valid"] and r.get("stable_contact") is not None:
            gc[r["i"], r["j"]] = 1.0 if r["stable_contact"] else 0.0
    contact_line = bool(np.nanmin(gc) == 0 and np.nanmax(gc) == 1) if np.isfinite(gc).any() else False
    if contact_line:
        ax.contour(x, y, gc.T, levels=[0.5], colors="0.3", linewidths=1.2, linestyles="--")
    marks = {"held": "o", "diverged": "x", "contact lost": "^"}
    k0, k1 = axes[0].keys[0], axes[1].keys[0]
    for c in checks:
        col = "limegreen" if c["agree"] else ("red" if c["agree"] is False else "0.5")
        ax.plot(c[k0], c[k1], marks.get(c["simulated"], "s"), color=col, ms=8, mew=2, mfc="none")
    if axes[0].log:
        ax.set_xscale("log")
    if axes[1].log:
        ax.set_yscale("log")
    ax.set_xlabel(axes[0].label)
    ax.set_ylabel(axes[1].label)
    ax.set_title(title + f" ({loop} loop)\nblack: predicted stability boundary (both loops stable)" + (
        " (dashed: the contact loop alone)" if contact_line else "") + (
        "; checks: o held, x diverged, ^ contact lost (green agrees)" if checks else ""), fontsize=9)
    fig.subplots_adjust(left=0.12, right=0.98, bottom=0.1, top=0.88)
    fig.savefig(path, dpi=110, format="png")


def write_stability(out: Path, scenario, scenario_path: str, axes: Sequence[Axis], metric: str = METRICS[0],
                    check: int = 0, check_steps: int = 1, overrides: Sequence[str] = (),
                    overlays: Sequence[str] = (), workers: Optional[int] = None, engine: str = "auto",
                    overwrite: bool = False, stream=None, loop: str = "contact") -> Tuple[Path, Dict[str, Any]]:
    """Compute the map (and the checks) and publish DIR; return (its path, stability.json's content).
    loop: whose metric the map colours ("contact" or "approach"). GridError (exit 2) when no point is valid."""
    import sys
    import time
    from ..results import runfolder
    from ..results.analysis import to_jsonable
    from .outputs import versions

    stream = stream or sys.stderr
    out = Path(out).absolute()
    runfolder.check_target(out, overwrite, STABILITY)
    t0 = time.perf_counter()
    rows = compute_map(scenario, axes)
    t_map = time.perf_counter() - t0
    n1, n2 = len(axes[0].values), len(axes[1].values)
    valid = [r for r in rows if r["valid"]]
    if not valid:
        first = rows[0]
        at = ", ".join(f"{k}={first[k]!r}" for ax in axes for k in ax.keys)
        raise GridError(f"--grid: no valid point in the map; the first ({at}): {first['error']}")
    doc: Dict[str, Any] = {
        "scenario": scenario.name, "metric": metric, "loop": loop,
        "grid": [{"keys": list(ax.keys), "start": ax.values[0], "stop": ax.values[-1], "n": len(ax.values),
                  "log": ax.log, "given": ax.text} for ax in axes],
        "points": len(rows), "valid": len(valid), "stable": sum(bool(r["stable"]) for r in valid),
        "map_seconds": t_map,
    }
    print(f"map: {len(rows)} points ({len(valid)} valid, {doc['stable']} stable) in {t_map:.3g} s",
          file=stream, flush=True)

    def fill(tmp: Path) -> None:
        (tmp / "scenario.yaml").write_text(scenario.to_yaml())
        (tmp / "versions.json").write_text(json.dumps(versions(), indent=2) + "\n")
        (tmp / "stability.csv").write_text(csv_text(rows, map_columns(axes)))
        checks: List[Dict[str, Any]] = []
        if check:
            picks = pick_checks(rows, n1, n2, check, check_steps)
            if len(picks) < check:
                print(f"--check {check}: only {len(picks)} points next to the boundary "
                      f"({sum(bool(p['stable']) for p in picks)} stable)", file=stream, flush=True)
            if picks:
                checks = run_checks(scenario_path, overrides, overlays, axes, picks, tmp / "checks", workers,
                                    engine, staging=tmp)
                cols = [k for ax in axes for k in ax.keys] + ["predicted_stable", *METRICS, "simulated", "agree",
                                                              "contact_lost_fraction", "simulated_any_loss",
                                                              "agree_any_loss", "case", "error"]
                (tmp / "checks.csv").write_text(csv_text(checks, cols))
            doc["checks"] = {"requested": check, "run": len(checks), "steps_from_boundary": check_steps,
                             "agree": sum(c["agree"] is True for c in checks),
                             "disagree": sum(c["agree"] is False for c in checks),
                             "undecided": sum(c["agree"] is None for c in checks),
                             "contact_lost_threshold": CONTACT_LOST_MAX,
                             "agree_any_loss": sum(c["agree_any_loss"] is True for c in checks),
                             "disagree_any_loss": sum(c["agree_any_loss"] is False for c in checks),
                             "stable_side": sum(c["predicted_stable"] for c in checks),
                             "unstable_side": sum(not c["predicted_stable"] for c in checks)}
        (tmp / FIGURES).mkdir()
        map_figure(rows, axes, metric, f"{scenario.name}: {metric}", tmp / FIGURES / "map.png", checks, loop)
        (tmp / "stability.json").write_text(json.dumps(to_jsonable(doc), indent=2, allow_nan=False) + "\n")

    return runfolder.publish(out, fill, overwrite, STABILITY), doc
