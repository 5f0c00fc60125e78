"""Replica recordings: the file a replay plays to the master (docs/contract.md, "Recordings"): its format,
checks and readers (the commands' writers and the lab CSV and rig readers: hapamp_sim/recording.py).

A recording is what a replica-side rig logs every control period T: its encoder counts c_k and its current
references I_k (A), optionally its true tip position (m) and true reaction force (N), with the rig constants
its observers need and where it came from. Replayed (`replica.source: recording`), the replica axis of the
controller reads c_k and I_k instead of its own encoder and law (blocks/recorded.py): its observers give
x_k = r c_k res, v_k, F_dis,k and f_k from them exactly as on the rig, its law encodes the payload, the channel
carries it, and the master side runs as usual.

File (`.npz`, format "hapamp-recording", version 1): float64 1-D arrays of one length N >= 2

    t        s      sample times k T (k = 0 .. N-1), strictly increasing, uniform, starting at 0
    count_r  count  replica encoder counts (whole numbers unless resampled)
    i_r_ref  A      replica current references (the I_k the rig applied in period k)
    x_r      m      optional: true tip-equivalent position r theta
    f_r_true N      optional: true reaction force on the replica

and `__meta__`, a 0-d unicode array holding a JSON document: {"format", "version", "units", "rig", "provenance"},
rig = RIG_KEYS (the replica's encoder_resolution rad/count, arm_radius m, nominal_mass kg, nominal_force_constant
N/A, current_limit A, the RFOB f_error model's model_viscous_friction N s/m, model_coulomb_friction N,
model_gravity_force N, and control_period s = the sampling of t).

Resampling (`resampled`, a replay whose control period is not the recording's): linear interpolation of
count_r and i_r_ref at k T' over the recording's span (numpy.interp), stated in the run's report. The
interpolated counts are then fractional: the observers take c res as they take any count.
"""
from __future__ import annotations

import hashlib
import io
import json
import math
import os
from functools import lru_cache
from typing import TYPE_CHECKING, Any, Dict, Mapping, Optional, Tuple

from ..errors import ScenarioError

if TYPE_CHECKING:  # numpy is imported where it is used: the blocks import light
    import numpy as np

FORMAT = "hapamp-recording"
VERSION = 1
#: Largest recording file read (bytes): 20 s at 35 us is 571 430 samples, ~23 MB with every column.
MAX_FILE_BYTES = 256 * 2**20
#: The columns: name -> (unit, required, description).
COLUMNS = {
    "t": ("s", True, "sample time k T"),
    "count_r": ("count", True, "replica encoder count"),
    "i_r_ref": ("A", True, "replica current reference"),
    "x_r": ("m", False, "true replica tip-equivalent position r theta"),
    "f_r_true": ("N", False, "true reaction force on the replica"),
}
#: The lab CSV's header names of the same columns (units in the names).
CSV_COLUMNS = {"t_s": "t", "count_r": "count_r", "i_r_ref_A": "i_r_ref", "x_r_m": "x_r", "f_r_N": "f_r_true"}
#: The rig constants a recording carries (the replay's replica.* keys, and control_period), with units.
RIG_KEYS = {"control_period": "s", "encoder_resolution": "rad/count", "arm_radius": "m", "nominal_mass": "kg",
            "nominal_force_constant": "N/A", "current_limit": "A", "model_viscous_friction": "N s/m",
            "model_coulomb_friction": "N", "model_gravity_force": "N"}
#: The rig constants a rig file (`record --from-csv --rig`) must give; the rest default to RIG_DEFAULTS.
RIG_REQUIRED = ("encoder_resolution", "arm_radius", "nominal_mass", "nominal_force_constant")
RIG_DEFAULTS = {"current_limit": 5.0, "model_viscous_friction": 0.0, "model_coulomb_friction": 0.0,
                "model_gravity_force": 0.0}
