"""The results table: one row per distinct case (status, the swept keys, the flattened summary), written as
DIR/results.csv and DIR/results.json (atomically, at most every few seconds while the batch runs), and the
BatchResult run_batch returns.
"""
from __future__ import annotations

import csv
import io
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from collections.abc import Mapping
from typing import Any, Dict, List, Optional

from ..config.sweep import Case, Sweep
from ..results.runfolder import write_atomic
from .folder import CASES

#: The fixed leading columns of results.csv; the swept keys and the flattened summary follow.
RESULT_COLUMNS = ("case", "status", "error_kind", "error", "wall_time_s", "resumed", "origin", "folder", "host")

_RESULTS_EVERY_S = 5.0  # rewrite results.csv/json at most this often while the batch runs


def _plain(o: Any) -> Any:
    if isinstance(o, Mapping):
        return dict(o)
    raise TypeError(f"{type(o).__name__} is not JSON serializable")


def _csv_value(v: Any) -> Any:
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):  # a list-valued key (defects.detected): one cell of compact JSON
        # the case's summary is JSON already (no numpy here); a swept list of mappings (surface.defects) holds
        # the resolved read-only FrozenMap items: written as objects
        return json.dumps(v, separators=(",", ":"), default=_plain)
    return v


@dataclass
class BatchResult:
    """What `run_batch` did: the folder, one row per case (the results.csv rows), counts, exit status."""

    out_dir: Optional[Path]
    rows: List[Dict[str, Any]]
    counts: Dict[str, int]
    swept_keys: List[str]
    figure: Optional[Path] = None
    notes: List[str] = field(default_factory=list)

    @property
    def exit_code(self) -> int:
        return 1 if self.counts.get("failed", 0) or self.counts.get("pending", 0) else 0


class Table:
    """The rows of results.csv, one per distinct case id, in expansion order."""

    def __init__(self, sweep: Sweep, cases: List[Case], out: Path):
        self.sweep = sweep
        self.cases = cases
        self.out = out
        self.keys = sweep.swept_keys
        self.rows: Dict[str, Dict[str, Any]] = {}
        for c in cases:
            self.add(c)
        self._summary_cols: List[str] = []
        self._last_write = 0.0
        self.unexpanded = 0  # grid cases not expanded yet (an interrupted lazy sweep), duplicates included

    def add(self, c: Case) -> None:
        """A pending row for a case (expansion order: cases are added as they are expanded)."""
        row = {"case": c.id, "status": "pending", "error_kind": None, "error": None, "wall_time_s": None,
               "resumed": False, "origin": c.origin, "folder": None, "host": None}
        for k in self.keys:  # an invalid case: the value given, else the base file's (None if neither)
            row[k] = c.scenario.get(k) if c.scenario is not None else \
                c.overrides.get(k, self.sweep._base_items.get(k, (None, ""))[0])
        self.rows[c.id] = row

    def set(self, case_id: str, rec: Dict[str, Any], resumed: bool = False) -> None:
        from ..dotted import flatten
        row = self.rows[case_id]
        row.update(status=rec["status"], error_kind=rec.get("error_kind"), error=rec.get("error"),
                   wall_time_s=rec.get("wall_time_s"), resumed=resumed, host=rec.get("host"),
                   folder=f"{CASES}/{case_id}" if rec["status"] == "ok" else None)
        summary = rec.get("summary")
        if summary:
            flat = flatten(summary)
            for k, v in flat.items():
                col = k if k not in RESULT_COLUMNS and k not in self.keys else f"summary.{k}"
                if col not in self._summary_cols:
                    self._summary_cols.append(col)
                row[col] = v

    def columns(self) -> List[str]:
        return list(RESULT_COLUMNS) + self.keys + self._summary_cols

    def as_rows(self) -> List[Dict[str, Any]]:
        cols = self.columns()
        return [{c: row.get(c) for c in cols} for row in self.rows.values()]

    def counts(self) -> Dict[str, int]:
        rows = list(self.rows.values())
        return {"cases": len(rows), "ok": sum(r["status"] == "ok" for r in rows),
                "failed": sum(r["status"] == "failed" for r in rows),
                "pending": sum(r["status"] == "pending" for r in rows) + self.unexpanded,
                "resumed": sum(bool(r["resumed"]) for r in rows)}

    def write(self, force: bool = True) -> None:
        now = time.monotonic()
        if not force and now - self._last_write < _RESULTS_EVERY_S:
            return
        self._last_write = now
        from ..results.analysis import to_jsonable
        cols = self.columns()
        rows = self.as_rows()
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: _csv_value(v) for k, v in r.items()})
        write_atomic(self.out / "results.csv", buf.getvalue())
        doc = {"sweep": {"file": self.sweep.file, "name": self.sweep.name, "description": self.sweep.description,
                         "base": str(self.sweep.base)},
               "swept_keys": self.keys, "counts": self.counts(), "columns": cols, "cases": rows}
        write_atomic(self.out / "results.json",
                      json.dumps(to_jsonable(doc), indent=1, allow_nan=False) + "\n")
