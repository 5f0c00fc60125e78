"""Tip friction (issue 29, docs/friction.md): the hinge torque on a sinusoid against the closed form on both
routes, the regularised law and its Stribeck curve, what the RFOB and the loop read of it, the refusals."""
import math
import warnings

import mujoco
import numpy as np
import pytest

import hapamp_sim as hs
from conftest import PAPER, one_error
from hapamp_sim.blocks import contact as cnt
from hapamp_sim.blocks import model as mm
from hapamp_sim.blocks import plant as plt
from hapamp_sim.blocks import surface as surf
from hapamp_sim.blocks.surface_kernel import height_derivatives

MU = 0.3
V = 5e-3  # m/s, the paper scenarios' drag speed
SBC1 = PAPER / "sbc_surface1.yaml"  # A = 0.3 mm, lambda = 10 mm
A1, K1 = 0.3e-3, 2 * math.pi / 10e-3


def _scenario(**over):
    return hs.load_scenario(SBC1, overrides={"duration": 7.0, **over})


def test_tip_friction_law_and_stribeck_curve():
    """tip_friction against its formula: Coulomb mu N opposing the sliding for s >> v_eps (within the
    regularisation's (v_eps / s)^2 / 2), mu_s N / v_eps as the slope at rest, the Stribeck value at s = v_S."""
    fn, v_eps = 0.8, 2e-4
    for s in (5e-3, 2e-2):  # Coulomb only
        f1, f2 = cnt.tip_friction(fn, -s, 0.0, MU, MU, 1e-3, 0.0, v_eps)
        assert f2 == 0.0 and f1 > 0.0  # opposes the sliding (v1 < 0)
        assert abs(f1 / (MU * fn) - 1.0) <= 0.5 * (v_eps / s) ** 2
    f1, f2 = cnt.tip_friction(fn, 3e-3, 4e-3, MU, MU, 1e-3, 0.0, v_eps)  # direction: along -v_t
    assert f1 / f2 == pytest.approx(3.0 / 4.0, rel=1e-15)
    # slope at rest: a stiff viscous law mu_s N / v_eps (to first order in v << v_eps)
    mu_s, v_s, c_v = 0.45, 1e-3, 2.0
    f1, _ = cnt.tip_friction(fn, 1e-9, 0.0, MU, mu_s, v_s, c_v, v_eps)
    assert -f1 / 1e-9 == pytest.approx(cnt.friction_slope(mu_s, fn, v_eps, c_v), rel=1e-9)
    # the Stribeck curve at s = v_S: mu_k + (mu_s - mu_k) / e, plus the viscous part
    s = v_s
    f1, _ = cnt.tip_friction(fn, -s, 0.0, MU, mu_s, v_s, c_v, v_eps)
    mu = MU + (mu_s - MU) / math.e
    assert f1 == pytest.approx(mu * fn * s / math.sqrt(s * s + v_eps * v_eps) + c_v * s, rel=1e-14)


def _following_state(kp, u, th_pen, r, R, pz, sz):
    """Tip centre at u (profile coordinate) pressed th_pen (m) into the profile along its normal, and the
    hinge rate that keeps the tip on the profile while u falls at V (v_rel . n = 0)."""
    from hapamp_sim.blocks.contact import closest_point
    h, hp, _ = height_derivatives(kp, u)
    # put the centre on the normal through (u, h) at distance R - pen: the closest point is then u itself
    inv = 1.0 / math.sqrt(1.0 + hp * hp)
    cu, cz = u - hp * inv * (R - th_pen), h + inv * (R - th_pen)
    assert abs(closest_point(cu, cz, kp, cu, R)[0] - u) < 1e-12
    # the tip centre must be at profile coordinate cu: the platform at x_p = -cu; theta from cz
    th = math.asin((pz - sz - cz) / r)
    # sliding along the profile: the centre moves along the tangent, vz = -V h' (u falling at V)
    thd = V * hp / (r * math.cos(th))  # vz = -r cos(th) thd = -V h'
    return cu, th, thd, hp