#: Units hints: a magnitude above these is refused as a unit mistake (SI expected).
LIMITS = {"i_r_ref": (1e3, "amperes?"), "x_r": (1.0, "metres?"), "f_r_true": (1e4, "newtons?"),
          "count_r": (2.0 ** 52, "counts beyond 2^52 are not whole in float64")}
#: Sampling: the gaps of t may differ from their mean by this fraction (clock jitter of a lab log's time
#: stamps written with a few digits); beyond it the file is refused, not silently resampled.
SAMPLING_RTOL = 1e-3


class RecordingError(ScenarioError):
    """A malformed recording, CSV or rig file: one line naming the file and the column (or rig key)."""

    def __init__(self, path, column, message):
        super().__init__(path, f"column {column}" if column else None, message)
        self.column = column


class Recording:
    """A checked recording: columns (read-only float64 arrays), rig constants, provenance."""

    def __init__(self, columns: Mapping[str, np.ndarray], rig: Mapping[str, float], provenance: Mapping[str, Any]):
        import numpy as np
        self.columns = dict(columns)
        self.rig = dict(rig)
        self.provenance = dict(provenance)
        for a in self.columns.values():
            a.setflags(write=False)

    @property
    def period(self) -> float:
        return float(self.rig["control_period"])

    @property
    def n(self) -> int:
        return len(self.columns["t"])

    @property
    def duration(self) -> float:
        """Time covered (s): N periods (the last sample holds for its period)."""
        return self.n * self.period

    def header(self) -> dict:
        units = {c: COLUMNS[c][0] for c in self.columns}
        return {"format": FORMAT, "version": VERSION, "units": units, "rig": self.rig,
                "rig_units": RIG_KEYS, "provenance": self.provenance}

    def to_bytes(self) -> bytes:
        """The .npz file's bytes (written whole by the caller: hapamp_sim.recording.write, a run's staging)."""
        import numpy as np
        buf = io.BytesIO()
        np.savez(buf, **{c: np.asarray(a, dtype=np.float64) for c, a in self.columns.items()},
                 __meta__=np.array(json.dumps(self.header())))
        return buf.getvalue()

    def describe(self) -> str:
        """One line for report.md: what was recorded, where, how long."""
        p = self.provenance
        what = p.get("source", "?")
        if what == "run":
            src = f"the run `{p.get('scenario', '?')}` ({p.get('run_dir', '?')}, controller {p.get('controller', '?')}, " \
                  f"seed {p.get('seed', '?')})"
        elif what == "csv":
            src = f"the lab CSV {p.get('csv', '?')} (rig {p.get('rig', '?')})"
        else:
            src = str(what)
        return f"{src}: {self.n} samples at {self.period:.6g} s"

    def resampled(self, period: float, n_steps: int) -> Tuple[np.ndarray, np.ndarray, str]:
        """(count_r, i_r_ref) at k period, k = 0 .. n_steps - 1, and the method (text for the report).
        Equal periods (within 1e-9 relative): the samples themselves, bit for bit."""
        import numpy as np
        c, i = self.columns["count_r"], self.columns["i_r_ref"]
        if abs(period - self.period) <= 1e-9 * self.period:
            return c[:n_steps], i[:n_steps], "none (the recording's period is the control period)"
        t = self.columns["t"]
        tk = np.arange(n_steps) * period
        return (np.interp(tk, t, c), np.interp(tk, t, i),
                f"linear interpolation from {self.period:.6g} s to {period:.6g} s (numpy.interp)")

    def steps_covered(self, period: float) -> int:
        """Control periods of `period` the recording covers (a replay may run at most these)."""
        if abs(period - self.period) <= 1e-9 * self.period:
            return self.n
        return int(math.floor(float(self.columns["t"][-1]) / period * (1 + 1e-12))) + 1


# --------------------------------------------------------------------------- checks shared by every route

