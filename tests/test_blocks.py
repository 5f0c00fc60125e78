"""The kernel's blocks (axis, laws, channel, their composition) against their declarations and closed forms.

- the log layout is the blocks' declared signals in family order, exactly the rows the output folders have;
  the module holding that order is keyed into the compiled kernel's cache;
- each block's state is the size it declares;
- the channel's ring buffer delivers each payload exactly d periods late (zeros before), alone and inside
  the controller (the replica's law sees the master's outputs of d periods ago, bit for bit);
- the per-side laws equal the central formulas of the paper bit for bit (same expression order).
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import make_scenario
from hapamp_sim.blocks import actuators, axis, channel, laws, operator, plant
from hapamp_sim.blocks import controllers as ctl
from hapamp_sim.loop import engines, layout, simulate

#: The log's rows as every run folder has had them (signals.npz, the docs' table): must never move.
ROWS = ("x_m", "x_r", "x_m_enc", "x_r_enc", "v_m", "v_r", "f_m", "f_r", "f_dis_m", "f_dis_r", "f_r_true",
        "f_contact", "f_h", "f_m_true", "i_m_ref", "i_r_ref", "i_m", "i_r", "x_platform", "surface_height",
        "xdd_m_ref", "xdd_r_ref")


def test_the_layout_is_the_declared_signals_in_family_order():
    assert tuple(name for name, _, _ in layout.SIGNALS) == ROWS
    declared = (plant.TRUTH_SIGNALS + axis.SIGNALS + plant.CONTACT_SIGNALS + operator.SIGNALS + axis.CURRENT_SIGNALS
                + actuators.SIGNALS + plant.PLATFORM_SIGNALS + laws.SIGNALS + channel.SIGNALS)
    assert layout.SIGNALS == declared
    assert all(len(s) == 3 and all(isinstance(x, str) and x for x in s) for s in layout.SIGNALS)
    assert simulate.SIGNALS is layout.SIGNALS and simulate.SIGNAL_INDEX == {n: i for i, n in enumerate(ROWS)}
    # The kernel's row constants are the layout's rows, by name.
    consts = {name: getattr(simulate, name) for name in dir(simulate) if name.startswith("R_")}
    assert sorted(consts.values()) == list(range(len(ROWS)))
    assert consts["R_X_M"] == ROWS.index("x_m") and consts["R_XDD_R_REF"] == ROWS.index("xdd_r_ref")


def test_every_row_constant_is_the_row_of_the_signal_its_name_says():
    """R_<NAME> is SIGNAL_INDEX["<name>"] for every constant (a swap of two names cannot pass), and closed_loop
    writes each row exactly once."""
    import inspect
    import re
    consts = {name: getattr(simulate, name) for name in dir(simulate) if name.startswith("R_")}
    assert set(consts) == {"R_" + n.upper() for n in ROWS}
    for name, row in consts.items():
        assert ROWS[row].upper() == name[2:], name
    written = re.findall(r"log\[(R_\w+), row\] = ", inspect.getsource(simulate.closed_loop))
    assert sorted(written) == sorted(consts)


def test_the_module_holding_the_row_order_keys_the_kernel_cache():
    """Changing the order of the families (layout.py) or a block's declarations must not load a stale kernel."""
    from hapamp_sim.loop import fastloop
    for mod in ("hapamp_sim.loop.layout", "hapamp_sim.blocks.axis", "hapamp_sim.blocks.laws",
                "hapamp_sim.blocks.channel", "hapamp_sim.blocks.controllers", "hapamp_sim.blocks.plant",
                "hapamp_sim.blocks.operator", "hapamp_sim.blocks.actuators", "hapamp_sim.loop.sequencer"):
        assert mod in fastloop.KERNEL_MODULES, mod