def test_analytic_hinge_torque_is_the_closed_form():
    """plant_forces' friction torque on the hinge, the tip following the sinusoid while the platform drags at
    V: tau_f = -mu N r cos(theta) h' / sqrt(1 + h'^2) (the issue's geometry: travel along the hinge axis),
    scaled by the regularisation's s / sqrt(s^2 + v_eps^2) (s = V sqrt(1 + h'^2), the sliding speed along the
    profile) and with the cross-travel lever's term; to rounding (1e-12 of the torque). Friction off: the
    frictionless outputs to the bit. Reversing the drag flips the torque."""
    d = _scenario(**{"contact.friction": MU}).data
    setup_info = mm.build(d)[2]
    on = plt.make_params(d, setup_info)
    off = plt.make_params(_scenario().data, setup_info)
    assert on.friction == 1 and off.friction == 0
    assert on.lateral == 0 and off.lateral == 0  # a rigid arm unless replica.lateral_stiffness > 0
    from hapamp_sim.blocks import operator as opr
    op = opr.make_params(d)
    r, R = on.radius, on.tip_radius
    kp = on.surface
    worst = 0.0
    for u in np.linspace(-10e-3, 0.0, 41):
        cu, th, thd, hp = _following_state(kp, float(u), 0.2e-6, r, R, on.pivot_z, on.surface_z)
        outs = {}
        for name, pp in (("on", on), ("off", off)):
            out = np.zeros(plt.PF_SIZE)
            plt.plant_forces(pp, op, 1.0, 0.0, 0.0, th, thd, -cu, V, 0.0, V, np.zeros(plt.PS_SIZE), out)
            outs[name] = out
        fn = outs["on"][plt.PF_F_CONTACT]
        assert fn > 0.0
        assert outs["on"][plt.PF_F_CONTACT] == outs["off"][plt.PF_F_CONTACT]
        s1 = V * math.sqrt(1.0 + hp * hp)  # sliding along the profile
        lever = r * math.sin(th) + R / math.sqrt(1.0 + hp * hp)  # the cross-travel lever, r sin(theta) + R n_z
        v2 = -lever * thd
        g = MU * fn / math.sqrt(s1 * s1 + v2 * v2 + on.v_eps ** 2)
        tau_f = outs["on"][plt.PF_TAU_R] - outs["off"][plt.PF_TAU_R]
        coulomb = -MU * fn * r * math.cos(th) * hp / math.sqrt(1.0 + hp * hp)  # the closed form
        closed = coulomb * s1 * g / (MU * fn) - g * lever * lever * thd
        # the kernel's closest point is Newton's, within NEWTON_TOL of u: its slope within NEWTON_TOL max|h''|
        assert tau_f == pytest.approx(closed, abs=MU * fn * r * (2.0 * cnt.NEWTON_TOL * A1 * K1 * K1 + 1e-13))
        # the regularisation and the cross-travel term are small: Coulomb's value within (v_eps / s)^2 / 2 + 2e-3
        assert abs(tau_f - coulomb) <= abs(coulomb) * 0.5 * (on.v_eps / V) ** 2 + 2e-3 * MU * fn * r
        assert outs["on"][plt.PF_F_R_TRUE] - outs["off"][plt.PF_F_R_TRUE] == pytest.approx(-tau_f / r, rel=1e-9,
                                                                                            abs=1e-15)
        worst = max(worst, abs(closed))
        out = np.zeros(plt.PF_SIZE)
        plt.plant_forces(on, op, 1.0, 0.0, 0.0, th, -thd, -cu, -V, 0.0, -V, np.zeros(plt.PS_SIZE), out)
        assert out[plt.PF_TAU_R] - outs["off"][plt.PF_TAU_R] == pytest.approx(-closed, rel=1e-12)
    assert worst > 0.1 * MU * fn * r  # the steepest points were reached (A k = 0.19)