def check_columns(path: str, cols: Dict[str, np.ndarray], where=None,
                   required: Tuple[str, ...] = ("t", "count_r", "i_r_ref")) -> None:
    """Shape, finiteness, units (LIMITS) and the time base; where(column, i) names sample i (a CSV's line)."""
    import numpy as np
    where = where or (lambda c, i: f"sample {i}")
    for name in required:
        if name not in cols:
            raise RecordingError(path, name, f"missing (a recording needs {', '.join(required)})")
    n = len(cols["t"])
    for name, a in cols.items():
        if a.ndim != 1:
            raise RecordingError(path, name, f"an array of shape {a.shape}; it must be 1-D")
        if len(a) != n:
            raise RecordingError(path, name, f"{len(a)} samples, but t has {n}")
        bad = ~np.isfinite(a)
        if bad.any():
            i = int(np.argmax(bad))
            raise RecordingError(path, name, f"{where(name, i)} is not finite ({float(a[i])!r})")
        if name in LIMITS:
            lim, hint = LIMITS[name]
            big = float(np.abs(a).max()) if n else 0.0
            if big > lim:
                i = int(np.argmax(np.abs(a)))
                raise RecordingError(path, name, f"{where(name, i)} is {a[i]:.6g}, above {lim:g}: {hint}")
    if n < 2:
        raise RecordingError(path, "t", f"{n} sample(s); a recording needs at least 2")
    t = cols["t"]
    dt = np.diff(t)
    if not (dt > 0).all():
        i = int(np.argmax(~(dt > 0))) + 1
        raise RecordingError(path, "t", f"not strictly increasing at {where('t', i)} ({float(t[i - 1])!r} then {float(t[i])!r})")
    mean = (t[-1] - t[0]) / (n - 1)
    off = np.abs(dt - mean)
    if float(off.max()) > SAMPLING_RTOL * mean:
        i = int(np.argmax(off)) + 1
        raise RecordingError(path, "t", f"not uniformly sampled: the gap before {where('t', i)} is {dt[i - 1]:.6g} s, "
                                        f"the mean {mean:.6g} s (resample it to a fixed period first)")
    if mean > 1e-2:
        raise RecordingError(path, "t", f"a sampling period of {mean:.6g} s is above 0.01 s (the largest "
                                        f"control_period): seconds?")


def check_rig(path: str, rig: Mapping[str, Any], what: str = "rig") -> Dict[str, float]:
    out = {}
    for k in RIG_KEYS:
        if k not in rig:
            raise RecordingError(path, None, f"{what} key {k} is missing ({RIG_KEYS[k]})")
        v = rig[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise RecordingError(path, None, f"{what} key {k}: {v!r} is not a finite number ({RIG_KEYS[k]})")
        v = float(v)
        positive = k not in ("model_viscous_friction", "model_coulomb_friction", "model_gravity_force")
        if (positive and not v > 0) or (not positive and k != "model_gravity_force" and v < 0):
            raise RecordingError(path, None, f"{what} key {k}: {v!r} must be {'> 0' if positive else '>= 0'}")
        out[k] = v
    if out["encoder_resolution"] > 1.0:
        raise RecordingError(path, None, f"{what} key encoder_resolution: {out['encoder_resolution']:g} rad per count "
                                         "is above 1: radians?")
    if out["arm_radius"] > 10.0:
        raise RecordingError(path, None, f"{what} key arm_radius: {out['arm_radius']:g} m is above 10: metres?")
    if out["control_period"] > 1e-2:
        raise RecordingError(path, None, f"{what} key control_period: {out['control_period']:g} s is above 0.01: "
                                         "seconds?")
    return out


def read_bytes(path: str, sha256: Optional[str] = None) -> bytes:
    try:
        size = os.path.getsize(path)
    except OSError as e:
        raise RecordingError(path, None, f"cannot be read ({e.strerror or e})") from None
    if os.path.isdir(path):
        raise RecordingError(path, None, "is a directory, not a file")
    if size > MAX_FILE_BYTES:
        raise RecordingError(path, None, f"{size / 2**20:.4g} MiB is more than the {MAX_FILE_BYTES >> 20} MiB a "
                                         "recording may have")
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_FILE_BYTES + 1)
    except OSError as e:
        raise RecordingError(path, None, f"cannot be read ({e.strerror or e})") from None
    if len(data) > MAX_FILE_BYTES:
        raise RecordingError(path, None, f"more than the {MAX_FILE_BYTES >> 20} MiB a recording may have")
    if sha256 is not None and hashlib.sha256(data).hexdigest() != str(sha256).lower():
        raise RecordingError(path, None, "changed since the scenario was resolved (its SHA-256 is not the one "
                                         "recorded in replica.recording_sha256)")
    return data


