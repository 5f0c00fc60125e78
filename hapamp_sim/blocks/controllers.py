"""The controller: both axes, each side's law and the channel's chains, wired once for one control period.

The sampled controller runs every `period` seconds. It reads only the two encoder counts and its own
previous current references; everything it knows of the plant is nominal (M_n, K_fn) or configured
(f_error models). The blocks and their equations: axis.py (encoder -> pseudo-derivative -> DOB -> RFOB
-> robust acceleration control), declare.py (laws and channel effects as declared blocks), laws.py (force,
position, SBC), channel.py (the chains of effects).

The wiring (`WIRING`), one control period k (`controller_step`), in this order:
 1. observe, each axis: count -> x, v, F_dis, f (axis_observe; master, then replica);
 2. encode, each side's law: (x, v, f) and its state -> the payload it sends (a float64 array);
 3. channel, each direction: the chain of effects turns the sent payload into the delivered one, in place
    (master -> replica, then replica -> master; an empty chain delivers this period's payload);
 4. decode, each side's law: (x, v, f), the delivered remote payload and its state -> xdd_m_ref, xdd_r_ref;
 5. current, each axis: I_ref = clip((M_n xdd_ref + F_dis) / K_fn) (axis_current).
A replay (`replica.source: recording`, blocks/recorded.py) replaces the replica's count before step 1 and its
current reference after step 5 with the recording's (off: both pass through unchanged).
`linear_steps` walks the same WIRING with the blocks' linear forms, so the linear model composes the very
blocks in the very order the kernel calls them.

Kept as one module (rather than folded into the loop) so that the controller is one thing to test and
replay: the loop and the tests (the honesty replay) run `controller_step` on encoder counts alone; the
identification rig (identify.py) uses the axis blocks alone (`axis_sense`, `axis_current`) with its own law.

State: `initial_state(p)`, a tuple (CS_* positions): master axis, replica axis, master law, replica law,
the master's payload, the replica's payload (each as sent, then as delivered), the master -> replica chain's
states, the replica -> master chain's states. Outputs (`CO_*` indices into one array): `OUTPUT_NAMES`, each
a logged signal of the same name (loop/layout.py maps them to the log's rows).
"""
from __future__ import annotations

from typing import NamedTuple

from . import axis as ax
from . import channel as chn
from . import declare as dcl
from . import law_linearise as lz
from . import recorded as rcd
from .axis import AxisParams
from .channel import ChannelParams
from ..jit import jitable

# Positions of the blocks' state in the controller state tuple.
CS_AXIS_M, CS_AXIS_R, CS_LAW_M, CS_LAW_R, CS_PAY_M, CS_PAY_R, CS_CHAN_MR, CS_CHAN_RM = range(8)
CS_SIZE = 8

#: The order of one period's blocks (stage, side or direction): controller_step calls them so, linear_steps
#: composes their linear forms so (tests/test_controllers.py records the calls and compares).
WIRING = (("observe", "m"), ("observe", "r"), ("encode", "m"), ("encode", "r"), ("channel", "mr"),
          ("channel", "rm"), ("decode", "m"), ("decode", "r"), ("current", "m"), ("current", "r"))

#: Controller outputs, each a logged signal of this name.
OUTPUT_NAMES = ("x_m_enc", "x_r_enc", "v_m", "v_r", "f_dis_m", "f_dis_r", "f_m", "f_r",
                "xdd_m_ref", "xdd_r_ref", "i_m_ref", "i_r_ref")
(CO_X_M, CO_X_R, CO_V_M, CO_V_R, CO_FDIS_M, CO_FDIS_R, CO_F_M, CO_F_R,
 CO_A_M, CO_A_R, CO_I_M, CO_I_R) = range(len(OUTPUT_NAMES))
CO_SIZE = len(OUTPUT_NAMES)
#: The acceleration references the laws give (the controller logs them as its outputs).
SIGNALS = (
    ("xdd_m_ref", "m/s^2", "master acceleration reference"),
    ("xdd_r_ref", "m/s^2", "replica acceleration reference"),
)


class ControllerParams(NamedTuple):
    """The controller's blocks: master and replica AxisParams, each side's law parameters (the chosen law's
    Side types), the ChannelParams, the recorded replica (blocks/recorded.py; off unless a replay)."""

    master: AxisParams
    replica: AxisParams
    law_m: tuple
    law_r: tuple
    channel: ChannelParams
    replay: rcd.RecordedParams


def law_of(d) -> dcl.Law:
    """The declared law a resolved scenario chooses (`controller.kind`)."""
    return dcl.LAWS[d["controller"]["kind"]]