def test_mujoco_hinge_torque_is_the_closed_form():
    """The mujoco route (condim 3, elliptic cone): the arm resting on the sinusoid under its own weight, the
    platform dragging at V; at every step with contact the friction's hinge torque (from each contact's frame
    and force, through the tip Jacobian) against -mu N r cos(theta) h' / sqrt(1 + h'^2), h' at the closest
    point of the true profile. Tolerance: the hfield facet's chord slope differs from h' by at most
    (dx / 2) max|h''| = (dx / 2) A k^2, and the sliding's cross-travel share |v2 / v1| (measured) turns the
    friction off the profile's tangent by at most that angle: |dtau| <= mu N r cos(theta) ((dx / 2) A k^2 +
    2 |v2 / v1| max|h'|) + 1e-9 N m."""
    d = _scenario(**{"contact.model": "mujoco", "contact.friction": MU, "replica.initial_gap": 0.0}).data
    _, m, info = mm.build(d)
    data = mujoco.MjData(m)
    kp = surf.make_params(d)
    r, R, h = info.arm_radius, info.tip_radius, m.opt.timestep
    A, k = 0.3e-3, 2 * math.pi / 10e-3
    dx = info.hfield_dx
    jac = np.zeros((3, m.nv))
    checked = 0
    for step in range(int(0.25 / h)):
        t = step * h
        moving = t > 0.05  # the tip settles first
        data.ctrl[info.act_p] = V * max(t - 0.05, 0.0)
        data.qfrc_applied[info.dadr_p] = d["platform"]["servo_damping"] * (V if moving else 0.0)
        mujoco.mj_step(m, data)
        if t < 0.1 or data.ncon == 0:
            continue
        th = data.qpos[info.qadr_r]
        tau_f = tau_n = fn = 0.0
        for i in range(data.ncon):
            c = data.contact[i]
            f = np.zeros(6)
            mujoco.mj_contactForce(m, data, i, f)
            fr = c.frame.reshape(3, 3)
            mujoco.mj_jac(m, data, jac, None, c.pos, m.geom_bodyid[info.tip_geom])
            jh = jac[:, info.dadr_r]
            sgn = 1.0 if c.geom2 == info.tip_geom else -1.0  # the frame's normal points from geom1 to geom2
            tau_n += sgn * jh @ (fr[0] * f[0])
            tau_f += sgn * jh @ (fr[1] * f[1] + fr[2] * f[2])
            fn += f[0]
        assert tau_n + tau_f == pytest.approx(data.qfrc_constraint[info.dadr_r], rel=1e-9, abs=1e-12)
        # the closest point of the true profile to the tip centre, and the sliding's cross-travel share
        cx, _, cz = data.geom_xpos[info.tip_geom]
        cu = cx - data.qpos[info.qadr_p]
        u, _, hp = cnt.closest_point(cu, cz - info.surface_z, kp, cu, R)
        v2 = (r * math.sin(th) + R) * abs(data.qvel[info.dadr_r])
        closed = -MU * fn * r * math.cos(th) * hp / math.sqrt(1.0 + hp * hp)
        tol = MU * fn * r * math.cos(th) * (0.5 * dx * A * k * k + 2.0 * v2 / V * A * k) + 1e-9
        assert abs(tau_f - closed) <= tol, (t, tau_f, closed, tol)
        checked += 1
    assert checked > 100


@pytest.fixture(scope="module")
def loop_runs():
    """The SBC on surface 1, 7 s, friction off and on, both routes (logged at every period on mujoco: its
    tip hops at the period's scale, docs/friction.md)."""
    warnings.simplefilter("ignore")
    runs = {}
    for route in ("analytic", "mujoco"):
        for mu in (0.0, MU):
            over = {"contact.model": route, "contact.friction": mu}
            if route == "mujoco":
                over["log.decimation"] = 1
            runs[route, mu] = hs.run(_scenario(**over), figures=False)
    return runs


def _component(sig, t, w, f):
    return 2.0 * np.mean(sig[w] * np.exp(-2j * np.pi * f * t[w]))


def _window(res):
    t = res.signals.t
    t0 = res.summary["window_start"]
    return t, (t >= t0) & (t < t0 + 4.0)  # two whole periods of the 0.5 Hz texture


AK2 = 0.5 * (A1 * K1) ** 2  # (A k)^2 / 2: the n_z = 1 / sqrt(1 + h'^2) the predictions below leave out, 1.8 %


def _normal_part(res, mu):
    """N cos(theta) per sample: f_contact on the analytic route; on the mujoco route f_contact is the net contact
    force's magnitude, sqrt(1 + mu^2) N on a sliding contact (elliptic cone, |f_t| = mu f_n)."""
    s = res.signals
    n = s["f_contact"] / (math.sqrt(1.0 + mu * mu) if res.scenario.data["contact"]["model"] == "mujoco" else 1.0)
    return n * np.cos(s["x_r"] / res.scenario.data["replica"]["arm_radius"])


