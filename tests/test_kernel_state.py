"""Every block's state lives in the loop's state tuple, each of its declared size; each family's kinds are
declared by the block that decodes them (the schema reads them from there).

- `simulate.new_buffers` gives a LoopState whose arrays have the sizes the blocks declare;
- the actuators' one-period delay, the operator's mean, the experiment sequencer and the contact warm start
  keep their state in those arrays (closed forms on a few steps);
- a law's state array (of its kind's declared size) is the very array handed to master_law / replica_law
  every period, and what a law writes there is what it reads next period (reference path; the compiled
  path runs the same source, and no kind has state yet to observe there).
"""
from __future__ import annotations

import math

import numpy as np

from conftest import make_scenario
from hapamp_sim.blocks import actuators, channel, contact, laws, operator, plant
from hapamp_sim.blocks import controllers as ctl
from hapamp_sim.blocks import declare as dcl
from hapamp_sim.config import schema
from hapamp_sim.loop import sequencer as seq
from hapamp_sim.loop import simulate


def _setup(**kw):
    return simulate.prepare(make_scenario(**kw))


def test_the_loop_state_holds_every_block_state_at_its_declared_size():
    setup = _setup()
    state, _ = simulate.new_buffers(setup)
    simulate.mjlog.end()
    assert isinstance(state, simulate.LoopState)
    assert len(state.controller) == ctl.CS_SIZE and state.outputs.shape == (ctl.CO_SIZE,)
    assert state.forces.shape == (plant.PF_SIZE,) and state.plant.shape == (plant.PS_SIZE,)
    assert state.actuator_m.shape == state.actuator_r.shape == (actuators.ACT_SIZE,)
    assert state.operator.shape == (operator.OP_SIZE,) and state.sequencer.shape == (seq.SQ_SIZE,)
    assert math.isnan(state.sequencer[seq.SQ_T_START]) and not state.sequencer[:seq.SQ_T_START].any()


def test_actuator_params_come_from_their_sections():
    setup = _setup(controller__computation_delay=True, replica__current_limit=3.0,
                   replica__amplifier_time_constant=1e-4)
    am, ar = setup.params.actuator_m, setup.params.actuator_r
    assert (am.delayed, am.i_limit, am.actadr) == (1, 5.0, -1)
    assert (ar.delayed, ar.i_limit) == (1, 3.0) and ar.actadr == 0


def test_the_delay_keeps_the_previous_reference_in_its_state():
    ap = actuators.ActuatorParams(delayed=1, i_limit=5.0, actadr=-1)
    s = actuators.initial_state()
    got = [actuators.amplifier_input(ap, s, i) for i in (0.1, -0.3, 0.7)]
    assert got == [0.0, 0.1, -0.3] and s[actuators.ACT_I_PREV] == 0.7
    ideal = ap._replace(delayed=0)
    assert [actuators.amplifier_input(ideal, s, i) for i in (0.2, 0.4)] == [0.2, 0.4]
    assert actuators.applied_current(ap, 7.0, np.zeros(1)) == 5.0
    assert actuators.applied_current(ap._replace(actadr=0), 7.0, np.array([1.25])) == 1.25


def test_the_operator_mean_is_its_state():
    op = operator.make_params(make_scenario().data)
    s = operator.initial_state()
    s[operator.OP_XBAR] = 1e-3
    operator.mean_update(op, s, 3e-3)
    assert s[operator.OP_XBAR] == 1e-3 + op.mean_gain * (3e-3 - 1e-3)


def test_the_sequencer_starts_after_the_hold_on_the_rfob_estimate():
    """Start on contact: f_r must exceed the threshold hold_steps periods in a row (a dip resets the count),
    and not before t_min_start; then v_ref = v_plat and the drive reference is v_plat (ts - t_start)."""
    lp = _setup(platform__start="contact").lp._replace(hold_steps=3, t_min_start=0.0, f_thr=0.2, v_plat=1e-3)
    s = seq.initial_state()
    f = [0.5, 0.5, 0.1, 0.5, 0.5, 0.5, 0.0, 0.0]
    v = [seq.sequencer_step(lp, s, k * 1.0, f[k]) for k in range(len(f))]
    assert v == [0.0] * 5 + [1e-3] * 3 and s[seq.SQ_T_START] == 5.0
    assert seq.platform_reference(lp, s, 7.5) == (7.5 - 5.0) * 1e-3
    timed = lp._replace(start_on_contact=0, t_min_start=2.0)
    s = seq.initial_state()
    assert [seq.sequencer_step(timed, s, float(k), 0.0) for k in range(4)] == [0.0, 0.0, 1e-3, 1e-3]
    assert seq.platform_reference(timed, seq.initial_state(), 3.0) == 0.0


