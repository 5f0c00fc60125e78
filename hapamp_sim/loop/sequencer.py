"""The experiment sequencer: when the platform starts and where its drive is told to be.

The experiment protocol, not a block of the rig: at the start of each control period it reads what the
rig knows (the RFOB replica force estimate f_r), never the truth.
 - platform.start: contact (start_on_contact = 1): the hold counter counts the periods in a row with
   f_r > f_thr (reset to 0 otherwise); the platform starts at the first period t >= t_min_start with
   hold >= hold_steps;
 - platform.start: time: it starts at the first period t >= t_min_start.
Once started at t_start the drive reference is x = v_plat (t - t_start) at every physics step, and the
velocity feed-forward v_ref = v_plat (0 before).

Parameters: the sequencer's fields of LoopParams (start_on_contact, t_min_start, f_thr, hold_steps,
v_plat). State: one float64 array of SQ_SIZE (`initial_state`): SQ_STARTED (0/1), SQ_HOLD (periods, a whole
number, exact in a double), SQ_T_START (s, NaN until the start). Logs no signals (x_platform is the plant's).
"""
from __future__ import annotations

from ..jit import jitable

SQ_STARTED, SQ_HOLD, SQ_T_START = range(3)
SQ_SIZE = 3


def initial_state():
    """Not started, no contact held, t_start = NaN."""
    import numpy as np
    s = np.zeros(SQ_SIZE)
    s[SQ_T_START] = np.nan
    return s


@jitable
def sequencer_step(lp, s, t, f_r):
    """Advance the sequence at the start of the period at t (s) with the RFOB estimate f_r (N); returns the
    platform velocity reference v_ref (m/s) of this period."""
    if s[SQ_STARTED] == 0.0:
        if lp.start_on_contact:
            s[SQ_HOLD] = s[SQ_HOLD] + 1.0 if f_r > lp.f_thr else 0.0
            if t >= lp.t_min_start and s[SQ_HOLD] >= lp.hold_steps:
                s[SQ_STARTED] = 1.0
                s[SQ_T_START] = t
        elif t >= lp.t_min_start:
            s[SQ_STARTED] = 1.0
            s[SQ_T_START] = t
    return lp.v_plat if s[SQ_STARTED] != 0.0 else 0.0


@jitable
def platform_reference(lp, s, ts):
    """The drive's position reference (m) at physics time ts (s): v_plat (ts - t_start) once started, else 0."""
    return (ts - s[SQ_T_START]) * lp.v_plat if s[SQ_STARTED] != 0.0 else 0.0