def _friction_part(res, mu):
    """p = mu N cos(theta) h' / sqrt(1 + h'^2), the closed form of the friction's f_r_true (-tau_f / r), from the
    run's own N and theta, h' under the tip centre."""
    kp = surf.make_params(res.scenario.data)
    hp = np.array([height_derivatives(kp, x)[1] for x in -res.signals["x_platform"]])
    return mu * _normal_part(res, mu) * hp / np.sqrt(1.0 + hp * hp)


@pytest.mark.parametrize("route", ["analytic", "mujoco"])
def test_rfob_reads_the_friction_as_hinge_torque(loop_runs, route):
    """The RFOB reads the friction's hinge torque like any torque: f_r (RFOB) - f_r_true keeps its mean and
    texture-frequency component with friction on (within 2 mN: the frictionless run's own texture residual is
    the observer's lag omega / g_r = 0.5 % of the 0.1 N texture force at 0.5 Hz, and friction adds 0.04 N
    there). The friction part p (closed form, _friction_part) has a bias (its mean; a sinusoid's mean slope is 0,
    so it is N's correlation with h') and a texture-frequency component, and the SBC holds f_r (to the operator's
    f_h / beta), so the normal force gives way: N_on cos(theta) + p = N_off cos(theta) + (f_r_true,on -
    f_r_true,off), mean and texture component, within (A k)^2 / 2 of the normal force's change (the n_z left
    out) and, on the mujoco route, the facet's slope error (dx / 2) A k^2 / (A k) = dx k / 2 of p."""
    on, off = loop_runs[route, MU], loop_runs[route, 0.0]
    t, w = _window(on)
    f1 = 0.5
    r_on, r_off = (r.signals["f_r"] - r.signals["f_r_true"] for r in (on, off))
    assert abs(r_on[w].mean() - r_off[w].mean()) < 2e-3
    assert abs(_component(r_on, t, w, f1) - _component(r_off, t, w, f1)) < 2e-3
    p = _friction_part(on, MU)
    p1 = _component(p, t, w, f1)
    assert abs(p1) > 0.03 and abs(p[w].mean()) > 5e-4  # what friction adds: 38 mN at 0.5 Hz, a 1.2 mN bias
    n_on, n_off = _normal_part(on, MU), _normal_part(off, 0.0)
    d_true = on.signals["f_r_true"] - off.signals["f_r_true"]
    facet = 0.5 * on.scenario.data['contact']['hfield_resolution'] * K1 if route == "mujoco" else 0.0
    dn1 = _component(n_on - n_off, t, w, f1)
    assert abs(dn1 - (_component(d_true, t, w, f1) - p1)) < AK2 * abs(dn1) + facet * abs(p1) + 2e-4
    dn0 = (n_on - n_off)[w].mean()
    assert abs(dn0 - (d_true[w].mean() - p[w].mean())) < AK2 * np.abs(n_on - n_off)[w].max() + facet * abs(
        p[w]).max() + 2e-4


def test_routes_agree_on_coulomb_in_the_loop(loop_runs):
    """Both routes with friction on: the normal force's mean and texture component (where friction shows under
    the SBC, test above) agree within the frictionless routes' own difference plus the facet's slope error
    dx k / 2 of the friction's part p; the amplifier's scales and phases within the frictionless routes'
    difference plus 1e-3 (friction leaves f_r, held by the SBC, as it is)."""
    a, m = loop_runs["analytic", MU], loop_runs["mujoco", MU]
    a0, m0 = loop_runs["analytic", 0.0], loop_runs["mujoco", 0.0]
    t, w = _window(a)
    tm, wm = _window(m)
    t0, w0 = _window(a0)
    tm0, wm0 = _window(m0)
    facet = 0.5 * m.scenario.data['contact']['hfield_resolution'] * K1
    p = _friction_part(a, MU)
    bound1 = abs(_component(_normal_part(a0, 0.0), t0, w0, 0.5) - _component(_normal_part(m0, 0.0), tm0, wm0, 0.5))
    diff1 = abs(_component(_normal_part(a, MU), t, w, 0.5) - _component(_normal_part(m, MU), tm, wm, 0.5))
    assert diff1 <= bound1 + facet * abs(_component(p, t, w, 0.5)) + 1e-4
    bound0 = abs(_normal_part(a0, 0.0)[w0].mean() - _normal_part(m0, 0.0)[wm0].mean())
    diff0 = abs(_normal_part(a, MU)[w].mean() - _normal_part(m, MU)[wm].mean())
    assert diff0 <= bound0 + facet * abs(p[w]).max() + 1e-4
    for key in ("force_scale_realized", "position_scale_realized", "force_phase_deg", "position_phase_deg"):
        base = abs(a0.summary[key] - m0.summary[key])
        assert abs(a.summary[key] - m.summary[key]) <= base + 1e-3 * max(1.0, abs(a.summary[key])), key


