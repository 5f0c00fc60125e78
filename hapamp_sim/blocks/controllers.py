"""The controller: both axes, the channel and each side's law, composed for one sampled control period.

The sampled controller runs every `period` seconds. It reads only the two encoder counts and its own
previous current references; everything it knows of the plant is nominal (M_n, K_fn) or configured
(f_error models). The blocks and their equations: axis.py (encoder -> pseudo-derivative -> DOB -> RFOB
-> robust acceleration control), channel.py (the payload each way), laws.py (force, position, SBC).

One control period k (`controller_step`), in this order:
 1. each axis: count -> x, v, F_dis, f (axis_observe; master, then replica);
 2. the channel: the master sends (x_m, v_m, f_m), the replica (x_r, v_r, f_r); each receives the
    other's payload as delivered (ideal: this period's);
 3. each side's law from its local and the delivered remote signals -> xdd_m_ref, xdd_r_ref;
 4. each axis: I_ref = clip((M_n xdd_ref + F_dis) / K_fn) (axis_current).

Kept as one module (rather than folded into the loop) so that the controller is one thing to test and
replay: the loop and the tests (the honesty replay) run `controller_step` on encoder counts alone; the
identification rig (identify.py) uses the axis blocks alone (`axis_sense`, `axis_current`) with its own law.

Linear form: `linear_steps(p, theta0)`, the blocks' linear forms in controller_step's order.

State: `initial_state(p)`, a tuple of per-block arrays (CS_* positions): master axis, replica axis,
master law, replica law, master->replica channel, replica->master channel. Outputs (`CO_*` indices
into one array): see `OUTPUT_NAMES`.
"""
from __future__ import annotations

from typing import NamedTuple

from . import axis as ax
from . import channel as chn
from . import laws
from .axis import AxisParams
from .channel import ChannelParams
from ..jit import jitable

# Positions of the blocks' state arrays in the controller state tuple.
CS_AXIS_M, CS_AXIS_R, CS_LAW_M, CS_LAW_R, CS_CHAN_MR, CS_CHAN_RM = range(6)
CS_SIZE = 6

# Controller outputs.
OUTPUT_NAMES = ("x_m_enc", "x_r_enc", "v_m", "v_r", "f_dis_m", "f_dis_r", "f_m", "f_r",
                "xdd_m_ref", "xdd_r_ref", "i_m_ref", "i_r_ref")
(CO_X_M, CO_X_R, CO_V_M, CO_V_R, CO_FDIS_M, CO_FDIS_R, CO_F_M, CO_F_R,
 CO_A_M, CO_A_R, CO_I_M, CO_I_R) = range(len(OUTPUT_NAMES))
CO_SIZE = len(OUTPUT_NAMES)


class ControllerParams(NamedTuple):
    """The controller's blocks: master and replica AxisParams, the LawParams, the ChannelParams."""

    master: AxisParams
    replica: AxisParams
    law: laws.LawParams
    channel: ChannelParams


def make_params(d, channel: ChannelParams = None) -> ControllerParams:
    """ControllerParams from a resolved scenario dict (nominal and configured values only); channel: ideal
    unless given."""
    return ControllerParams(master=ax.make_params(d, "master"), replica=ax.make_params(d, "replica"),
                            law=laws.make_params(d), channel=channel if channel is not None else chn.make_params(d))


def initial_state(p: ControllerParams):
    """Controller state at rest (zero readings, currents, filters, empty channel): the CS_* tuple of arrays."""
    mr, rm = chn.initial_state(p.channel)
    return (ax.initial_state(), ax.initial_state(), laws.initial_state(p.law), laws.initial_state(p.law), mr, rm)


@jitable
def controller_step(p, cs, k, count_m, count_r, out):
    """One sampled control period k from encoder counts to current references.

    p: ControllerParams; cs: initial_state(p)'s tuple (updated in place); k: period index (the channel's
    clock); count_m, count_r: encoder counts; out: output array (CO_SIZE) written in place.
    """
    x_m, v_m, fdis_m, f_m = ax.axis_observe(p.master, cs[CS_AXIS_M], count_m)
    x_r, v_r, fdis_r, f_r = ax.axis_observe(p.replica, cs[CS_AXIS_R], count_r)
    at_r = chn.transmit(cs[CS_CHAN_MR], p.channel.delay_mr, k, (x_m, v_m, f_m))  # what the replica receives
    at_m = chn.transmit(cs[CS_CHAN_RM], p.channel.delay_rm, k, (x_r, v_r, f_r))  # what the master receives
    a_m = laws.master_law(p.law, cs[CS_LAW_M], (x_m, v_m, f_m), at_m)
    a_r = laws.replica_law(p.law, cs[CS_LAW_R], (x_r, v_r, f_r), at_r)
    i_m = ax.axis_current(p.master, cs[CS_AXIS_M], a_m, fdis_m)
    i_r = ax.axis_current(p.replica, cs[CS_AXIS_R], a_r, fdis_r)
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


def linear_steps(p: ControllerParams, theta0=0.0, count_m="m.enc_in", count_r="r.enc_in"):
    """controller_step as linear steps (blocks/linear_form.Step), in its order: both axes' observers, the
    channel each way, each side's law, both currents. Reads the signals count_m (m) and count_r (rad), the
    true positions the encoders quantise; gives `m.x, m.v, m.f, m.fdis, m.a, m.i` and the same for `r.`;
    theta0: the replica's operating angle (its RFOB gravity model's slope)."""
    from .linear_form import Step
    obs_m, cur_m = ax.linear_steps(p.master, "m", 0.0, count_m)
    obs_r, cur_r = ax.linear_steps(p.replica, "r", theta0, count_r)
    pay = chn.PAYLOAD

    def side(q):
        return {e: f"{q}.{e}" for e in pay}

    chans = [
        Step(chn.linear_form(p.channel.delay_mr), "ch_mr.", side("m"), {"out_" + e: "at_r." + e for e in pay}),
        Step(chn.linear_form(p.channel.delay_rm), "ch_rm.", side("r"), {"out_" + e: "at_m." + e for e in pay}),
    ]

    def law_in(local, remote):
        w = {f"{e}_loc": f"{local}.{e}" for e in pay}
        w.update({f"{e}_rem": f"{remote}.{e}" for e in pay})
        return w

    law = [
        Step(laws.linear_form(p.law, "m"), "law_m.", law_in("m", "at_m"), {"a": "m.a"}),
        Step(laws.linear_form(p.law, "r"), "law_r.", law_in("r", "at_r"), {"a": "r.a"}),
    ]
    return obs_m + obs_r + chans + law + cur_m + cur_r
