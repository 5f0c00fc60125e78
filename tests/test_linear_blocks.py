"""Each block's linear form against its own step function (and the plant's against MuJoCo stepping).

The step functions of the observers, the pseudo-derivative, the channel, the actuators' delay, the laws, the
hand and the axis are linear (the clip inside its limit, f_error without Coulomb), so the linear form must give
the same response to round-off: the forms are evaluated with the same coefficients, in a different association
of the same sums, so each sample may differ by a few ulp of the largest term it adds. Over N steps of a stable
recursion the difference stays at the level of N * eps times the response scale; RTOL = 1e-12 (N <= 1000,
eps = 2.2e-16: N eps = 2.2e-13) relative to the largest |response| bounds it with a margin of about 4.
Nonlinear parts (gravity's cos theta, the contact's geometry) are checked by their slope: a central difference
with step delta has error (delta^2 / 6) |f'''| relative to f'.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from hapamp_sim.blocks import actuators as act
from hapamp_sim.blocks import axis as ax
from hapamp_sim.blocks import channel as chn
from hapamp_sim.blocks import contact as cnt
from hapamp_sim.blocks import controllers as ctl
from hapamp_sim.blocks import declare as dcl
from hapamp_sim.blocks import laws
from hapamp_sim.blocks import observers as obs
from hapamp_sim.blocks import operator as opr
from hapamp_sim.blocks import plant as plt
from hapamp_sim.blocks import sensors
from hapamp_sim.blocks.linear_form import Step, compose, form, lift
from hapamp_sim.config.scenario import load_scenario

RTOL = 1e-12
N = 600
PAPER = "scenarios/paper/sbc_surface1.yaml"


def run_form(f, U, x0=None):
    """Outputs (N, q) of form f driven by inputs U (N, p) from state x0 (zeros)."""
    x = np.zeros(len(f.states)) if x0 is None else np.array(x0, dtype=float)
    Y = []
    for u in U:
        Y.append(f.C @ x + f.D @ u)
        x = f.A @ x + f.B @ u
    return np.array(Y)


def close(a, b, rtol=RTOL):
    a, b = np.asarray(a), np.asarray(b)
    scale = max(np.max(np.abs(b)), 1e-300)
    assert np.max(np.abs(a - b)) <= rtol * scale, (np.max(np.abs(a - b)) / scale)


@pytest.fixture(scope="module")
def d():
    return load_scenario(PAPER).data


def test_pseudo_derivative_form_is_its_step():
    a, c = sensors.pseudo_derivative_coeffs(250.0, 35e-6)
    rng = np.random.default_rng(1)
    x = np.cumsum(rng.normal(0, 1e-6, N))
    v, xp, ref = 0.0, 0.0, []
    for xk in x:
        v = sensors.pseudo_derivative(xk, xp, v, a, c)
        xp = xk
        ref.append(v)
    close(run_form(sensors.pseudo_derivative_linear_form(a, c), x[:, None])[:, 0], ref)


def test_encoder_form_is_a_unit_gain_to_within_one_count():
    """floor(x / res) res = x - e, 0 <= e < res: the gain is 1 whatever the resolution."""
    f = sensors.encoder_linear_form()
    for res in (1e-7, 2 * math.pi / 2**20, 1e-12):
        for x in (0.37e-3, -1.234e-4, 0.02):
            y = (f.D @ [x])[0]
            q = sensors.encoder_count(x, res, 0.0) * res
            assert 0.0 <= y - q < res * (1 + 1e-9)


@pytest.mark.parametrize("visc", [0.0, 2.5])
def test_observer_form_is_its_step(visc):
    """DOB (f_error 0) and RFOB with a viscous f_error model (exactly linear)."""
    g, T = 300.0, 35e-6
    a, b = obs.lowpass_coeffs(g, T)
    rng = np.random.default_rng(2)
    U = np.column_stack([rng.normal(0, 0.1, N), rng.normal(0, 1e-3, N), rng.normal(0, 1e-3, N)])
    st = np.zeros(2)
    ref = [obs.observer_step(st, 0, i, v, obs.f_error_model(v, 1.0, visc, 0.0, 0.0), 0.643, 24.0, g, a, b)
           for i, v, _ in U]
    close(run_form(obs.observer_linear_form(0.643, 24.0, g, a, b, visc), U)[:, 0], ref)


def test_rfob_gravity_slope_is_the_models_derivative():
    """f_error's gravity term -F_g cos(theta): the form's e_th = F_g sin(theta0); central difference with
    delta = 1e-4 rad has relative error delta^2 / 6 ~ 2e-9."""
    fg, th0, dl = 0.26, 0.02, 1e-4
    slope = (obs.f_error_model(0.0, math.cos(th0 + dl), 0.0, 0.0, fg)
             - obs.f_error_model(0.0, math.cos(th0 - dl), 0.0, 0.0, fg)) / (2 * dl)
    f = obs.observer_linear_form(0.106, 8.87, 300.0, 0.9, 0.05, 0.0, fg * math.sin(th0))
    # u = ... - e_th theta: the form's B[u, theta] is -e_th
    assert f.B[1, 2] == pytest.approx(-slope, rel=1e-8)


def _axis_composite(ap, theta0=0.0):
    observe, current = ax.linear_steps(ap, "s", theta0)
    return compose(observe + current, ("s.enc_in", "s.a"), ("s.x", "s.v", "s.fdis", "s.f", "s.i"))


@pytest.mark.parametrize("side", ["master", "replica"])
def test_axis_form_is_axis_observe_and_axis_current(d, side):
    """The axis (encoder -> pd -> DOB -> RFOB ... current) from counts and an acceleration reference; the
    replica without its gravity model (exactly linear), viscous f_error on."""
    d = dict(d)
    d[side] = dict(d[side], model_viscous_friction=1.5, model_gravity_force=0.0)
    ap = ax.make_params(d, side)
    rng = np.random.default_rng(3)
    counts = np.round(np.cumsum(rng.normal(0, 20, N)))
    accel = rng.normal(0, 2.0, N)
    s = ax.initial_state()
    ref = []
    for c, a in zip(counts, accel):
        x, v, fdis, f = ax.axis_observe(ap, s, c)
        i = ax.axis_current(ap, s, a, fdis)
        ref.append((x, v, fdis, f, i))
    ref = np.array(ref)
    got = run_form(_axis_composite(ap), np.column_stack([counts * ap.res, accel]))
    for j in range(5):
        close(got[:, j], ref[:, j])


def test_axis_form_carries_the_rfob_gravity_slope_at_its_operating_angle(d):
    """The replica axis with its gravity model, about theta0 = 0.3 rad: counts stepped by dc from theta0 / res
    change the kernel's f (axis_observe, from rest at theta0) by the composite form's response (linear_steps(theta0): e_th = F_g
    sin theta0), to second order: the remainder of -F_g cos(theta) past its slope is F_g [cos(theta0) (1 - cos
    dtheta) + sin(theta0) (sin dtheta - dtheta)] <= F_g cos(theta0) dtheta^2 / 2 at the largest dtheta, and the
    RFOB's first-order low-pass (unit DC gain, no overshoot) passes no more of it than that, plus rounding. A form
    built at theta0 = 0 (no slope) misses the whole response."""
    d = dict(d)
    d["replica"] = dict(d["replica"], model_gravity_force=0.52, model_viscous_friction=0.0)
    ap = ax.make_params(d, "replica")
    th0 = 0.3
    c0 = round(th0 / ap.res)
    steps = np.concatenate([np.zeros(50), np.linspace(0.0, 1000.0, 200), np.full(N - 250, 1000.0)])

    def settle(s, c, n):  # hold still at count c: the observers and the pseudo-derivative come to rest there
        for _ in range(n):
            x, v, fdis, f = ax.axis_observe(ap, s, c)
            ax.axis_current(ap, s, 0.0, fdis)
    rest = ax.initial_state()
    settle(rest, float(c0), 20000)

    def kernel_f(counts):
        s = rest.copy()
        out = []
        for c in counts:
            x, v, fdis, f = ax.axis_observe(ap, s, c)
            ax.axis_current(ap, s, 0.0, fdis)
            out.append(f)
        return np.array(out)
    df = kernel_f(c0 + np.round(steps)) - kernel_f(np.full(N, float(c0)))
    U = np.column_stack([np.round(steps) * ap.res, np.zeros(N)])
    form_f = run_form(_axis_composite(ap, c0 * ap.res), U)[:, 3]
    dth = 1000.0 * ap.res
    bound = 0.52 * math.cos(th0) * dth ** 2 / 2 + 1e-12
    err = np.max(np.abs(df - form_f))
    assert err <= bound, (err, bound)
    assert np.max(np.abs(df)) > 20 * bound  # the slope's response is what is compared
    flat = run_form(_axis_composite(ap, 0.0), U)[:, 3]
    assert np.max(np.abs(df - flat)) > 10 * bound


@pytest.mark.parametrize("delay", [0, 1, 3])
def test_channel_form_delays_by_whole_periods(delay):
    rng = np.random.default_rng(4)
    U = rng.normal(size=(50, 3))
    e = chn.Delay(delay)
    s = np.zeros(chn.DELAY.state_size(e, 3))
    ref = []
    for k, u in enumerate(U):
        buf = u.copy()
        chn.delay_transmit(e, s, k, buf)
        ref.append(buf)
    np.testing.assert_array_equal(run_form(chn.delay_linear(e, ("x", "v", "f")), U), np.array(ref))


@pytest.mark.parametrize("delayed", [0, 1])
def test_amplifier_input_form_is_its_step(delayed):
    ap = act.ActuatorParams(delayed=delayed, i_limit=5.0, actadr=-1)
    s = act.initial_state()
    U = np.random.default_rng(5).normal(size=40)
    ref = [act.amplifier_input(ap, s, u) for u in U]
    np.testing.assert_array_equal(run_form(act.linear_form(delayed), U[:, None])[:, 0], ref)


@pytest.mark.parametrize("kind,inverse", [("sbc", "exact"), ("sbc", "as_printed"), ("force", "exact"),
                                          ("position", "exact")])
def test_law_forms_are_the_laws(d, kind, inverse):
    """Each built-in side's decode form (inputs LAW_INPUTS: local x, v, f, then the remote payload) is its decode
    step (F_r^ref, a constant, drops out of the form); the built-ins send (x, v, f) as they are (no encode form)."""
    d = dict(d)
    d["controller"] = dict(d["controller"], kind=kind, sbc_inverse=inverse, replica_force_reference=0.8)
    p = ctl.make_params(d)
    rng = np.random.default_rng(6)
    none = np.zeros(0)
    for lp, const in ((p.law_m, 0.0), (p.law_r, 0.8 * d["controller"]["cf"] if kind != "sbc" else 0.0)):
        enc, dec = ctl.side_of(lp).linear(lp)
        assert enc is None and dec.inputs == laws.LAW_INPUTS and dec.outputs == ("a",) and not dec.states
        for _ in range(20):
            loc, rem = tuple(rng.normal(size=3)), rng.normal(size=3)
            a = dcl.decode(lp, none, loc, rem) - const
            close((dec.D @ np.concatenate([loc, rem]))[0], a, 1e-14)


@pytest.mark.parametrize("model", ["impedance", "constant_force"])
def test_operator_form_is_hand_force_and_mean_update(d, model):
    d = dict(d)
    d["operator"] = dict(d["operator"], model=model, ramp_time=0.0)
    op = opr.make_params(d)
    rng = np.random.default_rng(7)
    U = np.column_stack([np.cumsum(rng.normal(0, 1e-5, N)), rng.normal(0, 1e-2, N), rng.normal(0, 0.1, N)])
    s = opr.initial_state()
    ref = []
    for x, v, df in U:
        ref.append(opr.hand_force(op, 1.0, x, v, s[opr.OP_XBAR]) - op.force + df)
        opr.mean_update(op, s, x)
    close(run_form(opr.linear_form(op), U)[:, 0], ref)


def test_contact_form_on_a_flat_surface_is_the_contact_law(d):
    """On a flat surface the analytic contact's normal force is linear in the tip height (pen = R - c_z) and
    its rate: fn = k pen + c pen_rate exactly; the hinge torque -r cos(theta) fn and f_r_true cos(theta) fn
    by their slopes about theta0 (central differences, delta = 1e-7 rad: error ~ delta^2 ~ 1e-14 relative)."""
    d = dict(d)
    d["surface"] = dict(d["surface"], kind="flat")
    from hapamp_sim.blocks import surface as surf
    sp = surf.make_params(d)
    k, c, r, R = 3e6, 150.0, 0.05, 0.5e-3
    th0, f0 = 0.02, 0.8
    pz = 0.1
    zs = pz - r * math.sin(th0) - R + f0 / k  # the tip presses f0 at th0, at rest

    def hinge(th, thd, s=0.0, sd=0.0):
        cz = pz - r * math.sin(th) - (zs + s)
        vz = -r * math.cos(th) * thd - sd
        fn, nu, nz, _, _ = cnt.sphere_contact(0.0, cz, 0.0, vz, R, sp, k, c, 0.0)
        return fn, -r * math.cos(th) * fn * nz, math.cos(th) * fn * nz

    f = cnt.linear_form(k, c, r, math.cos(th0), math.sin(th0), f0)
    base = np.array(hinge(th0, 0.0))
    assert base[0] == pytest.approx(f0, rel=1e-9)
    for j, (dth, dthd, ds, dsd) in enumerate([(1e-7, 0, 0, 0), (0, 1e-4, 0, 0), (0, 0, 1e-9, 0), (0, 0, 0, 1e-6)]):
        plus = np.array(hinge(th0 + dth, dthd, ds, dsd))
        minus = np.array(hinge(th0 - dth, -dthd, -ds, -dsd))
        step = [dth, dthd, ds, dsd][j]
        np.testing.assert_allclose(f.D[:, j], (plus - minus) / (2 * step), rtol=1e-6)


def test_lift_is_n_steps_with_held_input():
    f = form(("a", "b"), ("u",), ("y",), A={("a", "a"): 0.9, ("a", "b"): 0.1, ("b", "b"): 0.5},
             B={("a", "u"): 1.0, ("b", "u"): 2.0}, C={("y", "a"): 1.0})
    g = lift(f, 4)
    x = np.array([0.3, -0.2])
    y = x.copy()
    for _ in range(4):
        y = f.A @ y + f.B @ [1.5]
    np.testing.assert_allclose(g.A @ x + g.B @ [1.5], y, rtol=1e-15)


def test_compose_refuses_an_algebraic_loop():
    g = form((), ("u",), ("y",), D={("y", "u"): 1.0})
    with pytest.raises(ValueError, match="not yet available"):
        compose([Step(g, "a.", {"u": "y2"}, {"y": "y1"}), Step(g, "b.", {"u": "y1"}, {"y": "y2"})], (), ("y1",))


@pytest.mark.parametrize("chains", [((), ()), ((0,), (0,)), ((2,), (2,)), ((2, 1), (0, 3, 1))],
                         ids=["ideal", "delay0", "delay2", "chains"])
def test_controller_form_is_controller_step(d, chains):
    """controller_step (both axes, the channel's chains, the SBC law, the currents) against its composed linear
    steps, from encoder counts (the replica's gravity model off: exactly linear); chains of several delays
    compose effect by effect."""
    d = dict(d)
    d["replica"] = dict(d["replica"], model_gravity_force=0.0)
    mr, rm = (tuple(chn.Delay(k) for k in c) for c in chains)
    p = ctl.make_params(d, chn.ChannelParams(mr=mr, rm=rm))
    cs = ctl.initial_state(p)
    rng = np.random.default_rng(8)
    cm = np.round(np.cumsum(rng.normal(0, 30, N)))
    cr = np.round(np.cumsum(rng.normal(0, 3, N)))
    out = np.zeros(ctl.CO_SIZE)
    ref = []
    for k in range(N):
        ctl.controller_step(p, cs, k, cm[k], cr[k], out)
        ref.append(out.copy())
    ref = np.array(ref)
    names = ("m.x", "r.x", "m.v", "r.v", "m.fdis", "r.fdis", "m.f", "r.f", "m.a", "r.a", "m.i", "r.i")
    f = compose(ctl.linear_steps(p), ("m.enc_in", "r.enc_in"), names)
    got = run_form(f, np.column_stack([cm * p.master.res, cr * p.replica.res]))
    for j in range(len(names)):
        close(got[:, j], ref[:, j])


# --- the plant against MuJoCo ---------------------------------------------------------------------------------

def _mujoco_plant_run(d, ctrl, fop):
    """Step the MuJoCo model of d as the loop's inner physics loop does (plant_forces: the hand; contact out
    of reach), one physics step per row of ctrl (N, 2) with operator force deviation fop (N). Returns rows
    (x_m, v_m, theta, theta_dot, xbar) before each step and the model's start angle."""
    import mujoco
    from hapamp_sim.loop.simulate import prepare
    setup = prepare(d)
    m, a = setup.model, setup.info
    data = mujoco.MjData(m)
    op = setup.params.operator
    s_op = opr.initial_state()
    rows = []
    for j in range(len(ctrl)):
        x_m, th = data.qpos[a.qadr_m], data.qpos[a.qadr_r]
        rows.append((x_m, data.qvel[a.dadr_m], th, data.qvel[a.dadr_r], s_op[0]))
        data.ctrl[a.act_m], data.ctrl[a.act_r] = ctrl[j]
        data.qfrc_applied[a.dadr_m] = opr.hand_force(op, 10.0, x_m, data.qvel[a.dadr_m], s_op[0]) - op.force + fop[j]
        data.qfrc_applied[a.dadr_r] = 0.0
        opr.mean_update(op, s_op, x_m)
        mujoco.mj_step(m, data)
    return np.array(rows)


@pytest.mark.parametrize("lag,visc", [(0.0, 0.0), (1e-4, 3.0)])
def test_plant_form_is_mujoco_euler_stepping(d, lag, visc):
    """The physics step's linear form (hand, amplifier lag, joint damping, MuJoCo's semi-implicit Euler)
    against mj_step with known current references, gravity off and the tip in the air (no contact: the form
    with k = c = 0), from rest at qpos = 0. Linear throughout: agreement to round-off (RTOL of the response;
    measured 6e-15); MuJoCo's hinge inertia i_com + M_r l_c^2 equals J = M_r r^2 to a few ulp."""
    d = {**d, "physics": dict(d["physics"], gravity=0.0), "operator": dict(d["operator"], ramp_time=0.0)}
    for side in ("master", "replica"):
        d[side] = dict(d[side], amplifier_time_constant=lag, viscous_friction=visc)
    rng = np.random.default_rng(9)
    n = 400
    ctrl = np.column_stack([rng.normal(0, 0.05, n), rng.normal(0, 0.01, n)])
    fop = rng.normal(0, 0.1, n)
    ref = _mujoco_plant_run(d, ctrl, fop)
    lp = plt.linear_params(d)._replace(k_c=0.0, c_c=0.0, cos0=1.0, sin0=0.0, f0=0.0)
    f = plt.physics_linear_form(lp)
    U = np.column_stack([ctrl, np.zeros(n), np.zeros(n), fop])
    x = np.zeros(len(f.states))
    got = []
    idx = [f.states.index(s) for s in ("m.q", "m.qd", "r.q", "r.qd", "op.xbar")]
    for u in U:
        got.append(x[idx])
        x = f.A @ x + f.B @ u
    got = np.array(got)
    for j in range(5):
        close(got[:, j], ref[:, j])


def test_mujoco_contact_constants_are_the_solvers(d):
    """The mujoco route's linear contact uses MuJoCo's own constants: the regulariser of each tip contact row
    is R = (1 - d0)/d0 * diag_approx (solimp d0 = 0.9 at micrometre penetration, far below its width 1 mm),
    with diag_approx the bodies' inverse weights (plant.mujoco_diag_approx); the reference acceleration's
    k, b from solref as MuJoCo's docs give them. Checked against MuJoCo's efc_R in contact: d(r) differs from
    d0 by (dmax - d0) 2 (r / width)^2 (solimp's power-2 sigmoid), which moves R = (1 - d)/d A by that over
    d0 (1 - d0): at a penetration r <= 1e-6 m, 0.05 * 2e-6 / 0.09 = 1.1e-6 relative; rtol 2e-6."""
    import mujoco
    from hapamp_sim.loop.simulate import prepare
    d = {**d, "contact": dict(d["contact"], model="mujoco"), "physics": dict(d["physics"], gravity=0.0),
         "replica": dict(d["replica"], initial_gap=-2e-7), "surface": dict(d["surface"], amplitude=0.0)}
    setup = prepare(d)
    m, a = setup.model, setup.info
    data = mujoco.MjData(m)
    for _ in range(20):
        data.ctrl[a.act_r] = 0.05
        mujoco.mj_step(m, data)
    assert data.ncon >= 1
    lp = plt.linear_params(d, diag_approx=plt.mujoco_diag_approx(m, a))
    np.testing.assert_allclose(data.efc_R[:data.nefc], (1 - lp.mj_d) / lp.mj_d * lp.mj_aratio *
                               (lp.radius * lp.cos0) ** 2 / lp.j_r, rtol=2e-6)
    tc, dr = d["contact"]["solref_timeconst"], d["contact"]["solref_dampratio"]
    dmax = plt.MUJOCO_SOLIMP[1]
    assert lp.mj_b == pytest.approx(2 / (dmax * tc)) and lp.mj_k == pytest.approx(0.9 / (dmax * tc * dr) ** 2)