@pytest.mark.parametrize("over, key, needle", [
    ({"contact.friction": 0.3, "contact.friction_static": 0.2}, "contact.friction_static", "at least the kinetic"),
    ({"contact.model": "mujoco", "contact.friction": 0.3, "contact.friction_static": 0.4},
     "contact.friction_static", "Coulomb only"),
    ({"contact.model": "mujoco", "contact.friction": 0.3, "contact.friction_viscous": 1.0},
     "contact.friction_viscous", "Coulomb only"),
    ({"contact.friction": 1.0, "contact.friction_regularisation": 1e-6}, "contact.friction_regularisation",
     "not resolved by the timestep"),
    ({"contact.friction": -0.1}, "contact.friction", ""),
    ({"contact.model": "mujoco", "replica.lateral_stiffness": 1.7e5}, "replica.lateral_stiffness",
     "analytic route only"),
    ({"replica.lateral_stiffness": 1.7e5, "replica.lateral_mass": 1e-4}, "replica.lateral_mass",
     "not resolved by the timestep"),
    ({"contact.friction_cone": "round"}, "contact.friction_cone", ""),
])
def test_bad_friction_is_one_line(capsys, over, key, needle):
    argv = ["validate", SBC1] + [a for k, v in over.items() for a in ("--set", f"{k}={v}")]
    one_error(capsys, argv, key, needle)


def test_linear_form_is_the_kernels_slope():
    """The linear model's friction (contact.friction_linear_form): tau = g0 r cos0 s_dot - g0 lever^2 theta_dot.
    Against plant_forces where the profile is nearly level (h' = A k cos(phase) = 0.0094, the linear form's
    level surface to first order): the kernel's friction torque, the tip following the profile at the drag
    speed, within (h')^2 (the left-out sqrt(1 + h'^2) factors) of the form's value for the kernel's own N and
    theta; and fr_g is the law's F / s at the drag speed for the steady force."""
    from hapamp_sim.blocks import operator as opr
    phase = 0.5 * math.pi - 0.05
    sc = _scenario(**{"contact.friction": MU, "surface.phase": phase})
    d = sc.data
    lp = plt.linear_params(d)
    v_eps = d["contact"]["friction_regularisation"]
    assert lp.fr_g == pytest.approx(MU * lp.f0 / math.sqrt(V * V + v_eps * v_eps), rel=1e-15)
    # with a Stribeck curve and a viscous part: the kernel's own law's F / s at the drag speed
    strib = {"contact.friction": MU, "contact.friction_static": 0.45, "contact.stribeck_velocity": 4e-3,
             "contact.friction_viscous": 3.0, "surface.phase": phase}
    lps = plt.linear_params(_scenario(**strib).data)
    f1, _ = cnt.tip_friction(lps.f0, -V, 0.0, MU, 0.45, 4e-3, 3.0, v_eps)
    assert lps.fr_g == pytest.approx(f1 / V, rel=1e-12)
    assert plt.linear_params(_scenario(**{"surface.phase": phase}).data).fr_g == 0.0
    info = mm.build(d)[2]
    on, off = plt.make_params(d, info), plt.make_params(_scenario(**{"surface.phase": phase}).data, info)
    op = opr.make_params(d)
    kp, r, R = on.surface, on.radius, on.tip_radius
    cu, th, thd, hp = _following_state(kp, 0.0, lp.f0 / on.k_c, r, R, on.pivot_z, on.surface_z)
    assert 0.005 < abs(hp) < 0.01
    outs = []
    for pp in (on, off):
        out = np.zeros(plt.PF_SIZE)
        plt.plant_forces(pp, op, 1.0, 0.0, 0.0, th, thd, -cu, V, 0.0, V, np.zeros(plt.PS_SIZE), out)
        outs.append(out)
    tau_f = outs[0][plt.PF_TAU_R] - outs[1][plt.PF_TAU_R]
    fn = outs[0][plt.PF_F_CONTACT]
    g0 = MU * fn / math.sqrt(V * V + v_eps * v_eps)
    form = cnt.friction_linear_form(g0, r, math.cos(th), r * math.sin(th) + R)
    s_dot = -V * hp  # the surface under the tip rises at -V h' (u = -V t)
    lin = form.D[0, 1] * s_dot + form.D[0, 0] * thd
    assert form.inputs == ("theta_dot", "surface_rate")
    assert abs(tau_f - lin) <= 2.0 * hp * hp * abs(lin)


