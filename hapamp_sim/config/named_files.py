"""The files a scenario names (surface.file, perception.thresholds): their absolute paths, and their bytes read
once for a SHA-256 that the resolved scenario records and checks against a recorded one (issue 16).

Every problem is raised as err(key, message), naming the key that names the file.
"""
from __future__ import annotations

import hashlib
import os
import stat
from typing import Any, Callable, Dict, Mapping, Optional, Tuple

from ..blocks import surface_input
from ..errors import ScenarioError


#: Bytes of a surface.file read for its SHA-256: the profile kind's own limit (surface_input owns it).
MAX_SURFACE_FILE_BYTES = surface_input.MAX_FILE_BYTES


def abs_file(path: str, source: Optional[str]) -> str:
    """surface.file (or perception.thresholds) as an absolute path: relative to the scenario file's directory
    (the current directory for a scenario with no file)."""
    p = os.path.expanduser(path)
    if not os.path.isabs(p):
        p = os.path.join(os.path.dirname(os.path.abspath(source)) if source else os.getcwd(), p)
    return os.path.normpath(os.path.abspath(p))


def file_sha256(path: str, err: Callable[[str, str], ScenarioError]) -> str:
    """SHA-256 (hex) of a surface file, read once up to MAX_SURFACE_FILE_BYTES; err naming surface.file."""
    try:
        st = os.stat(path)
        if stat.S_ISDIR(st.st_mode):
            raise err("surface.file", f"{path}: is a directory, not a profile file")
        if not stat.S_ISREG(st.st_mode):
            raise err("surface.file", f"{path}: not a regular file (a device, pipe or socket)")
        if st.st_size > MAX_SURFACE_FILE_BYTES:
            raise err("surface.file", f"{path}: {st.st_size} bytes is too large for a profile file (at most "
                                      f"{MAX_SURFACE_FILE_BYTES >> 20} MiB)")
        return _sha256_cached(path, st.st_size, st.st_mtime_ns, st.st_ino)
    except FileNotFoundError:
        raise err("surface.file", f"{path}: no such file") from None
    except ScenarioError:
        raise
    except _TooLarge:
        raise err("surface.file", f"{path}: too large for a profile file (at most "
                                  f"{MAX_SURFACE_FILE_BYTES >> 20} MiB)") from None
    except (OSError, ValueError) as e:
        raise err("surface.file", f"{path}: cannot read: {getattr(e, 'strerror', None) or e}") from None


class _TooLarge(Exception):
    pass


_SHA_CACHE: Dict[Tuple, str] = {}


def _sha256_cached(path: str, size: int, mtime_ns: int, ino: int) -> str:
    """The file's SHA-256, once per (path, size, mtime, inode): sweeps and with_overrides resolve it often."""
    key = (path, size, mtime_ns, ino)
    if key not in _SHA_CACHE:
        h = hashlib.sha256()
        n = 0
        with open(path, "rb") as fh:
            while True:
                block = fh.read(1 << 20)
                if not block:
                    break
                n += len(block)
                if n > MAX_SURFACE_FILE_BYTES:  # the file grew since stat
                    raise _TooLarge()
                h.update(block)
        if len(_SHA_CACHE) > 256:
            _SHA_CACHE.clear()
        _SHA_CACHE[key] = h.hexdigest()
    return _SHA_CACHE[key]


def _pin(values: Dict[str, Any], given: Mapping[str, Any], key: str, sha: str, path: str, digest: str, err) -> None:
    """Record the file's SHA-256 under `sha`; a value the scenario gave for it must be the file's."""
    if sha in given and given[sha].lower() != digest:
        raise err(sha, f"the scenario records {given[sha][:80]!r}, but {key} ({path}) has SHA-256 {digest}: the "
                       "file is not the one recorded (set it to null to accept the file as it is)")
    values[sha] = digest


def record_surface_file(values: Dict[str, Any], given: Mapping[str, Any], err) -> None:
    """surface.file: record its SHA-256 (checked against a given one); a given SHA-256 without a file is
    refused."""
    sha = "surface.file_sha256"
    if values["surface.file"] is not None:
        _pin(values, given, "surface.file", sha, values["surface.file"], file_sha256(values["surface.file"], err), err)
    elif sha in given:
        raise err(sha, "given without surface.file (it records the profile file's SHA-256)")


def record_thresholds_file(values: Dict[str, Any], given: Mapping[str, Any], err) -> None:
    """perception.thresholds: read and check the table now (before any simulation; its errors name the file,
    row and column), record its SHA-256 (checked against a given one), as surface.file (issue 16)."""
    key, sha = "perception.thresholds", "perception.thresholds_sha256"
    path = values[key]
    if path is None:
        if sha in given:
            raise err(sha, "given without perception.thresholds (it records the table file's SHA-256)")
        return
    from . import thresholds  # light: csv and the standard library only

    try:
        thresholds.load_table(path)
        with open(path, "rb") as fh:  # load_table bounded the size
            digest = hashlib.sha256(fh.read(thresholds.MAX_TABLE_BYTES + 1)).hexdigest()
        thresholds.load_table(path, digest)  # the bytes of that digest are a table (not rewritten in between)
    except thresholds.TableError as e:
        raise err(key, str(e).removeprefix(f"{key}: ")) from None
    except OSError as e:
        raise err(key, f"{path}: cannot read: {e.strerror or e}") from None
    _pin(values, given, key, sha, path, digest, err)