def test_the_contact_warm_start_is_the_plant_state():
    """A second call at the same configuration starts the search where the first ended (same force)."""
    setup = _setup()
    pp, op = setup.pp, setup.params.operator
    ps, out = plant.initial_state(), np.zeros(plant.PF_SIZE)
    args = (pp, op, 0.0, 0.0, 0.0, 0.02, 0.0, 0.0, 0.0, 0.0, 0.0)
    plant.plant_forces(*args, ps, out)
    first, u_offset = out.copy(), ps[plant.PS_U_OFFSET]
    assert first[plant.PF_F_CONTACT] > 0.0 and u_offset != 0.0  # in contact, off the tip's own coordinate
    plant.plant_forces(*args, ps, out)
    assert out[plant.PF_F_CONTACT] == first[plant.PF_F_CONTACT] and ps[plant.PS_U_OFFSET] == u_offset


def test_each_family_declares_its_kinds_and_the_schema_reads_them():
    keys = schema.KEY_BY_PATH
    assert keys["operator.model"].choices is operator.MODELS
    assert keys["contact.model"].choices is contact.ROUTES
    assert keys["controller.sbc_inverse"].choices is laws.SBC_INVERSES
    assert list(keys["controller.kind"].choices) == list(dcl.LAWS)
    assert list(keys["channel.master_to_replica"].items[0].choices) == list(dcl.EFFECTS)
    # a law's keys are its own: declared once in the law (blocks/laws.py), read by the schema
    assert keys["controller.kp"] == schema.from_param("controller.kp", laws.KP, law=True)


def test_a_law_state_is_handed_to_the_law_and_persists_across_periods(monkeypatch):
    """With a law declaring 2 slots a side, the controller hands each side's law steps the same array of 2 every
    period, encode then decode; a count written there by decode is read back next period (both sides)."""
    sbc = dcl.LAWS["sbc"]
    twin = sbc._replace(master=sbc.master._replace(state_size=2), replica=sbc.replica._replace(state_size=2))
    monkeypatch.setitem(dcl.LAWS, "sbc", twin)
    p = ctl.make_params(make_scenario(controller__kind="sbc").data,
                        channel.ChannelParams(mr=(channel.Delay(1),), rm=()))
    cs, out = ctl.initial_state(p), np.zeros(ctl.CO_SIZE)
    seen = {"m": [], "r": []}
    side = {id(p.law_m): "m", id(p.law_r): "r"}

    def counting(stage, step):
        def wrapped(lp, s, local, other):
            seen[side[id(lp)]].append((stage, id(s), s.shape, s[0]))
            if stage == "decode":
                s[0] += 1.0
            return step(lp, s, local, other)
        return wrapped
    monkeypatch.setattr(dcl, "encode", counting("encode", dcl.encode))
    monkeypatch.setattr(dcl, "decode", counting("decode", dcl.decode))
    for k in range(5):
        ctl.controller_step(p, cs, k, 10.0 + k, -4.0, out)
    for q, arr in (("m", cs[ctl.CS_LAW_M]), ("r", cs[ctl.CS_LAW_R])):
        assert [x[0] for x in seen[q]] == ["encode", "decode"] * 5
        assert {x[1] for x in seen[q]} == {id(arr)} and {x[2] for x in seen[q]} == {(2,)}
        assert [x[3] for x in seen[q]][1::2] == [0.0, 1.0, 2.0, 3.0, 4.0] and arr[0] == 5.0


def test_a_force_exactly_at_the_threshold_does_not_count_as_contact():
    """'Exceed' is strict (f_r > f_thr): a period at exactly f_thr resets the hold, one just above counts."""
    lp = _setup(platform__start="contact").lp._replace(hold_steps=2, t_min_start=0.0, f_thr=0.2, v_plat=1e-3)
    s = seq.initial_state()
    above = math.nextafter(0.2, 1.0)
    f = [above, 0.2, above, above, 0.2]
    v = [seq.sequencer_step(lp, s, float(k), f[k]) for k in range(len(f))]
    assert v == [0.0, 0.0, 0.0, 1e-3, 1e-3] and s[seq.SQ_T_START] == 3.0
    s = seq.initial_state()
    seq.sequencer_step(lp, s, 0.0, 0.2)
    assert s[seq.SQ_HOLD] == 0.0