# --------------------------------------------------------------------------------------------
# the tip's lateral compliance along the travel, and stick-slip on it

N_SS = 0.75  # N, the paper scenarios' steady normal force
K_X = 1.7e5  # N/m: docs/friction.md's beam, 3 E I / r^3 for a 5 mm x 10 mm aluminium arm 50 mm long


def _lateral(c_x, mu_s=0.4, v_s=5e-3):
    """The flat surface, friction on a Stribeck curve (mu_k 0.3, mu_s, v_S), the tip on its lateral spring."""
    from hapamp_sim.blocks import operator as opr
    d = _scenario(**{"surface.kind": "flat", "surface.amplitude": 0.0, "contact.friction": MU,
                     "contact.friction_static": mu_s, "contact.stribeck_velocity": v_s,
                     "replica.lateral_stiffness": K_X, "replica.lateral_damping": c_x}).data
    return plt.make_params(d, mm.build(d)[2]), opr.make_params(d)


def _drag(pp, op, speed, t_end, dxi=1e-8):
    """plant_forces stepped with the hinge held at the angle that presses N_SS and the platform dragging at
    `speed` (a float or a function of t), xi started dxi off steady sliding at speed(0). Returns (t, xi - xi0)."""
    r, R = pp.radius, pp.tip_radius
    th = math.asin((pp.pivot_z - pp.surface_z - (R - N_SS / pp.k_c)) / r)
    v_of = speed if callable(speed) else (lambda t: speed)
    f1, _ = cnt.tip_friction(N_SS, -v_of(0.0), 0.0, pp.mu_k, pp.mu_s, pp.v_s, pp.c_v, pp.v_eps)
    xi0 = f1 / pp.k_x
    s = np.zeros(plt.PS_SIZE)
    s[plt.PS_XI] = xi0 + dxi
    out = np.zeros(plt.PF_SIZE)
    n = int(round(t_end / pp.h))
    xs = np.empty(n)
    x_p = 0.0
    for k in range(n):
        v = v_of(k * pp.h)
        plt.plant_forces(pp, op, k * pp.h, 0.0, 0.0, th, 0.0, x_p, v, 0.0, v, s, out)
        assert out[plt.PF_F_CONTACT] == pytest.approx(N_SS, rel=1e-9)  # the hinge held: N constant
        x_p += v * pp.h
        xs[k] = s[plt.PS_XI]
    return np.arange(n) * pp.h, xs - xi0


