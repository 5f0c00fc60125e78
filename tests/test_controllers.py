"""Control laws: the S2 mode transformation, sign conventions, and the SBC inverse variants."""
import math

import numpy as np
import pytest

from conftest import make_scenario
from hapamp_sim.blocks import controllers as ctl
from hapamp_sim.blocks import declare as dcl
from hapamp_sim.blocks import laws

GAMMA = 0.106 / 0.643
ALPHA = 3.0 * GAMMA
BETA = 3.0


def test_exact_inverse_inverts_s2_and_decouples_modes():
    s2 = laws.s2_matrix(ALPHA, BETA, GAMMA)
    inv = laws.sbc_matrices(ALPHA, BETA, GAMMA, "exact")
    np.testing.assert_allclose(s2 @ inv, np.eye(2), atol=1e-15)
    mu = ALPHA + BETA * GAMMA
    # The closed form of the paper's derivation: replica force term gamma / mu.
    np.testing.assert_allclose(inv, np.array([[ALPHA, BETA], [GAMMA, -1.0]]) / mu, rtol=1e-14)


def test_as_printed_leaks_common_mode_into_differential_mode_unless_gamma_is_one():
    mu = ALPHA + BETA * GAMMA
    printed = laws.sbc_matrices(ALPHA, BETA, GAMMA, "as_printed")
    modes = laws.s2_matrix(ALPHA, BETA, GAMMA) @ printed  # [xdd_C, xdd_D] realised per unit reference
    # Differential mode receives -alpha (1 - gamma) / mu of the common-mode reference...
    assert modes[1, 0] == pytest.approx(-ALPHA * (1 - GAMMA) / mu, rel=1e-12)
    assert modes[1, 1] == pytest.approx(1.0, rel=1e-12)
    # ...and the common mode is amplified by (alpha + beta) / mu instead of 1.
    assert modes[0, 0] == pytest.approx((ALPHA + BETA) / mu, rel=1e-12)
    # At gamma = 1 the printed equations are the exact inverse.
    a1 = 3.0
    np.testing.assert_allclose(laws.sbc_matrices(a1, BETA, 1.0, "as_printed"),
                               laws.sbc_matrices(a1, BETA, 1.0, "exact"), rtol=1e-14)


def _laws(p, x_m, x_r, v_m, v_r, f_m, f_r):
    """(xdd_m_ref, xdd_r_ref) of both sides' laws (their declared decode steps) at one instant, as over the
    ideal channel (stateless laws: an empty state array)."""
    none = np.zeros(0)
    return (dcl.decode(p.law_m, none, (x_m, v_m, f_m), np.array([x_r, v_r, f_r])),
            dcl.decode(p.law_r, none, (x_r, v_r, f_r), np.array([x_m, v_m, f_m])))


def _params(kind, **kw):
    return ctl.make_params(make_scenario(controller__kind=kind, **kw).data)


def test_sbc_is_at_rest_when_both_laws_hold():
    """x_m = s_x x_r and f_m = -beta f_r give zero acceleration references (eqs. 7, 12)."""
    p = _params("sbc")
    assert p.law_m.alpha == p.law_r.alpha == pytest.approx(3.0 * GAMMA)
    a_m, a_r = _laws(p, 3.0e-3, 1.0e-3, 6e-3, 2e-3, -2.4, 0.8)
    assert a_m == pytest.approx(0.0, abs=1e-12) and a_r == pytest.approx(0.0, abs=1e-12)