# --------------------------------------------------------------------------- the loader

def load(path, sha256: Optional[str] = None) -> Recording:
    """A recording file, every check made (RecordingError naming the file and the column otherwise)."""
    import numpy as np
    p = os.fspath(path)
    if not p.lower().endswith(".npz"):
        raise RecordingError(p, None, "a recording is a .npz file (hapamp record writes one; docs/contract.md)")
    data = read_bytes(p, sha256)
    try:
        with np.load(io.BytesIO(data), allow_pickle=False) as z:
            files = set(z.files)
            if "__meta__" not in files:
                raise RecordingError(p, None, "not a hapamp recording (no __meta__ entry)")
            header = json.loads(str(z["__meta__"][()]))
            if not isinstance(header, dict) or header.get("format") != FORMAT:
                raise RecordingError(p, None, f"not a hapamp recording (format {header.get('format') if isinstance(header, dict) else header!r})")
            version = header.get("version")
            if not isinstance(version, int) or version > VERSION or version < 1:
                raise RecordingError(p, None, f"format version {version!r}; this package reads 1 .. {VERSION}")
            unknown = sorted(files - set(COLUMNS) - {"__meta__"})
            if unknown:
                raise RecordingError(p, unknown[0], f"not a recording column (columns: {', '.join(COLUMNS)})")
            cols = {}
            for c in COLUMNS:
                if c in files:
                    a = z[c]
                    if a.dtype.kind not in "fiu":
                        raise RecordingError(p, c, f"an array of {a.dtype}; it must hold numbers (float64)")
                    cols[c] = a.astype(np.float64)
    except RecordingError:
        raise
    except Exception as e:  # noqa: BLE001 - a truncated zip, bad JSON, a pickled array: all the file's fault
        raise RecordingError(p, None, f"cannot be read as a recording ({type(e).__name__}: {str(e)[:120]})") from None
    units = header.get("units") or {}
    for c in cols:
        if units.get(c, COLUMNS[c][0]) != COLUMNS[c][0]:
            raise RecordingError(p, c, f"in {units[c]!r}; a recording holds it in {COLUMNS[c][0]}")
    check_columns(p, cols)
    rig = check_rig(p, header.get("rig") or {})
    t = cols["t"]
    if abs(t[0]) > 1e-6 * rig["control_period"]:
        raise RecordingError(p, "t", f"starts at {float(t[0])!r} s; a recording starts at 0")
    mean = (t[-1] - t[0]) / (len(t) - 1)
    if abs(mean - rig["control_period"]) > SAMPLING_RTOL * rig["control_period"]:
        raise RecordingError(p, "t", f"sampled every {mean:.6g} s, but the rig's control_period is "
                                     f"{rig['control_period']:.6g} s")
    prov = header.get("provenance")
    return Recording(cols, rig, prov if isinstance(prov, dict) else {})


@lru_cache(maxsize=4)
def _load_cached(path: str, sha256: Optional[str], stamp: Tuple) -> Recording:
    return load(path, sha256)


