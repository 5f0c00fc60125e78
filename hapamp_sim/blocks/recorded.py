"""The recorded replica: a replay's replica axis reads a recording instead of its own encoder and law.

With `replica.source: recording` (blocks/recording_file.py), in control period k the replica axis of
controller_step takes
    count_r,k = the recording's count c_k          (instead of floor((theta + n) / res)),
    I_r,k     = the recording's current I_k (A)     (instead of clip((M_n xdd_r_ref + F_dis) / K_fn)),
and keeps I_r,k as the next period's I_prev, so its DOB and RFOB (axis.py) see exactly what the recorded rig's
observers saw: F_dis,k and f_k are the rig's, and the replica law encodes them for the master. The replica
law's own acceleration reference is still computed (logged as xdd_r_ref: what the replica would have been
told); the recorded current drives the simulated replica arm (its truth signals are that model's response to
the recorded currents).

Replaying a run's own recording therefore feeds the master's law the very payload of the recorded run: with
the same master, hand and seed, every master signal is the same to the bit (tests/test_replay.py).

Off (`replica.source: model`), both functions return their input: nothing else changes. Reads beyond the
recording (another kernel running longer than the resolved duration) fall back to the model's count and
current rather than read past the arrays (resolution refuses a replay longer than its recording).
"""
from __future__ import annotations

from typing import NamedTuple

from ..jit import jitable
from .axis import AX_I


class RecordedParams(NamedTuple):
    """on: 1 replay, 0 off; count (counts) and current (A): one sample per control period (float64)."""

    on: int
    count: object
    current: object


def off() -> RecordedParams:
    """The block off: no recording (empty arrays: the kernel's types are the same either way)."""
    import numpy as np
    return RecordedParams(on=0, count=np.zeros(0), current=np.zeros(0))


def make_params(d) -> RecordedParams:
    """RecordedParams of a resolved scenario dict: its recording resampled to the control period, or off()."""
    r = d["replica"]
    if r.get("source", "model") != "recording":
        return off()
    import numpy as np
    from . import recording_file as recording
    rec = recording.load_cached(r["recording"], r.get("recording_sha256"))
    n = int(round(d["duration"] / d["control_period"]))
    count, current, _ = rec.resampled(d["control_period"], n)
    return RecordedParams(on=1, count=np.ascontiguousarray(count, dtype=np.float64),
                          current=np.ascontiguousarray(current, dtype=np.float64))


@jitable(refcount=False)
def replica_count(rp, k, count):
    """The replica's encoder count of period k: the recording's when replaying, else `count`."""
    if rp.on and k < rp.count.shape[0]:
        return rp.count[k]
    return count


@jitable(refcount=False)
def replica_current(rp, s, k, i):
    """The replica's current reference of period k (A): the recording's when replaying (kept in the axis
    state s as the next I_prev), else `i` (axis_current kept it already)."""
    if rp.on and k < rp.current.shape[0]:
        i = rp.current[k]
        s[AX_I] = i
    return i
