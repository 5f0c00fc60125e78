"""The master <-> replica channel: what a networked bilateral rig sends each control period.

Payload each way (`PAYLOAD`): the sending side's encoder position x (m, tip-equivalent on the replica),
pseudo-derivative velocity v (m/s) and RFOB force estimate f (N). Each direction is a ring buffer of
delay + 1 payloads, sized at prepare: at period k the sender's payload goes into slot k mod n and the
receiver reads slot (k + 1) mod n = (k - delay) mod n, the payload sent `delay` periods earlier
(zeros before anything arrived: the rest payload, as the joints start at qpos = 0). delay = 0 (today, no
scenario key) is the ideal channel: this period's payload, unchanged. Delay or packet loss are later parameters of this block, not a new loop.

State: one float64 array per direction, (delay + 1) * PAYLOAD_SIZE. Logs no signals.
Linear form: `linear_form(delay)` (a pure delay z^-d of the payload, d shift states per entry) beside `transmit`.
"""
from __future__ import annotations

import numbers
from typing import NamedTuple

from ..jit import jitable

PAYLOAD = ("x", "v", "f")
PAYLOAD_SIZE = len(PAYLOAD)
SIGNALS = ()


class ChannelParams(NamedTuple):
    """delay_mr, delay_rm: control periods from master to replica and back (0 = ideal)."""

    delay_mr: int
    delay_rm: int


def _whole_periods(name, delay) -> int:
    """delay as an int, or ValueError naming it unless it is a whole number of periods >= 0 (1.5 is refused,
    never truncated; a bool is not a delay)."""
    ok = (not isinstance(delay, bool) and isinstance(delay, numbers.Real) and delay == delay
          and delay >= 0 and float(delay).is_integer())
    if not ok:
        raise ValueError(f"channel {name} must be a whole number of control periods >= 0, got {delay!r}")
    return int(delay)


def make_params(d, delay_mr: int = 0, delay_rm: int = 0) -> ChannelParams:
    """ChannelParams of a resolved scenario: ideal (no scenario keys yet; delays as arguments for tests).

    The ring buffers start at zero, so before the first payload arrives a side receives x = v = f = 0: the
    rest payload, since every joint starts at qpos = 0 and at rest (an encoder at 0, no force estimate yet)."""
    return ChannelParams(delay_mr=_whole_periods("delay_mr", delay_mr),
                         delay_rm=_whole_periods("delay_rm", delay_rm))


def initial_state(cp):
    """(master -> replica, replica -> master) ring buffers, zero."""
    import numpy as np
    return np.zeros((cp.delay_mr + 1) * PAYLOAD_SIZE), np.zeros((cp.delay_rm + 1) * PAYLOAD_SIZE)


@jitable
def transmit(buf, delay, k, payload):
    """Send this period's payload (x, v, f) at period k and return the one delivered now (sent delay periods ago)."""
    if delay == 0:  # the ideal channel: this period's payload (the buffer's one slot would hold just that)
        return payload
    n = delay + 1
    w = (k % n) * PAYLOAD_SIZE
    x, v, f = payload
    buf[w] = x
    buf[w + 1] = v
    buf[w + 2] = f
    r = ((k + 1) % n) * PAYLOAD_SIZE
    return buf[r], buf[r + 1], buf[r + 2]


def linear_form(delay: int):
    """Linear form of transmit for one direction: y_k = u_{k-d} for each payload entry (x, v, f).

    States `{entry}_{j}` = u_{k-j}, j = 1..d (zero at the start, as the ring buffer); inputs and outputs
    the payload names. delay 0 is the identity (no state)."""
    from .linear_form import form
    d = int(delay)
    st = tuple(f"{e}_{j}" for e in PAYLOAD for j in range(1, d + 1))
    outs = tuple("out_" + e for e in PAYLOAD)
    if d == 0:
        return form((), PAYLOAD, outs, D={("out_" + e, e): 1.0 for e in PAYLOAD})
    A, B, C = {}, {}, {}
    for e in PAYLOAD:
        B[(f"{e}_1", e)] = 1.0
        for j in range(2, d + 1):
            A[(f"{e}_{j}", f"{e}_{j - 1}")] = 1.0
        C[("out_" + e, f"{e}_{d}")] = 1.0
    return form(st, PAYLOAD, outs, A=A, B=B, C=C)