def make_params(d, channel: ChannelParams = None) -> ControllerParams:
    """ControllerParams from a resolved scenario dict (nominal and configured values only); channel: the
    scenario's chains unless given."""
    lw = law_of(d)
    return ControllerParams(master=ax.make_params(d, "master"), replica=ax.make_params(d, "replica"),
                            law_m=lw.master.make(d), law_r=lw.replica.make(d),
                            channel=channel if channel is not None else chn.make_params(d),
                            replay=rcd.make_params(d))


def side_of(lp) -> dcl.Side:
    """The declared Side whose parameter class lp is (a law's master or replica)."""
    for lw in dcl.LAWS.values():
        for side in (lw.master, lw.replica):
            if type(lp) is side.type:
                return side
    raise KeyError(f"no registered law has the parameter class {type(lp).__name__}")


def initial_state(p: ControllerParams):
    """Controller state at rest (zero readings, currents, filters, law states, payloads, empty channel): the
    CS_* tuple."""
    import numpy as np
    sm, sr = side_of(p.law_m), side_of(p.law_r)
    return (ax.initial_state(), ax.initial_state(), np.zeros(sm.state_size), np.zeros(sr.state_size),
            np.zeros(len(sm.payload)), np.zeros(len(sr.payload)),
            chn.initial_state(p.channel.mr, len(sm.payload)), chn.initial_state(p.channel.rm, len(sr.payload)))


@jitable(inline=True)
def controller_step(p, cs, k, count_m, count_r, out):
    """One sampled control period k from encoder counts to current references, in WIRING's order.

    p: ControllerParams; cs: initial_state(p)'s tuple (updated in place); k: period index (the channel's
    clock); count_m, count_r: encoder counts; out: output array (CO_SIZE) written in place.
    """
    count_r = rcd.replica_count(p.replay, k, count_r)  # a replay: the recorded count
    x_m, v_m, fdis_m, f_m = ax.axis_observe(p.master, cs[CS_AXIS_M], count_m)
    x_r, v_r, fdis_r, f_r = ax.axis_observe(p.replica, cs[CS_AXIS_R], count_r)
    pay_m = cs[CS_PAY_M]
    pay_r = cs[CS_PAY_R]
    dcl.encode(p.law_m, cs[CS_LAW_M], (x_m, v_m, f_m), pay_m)
    dcl.encode(p.law_r, cs[CS_LAW_R], (x_r, v_r, f_r), pay_r)
    dcl.transmit_chain(p.channel.mr, cs[CS_CHAN_MR], k, pay_m)  # pay_m: now what the replica receives
    dcl.transmit_chain(p.channel.rm, cs[CS_CHAN_RM], k, pay_r)  # pay_r: what the master receives
    a_m = dcl.decode(p.law_m, cs[CS_LAW_M], (x_m, v_m, f_m), pay_r)
    a_r = dcl.decode(p.law_r, cs[CS_LAW_R], (x_r, v_r, f_r), pay_m)
    i_m = ax.axis_current(p.master, cs[CS_AXIS_M], a_m, fdis_m)
    i_r = ax.axis_current(p.replica, cs[CS_AXIS_R], a_r, fdis_r)
    i_r = rcd.replica_current(p.replay, cs[CS_AXIS_R], k, i_r)  # a replay: the recorded current
    out[CO_X_M] = x_m
    out[CO_X_R] = x_r
    out[CO_V_M] = v_m
    out[CO_V_R] = v_r
    out[CO_FDIS_M] = fdis_m
    out[CO_FDIS_R] = fdis_r
    out[CO_F_M] = f_m
    out[CO_F_R] = f_r
    out[CO_A_M] = a_m
    out[CO_A_R] = a_r
    out[CO_I_M] = i_m
    out[CO_I_R] = i_r


class NoLinearForm(ValueError):
    """A block of the controller has no linear form (the linear model cannot be built): a channel effect that
    declares none, or a law side that declares none and whose steps cannot be linearised."""


_WHICH = {"m": "master", "r": "replica"}


def _side_name(side: dcl.Side, q: str) -> str:
    name = next(n for n, lw in dcl.LAWS.items() if side in (lw.master, lw.replica))
    return f"the {_WHICH[q]} side of the law {name!r}"


def _law_forms(lp, sides, q, local):
    """Side q's declared linear form, or the one derived from its steps at the operating point."""
    side = sides[q]
    if side.linear is not None:
        return side.linear(lp[q])
    o = "r" if q == "m" else "m"
    try:
        remote = lz.payload_at(sides[o], lp[o], local[o])
    except lz.NotLinearisable as e:
        raise NoLinearForm(f"{_side_name(sides[o], o)}: {e}") from None
    try:
        return lz.derive(side, lp[q], sides[o].payload, local[q], remote)
    except lz.NotLinearisable as e:
        raise NoLinearForm(f"{_side_name(side, q)} declares no linear form and cannot be linearised: {e}") \
            from None