def test_each_block_state_has_its_declared_size():
    d = make_scenario().data
    p = ctl.make_params(d, channel.make_params(d, delay_mr=3, delay_rm=1))
    cs = ctl.initial_state(p)
    assert len(cs) == ctl.CS_SIZE
    assert cs[ctl.CS_AXIS_M].shape == cs[ctl.CS_AXIS_R].shape == (axis.AX_SIZE,)
    assert cs[ctl.CS_LAW_M].shape == cs[ctl.CS_LAW_R].shape == (laws.KINDS[d["controller"]["kind"]].state_size,)
    assert cs[ctl.CS_CHAN_MR].shape == (4 * channel.PAYLOAD_SIZE,) and cs[ctl.CS_CHAN_RM].shape == (2 * channel.PAYLOAD_SIZE,)
    assert channel.PAYLOAD == ("x", "v", "f")
    assert all(not a.any() for a in cs)
    assert set(laws.KINDS) == {"position", "force", "sbc"} and len({k.code for k in laws.KINDS.values()}) == 3
    # The scenario's channel is ideal (no scenario key yet).
    assert ctl.make_params(d).channel == channel.ChannelParams(0, 0)
    for bad in (-1, 1.5, float("nan"), True, "2"):
        with pytest.raises(ValueError, match="delay_rm"):
            channel.make_params(d, delay_rm=bad)
    assert channel.make_params(d, delay_mr=np.int64(2), delay_rm=3.0) == channel.ChannelParams(2, 3)


def test_a_law_state_size_from_the_registry_sizes_its_state(monkeypatch):
    """Room for a law with state: the kind's declared size flows to LawParams and the controller's state."""
    monkeypatch.setitem(laws.KINDS, "sbc", laws.LawKind(laws.KIND_SBC, 3))
    p = ctl.make_params(make_scenario(controller__kind="sbc").data)
    assert laws.state_size(p.law) == 3
    cs = ctl.initial_state(p)
    assert cs[ctl.CS_LAW_M].shape == cs[ctl.CS_LAW_R].shape == (3,)
    out = np.zeros(ctl.CO_SIZE)
    ctl.controller_step(p, cs, 0, 10.0, -4.0, out)
    assert np.all(np.isfinite(out))


@pytest.mark.parametrize("delay", [0, 1, 5])
def test_the_channel_delivers_each_payload_exactly_delay_periods_late(delay):
    rng = np.random.default_rng(delay)
    sent = rng.normal(size=(40, 3))
    buf = np.zeros((delay + 1) * channel.PAYLOAD_SIZE)
    got = np.array([channel.transmit(buf, delay, k, tuple(sent[k])) for k in range(len(sent))])
    np.testing.assert_array_equal(got[delay:], sent[:len(sent) - delay])
    assert not got[:delay].any()  # nothing arrived yet


def _run_controller(p, counts_m, counts_r):
    cs, out = ctl.initial_state(p), np.zeros(ctl.CO_SIZE)
    rows = []
    for k in range(len(counts_m)):
        ctl.controller_step(p, cs, k, counts_m[k], counts_r[k], out)
        rows.append(out.copy())
    return np.array(rows)


@pytest.mark.parametrize("kind", ["sbc", "force", "position"])
def test_each_side_reads_the_other_through_the_channel(kind):
    """A controller with delays d_mr = 4, d_rm = 2 on random encoder motion: at every period each side's law is
    its own outputs of now and the other side's (x, v, f) of d periods ago (zeros before), bit for bit; with
    both delays 0 it is the ideal controller. The RFOB and DOB differ here (other cutoffs, a friction and a
    gravity model), so sending the disturbance estimate F_dis instead of the force estimate f fails."""
    d = make_scenario(controller__kind=kind, controller__kp=1210.0, controller__kd=900.0,
                      observer__rfob_cutoff=150.0, master__model_viscous_friction=2.0,
                      replica__model_gravity_force=0.3).data
    rng = np.random.default_rng(3)
    n = 300
    counts_m = (np.cumsum(rng.integers(-3, 4, n)) + 40).astype(float)
    counts_r = (np.cumsum(rng.integers(-1, 2, n)) + 5).astype(float)
    dmr, drm = 4, 2
    p = ctl.make_params(d, channel.make_params(d, delay_mr=dmr, delay_rm=drm))
    got = _run_controller(p, counts_m, counts_r)
    side_m = got[:, [ctl.CO_X_M, ctl.CO_V_M, ctl.CO_F_M]]
    side_r = got[:, [ctl.CO_X_R, ctl.CO_V_R, ctl.CO_F_R]]
    none = np.zeros(0)
    for k in range(n):
        at_m = tuple(side_r[k - drm]) if k >= drm else (0.0, 0.0, 0.0)
        at_r = tuple(side_m[k - dmr]) if k >= dmr else (0.0, 0.0, 0.0)
        assert got[k, ctl.CO_A_M] == laws.master_law(p.law, none, tuple(side_m[k]), at_m), k
        assert got[k, ctl.CO_A_R] == laws.replica_law(p.law, none, tuple(side_r[k]), at_r), k
    assert np.any(got[:, ctl.CO_A_M] != _run_controller(ctl.make_params(d), counts_m, counts_r)[:, ctl.CO_A_M])
    ideal = ctl.make_params(d, channel.make_params(d, 0, 0))
    np.testing.assert_array_equal(_run_controller(ideal, counts_m, counts_r),
                                  _run_controller(ctl.make_params(d), counts_m, counts_r))


