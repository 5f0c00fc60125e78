"""Per-step kernel functions against closed forms and independent routes (docs/mutation.md).

Written to kill the mutants that survived the targeted fast tests: each check is either the
closed form of the documented equation or an independent computation of the same physics
(a bracketing root finder instead of Newton, a finite difference instead of the analytic
rate, a controller re-derived from the module docstring with its own state variables).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from conftest import make_scenario
from hapamp_sim.blocks import axis
from hapamp_sim.blocks import controllers as ctl
from hapamp_sim.blocks import plant as plt
from hapamp_sim.blocks.surface import sine
from hapamp_sim.blocks.contact import closest_point, sphere_contact
from hapamp_sim.blocks.observers import f_error_model
from hapamp_sim.blocks.operator import OperatorParams

EPS = np.finfo(float).eps

# --------------------------------------------------------------------------------------------
# observers: the f_error friction and gravity model


@pytest.mark.parametrize("coulomb", [0.0, 0.3, 1.0])
def test_f_error_model_is_the_documented_closed_form(coulomb):
    """f_error = B v + F_c tanh(v / 1e-4 m/s) - F_g cos(theta), term by term.

    coulomb = 1.0 N on purpose (a special-cased value must not drop the term). Few flops on
    O(1) numbers: agreement to a few ulps, 1e-14 relative.
    """
    b, fg, cth = 0.7, 0.52, math.cos(0.3)
    for v in (-5e-3, -1e-4, -1e-5, 0.0, 1e-5, 1e-4, 3e-4, 5e-3):
        want = b * v + coulomb * math.tanh(v / 1e-4) - fg * cth
        assert f_error_model(v, cth, b, coulomb, fg) == pytest.approx(want, rel=1e-14, abs=1e-15), v


def test_coulomb_term_is_smoothed_only_within_a_fraction_of_a_mm_per_s():
    """The Coulomb term reaches F_c sign(v) (1 - 2 exp(-20) = 1 - 4.1e-9) beyond 1 mm/s and is odd and
    linear through rest, slope F_c / 1e-4 m/s (tanh x = x - x^3/3: 0.3 % at v = 1e-5 m/s)."""
    fc = 0.4
    for v in (1e-3, 5e-3, 0.1):
        assert f_error_model(v, 0.0, 0.0, fc, 0.0) == pytest.approx(fc, rel=4.2e-9)
        assert f_error_model(-v, 0.0, 0.0, fc, 0.0) == pytest.approx(-fc, rel=4.2e-9)
    assert f_error_model(0.0, 0.0, 0.0, fc, 0.0) == 0.0
    v = 1e-6
    assert f_error_model(v, 0.0, 0.0, fc, 0.0) == pytest.approx(fc * v / 1e-4, rel=(v / 1e-4) ** 2 / 3 + 1e-12)


# --------------------------------------------------------------------------------------------
# controllers: one control step re-derived from the module docstring, with its own state


def _mismatched_scenario(kind):
    """Every nominal and model value different between the axes and from 1, so a swapped or
    dropped term shows (model friction and gravity included)."""
    return make_scenario(
        controller__kind=kind, master__nominal_mass=0.61, replica__nominal_mass=0.13,
        master__nominal_force_constant=21.0, replica__nominal_force_constant=9.3,
        master__model_viscous_friction=0.8, master__model_coulomb_friction=0.05,
        replica__model_viscous_friction=0.3, replica__model_coulomb_friction=0.02,
        replica__model_gravity_force=0.47, observer__dob_cutoff=400.0, observer__rfob_cutoff=150.0,
        observer__velocity_cutoff=600.0, master__current_limit=4.0, replica__current_limit=3.0).data


def _reference_controller(d, counts_m, counts_r):
    """The controller of controllers.py's docstring, step by step, in plain scalars.

    Tustin coefficients from the bilinear transform s = (2/T)(z - 1)/(z + 1) of
    g/(s + g) and g s/(s + g); the SBC inverse from its closed form
    S2^-1 = [[alpha, beta], [gamma, -1]] / mu, mu = alpha + beta gamma.
    Returns an (n, 12) array in the order of controllers.OUTPUT_NAMES.
    """
    T = d["control_period"]
    m, r, o, c = d["master"], d["replica"], d["observer"], d["controller"]

    def lp(g):
        return (2 - g * T) / (2 + g * T), g * T / (2 + g * T)

    def pd(g):
        return (2 - g * T) / (2 + g * T), 2 * g / (2 + g * T)

    pa, pc = pd(o["velocity_cutoff"])
    gd, gr = o["dob_cutoff"], o["rfob_cutoff"]
    (da, db), (ra, rb) = lp(gd), lp(gr)
    mm, mr, km, kr = m["nominal_mass"], r["nominal_mass"], m["nominal_force_constant"], r["nominal_force_constant"]
    gamma = mr / mm
    sx, beta = c["position_scale"], c["force_scale"]
    alpha = sx * gamma if c["kind"] == "sbc" else sx
    mu = alpha + beta * gamma
    xm0 = xr0 = vm = vr = im = ir = 0.0
    obs = {name: [0.0, 0.0] for name in ("dm", "rm", "dr", "rr")}  # (y, u) of each filter

    def observe(name, a, b, i_prev, v, mass, kf, g, ferr):
        y_prev, u_prev = obs[name]
        u = kf * i_prev + mass * g * v - ferr
        y = a * y_prev + b * (u + u_prev)
        obs[name] = [y, u]
        return y - mass * g * v

    out = []
    for cm, cr in zip(counts_m, counts_r):
        xm = cm * m["encoder_resolution"]
        th = cr * r["encoder_resolution"]
        xr = r["arm_radius"] * th
        vm = pa * vm + pc * (xm - xm0)
        vr = pa * vr + pc * (xr - xr0)
        xm0, xr0 = xm, xr
        fdm = observe("dm", da, db, im, vm, mm, km, gd, 0.0)
        fdr = observe("dr", da, db, ir, vr, mr, kr, gd, 0.0)
        ferr_m = m["model_viscous_friction"] * vm + m["model_coulomb_friction"] * math.tanh(vm / 1e-4)
        ferr_r = (r["model_viscous_friction"] * vr + r["model_coulomb_friction"] * math.tanh(vr / 1e-4)
                  - r["model_gravity_force"] * math.cos(th))
        fm = observe("rm", ra, rb, im, vm, mm, km, gr, ferr_m)
        fr = observe("rr", ra, rb, ir, vr, mr, kr, gr, ferr_r)
        if c["kind"] == "sbc":
            ac = -c["cf"] * (fm + beta * fr)
            ad = -(c["kp"] * (gamma * xm - alpha * xr) + c["kd"] * (gamma * vm - alpha * vr))
            am, ar = (alpha * ac + beta * ad) / mu, (gamma * ac - ad) / mu
        else:
            ar = c["cf"] * (c["replica_force_reference"] - fr)
            if c["kind"] == "force":
                am = c["cf"] * (-beta * fr - fm)
            else:
                am = c["kp"] * (alpha * xr - xm) + c["kd"] * (alpha * vr - vm)
        im = min(max((mm * am + fdm) / km, -m["current_limit"]), m["current_limit"])
        ir = min(max((mr * ar + fdr) / kr, -r["current_limit"]), r["current_limit"])
        out.append((xm, xr, vm, vr, fdm, fdr, fm, fr, am, ar, im, ir))
    return np.array(out)


@pytest.mark.parametrize("kind", ["sbc", "force", "position"])
def test_controller_step_matches_the_documented_controller(kind):
    """controller_step over 600 periods of random encoder motion vs the re-derivation.

    Counts: the replica around 0.3 rad, the master near s_x x_r, and a seeded random walk of up
    to 3 counts per period (up to 9 mm/s on the master, 1 count, 9 mm/s, on the replica tip: the
    Coulomb term both saturated and not); cos theta != 1; so every term and the current limits
    are exercised. Both compute the same sums in nearly the same order; the filters are stable
    (|a| < 1) and remember rounding for about 1 / (1 - a) ~ 2 / (g T) < 400 steps, so the two
    differ by at most ~400 * 8 eps = 7e-13 of each signal's scale: checked to 1e-10.
    """
    d = _mismatched_scenario(kind)
    p = ctl.make_params(d)
    rng = np.random.default_rng(7)
    n = 600
    c_r0 = round(0.3 / d["replica"]["encoder_resolution"])
    c_m0 = round(3.0 * d["replica"]["arm_radius"] * 0.3 / d["master"]["encoder_resolution"])  # x_m = s_x x_r
    counts_m = (c_m0 + np.cumsum(rng.integers(-3, 4, n))).astype(float)
    counts_r = (c_r0 + np.cumsum(rng.integers(-1, 2, n))).astype(float)
    cs, co = ctl.initial_state(p), np.zeros(ctl.CO_SIZE)
    got = np.empty((n, ctl.CO_SIZE))
    for k in range(n):
        ctl.controller_step(p, cs, k, counts_m[k], counts_r[k], co)
        got[k] = co
    want = _reference_controller(d, counts_m, counts_r)
    scale = np.max(np.abs(want), axis=0)
    assert np.all(scale > 0)
    for j, name in enumerate(ctl.OUTPUT_NAMES):
        np.testing.assert_allclose(got[:, j], want[:, j], rtol=0, atol=1e-10 * scale[j], err_msg=name)
    # The currents were clipped at the limits at some step (the start-up velocity jump) and not at others.
    for j, lim in ((ctl.CO_I_M, d["master"]["current_limit"]), (ctl.CO_I_R, d["replica"]["current_limit"])):
        assert np.any(np.abs(got[:, j]) == lim) and np.any(np.abs(got[:, j]) < lim)


def test_current_limit_clips_both_signs():
    assert axis.clip(7.0, 5.0) == 5.0 and axis.clip(-7.0, 5.0) == -5.0 and axis.clip(-4.0, 5.0) == -4.0


def test_controller_state_slots_are_distinct_and_fill_the_state():
    """Each axis filter owns two slots, position/velocity/current one each, none shared; the controller's
    state is one array per block."""
    slots = [axis.AX_X, axis.AX_V, axis.AX_I]
    for base in (axis.AX_DOB, axis.AX_RFOB):
        slots += [base, base + 1]
    assert sorted(slots) == list(range(axis.AX_SIZE))
    cs = ctl.initial_state(ctl.make_params(_mismatched_scenario("sbc")))
    arrays = cs[:ctl.CS_CHAN_MR] + cs[ctl.CS_CHAN_MR] + cs[ctl.CS_CHAN_RM]  # the chains: a tuple of arrays each
    assert len(cs) == ctl.CS_SIZE and len({id(a) for a in arrays}) == len(arrays)
    assert cs[ctl.CS_AXIS_M].shape == cs[ctl.CS_AXIS_R].shape == (axis.AX_SIZE,)


def test_sbc_params_hold_the_exact_inverse_rows():
    cp = ctl.make_params(_mismatched_scenario("sbc"))
    p = cp.law_m
    mu = p.alpha + p.beta * p.gamma
    np.testing.assert_allclose([p.rc, p.rd, cp.law_r.rc, cp.law_r.rd],
                               [p.alpha / mu, p.beta / mu, p.gamma / mu, -1.0 / mu], rtol=1e-14)


# --------------------------------------------------------------------------------------------
# plant: the analytic contact forces against an independent route

R_TIP, AMP, LAM, PHASE = 0.5e-3, 0.3e-3, 10e-3, 0.4
K_C, C_C, RADIUS, PIVOT_Z = 3e6, 150.0, 0.05, 0.02
K = 2 * math.pi / LAM
OP = OperatorParams(impedance=1, force=2.4, ramp_time=0.5, stiffness=300.0, damping=5.0, mean_gain=1e-5)


def _pp(analytic=1, surface_z=0.004):
    return plt.PlantParams(analytic=analytic, radius=RADIUS, pivot_z=PIVOT_Z, surface_z=surface_z, tip_radius=R_TIP,
                           surface=sine(AMP, K, PHASE), k_c=K_C, c_c=C_C, servo_damping=1300.0)


def _tip(th, x_p, sz):
    """Tip centre in the profile's (u, z) plane, z above the mean level sz: u = -x_p (the tip
    is fixed in x, the platform moves), z from the hinge geometry of plant.py."""
    return -x_p, PIVOT_Z - RADIUS * math.sin(th) - sz


def _closest(cu, cz):
    """Closest profile point by bracketing the stationarity condition (brentq, not Newton)."""
    def g(u):
        h = AMP * math.sin(K * u + PHASE)
        return (u - cu) + (h - cz) * AMP * K * math.cos(K * u + PHASE)
    u = brentq(g, cu - R_TIP, cu + R_TIP, xtol=1e-18, rtol=4 * EPS)
    return u, AMP * math.sin(K * u + PHASE)


def _penetration(th, x_p, sz):
    cu, cz = _tip(th, x_p, sz)
    u, h = _closest(cu, cz)
    return R_TIP - math.hypot(cu - u, cz - h)


@pytest.mark.parametrize("x_p", [-3.1e-3, 1.7e-3, 6.0e-3])
def test_plant_contact_forces_match_an_independent_route(x_p):
    """The tip pressed 5 um into a slope of the sinusoid, moving: force law, normal, hinge torque,
    platform reaction and the warm-start offset, against brentq geometry and a central
    difference of the penetration along the motion (step 1e-6 s: truncation ~ dt^2 A k^3 v^3
    ~ 1e-14 m/s, rounding ~ 1e-19 m / dt = 1e-13 m/s: fn to 1e-7 N of a few N).
    """
    # The sphere 5 um into the profile right below it at hinge angle 0.3 rad.
    th, thd, xd_p = 0.3, 0.05, -7e-3
    sz = PIVOT_Z - RADIUS * math.sin(th) - (AMP * math.sin(-K * x_p + PHASE) + R_TIP - 5e-6)
    out, ps = np.zeros(plt.PF_SIZE), plt.initial_state()
    plt.plant_forces(_pp(surface_z=sz), OP, 1.0, 0.0, 0.0, th, thd, x_p, xd_p, 0.0, 5e-3, ps, out)
    cu, cz = _tip(th, x_p, sz)
    u, h = _closest(cu, cz)
    d = math.hypot(cu - u, cz - h)
    nu, nz = (cu - u) / d, (cz - h) / d
    dt = 1e-6
    rate = (_penetration(th + thd * dt, x_p + xd_p * dt, sz)
            - _penetration(th - thd * dt, x_p - xd_p * dt, sz)) / (2 * dt)
    fn = K_C * (R_TIP - d) + C_C * rate
    assert R_TIP - d > 4e-6 and abs(nu) > 0.05  # pressed in, on a slope: both normal components count
    assert out[plt.PF_F_CONTACT] == pytest.approx(fn, abs=1e-7)
    # Hinge torque = F . d(tip)/d(theta), the Jacobian by central difference of the geometry.
    e = 1e-7
    dz_dth = (_tip(th + e, x_p, sz)[1] - _tip(th - e, x_p, sz)[1]) / (2 * e)
    assert out[plt.PF_TAU_R] == pytest.approx(fn * nz * dz_dth, rel=1e-8)
    assert out[plt.PF_F_R_TRUE] == pytest.approx(math.cos(th) * fn * nz, rel=1e-8)
    # Platform: drive feed-forward plus the reaction of the force's travel component on the
    # surface (u = -x_p, so a force +F_u on the tip pushes the platform by -F_u along x).
    assert out[plt.PF_Q_P] == pytest.approx(1300.0 * 5e-3 - fn * nu, rel=1e-8)
    # The warm-start state: the closest point's offset from the tip's profile coordinate.
    assert ps[plt.PS_U_OFFSET] == pytest.approx(u - cu, abs=1e-12)


def test_plant_without_analytic_contact_applies_no_contact_force():
    """The MuJoCo route: hand force and drive feed-forward only, contact outputs zero."""
    out, ps = np.full(plt.PF_SIZE, 7.0), plt.initial_state()
    plt.plant_forces(_pp(analytic=0, surface_z=PIVOT_Z - 0.1), OP, 1.0, 1e-3, 2e-3, 0.3, 0.1, 2e-3, 5e-3, 0.0,
                     5e-3, ps, out)
    assert out[plt.PF_TAU_R] == 0.0 and out[plt.PF_F_CONTACT] == 0.0 and out[plt.PF_F_R_TRUE] == 0.0
    assert out[plt.PF_Q_P] == 1300.0 * 5e-3
    assert out[plt.PF_F_H] == pytest.approx(2.4 - 300.0 * 1e-3 - 5.0 * 2e-3, rel=1e-14)


def test_surface_under_tip_is_the_profile_at_minus_the_platform_position():
    for x_p in (-2e-3, 1e-3, 4.2e-3):
        assert plt.surface_under_tip(_pp(), x_p) == pytest.approx(AMP * math.sin(-K * x_p + PHASE), rel=1e-13)


def test_plant_params_from_the_scenario():
    """Wavenumber 2 pi / lambda; the analytic flag set only for the analytic model; a flat
    surface has zero amplitude whatever amplitude is configured."""
    sc = make_scenario(surface__wavelength=4e-3, surface__phase=0.25)
    info = type("Info", (), dict(arm_radius=0.05, pivot_z=0.02, surface_z=0.0, tip_radius=0.5e-3))
    pp = plt.make_params(sc.data, info)
    # the kernel's surface data: A, k, phi of its one term
    assert list(pp.surface.data) == [0.3e-3, pytest.approx(2 * math.pi / 4e-3, rel=1e-15), 0.25]
    assert pp.analytic == 1 and pp.surface.crest == 0.3e-3
    flat = plt.make_params(make_scenario(surface__kind="flat").data, info)
    assert flat.surface.data[0] == 0.0 and len(flat.surface.data) == 3
    mj = plt.make_params(make_scenario(contact__model="mujoco").data, info)
    assert mj.analytic == 0


# --------------------------------------------------------------------------------------------
# contact: the branches of sphere_contact and closest_point


def test_sphere_sunk_below_the_surface_is_pushed_out_not_in():
    """Flat profile, centre 0.2 R below it: the sphere is in by R + 0.2 R and the normal is +z
    (the centre-to-curve direction flipped); exact arithmetic on one flop each."""
    R = 0.5e-3
    fn, nu, nz, pen, u = sphere_contact(1e-3, -0.2 * R, 0.0, 0.0, R, sine(0.0, K, 0.0), 3e6, 0.0, 1e-3)
    assert pen == pytest.approx(1.2 * R, rel=1e-15) and (nu, nz) == (0.0, 1.0) and u == 1e-3
    assert fn == pytest.approx(3e6 * 1.2 * R, rel=1e-15)


def test_centre_exactly_on_the_curve_uses_the_curve_normal():
    """d = 0 (centre on the profile, Newton converged at u = cu in one step): the outward
    normal is the curve's, (-h', 1) / sqrt(1 + h'^2), and the penetration is R."""
    R, cu = 0.5e-3, 0.7e-3
    cz = AMP * math.sin(K * cu + PHASE)
    hp = AMP * K * math.cos(K * cu + PHASE)
    fn, nu, nz, pen, u = sphere_contact(cu, cz, 0.0, 0.0, R, sine(AMP, K, PHASE), 3e6, 0.0, cu)
    assert u == cu and pen == R
    assert nu == pytest.approx(-hp / math.sqrt(1 + hp * hp), rel=1e-15)
    assert nz == pytest.approx(1 / math.sqrt(1 + hp * hp), rel=1e-15)
    assert abs(hp) > 0.1  # on a slope, so the normal is not trivially +z


@pytest.mark.parametrize("rate", [-1e-3, -3e-3, -3.0])
def test_contact_is_never_adhesive(rate):
    """delta = 1e-7 m on a flat surface, d(delta)/dt = -v_z: k delta + c d(delta)/dt is 0.15 N,
    -0.15 N, -450 N; a negative one (a fast separation) gives no force, never a pull.
    delta = R - (R - 1e-7) carries 1e-12 relative rounding."""
    R = 0.5e-3
    fn, _, _, pen, _ = sphere_contact(0.0, R - 1e-7, 0.0, -rate, R, sine(0.0, K, 0.0), 3e6, 150.0, 0.0)
    want = 3e6 * 1e-7 + 150.0 * rate
    assert pen == pytest.approx(1e-7, rel=1e-9)
    if want > 0:
        assert fn == pytest.approx(want, rel=1e-9)
    else:
        assert fn == 0.0


def test_sphere_above_every_crest_returns_the_documented_no_contact_values():
    """Centre higher than R + |A|: (0, 0, 1, -clearance, cu), no search."""
    R, cu = 0.5e-3, 1.3e-3
    for gap in (1e-9, 1e-6, 0.5, 2.0):
        cz = R + AMP + gap
        out = sphere_contact(cu, cz, 0.0, 0.0, R, sine(AMP, K, PHASE), 3e6, 150.0, cu + 1e-4)
        assert out[:3] == (0.0, 0.0, 1.0) and out[4] == cu
        assert out[3] == pytest.approx(-gap, rel=1e-6, abs=1e-18)


def test_closest_point_recovers_from_a_warm_start_on_a_distance_maximum():
    """Touching a crest (1 um in), the search started half a wavelength away in the trough,
    where the centre is more than 1 / (A k^2) above the profile: there the squared distance is
    concave (Newton's g' < 0), and the search must fall back on the scan and still find the
    crest contact the cold start finds (brentq reference)."""
    lam = 3e-3
    k = 2 * math.pi / lam
    R = 0.5e-3
    crest = lam / 4
    for cu in (crest - 0.1e-3, crest, crest + 0.15e-3):
        cz = AMP * math.sin(k * cu) + R - 1e-6
        assert cz - (-AMP) > 1 / (AMP * k * k)  # concave at the trough: the warm start fails
        def g(u):
            return (u - cu) + (AMP * math.sin(k * u) - cz) * AMP * k * math.cos(k * u)
        u_ref = brentq(g, cu - R, cu + R, xtol=1e-18, rtol=4 * EPS)
        for start in (cu, cu + lam / 2, cu - lam / 2):
            u, h, _ = closest_point(cu, cz, sine(AMP, k, 0.0), start, R)
            assert u == pytest.approx(u_ref, abs=1e-12), (cu, start)
            assert h == pytest.approx(AMP * math.sin(k * u_ref), abs=1e-12)


@pytest.mark.parametrize("cu", [-0.3e-3, 3.5e-3])
def test_sphere_sunk_below_a_slope_is_pushed_out_along_the_outward_normal(cu):
    """Centre 0.2 R below a sloped part of the profile: penetration R + d and the outward curve
    normal at the closest point (brentq reference), whose travel component is nonzero.
    Newton stops within NEWTON_TOL = 1e-13 m of u*: the normal to 1e-13 / d = 1e-9, checked to 1e-8."""
    R = 0.5e-3
    cz = AMP * math.sin(K * cu + PHASE) - 0.2 * R

    def g(u):
        return (u - cu) + (AMP * math.sin(K * u + PHASE) - cz) * AMP * K * math.cos(K * u + PHASE)
    u_ref = brentq(g, cu - R, cu + R, xtol=1e-18, rtol=4 * EPS)
    h, hp = AMP * math.sin(K * u_ref + PHASE), AMP * K * math.cos(K * u_ref + PHASE)
    d = math.hypot(cu - u_ref, cz - h)
    fn, nu, nz, pen, u = sphere_contact(cu, cz, 0.0, 0.0, R, sine(AMP, K, PHASE), 3e6, 0.0, cu)
    assert u == pytest.approx(u_ref, abs=1e-12)
    assert pen == pytest.approx(R + d, abs=1e-12)
    assert abs(hp) > 0.05
    assert nu == pytest.approx(-hp / math.sqrt(1 + hp * hp), abs=1e-8)
    assert nz == pytest.approx(1 / math.sqrt(1 + hp * hp), abs=1e-8)


@pytest.mark.parametrize("gap", [1e-9, 1e-6, 0.1e-3])
def test_sphere_apart_feels_no_force_even_approaching_fast(gap):
    """Centre over a trough, below R + |A| (so the closest point is searched) but `gap` clear of
    the profile, approaching at 1 m/s: k delta + c d(delta)/dt would be +150 N, yet there is no
    contact, so no force; the penetration is minus the gap (brentq reference to 1e-12 m)."""
    R, cu = 0.5e-3, (1.5 * math.pi - PHASE) / K  # a trough: h(cu) = -A
    cz = -AMP + R + gap
    assert cz - R - AMP < 0  # not ruled out by the crest clearance
    fn, _, _, pen, _ = sphere_contact(cu, cz, 0.0, -1.0, R, sine(AMP, K, PHASE), 3e6, 150.0, cu)
    assert fn == 0.0
    assert pen == pytest.approx(-gap, abs=1e-12)


def test_sensor_contact_reads_the_force_on_the_tip_after_the_found_flag():
    """MuJoCo route: sensordata[adr] is `found`, [adr+1 .. adr+3] the force exerted by the tip
    on the surface (world frame); the force on the tip is its negative. Read at adr = 2 of a
    longer array so a neighbouring sensor's values cannot stand in."""
    th = 0.2
    sd = np.array([5.0, -6.0, 1.0, 0.3, -0.4, -1.2, 7.0, 8.0])
    fn, f_r = plt.sensor_contact(sd, 2, th)
    assert fn == pytest.approx(math.sqrt(0.3**2 + 0.4**2 + 1.2**2), rel=1e-15)
    assert f_r == pytest.approx(math.cos(th) * 1.2, rel=1e-15)
