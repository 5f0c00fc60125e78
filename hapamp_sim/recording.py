"""Replica recordings for the commands: `hapamp record`'s writers and readers (a run folder, a lab CSV with its
rig file) on top of the format of blocks/recording_file.py (docs/contract.md, "Recordings")."""
from __future__ import annotations

import hashlib
import io
import math
import os
from typing import Dict

import numpy as np

from .blocks.recording_file import (  # noqa: F401  (the format's names, for the commands and the Python API)
    COLUMNS, CSV_COLUMNS, FORMAT, MAX_FILE_BYTES, RIG_DEFAULTS, RIG_KEYS, RIG_REQUIRED, VERSION, Recording,
    SAMPLING_RTOL, RecordingError, check_columns, package_version, check_rig, from_signals, hand_force_table, load, load_cached, load_hand_force,
    read_bytes, rig_of)


def write(rec: Recording, path) -> None:
    """Write the recording's .npz at path whole or not at all (results/runfolder.py's write_atomic)."""
    from .results.runfolder import write_atomic
    write_atomic(os.fspath(path), rec.to_bytes())


def from_run(run_dir) -> Recording:
    """The recording of a run folder logged every control period (`log.decimation: 1`): from_signals of its
    signals.npz and scenario.yaml (RecordingError naming the folder otherwise)."""
    from .results.runfolder import read_run
    run_dir = os.fspath(run_dir)
    signals, scenario, summary = read_run(run_dir)
    return from_signals(signals, scenario, run_dir, {"run_dir": os.path.abspath(run_dir),
                                                     "engine": summary.get("engine")})



def read_rig(path) -> Dict[str, float]:
    """A rig file (YAML mapping): RIG_REQUIRED, optionally the rest of RIG_KEYS (control_period: resample the
    CSV to it) and name, description; anything else refused."""
    from .config.yamlio import yaml_load
    p = os.fspath(path)
    try:
        text = read_bytes(p).decode("utf-8")
        doc = yaml_load(text)
    except RecordingError:
        raise
    except Exception as e:  # noqa: BLE001 - YAML syntax, encoding
        raise RecordingError(p, None, f"cannot be read as YAML ({type(e).__name__}: {str(e)[:120]})") from None
    if not isinstance(doc, dict):
        raise RecordingError(p, None, "a rig file is a YAML mapping of rig constants (docs/contract.md)")
    allowed = set(RIG_KEYS) | {"name", "description"}
    for k in doc:
        if k not in allowed:
            raise RecordingError(p, None, f"key {k!r} is not a rig constant (allowed: {', '.join(sorted(allowed))})")
    for k in RIG_REQUIRED:
        if k not in doc:
            raise RecordingError(p, None, f"rig key {k} is missing ({RIG_KEYS[k]})")
    return doc


def from_csv(csv_path, rig_path) -> Recording:
    """The recording of a lab CSV (header: t_s, count_r, i_r_ref_A, optionally x_r_m, f_r_N; one sample a row)
    with the rig constants of rig_path. Time is shifted to start at 0; a rig control_period other than the
    CSV's sampling resamples it (linear interpolation, stated in the provenance)."""
    import csv
    p = os.fspath(csv_path)
    rig_doc = read_rig(rig_path)
    if not p.lower().endswith(".csv"):
        raise RecordingError(p, None, "a lab recording is a .csv file (header t_s,count_r,i_r_ref_A[,x_r_m,f_r_N])")
    text = read_bytes(p)
    try:
        rows = list(csv.reader(io.StringIO(text.decode("utf-8-sig"))))
    except (UnicodeDecodeError, csv.Error) as e:
        raise RecordingError(p, None, f"cannot be read as CSV ({type(e).__name__}: {str(e)[:120]})") from None
    if not rows:
        raise RecordingError(p, None, "empty: a header line t_s,count_r,i_r_ref_A is needed")
    header = [h.strip() for h in rows[0]]
    for h in header:
        if h not in CSV_COLUMNS:
            raise RecordingError(p, h, f"not a recording column (allowed: {', '.join(CSV_COLUMNS)})")
    if len(set(header)) != len(header):
        dup = next(h for h in header if header.count(h) > 1)
        raise RecordingError(p, dup, "given twice in the header")
    for h in ("t_s", "count_r", "i_r_ref_A"):
        if h not in header:
            raise RecordingError(p, h, "missing from the header (t_s,count_r,i_r_ref_A are required)")
    vals = {h: [] for h in header}
    lines = []
    for lineno, row in enumerate(rows[1:], start=2):
        if not row or all(not f.strip() for f in row):
            continue
        if len(row) != len(header):
            raise RecordingError(p, None, f"line {lineno} has {len(row)} fields; the header has {len(header)}")
        for h, f in zip(header, row):
            try:
                vals[h].append(float(f))
            except ValueError:
                raise RecordingError(p, h, f"line {lineno}: {f.strip()[:40]!r} is not a number") from None
        lines.append(lineno)
    cols = {CSV_COLUMNS[h]: np.asarray(v, dtype=np.float64) for h, v in vals.items()}
    names = {v: k for k, v in CSV_COLUMNS.items()}

    def where(c, i):
        return f"line {lines[i]}" if i < len(lines) else f"sample {i}"
    try:
        check_columns(p, cols, where)
    except RecordingError as e:  # name the CSV's own column
        raise RecordingError(p, names.get(e.column, e.column), e.message) from None
    t = cols["t"] - cols["t"][0]
    n = len(t)
    measured = float(t[-1] / (n - 1))
    period = rig_doc.get("control_period", measured)
    rig = dict(RIG_DEFAULTS)
    rig.update({k: v for k, v in rig_doc.items() if k in RIG_KEYS})
    rig["control_period"] = period
    rig = check_rig(os.fspath(rig_path), rig)
    method = "none (the CSV's own sampling, times shifted to start at 0)"
    if abs(rig["control_period"] - measured) > SAMPLING_RTOL * measured:  # resample every column onto k T
        period = rig["control_period"]
        tk = np.arange(int(math.floor(t[-1] / period * (1 + 1e-12))) + 1) * period
        cols = {c: (tk if c == "t" else np.interp(tk, t, a)) for c, a in cols.items()}
        method = f"linear interpolation from {measured:.6g} s to {period:.6g} s (numpy.interp)"
    else:  # the rig's period is the CSV's: t is k T (stamps within SAMPLING_RTOL)
        cols["t"] = np.arange(n) * rig["control_period"]
    prov = {"source": "csv", "csv": os.path.abspath(p), "rig": os.path.abspath(os.fspath(rig_path)),
            "csv_sha256": hashlib.sha256(text).hexdigest(), "resampling": method,
            "name": rig_doc.get("name"), "description": rig_doc.get("description"), "package_version": package_version()}
    return Recording(cols, rig, prov)


# --------------------------------------------------------------------------- a recorded hand (operator.model recorded)