def load_cached(path, sha256: Optional[str] = None) -> Recording:
    """load, cached by path, digest and the file's (size, mtime, inode) (a scenario resolves it more than once)."""
    p = os.fspath(path)
    try:
        st = os.stat(p)
        stamp: Tuple = (st.st_size, st.st_mtime_ns, st.st_ino)
    except OSError:
        stamp = ()
    return _load_cached(p, sha256, stamp)


# --------------------------------------------------------------------------- writers

def rig_of(d: Mapping) -> Dict[str, float]:
    """The rig constants of a resolved scenario dict (nested): its replica section and control_period."""
    r = d["replica"]
    rig = {k: float(r[k]) for k in RIG_KEYS if k != "control_period"}
    rig["control_period"] = float(d["control_period"])
    return {k: rig[k] for k in RIG_KEYS}


def from_signals(signals, scenario: Mapping, where: str = "<run>", provenance: Optional[Mapping] = None) -> Recording:
    """The recording of a run's Signals and its resolved scenario dict (nested), logged every control period:
    count_r from x_r_enc (exactly: x_r_enc = r (c res), checked), i_r_ref, x_r and f_r_true as logged.
    where: the run's name in error messages; provenance: added to the recording's."""
    import numpy as np
    dec = (scenario.get("log") or {}).get("decimation")
    if dec != 1:
        raise RecordingError(where, None, f"log.decimation is {dec}: a recording needs every control period; "
                                          "run the scenario again with --set log.decimation=1")
    try:
        rig = check_rig(where, rig_of(scenario), "scenario.yaml")
    except (KeyError, TypeError) as e:
        raise RecordingError(where, None, f"scenario.yaml lacks the rig constant {e}") from None
    for c in ("x_r_enc", "i_r_ref", "x_r", "f_r_true"):
        if c not in signals:
            raise RecordingError(where, c, "not in signals.npz")
    x_enc = np.asarray(signals["x_r_enc"], dtype=np.float64)
    res, r = rig["encoder_resolution"], rig["arm_radius"]
    count = np.rint(x_enc / r / res)
    if not np.array_equal(r * (count * res), x_enc):
        i = int(np.argmax(r * (count * res) != x_enc))
        raise RecordingError(where, "x_r_enc", f"sample {i} ({float(x_enc[i])!r} m) is not a whole number of counts "
                                               f"of {res!r} rad at r = {r!r} m")
    t = np.arange(len(x_enc)) * rig["control_period"]
    if not np.allclose(t, signals.t, rtol=0, atol=1e-9 * rig["control_period"] * len(t)):
        raise RecordingError(where, "t", "signals.npz's t is not k control_period")
    cols = {"t": t, "count_r": count, "i_r_ref": np.array(signals["i_r_ref"], dtype=np.float64),
            "x_r": np.array(signals["x_r"], dtype=np.float64),
            "f_r_true": np.array(signals["f_r_true"], dtype=np.float64)}
    check_columns(where, cols)
    prov = {"source": "run", "scenario": scenario.get("name"),
            "controller": (scenario.get("controller") or {}).get("kind"), "seed": scenario.get("seed"),
            "position_scale": (scenario.get("controller") or {}).get("position_scale"),
            "force_scale": (scenario.get("controller") or {}).get("force_scale"),
            "contact_model": (scenario.get("contact") or {}).get("model"),
            "surface_kind": (scenario.get("surface") or {}).get("kind"), "package_version": package_version(),
            **(provenance or {})}
    return Recording(cols, rig, prov)


def package_version() -> str:
    try:
        from ..version import versions
        return str(versions().get("hapamp_sim", "?"))
    except Exception:  # noqa: BLE001 - provenance only
        return "?"


#: A hand force above this (N) is refused as a unit mistake.
MAX_HAND_FORCE = 1e3