def record_recording_file(values: Dict[str, Any], given: Mapping[str, Any], err) -> None:
    """replica.recording (issue 28): with replica.source recording, read and check the recording now (its errors
    name the file and the column), record its SHA-256 (checked against a given one), take its rig constants
    as the replica's keys (a key the user gave must agree) and check that it covers the duration."""
    key, sha = "replica.recording", "replica.recording_sha256"
    path = values.get(key)
    if values.get("replica.source") != "recording":
        if path is not None:
            raise err(key, "given, but replica.source is model (set replica.source: recording to replay it)")
        if sha in given:
            raise err(sha, "given without replica.recording (it records the recording file's SHA-256)")
        return
    if path is None:
        raise err(key, "required for replica.source recording (a .npz file of `hapamp record`)")
    from ..blocks import recording_file as recording

    try:
        rec = recording.load_cached(path)
        with open(path, "rb") as fh:  # load bounded the size
            digest = hashlib.sha256(fh.read(recording.MAX_FILE_BYTES + 1)).hexdigest()
        rec = recording.load_cached(path, digest)  # the bytes of that digest are the recording checked
    except recording.RecordingError as e:
        raise err(key, str(e)) from None
    except OSError as e:
        raise err(key, f"{path}: cannot read: {e.strerror or e}") from None
    _pin(values, given, key, sha, path, digest, err)
    for k, v in rec.rig.items():
        if k == "control_period":
            continue  # another control period resamples the recording (recording.Recording.resampled)
        dotted = f"replica.{k}"
        if dotted in given and float(given[dotted]) != v:
            raise err(dotted, f"{given[dotted]!r} in the scenario, but the recording {path} was made with {v!r}: "
                              "leave the key out (a replay takes the recording's rig constants)")
        values[dotted] = v
    for true, nominal in (("replica.mass", "replica.nominal_mass"),
                          ("replica.force_constant", "replica.nominal_force_constant")):
        if true not in given:  # auto keys: derived from the nominal values, now the recording's
            values[true] = values[nominal]
    period = values["control_period"]
    n = round(values["duration"] / period)
    covered = rec.steps_covered(period)
    if n > covered:
        raise err("duration", f"{values['duration']!r} s is longer than the recording {path} "
                              f"({covered} control periods of {period:.6g} s = {covered * period:.6g} s)")


def record_hand_file(values: Dict[str, Any], given: Mapping[str, Any], err) -> None:
    """operator.recording (issue 28): with operator.model recorded, read and check the hand force now (errors
    name the file and the column), record its SHA-256 (checked against a given one), check that it covers the
    duration and that nothing else drives the hand (no excitation)."""
    key, sha = "operator.recording", "operator.recording_sha256"
    path = values.get(key)
    if values.get("operator.model") != "recorded":
        if path is not None:
            raise err(key, f"given, but operator.model is {values.get('operator.model')} (set operator.model: "
                           "recorded to play it)")
        if sha in given:
            raise err(sha, "given without operator.recording (it records the hand force file's SHA-256)")
        return
    if path is None:
        raise err(key, "required for operator.model recorded (a CSV t_s,f_h_N or a run's signals.npz)")
    if values.get("operator.excitation.kind", "none") != "none":
        raise err("operator.excitation.kind", f"{values['operator.excitation.kind']}: a recorded hand plays its "
                                              "force as recorded; set none")
    from ..blocks import recording_file as recording

    try:
        t, _, digest = recording.load_hand_force(path)
    except recording.RecordingError as e:
        raise err(key, str(e)) from None
    _pin(values, given, key, sha, path, digest, err)
    n_sub = round(values["control_period"] / values["timestep"])  # the run's last physics step (simulate.prepare)
    last = (round(values["duration"] / values["control_period"]) * n_sub - 1) * values["timestep"]
    if last > float(t[-1]) + 1e-9 * values["duration"]:
        raise err("duration", f"{values['duration']!r} s is longer than the hand force recording {path} "
                              f"({float(t[-1]):.6g} s: the run's last physics step is at {last:.6g} s)")
    from ..blocks.operator import MAX_EXCITATION_TABLE
    if values["duration"] / values["timestep"] + 1 > MAX_EXCITATION_TABLE:
        raise err(key, f"a recorded hand over {values['duration']!r} s is more than the {MAX_EXCITATION_TABLE:.0e} "
                       "physics steps its table may hold")