def test_sbc_signs_follow_the_spec_conventions():
    """The operator pushing (f_m < 0) with no replica force drives both axes forward,
    the replica toward the surface, in the ratio x_m : x_r = alpha : gamma = s_x."""
    p = _params("sbc")
    a_m, a_r = _laws(p, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0)
    assert a_m > 0 and a_r > 0
    assert a_m / a_r == pytest.approx(p.law_m.alpha / p.law_m.gamma, rel=1e-12)
    # Surface reaction (f_r > 0) with no hand force pushes both back.
    a_m, a_r = _laws(p, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
    assert a_m < 0 and a_r < 0


def test_force_controller_mirrors_replica_force_with_action_reaction_sign():
    """(4) as the spec fixes it: xdd_m = C_f (-beta f_r - f_m); at rest when f_m = -beta f_r."""
    p = _params("force", controller__cf=2.0)
    a_m, a_r = _laws(p, 0.0, 0.0, 0.0, 0.0, -2.4, 0.8)
    assert a_m == pytest.approx(0.0, abs=1e-12)
    assert a_r == pytest.approx(0.0, abs=1e-12)  # F_r^ref = 0.8 reached
    a_m, _ = _laws(p, 0.0, 0.0, 0.0, 0.0, -2.0, 0.8)  # hand pushes less than beta f_r
    assert a_m == pytest.approx(2.0 * (-2.4 + 2.0))  # master yields toward the hand
    _, a_r = _laws(p, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert a_r == pytest.approx(2.0 * 0.8)  # no contact yet: accelerate toward the surface


def test_position_controller_tracks_scaled_replica_position():
    p = _params("position", controller__kp=1210.0, controller__kd=900.0)
    assert p.law_m.alpha == 3.0
    a_m, _ = _laws(p, 2.0e-3, 1.0e-3, 0.0, 1e-3, 0.0, 0.8)
    assert a_m == pytest.approx(1210.0 * (3e-3 - 2e-3) + 900.0 * 3e-3)


def test_current_reference_is_robust_acceleration_control():
    """One controller step at rest with zero counts: I_ref = (M_n xdd_ref + F_dis) / K_fn, clipped."""
    p = _params("force")
    cs, out = ctl.initial_state(p), np.zeros(ctl.CO_SIZE)
    ctl.controller_step(p, cs, 0, 0, 0, out)
    # Replica: no contact -> xdd_r = C_f F_ref; the RFOB sees the modelled gravity at first.
    assert out[ctl.CO_I_R] == pytest.approx((p.replica.mn * out[ctl.CO_A_R] + out[ctl.CO_FDIS_R]) / p.replica.kn)
    assert out[ctl.CO_I_M] == pytest.approx((p.master.mn * out[ctl.CO_A_M] + out[ctl.CO_FDIS_M]) / p.master.kn)
    p2 = p._replace(replica=p.replica._replace(i_limit=1e-6))
    cs, out = ctl.initial_state(p2), np.zeros(ctl.CO_SIZE)
    ctl.controller_step(p2, cs, 0, 0, 0, out)
    assert abs(out[ctl.CO_I_R]) == pytest.approx(1e-6)
    assert math.isfinite(out[ctl.CO_F_R])


def test_controller_step_calls_the_blocks_in_the_wiring_order(monkeypatch):
    """controller_step (reference path) calls observe, encode, channel, decode and current per side in WIRING's
    order, the very order linear_steps composes: a swap of two calls fails here."""
    from hapamp_sim.blocks import axis
    p = _params("sbc")
    calls = []

    def spy(stage, fn, who):
        def wrapped(*a):
            calls.append((stage, who(a)))
            return fn(*a)
        return wrapped
    cs = ctl.initial_state(p)
    side = {id(p.master): "m", id(p.replica): "r", id(p.law_m): "m", id(p.law_r): "r",
            id(cs[ctl.CS_PAY_M]): "mr", id(cs[ctl.CS_PAY_R]): "rm"}  # a direction by the payload it carries
    monkeypatch.setattr(axis, "axis_observe", spy("observe", axis.axis_observe, lambda a: side[id(a[0])]))
    monkeypatch.setattr(axis, "axis_current", spy("current", axis.axis_current, lambda a: side[id(a[0])]))
    monkeypatch.setattr(dcl, "encode", spy("encode", dcl.encode, lambda a: side[id(a[0])]))
    monkeypatch.setattr(dcl, "decode", spy("decode", dcl.decode, lambda a: side[id(a[0])]))
    monkeypatch.setattr(dcl, "transmit_chain", spy("channel", dcl.transmit_chain, lambda a: side[id(a[3])]))
    ctl.controller_step(p, cs, 0, 3.0, -2.0, np.zeros(ctl.CO_SIZE))
    assert tuple(calls) == ctl.WIRING
    stages = [s.prefix for s in ctl.linear_steps(p)]
    # the linear steps in the same order: observers, channels, laws, currents (the built-ins encode by identity)
    assert [x for x in stages if x.startswith(("ch_", "law_"))] == ["ch_mr.", "ch_rm.", "law_m.", "law_r."]
    first_cur = stages.index("m.cur.")
    assert all(x.startswith(("m.", "r.")) for x in stages[:stages.index("ch_mr.")]) and first_cur > stages.index("law_r.")