def linear_steps(p: ControllerParams, theta0=0.0, count_m="m.enc_in", count_r="r.enc_in", operating=None):
    """controller_step as linear steps (blocks/linear_form.Step), walking WIRING. Reads the signals count_m
    (m) and count_r (rad), the true positions the encoders quantise; gives `m.x, m.v, m.f, m.fdis, m.a, m.i`
    and the same for `r.`; theta0: the replica's operating angle (its RFOB gravity model's slope); operating:
    {"m": (x, v, f), "r": (x, v, f)}, each side's local signals at the operating point (m, m/s, N; floats or
    arrays of the batch shape; None: all zero), where a law side without a declared linear form is
    linearised (blocks/law_linearise.py).

    The laws' linear forms (declared `linear(p)` or derived) take one of two shapes:
     - (encode form, decode form): encode's inputs are the local x, v, f, its outputs the payload names (None:
       the payload is (x, v, f) as they are, no step); decode's inputs are `{e}_loc` for the local x, v, f and
       `{e}_rem` for each entry e of the other side's payload, its output `a` (it may have states of its own:
       its output reads them, then they update);
     - one LinearForm with inputs `{e}_loc` and `{e}_rem`, outputs the payload names then `a`: a state read at
       encode and updated at decode, wired as an "out" step at the encode stage (the payload, which must not
       depend on `{e}_rem`) and an "update" step at the decode stage (`a`), sharing the prefix `law_{side}.`.
    Raises NoLinearForm naming a law side that cannot be linearised or a channel effect that declares none."""
    from .linear_form import LinearForm, Step
    lp = {"m": p.law_m, "r": p.law_r}
    sides = {q: side_of(lp[q]) for q in lp}
    local = {q: (operating or {}).get(q, (0.0, 0.0, 0.0)) for q in lp}
    forms = {q: _law_forms(lp, sides, q, local) for q in lp}
    obs, cur = {}, {}
    obs["m"], cur["m"] = ax.linear_steps(p.master, "m", 0.0, count_m)
    obs["r"], cur["r"] = ax.linear_steps(p.replica, "r", theta0, count_r)
    chains = {"mr": p.channel.mr, "rm": p.channel.rm}
    sent, delivered, steps = {}, {}, []
    for stage, who in WIRING:
        if stage == "observe":
            steps += obs[who]
        elif stage == "current":
            steps += cur[who]
        elif stage == "encode":
            f, payload = forms[who], sides[who].payload
            one = isinstance(f, LinearForm)
            if not one and f[0] is None:
                sent[who] = {e: f"{who}.{e}" for e in dcl.LOCAL}
            else:
                sent[who] = {e: f"{who}.pay.{e}" for e in payload}
                if one:
                    steps.append(Step(f, f"law_{who}.", {f"{e}_loc": f"{who}.{e}" for e in dcl.LOCAL}, sent[who],
                                      "out"))
                else:
                    steps.append(Step(f[0], f"enc_{who}.", {e: f"{who}.{e}" for e in dcl.LOCAL}, sent[who]))
        elif stage == "channel":
            src, dst = who[0], who[1]
            payload = tuple(sent[src])
            try:
                effects = chn.linear_forms(chains[who], payload)
            except ValueError as e:
                raise NoLinearForm(f"{dict(chn.DIRECTIONS)[who]}: {e}") from None
            signals = sent[src]  # each effect reads the one before it; the decode reads the last one's outputs
            for i, (_, f) in enumerate(effects):
                pre = f"ch_{who}." if len(effects) == 1 else f"ch_{who}.{i}."
                outs = {"out_" + e: f"{pre}out.{e}" for e in payload}
                steps.append(Step(f, pre, dict(signals), outs))
                signals = {e: outs["out_" + e] for e in payload}
            delivered[dst] = signals
        elif stage == "decode":
            f = forms[who]
            ins = {f"{e}_loc": f"{who}.{e}" for e in dcl.LOCAL}
            ins.update({f"{e}_rem": s for e, s in delivered[who].items()})
            if isinstance(f, LinearForm):
                steps.append(Step(f, f"law_{who}.", ins, {"a": f"{who}.a"}, "update"))
            else:
                steps.append(Step(f[1], f"law_{who}.", ins, {"a": f"{who}.a"}))
    return steps