def _central(lp, x_m, x_r, v_m, v_r, f_m, f_r):
    """The central law as it stood before the per-side split (one function, both sides at one instant)."""
    if lp.kind == laws.KIND_SBC:
        a_c = -lp.cf * (f_m + lp.beta * f_r)
        a_d = -(lp.kp * (lp.gamma * x_m - lp.alpha * x_r) + lp.kd * (lp.gamma * v_m - lp.alpha * v_r))
        return lp.sm_c * a_c + lp.sm_d * a_d, lp.sr_c * a_c + lp.sr_d * a_d
    a_r = lp.cf * (lp.f_ref - f_r)
    if lp.kind == laws.KIND_FORCE:
        a_m = lp.cf * (-lp.beta * f_r - f_m)
    else:
        a_m = lp.kp * (lp.alpha * x_r - x_m) + lp.kd * (lp.alpha * v_r - v_m)
    return a_m, a_r


@pytest.mark.parametrize("kind", ["sbc", "force", "position"])
@pytest.mark.parametrize("inverse", ["exact", "as_printed"])
def test_the_per_side_laws_equal_the_central_law_bit_for_bit(kind, inverse):
    lp = laws.make_params(make_scenario(controller__kind=kind, controller__sbc_inverse=inverse,
                                        controller__kp=1210.0, controller__kd=900.0).data)
    rng = np.random.default_rng(11)
    none = np.zeros(0)
    for x_m, x_r, v_m, v_r, f_m, f_r in rng.normal(size=(500, 6)) * [3e-3, 1e-3, 1e-2, 3e-3, 2.0, 0.8]:
        a_m = laws.master_law(lp, none, (x_m, v_m, f_m), (x_r, v_r, f_r))
        a_r = laws.replica_law(lp, none, (x_r, v_r, f_r), (x_m, v_m, f_m))
        assert (a_m, a_r) == _central(lp, x_m, x_r, v_m, v_r, f_m, f_r)


def test_the_axis_block_is_the_same_for_both_sides_but_the_geometry():
    """Master: x = count res; replica: theta = count res, x = r theta, gravity cos(theta) in f_error."""
    d = make_scenario(replica__model_gravity_force=0.5).data
    am, ar = axis.make_params(d, "master"), axis.make_params(d, "replica")
    assert (am.rotary, ar.rotary) == (0, 1) and am.grav == 0.0 and ar.grav == 0.5
    assert ar.radius == d["replica"]["arm_radius"]
    x, theta, v, _ = axis.axis_sense(ar, axis.initial_state(), 7.0)
    assert theta == 7.0 * ar.res and x == ar.radius * theta and v == ar.pd_c * x
    x, theta, _, _ = axis.axis_sense(am, axis.initial_state(), 7.0)
    assert x == theta == 7.0 * am.res


def test_run_loop_runs_either_engine_and_refuses_others():
    from hapamp_sim.loop import fastloop
    setup = simulate.prepare(make_scenario()).with_loop(n_steps=400)
    ref = engines.run_loop(setup, "reference")
    if fastloop.available():
        np.testing.assert_array_equal(engines.run_loop(setup, "compiled").log, ref.log)
    with pytest.raises(ValueError, match="engine"):
        engines.run_loop(setup, "auto")


def test_a_delayed_channel_runs_the_same_on_both_engines():
    """The ring buffers inside the whole loop: the compiled kernel (same types, no scenario key) and the
    reference path agree bit for bit, and the delay changes the run."""
    from hapamp_sim.loop import fastloop
    if not fastloop.available():
        pytest.skip("numba not available")
    setup = simulate.prepare(make_scenario(replica__initial_gap=0.0)).with_loop(n_steps=3000)
    cp = setup.cp._replace(channel=channel.ChannelParams(delay_mr=7, delay_rm=3))
    delayed = setup.replace(controller=cp)
    ref = engines.run_loop(delayed, "reference")
    np.testing.assert_array_equal(engines.run_loop(delayed, "compiled").log, ref.log)
    assert np.any(ref.log != engines.run_loop(setup, "compiled").log)