def load_hand_force(path, sha256: Optional[str] = None):
    """(t (s), f_h (N), SHA-256 of the bytes) of a recorded hand force: a CSV with header t_s,f_h_N, or a run's
    signals.npz (its t and f_h); t from 0, strictly increasing and uniform as a recording's (check_columns),
    f_h finite and at most MAX_HAND_FORCE. RecordingError naming the file and the column otherwise."""
    import numpy as np
    import csv
    p = os.fspath(path)
    low = p.lower()
    data = read_bytes(p, sha256)
    digest = hashlib.sha256(data).hexdigest()
    if low.endswith(".npz"):
        try:
            with np.load(io.BytesIO(data), allow_pickle=False) as z:
                if "t" not in z.files or "f_h" not in z.files:
                    raise RecordingError(p, "f_h" if "t" in z.files else "t", "missing (a run's signals.npz holds t "
                                                                              "and f_h)")
                t, f = z["t"].astype(np.float64), z["f_h"].astype(np.float64)
        except RecordingError:
            raise
        except Exception as e:  # noqa: BLE001 - the file's fault
            raise RecordingError(p, None, f"cannot be read as signals.npz ({type(e).__name__}: {str(e)[:120]})") \
                from None
        where = None
    elif low.endswith(".csv"):
        try:
            rows = list(csv.reader(io.StringIO(data.decode("utf-8-sig"))))
        except (UnicodeDecodeError, csv.Error) as e:
            raise RecordingError(p, None, f"cannot be read as CSV ({type(e).__name__}: {str(e)[:120]})") from None
        header = [h.strip() for h in rows[0]] if rows else []
        if header != ["t_s", "f_h_N"]:
            raise RecordingError(p, None, f"the header is {','.join(header)[:60]!r}; it must be t_s,f_h_N")
        vals, lines = [], []
        for lineno, row in enumerate(rows[1:], start=2):
            if not row or all(not x.strip() for x in row):
                continue
            if len(row) != 2:
                raise RecordingError(p, None, f"line {lineno} has {len(row)} fields; it must have 2 (t_s,f_h_N)")
            for name, x in zip(header, row):
                try:
                    float(x)
                except ValueError:
                    raise RecordingError(p, name, f"line {lineno}: {x.strip()[:40]!r} is not a number") from None
            vals.append((float(row[0]), float(row[1])))
            lines.append(lineno)
        a = np.asarray(vals, dtype=np.float64).reshape(-1, 2)
        t, f = a[:, 0], a[:, 1]

        def where(c, i):
            return f"line {lines[i]}" if i < len(lines) else f"sample {i}"
    else:
        raise RecordingError(p, None, "a recorded hand force is a .csv (t_s,f_h_N) or a run's signals.npz")
    names = {"t": "t_s", "f_h": "f_h_N"} if where is not None else {"t": "t", "f_h": "f_h"}
    try:
        check_columns(p, {"t": t, "f_h": f}, where, required=("t", "f_h"))
    except RecordingError as e:  # the file's own column names
        raise RecordingError(p, names.get(e.column, e.column), e.message) from None
    if abs(t[0]) > 1e-9:
        raise RecordingError(p, names["t"], f"starts at {float(t[0])!r} s; a recorded hand force starts at 0")
    big = float(np.abs(f).max())
    if big > MAX_HAND_FORCE:
        raise RecordingError(p, names["f_h"], f"{big:.6g} N is above {MAX_HAND_FORCE:g} N: newtons?")
    return t, f, digest


def hand_force_table(d: Mapping) -> np.ndarray:
    """The recorded hand force of a resolved scenario dict at every physics step k h, k = 0 .. n (N): linear
    interpolation (numpy.interp) of operator.recording."""
    import numpy as np
    o = d["operator"]
    t, f, _ = load_hand_force(o["recording"], o.get("recording_sha256"))
    n = int(round(d["duration"] / d["timestep"])) + 1
    return np.interp(np.arange(n + 1) * d["timestep"], t, f)
