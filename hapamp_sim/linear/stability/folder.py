"""`hapamp stability`'s folder: its layout (STABILITY), stability.csv / checks.csv, and write_stability, which computes
the map and the checks and publishes the folder."""
from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from ...results.runfolder import FIGURES, MARKER, Layout
from ...results.labels import changes, describe, title
from .checks import CONTACT_LOST_MAX, MARKERS, phase_of, pick_checks, run_checks
from .figure import map_figure
from .grid import Axis, GridError
from .maps import LOOPS, METRICS, compute_map


def _batch_marker_ok(path: Path) -> Optional[str]:
    from ...batch.folder import read_marker
    return None if read_marker(path) is not None else "not a hapamp batch folder"


STABILITY = Layout("stability folder",
                   frozenset({MARKER, "scenario.yaml", "versions.json", "stability.csv", "stability.json",
                              "checks.csv"}),
                   frozenset({"map.png"}), (MARKER, "scenario.yaml", "stability.csv", "stability.json"),
                   kind="stability", subfolders={"checks": _batch_marker_ok})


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


def write_stability(out: Path, scenario, scenario_path: str, axes: Sequence[Axis], metric: str = METRICS[0],
                    check: int = 0, check_steps: int = 1, overrides: Sequence[str] = (),
                    overlays: Sequence[str] = (), workers: Optional[int] = None, engine: str = "auto",
                    overwrite: bool = False, stream=None, loop: str = "contact",
                    plugins: Sequence[str] = (), progress: str = "lines") -> Tuple[Path, Dict[str, Any]]:
    """Compute the map (and the checks) and publish DIR; return (its path, stability.json's content).
    loop: whose metric the map colours ("contact" or "approach"). GridError (exit 2) when no point is valid.
    progress: the checks' batch progress on stderr (batch/progress.py: "auto", "bar", "lines" or "none")."""
    import sys
    import time
    from ...results import runfolder
    from ...results.analysis import to_jsonable
    from ..outputs import versions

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
                                    engine, staging=tmp, plugins=plugins, progress=progress)
                cols = [k for ax in axes for k in ax.keys] + ["predicted_stable", *METRICS, "simulated", "phase",
                                                              "agree",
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
                             "unstable_side": sum(not c["predicted_stable"] for c in checks),
                             # which phase each run failed in (checks.MARKERS): in contact or in the approach
                             "outcomes": {w: [phase_of(c) for c in checks].count(w) for w in MARKERS
                                          if w in [phase_of(c) for c in checks]}}
        (tmp / FIGURES).mkdir()
        map_figure(rows, axes, metric, title("stability map", scenario.name, None, describe(changes(scenario))),
                   tmp / FIGURES / "map.png", checks, loop)
        (tmp / "stability.json").write_text(json.dumps(to_jsonable(doc), indent=2, allow_nan=False) + "\n")

    return runfolder.publish(out, fill, overwrite, STABILITY), doc