@pytest.mark.parametrize("c_x", [2.0, 8.0, 14.0])
def test_steady_sliding_is_unstable_where_the_net_damping_is_negative(c_x):
    """Linear stability of steady sliding on a rate-dependent friction curve (Armstrong-Helouvry, Dupont &
    Canudas de Wit 1994, Automatica 30(7), sec. 5: the negative-slope instability): a small perturbation of the
    tip on its spring, m_x xi'' + (c_x + dF/ds) xi' + k_x xi = 0, grows at sigma = -(c_x + dF/ds) / (2 m_x) where
    the net damping c_x + dF/ds (dF/ds ~ N dmu/dv on the Stribeck curve at the drag speed, here -10.9 N s/m)
    is negative, and decays where it is positive. Measured: the envelope's log-slope over 0.08 s (16 cycles at
    200 Hz) against the rate of plant.lateral_step's own linear map (semi-implicit Euler), which differs from the
    continuous sigma by O(h sigma); tolerance 1 % of sigma + 0.02 1/s (the peaks sampled at 2 pi f h = 0.045 rad
    from the true ones: 2.5e-4 of the amplitude over the fit's 0.08 s)."""
    from scipy.signal import find_peaks
    pp, op = _lateral(c_x)
    S = -cnt.tip_friction_slope(N_SS, -V, 0.0, pp.mu_k, pp.mu_s, pp.v_s, pp.c_v, pp.v_eps)
    assert S == pytest.approx(-10.95, abs=0.01)  # N dmu/ds at 5 mm/s = v_S: -2 (mu_s - mu_k) N / (e v_S) ...
    assert S == pytest.approx(-2 * 0.1 * N_SS * V / 5e-3 ** 2 * math.exp(-1.0), rel=0.01)  # ... + the regularisation
    sigma = -(c_x + S) / (2.0 * pp.m_x)
    h, m, k = pp.h, pp.m_x, pp.k_x
    den = m + h * (c_x + S)
    lam = np.linalg.eigvals(np.array([[1.0 - h * h * k / den, h * m / den], [-h * k / den, m / den]]))
    sigma_map = math.log(abs(lam[0])) / h
    assert sigma_map == pytest.approx(sigma, rel=0.01)
    t, xs = _drag(pp, op, V, 0.08)
    pk, _ = find_peaks(np.abs(xs))
    grow = np.polyfit(t[pk], np.log(np.abs(xs[pk])), 1)[0]
    assert abs(grow - sigma_map) < 0.01 * abs(sigma_map) + 0.02
    assert (grow > 0) == (c_x + S < 0)


def test_stick_slip_onset_and_persistence_with_the_speed_falling_and_rising():
    """With stiction (mu_s = 0.4 above mu_k = 0.3 on the Stribeck curve, v_S = 5 mm/s) and light damping
    (c_x = 2 N s/m), steady sliding is linearly unstable below v_hi = 9.1 mm/s (c_x + dF/ds < 0, test above).
    Ramping the drag speed over 1 s: falling from 14 to 2 mm/s, stick-slip (the tip's sliding velocity relative
    to the surface falls below 5 % of the drag speed: the regularised law's stick, a creep of a few v_eps)
    starts only below v_hi, where a perturbation grows; rising from 2 to 14 mm/s, the stick-slip cycle born at
    low speed persists past v_hi (the nonlinear limit cycle outlives the linear boundary: Armstrong-Helouvry et
    al. 1994, sec. 5, the hysteresis of the onset in speed)."""
    c_x = 2.0
    pp, op = _lateral(c_x)
    speeds = np.linspace(1e-3, 20e-3, 2000)
    net = np.array([c_x - cnt.tip_friction_slope(N_SS, -v, 0.0, pp.mu_k, pp.mu_s, pp.v_s, pp.c_v, pp.v_eps)
                    for v in speeds])
    v_hi = speeds[np.nonzero(net < 0)[0].max()]
    assert 8.5e-3 < v_hi < 9.5e-3
    t_ramp = 1.0
    result = {}
    for name, lo, hi in (("falling", 14e-3, 2e-3), ("rising", 2e-3, 14e-3)):
        t, xs = _drag(pp, op, lambda t: lo + (hi - lo) * min(t / t_ramp, 1.0), t_ramp, dxi=1e-7)
        v_drag = lo + (hi - lo) * np.minimum(t / t_ramp, 1.0)
        stuck = np.abs(np.gradient(xs, t) - v_drag) < 0.05 * v_drag
        assert stuck.any(), name
        result[name] = v_drag[np.nonzero(stuck)[0]]
    assert result["falling"].max() < v_hi  # starts only where the linear criterion says unstable
    assert result["rising"].max() > 1.2 * v_hi  # and, once there, persists past the linear boundary


@pytest.mark.parametrize("route", ["analytic", "mujoco"])
def test_linear_plant_carries_the_friction_torque(route):
    """physics_linear_form with friction on differs from the frictionless one by the friction's form alone: in the
    surface rate, f_r_true by -g0 cos0 (-tau_f / r) and the hinge velocity's update by the Euler step's h / (J + h
    d_r) times g0 r cos0; in theta_dot, the hinge update by -g0 lever^2 times the same. To rounding (1e-12)."""
    d = _scenario(**{"contact.model": route, "contact.friction": MU}).data
    diag = None
    if route == "mujoco":
        _, model, info = mm.build(d)
        diag = plt.mujoco_diag_approx(model, info)
    lp = plt.linear_params(d, diag_approx=diag)
    assert lp.fr_g > 0.0
    on, off = plt.physics_linear_form(lp), plt.physics_linear_form(lp._replace(fr_g=0.0))
    assert on.states == off.states and on.inputs == off.inputs and on.outputs == off.outputs
    i_s, o_f = on.inputs.index("surface_rate"), on.outputs.index("f_r_true")
    g0, cos0 = lp.fr_g, lp.cos0
    assert on.D[o_f, i_s] - off.D[o_f, i_s] == pytest.approx(-g0 * cos0, rel=1e-12)
    q = on.states.index("r.qd")
    step = lp.h / (lp.j_r + lp.h * lp.d_r)
    assert on.B[q, i_s] - off.B[q, i_s] == pytest.approx(step * g0 * lp.radius * cos0, rel=1e-9)
    lever = lp.fr_lever
    assert on.A[q, q] - off.A[q, q] == pytest.approx(-step * g0 * lever * lever, rel=1e-9)
    assert np.count_nonzero(on.A - off.A) == 2  # and nothing else: the hinge's qd' and q' = q + h qd'


def test_a_deflected_tip_reads_the_profile_where_it_is():
    """With the tip deflected by xi along the travel (moving at xi_dot), the contact is the undeflected one's with
    the platform at x_p - xi (moving at x_p_dot - xi_dot): the tip reads the profile at u = xi - x_p. Friction
    off, so only the geometry is compared: normal force, hinge torque and platform force to rounding (1e-9)."""
    from hapamp_sim.blocks import operator as opr
    d = _scenario(**{"replica.lateral_stiffness": K_X}).data
    info = mm.build(d)[2]
    pp, op = plt.make_params(d, info), opr.make_params(d)
    rigid = pp._replace(lateral=0)
    xi, xid = 0.4e-3, 2e-3
    for x_p in (1.0e-3, 2.5e-3, 6.0e-3):  # on the sinusoid's flanks: the height and slope differ with u
        h = height_derivatives(pp.surface, xi - x_p)[0]  # the tip centre 1 um into the profile under it
        th = math.asin((pp.pivot_z - pp.surface_z - (h + pp.tip_radius - 1e-6)) / pp.radius)
        s = np.zeros(plt.PS_SIZE)
        s[plt.PS_XI], s[plt.PS_XI_DOT] = xi, xid
        out = np.zeros(plt.PF_SIZE)
        plt.plant_forces(pp, op, 1.0, 0.0, 0.0, th, 0.0, x_p, V, 0.0, V, s, out)
        ref = np.zeros(plt.PF_SIZE)
        plt.plant_forces(rigid, op, 1.0, 0.0, 0.0, th, 0.0, x_p - xi, V - xid, 0.0, V, np.zeros(plt.PS_SIZE), ref)
        assert out[plt.PF_F_CONTACT] > 0.0
        for k in (plt.PF_F_CONTACT, plt.PF_TAU_R, plt.PF_F_R_TRUE):
            assert out[k] == pytest.approx(ref[k], rel=1e-9), k
        assert out[plt.PF_Q_P] - V * pp.servo_damping == pytest.approx(ref[plt.PF_Q_P] - V * pp.servo_damping,
                                                                        rel=1e-9)
        # and the lateral step it took (friction off: the normal force's x part alone loads the spring), the
        # semi-implicit Euler of plant.lateral_step written out
        fx = -(ref[plt.PF_Q_P] - V * pp.servo_damping)  # the platform carries -fn n_u
        xid_new = (pp.m_x * xid + pp.h * (fx - pp.k_x * xi)) / (pp.m_x + pp.h * pp.c_x)
        assert s[plt.PS_XI_DOT] == pytest.approx(xid_new, rel=1e-9)
        assert s[plt.PS_XI] == pytest.approx(xi + pp.h * xid_new, rel=1e-12)
