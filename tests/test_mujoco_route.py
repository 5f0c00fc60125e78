"""The mujoco contact route: its contact parameters, its compliance, and its agreement with the analytic route
for every surface kind (docs/contact-routes.md).

To add a kind: append a `KindCase` to KIND_SCENARIOS (its scenario overrides, with its hfield spacing). The
agreement bound is derived from the lowered Surface, the built hfield and the two runs' logs, so nothing else
needs to change: HARMONICS from its closed-form slope and curvature, TABULATED from its locus (`locus_error`).
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple, Optional

import mujoco
import numpy as np
import pytest

from conftest import make_scenario
from hapamp_sim import api
from hapamp_sim.blocks import model as model_mod
from hapamp_sim.blocks import locus, surface_description
from hapamp_sim.blocks import surface as surf

START, SETTLE = 0.5, 1.0  # s: platform start and settling before the compared window


class KindCase(NamedTuple):
    """One kind's agreement run: id, scenario overrides (dotted keys) and the run's duration (s; None:
    the shortest the scenario accepts, start + settle + 2 periods, at least 3 s)."""

    id: str
    overrides: dict
    duration: Optional[float] = None


ROOT = Path(__file__).resolve().parent.parent
MEASURED_TRACE = str(ROOT / "scenarios" / "surfaces" / "measured_trace.csv")

# Per-kind hfield spacings (contact.hfield_resolution, m). Each is chosen so that the hfield's locus (the
# piecewise-linear hfield dilated by the tip disc, what MuJoCo's sphere rides) is within about the
# contact's own penetration F / k (0.27 um) of the true locus over the compared window, at a few seconds
# per run; where it cannot be (sharp edges), the bound says so by being large (docs/contact-routes.md,
# `python tools/route_limits.py tabulated` measures the locus error against dx). The bound is computed
# from the table and the built hfield in every case, never from these numbers.
KIND_SCENARIOS = [
    KindCase("flat", {"surface.kind": "flat"}),
    KindCase("sinusoid", {}),  # the paper's surface 1: A = 0.3 mm, lambda = 10 mm
    KindCase("sinusoid_5mm", {"surface.wavelength": 5e-3}),  # surface 2's wavelength: 4x the faceting
    KindCase("multisine", {"surface.kind": "multisine",
                           "surface.components": [{"amplitude": 0.2e-3, "wavelength": 10e-3},
                                                  {"amplitude": 0.2e-3 / 3, "wavelength": 2.5e-3, "phase": 0.5}]}),
    # square and sawtooth: 100 um vertical edges rounded to 40 um; the hfield cannot hold a vertical edge (its
    # chord across one is dx wide), so dx must be well below the edge radius: 5 um, the validation's
    # edge_radius / 8 (46 contacts, ~20 s: slow).
    # At 1 mm/s: at 5 mm/s the tip lands on the foot of each edge (a crease of the locus, slope jump ~0.5)
    # hard enough to bounce off for a step on both routes, and the bound holds only while both ride.
    pytest.param(KindCase("grating_square", {"surface.kind": "grating", "surface.shape": "square",
                                             "surface.amplitude": 50e-6, "surface.wavelength": 1e-3,
                                             "surface.edge_radius": 40e-6, "platform.velocity": 1e-3,
                                             "contact.hfield_resolution": 5e-6}), marks=pytest.mark.slow),
    KindCase("grating_triangle", {"surface.kind": "grating", "surface.shape": "triangle",
                                  "surface.amplitude": 0.1e-3, "surface.wavelength": 4e-3,
                                  "surface.edge_radius": 0.5e-3, "contact.hfield_resolution": 20e-6}),
    pytest.param(KindCase("grating_sawtooth", {"surface.kind": "grating", "surface.shape": "sawtooth",
                                               "surface.amplitude": 50e-6, "surface.wavelength": 1e-3,
                                               "surface.edge_radius": 40e-6, "platform.velocity": 1e-3,
                                               "contact.hfield_resolution": 5e-6}), marks=pytest.mark.slow),
    KindCase("random", {"surface.kind": "random", "surface.rms_height": 2e-6, "surface.hurst": 0.8,
                        "surface.short_cutoff": 0.1e-3, "surface.long_cutoff": 10e-3, "surface.seed": 7,
                        "contact.hfield_resolution": 12.5e-6}),  # the validation's short_cutoff / 8
    KindCase("profile", {"surface.kind": "profile", "surface.file": MEASURED_TRACE,
                         "contact.hfield_resolution": 20e-6}),
    KindCase("sinusoid_overlays", {"surface.roughness.rms_height": 2e-6, "surface.roughness.short_cutoff": 0.1e-3,
                                   "surface.defects": [{"kind": "bump", "position": 8e-3, "width": 2e-3,
                                                        "height": 20e-6},
                                                       {"kind": "scratch", "position": 11e-3, "width": 0.2e-3,
                                                        "height": 5e-6}],
                                   "contact.hfield_resolution": 12.5e-6}),  # roughness short_cutoff / 8
]


# --------------------------------------------------------------------------- contact parameters

@pytest.mark.parametrize("solref", [None, (1e-3, 1.5)])
def test_contact_uses_the_scenario_solref_and_solimp(solref):
    """Every tip contact carries contact.solref_* and CONTACT_SOLIMP exactly: MuJoCo mixes the two geoms'
    values (priority, else the solmix-weighted average), so both geoms must carry them; the tip alone
    with the surface's default 0.02 s gave (2 dt + 0.02) / 2 = 0.010035 s."""
    over = {"contact__model": "mujoco"}
    if solref is not None:
        over.update(contact__solref_timeconst=solref[0], contact__solref_dampratio=solref[1])
    sc = make_scenario(**over)
    want = (sc["contact.solref_timeconst"], sc["contact.solref_dampratio"])
    _, m, info = model_mod.build(sc)
    for g in (info.tip_geom, info.surface_geom):
        assert tuple(m.geom_solref[g]) == want
        assert tuple(m.geom_solimp[g]) == model_mod.CONTACT_SOLIMP
    d = mujoco.MjData(m)
    A, k = 0.3e-3, 2 * math.pi / 10e-3
    for xp in (0.0, -1.3e-3, -2.5e-3, 2.1e-3):  # flank, crest, between samples
        d.qpos[info.qadr_p] = xp
        h = A * math.sin(k * -xp)
        d.qpos[info.qadr_r] = math.asin((info.pivot_z - (info.surface_z + h + info.tip_radius - 2e-6))
                                        / info.arm_radius)
        mujoco.mj_forward(m, d)
        assert d.ncon > 0
        for i in range(d.ncon):
            con = d.contact[i]
            assert {con.geom1, con.geom2} == {info.tip_geom, info.surface_geom}
            assert tuple(con.solref) == want  # exact: 0.5 a + 0.5 a == a
            assert tuple(con.solimp) == model_mod.CONTACT_SOLIMP
        # The solver's reference stiffness and damping are the documented ones of that solref:
        # K = 1 / (d_width^2 tc^2 dr^2), B = 2 / (d_width tc).
        dw = model_mod.CONTACT_SOLIMP[1]
        kbip = d.efc_KBIP[:d.nefc]
        np.testing.assert_allclose(kbip[:, 0], 1.0 / (dw * dw * want[0] ** 2 * want[1] ** 2), rtol=1e-12)
        np.testing.assert_allclose(kbip[:, 1], 2.0 / (dw * want[0]), rtol=1e-12)


def test_mujoco_contact_at_rest_has_the_derived_stiffness():
    """The tip pressed onto the flat hfield by gravity and a motor current, MuJoCo alone, until at rest.
    Each active contact then obeys R f = a_ref (model.contact_stiffness's derivation): f_i = K d_i^2 /
    ((1 - d_i) diagApprox) |r_i|, checked against the solver's own forces; and the penetration is the
    total force over n such contacts, sub-nanometre at solref = 2 dt, where the analytic route's F / k is
    0.3 um (which is why the routes now differ by the analytic compliance alone)."""
    sc = make_scenario(contact__model="mujoco", surface__kind="flat", replica__initial_gap=0.0)
    _, m, info = model_mod.build(sc)
    d = mujoco.MjData(m)
    d.ctrl[info.act_r] = 0.05  # A: about 0.45 N at the tip, plus the arm's gravity
    for _ in range(int(0.05 / m.opt.timestep)):
        mujoco.mj_step(m, d)
    mujoco.mj_forward(m, d)
    assert abs(d.qvel[info.dadr_r]) * info.arm_radius < 1e-9  # at rest
    n = d.nefc
    assert n >= 1
    kd = d.efc_KBIP[:n]
    pos = d.efc_pos[:n]
    f = d.efc_force[:n]
    imp = kd[:, 2]
    diag = (d.efc_diagA if hasattr(d, "efc_diagA") else d.efc_diagApprox)[:n]  # renamed in MuJoCo 3.3
    bodies = m.geom_bodyid[[info.tip_geom, info.surface_geom]]
    np.testing.assert_allclose(diag, m.body_invweight0[bodies, 0].sum(), rtol=1e-12)  # contact_stiffness's diag
    np.testing.assert_allclose(d.efc_R[:n], (1 - imp) / imp * diag, rtol=1e-9)
    active = f > 0
    np.testing.assert_allclose(f[active], kd[active, 0] * imp[active] ** 2 / ((1 - imp[active]) * diag[active])
                               * -pos[active], rtol=1e-6)
    k1 = model_mod.contact_stiffness(m, info)
    assert np.all(kd[active, 0] * imp[active] ** 2 / ((1 - imp[active]) * diag[active]) >= k1 * (1 - 1e-9))
    # Flat: every contact has the same depth; that depth is the total force over n contacts of stiffness k1
    # (d(r) - d0 <= 2 (d_width - d0) (|r| / width)^2 < 1e-10 here).
    total = f[active].sum()
    assert -pos[active].max() == pytest.approx(total / (active.sum() * k1), rel=1e-6)
    assert -pos.min() < 1e-9 < total / sc["contact.stiffness"]


def _profile_distance(m, d, info):
    """Signed distance (m) of the tip sphere from the built hfield, in closed form: the hfield's rows are one
    profile repeated along y, so its surface is that profile's piecewise-linear interpolant extruded along y
    (every prism top in a column is one plane) and the distance is the 2D one, in x-z, of the sphere's centre
    from the polyline of the samples as MuJoCo holds them (float32 elevation times relief), minus the radius."""
    g, tg = info.surface_geom, info.tip_geom
    hid = int(m.geom_dataid[g])
    ncol, adr = int(m.hfield_ncol[hid]), int(m.hfield_adr[hid])
    half, relief = float(m.hfield_size[hid, 0]), float(m.hfield_size[hid, 2])
    ux = d.geom_xpos[g][0] + np.linspace(-half, half, ncol)
    uz = d.geom_xpos[g][2] + m.hfield_data[adr:adr + ncol].astype(np.float64) * relief
    c = d.geom_xpos[tg]
    k = int(np.searchsorted(ux, c[0]))
    reach = int(math.ceil(m.geom_size[tg][0] / info.hfield_dx)) + 2  # every segment the sphere can touch
    lo, hi = max(k - reach, 0), min(k + reach, ncol)
    p0 = np.stack([ux[lo:hi - 1], uz[lo:hi - 1]], 1)
    seg = np.stack([ux[lo + 1:hi], uz[lo + 1:hi]], 1) - p0
    cc = np.array([c[0], c[2]])
    t = np.clip(((cc - p0) * seg).sum(1) / (seg * seg).sum(1), 0.0, 1.0)
    near = p0 + t[:, None] * seg - cc
    j = int(np.argmin(np.hypot(near[:, 0], near[:, 1])))
    return float(np.hypot(*near[j])) - m.geom_size[tg][0], -near[j] / np.hypot(*near[j])


def test_hfield_contact_depth_is_the_true_penetration():
    """The sphere-hfield contacts MuJoCo makes, with the tip pressed 1 nm into the sinusoid (the route's
    penetrations are 0.3-10 nm) at 600 random positions over one wavelength: at least one contact, none deeper
    than the true penetration (`_profile_distance`, closed form), and the deepest equal to it, within 1e-12 m
    (double rounding at 0.1 m coordinates is ~1e-17 m; a contact error of even 1e-12 m is 1/1000 of the depth).
    MuJoCo 4.2.0 fails this: its new hfield seam handling (changelog 4.2.0, Engine 12, commit 4801ad526,
    "projecting internal prism cut-wall ... hits onto exterior faces") reports contacts up to ~45 nm deep where
    the sphere penetrates 1 nm, at ~1.5 % of positions (5 of these 600) near the cells' seams; in a run the
    kick throws the tip off the surface and every textured case of test_routes_agree_on_the_tip_trajectory
    loses contact. 3.17.0 and 4.1.0 pass (excess < 2e-17 m; docs/contact-routes.md)."""
    sc = make_scenario(contact__model="mujoco")
    _, m, info = model_mod.build(sc)
    d = mujoco.MjData(m)
    rng = np.random.default_rng(3)
    pen, tol = 1e-9, 1e-12
    bad = []
    for xp in rng.uniform(-5e-3, 5e-3, 600):  # one 10 mm wavelength under the tip
        d.qpos[:] = 0.0
        d.qpos[info.qadr_p] = xp
        theta = 0.0
        for _ in range(4):  # place the sphere pen deep along the normal (Newton on the hinge angle)
            d.qpos[info.qadr_r] = theta
            mujoco.mj_kinematics(m, d)
            dist, normal = _profile_distance(m, d, info)
            # x_r = r theta moves the tip down (-z) by about r cos(theta) d theta
            theta += (dist + pen) / (info.arm_radius * math.cos(theta) * normal[1])
        d.qpos[info.qadr_r] = theta
        mujoco.mj_forward(m, d)
        true, _ = _profile_distance(m, d, info)
        assert -1.5 * pen < true < -0.5 * pen
        depths = np.array([d.contact[i].dist for i in range(d.ncon)])
        if depths.size == 0 or depths.min() < true - tol or abs(depths.min() - true) > tol:
            bad.append((xp, true, depths.min() if depths.size else None))
    assert not bad, (f"{len(bad)} of 600 positions: contacts deeper or shallower than the true penetration "
                     f"(mujoco {mujoco.__version__}), e.g. (x_p, true, deepest) = {bad[:3]}")


# --------------------------------------------------------------------------- route agreement per kind

def _slope_curvature(sp):
    """(max |h'|, max |h''|) bounds of a HARMONICS surface (sum A k, sum A k^2)."""
    slope = sum(abs(a) * k for a, k in zip(sp.amplitudes, sp.wavenumbers))
    return slope, surf.curvature_bound(sp)


def hfield_profile(m, info):
    """(u, P): the built hfield's sample positions along u (m) and its heights above the mean level (m),
    as MuJoCo holds them: the float32 elevations (0..1) times the relief, from the geom's level (at
    qpos = 0 a world x is the profile coordinate u)."""
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    g = info.surface_geom
    hid = int(m.geom_dataid[g])
    ncol, adr = int(m.hfield_ncol[hid]), int(m.hfield_adr[hid])
    half, relief = float(m.hfield_size[hid, 0]), float(m.hfield_size[hid, 2])
    u = d.geom_xpos[g][0] + np.linspace(-half, half, ncol)
    return u, (d.geom_xpos[g][2] - info.surface_z) + m.hfield_data[adr:adr + ncol].astype(np.float64) * relief


def locus_error(sp, m, info, u_lo, u_hi, fine=8):
    """(e_geom, slope, relief) of a TABULATED surface over the tip's range [u_lo, u_hi] (m).

    The analytic tip centre rides the table's locus L (the true profile dilated by the tip disc, C1
    lookup within sp.lookup_error); MuJoCo's sphere rides the dilation of the hfield's piecewise-linear
    interpolant P. Both are computed here: P resampled at delta = dx / fine (exact: P is linear between
    its samples) and dilated over those points (envelope.dilate), which is below the dilation of the
    segments by at most the sagitta R - sqrt(R^2 - (l / 2)^2) of a chord l = delta sqrt(1 + max|P'|^2).
    e_geom = max |L_hfield - L| + that sagitta + lookup_error. slope: max |L'| of either locus (their
    normals tilt the penetration and the platform's yield); relief: ptp of L over the range."""
    radius = sp.tab_radius
    uh, ph = hfield_profile(m, info)
    dx = info.hfield_dx
    delta = dx / fine
    uf = np.arange(u_lo - radius - 2 * dx, u_hi + radius + 2 * dx, delta)
    pf = np.interp(uf, uh, ph)
    l_mj, _ = locus.dilate(pf, delta, radius, False)
    l_true, lp_true = surf.table_heights(sp, uf, 2)
    inside = (uf >= u_lo) & (uf <= u_hi)
    chord = delta * math.sqrt(1.0 + float(np.max(np.abs(np.diff(pf)))) ** 2 / delta ** 2)
    sag = radius - math.sqrt(radius * radius - 0.25 * chord * chord)
    e_geom = float(np.max(np.abs(l_mj - l_true)[inside])) + sag + sp.lookup_error
    slope = max(float(np.max(np.abs(lp_true[inside]))), float(np.max(np.abs(np.gradient(l_mj, delta)[inside]))))
    return e_geom, slope, float(np.ptp(l_true[inside]))


def agreement_bound(e_geom, slope, f_max, k_analytic, k_mujoco, dxp_max, relief):
    """Bound (m) on |x_r(analytic) - x_r(mujoco)| while both tips ride the surface (test docstring below)."""
    e_pen = 1.02 * max(f_max / k_analytic, f_max / k_mujoco) * math.sqrt(1.0 + slope * slope)
    e_plat = slope * dxp_max
    e_f32 = relief * 2.0 ** -23
    return e_geom + e_pen + e_plat + e_f32


def _case_id(c):
    return (c.values[0] if hasattr(c, "values") else c).id


@pytest.mark.parametrize("case", KIND_SCENARIOS, ids=_case_id)
def test_routes_agree_on_the_tip_trajectory(case):
    """Same SBC run on both routes; the tip trajectories x_r (= r theta: the tip's height, + down) agree within

        e_geom + e_pen + e_plat + e_f32, where

    - e_geom = 2 dx^2 max|h''| / 8: MuJoCo collides the sphere with the triangulated hfield, the
      piecewise-linear interpolant of h at spacing dx, which is within dx^2 max|h''| / 8 of h (the chord
      error); the samples are stretched to the hfield's elevation range by at most that much again
      (surface.hfield_samples: one term keeps the range +-A its samples miss by <= A k^2 dx^2 / 8). The tip
      centre's locus (the profile dilated by the tip disc) moves by no more than the profile does.
    - e_pen = max(F/k, F/k_mj) sec(phi): each route's tip sits below the profile by its own penetration,
      the analytic delta = (F - c delta') / k and MuJoCo's F / (n k_mj) <= F / k_mj
      (model.contact_stiffness, n >= 1 contacts), both >= 0, so their difference is at most the larger;
      a normal penetration is 1 / cos(phi) <= sqrt(1 + max h'^2) as high. F = the largest contact force
      either route logged in the window; the factor 1.02 is the damper's share c delta' / F it leaves out
      (c / k = 50 us times the force's rate of change: under 1 % in these runs).
    - e_plat = max|h'| max|x_p,a - x_p,m|: the servoed platform yields to the contact's horizontal force,
      differently on the two routes; its logged position difference moves the point under the tip.
    - e_f32 = relief 2^-23: the hfield stores its elevations as float32.

    For a TABULATED surface (grating, random, profile, any overlay) e_geom is instead the locus difference
    computed by `locus_error` from the table and the built hfield over the window's range of u: the
    analytic tip rides the exact locus (the profile dilated by the tip disc), MuJoCo's sphere the dilation
    of the hfield's piecewise-linear interpolant; slope is the loci's max |L'|. Where the hfield cannot
    resolve an edge (a chord dx wide across a vertical side), this e_geom is large and the bound says so.

    The mean difference is also checked against F/k: that is the route's constant offset (the analytic
    compliance), which the averaged solref of the old model (0.01 s) turned into -1.6 um.
    """
    over = {k.replace(".", "__"): v for k, v in case.overrides.items()}
    probe = make_scenario(**over)
    sp = surf.params(probe.data)
    v = probe["platform.velocity"]
    if case.duration:
        dur = case.duration
    elif surf.is_textured(sp):
        dur = max(3.0, START + SETTLE + 2.0 * sp.period / v + 0.1)
    else:
        dur = 3.0
    runs = {}
    for route in ("analytic", "mujoco"):
        sc = make_scenario(**over, duration=dur, contact__model=route, platform__start="time",
                           platform__start_time=START, analysis__settle_time=SETTLE)
        runs[route], _ = api.simulate_scenario(sc)
    sp = surf.params(sc.data)  # the run's own lowering (a table covers the run's travel)
    _, m, info = model_mod.build(sc)
    a, mj = runs["analytic"], runs["mujoco"]
    np.testing.assert_array_equal(a.t, mj.t)
    w = a.t >= START + SETTLE
    assert np.all(a["f_contact"][w] > 0) and np.all(mj["f_contact"][w] > 0)  # both ride the surface throughout
    diff = a["x_r"][w] - mj["x_r"][w]
    f_max = max(a["f_contact"][w].max(), mj["f_contact"][w].max())
    k = probe["contact.stiffness"]
    k_mj = model_mod.contact_stiffness(m, info)
    dxp = np.abs(a["x_platform"][w] - mj["x_platform"][w]).max()
    if sp.kind == surf.HARMONICS:
        slope, curv = _slope_curvature(sp)
        e_geom = 2.0 * info.hfield_dx ** 2 * curv / 8.0
        followed = 1.5 * sp.amplitudes[0]
    else:
        xp = np.concatenate([a["x_platform"][w], mj["x_platform"][w]])
        e_geom, slope, locus_relief = locus_error(sp, m, info, -xp.max(), -xp.min())
        followed = 0.5 * locus_relief
    _, relief = surf.hfield_range(sp)
    bound = agreement_bound(e_geom, slope, f_max, k, k_mj, dxp, relief)
    print(f"{case.id}: max|diff| {np.abs(diff).max() * 1e6:.3f} um, bound {bound * 1e6:.3f} um "
          f"(e_geom {e_geom * 1e6:.3f} um, dx {info.hfield_dx * 1e6:.3g} um)")  # shown with pytest -s
    assert np.abs(diff).max() <= bound, (np.abs(diff).max(), bound)
    # The offset: mean(diff) = mean(F)/k (analytic compliance) - MuJoCo's (sub-nm), give or take the
    # faceting, whose mean over whole periods is smaller than its peak; bounded by the same terms.
    offset = a["f_contact"][w].mean() / k
    assert abs(diff.mean() - offset) <= e_geom + f_max / k_mj + slope * dxp + 0.02 * offset + relief * 2.0 ** -23
    if surf.is_textured(sp) or sp.kind == surf.TABULATED:  # the texture was followed, not skipped
        assert np.ptp(a["x_r"][w]) > followed


# --------------------------------------------------------------------------- the hfield of any profile

def _bumpy(u):
    """A stand-in profile (m): a 20 um raised-cosine bump 2 mm wide at u = -6 mm (a crest) on a 50 um, 8 mm sine."""
    u = np.asarray(u, dtype=float)
    bump = np.where(np.abs(u + 6e-3) < 1e-3, 10e-6 * (1 + np.cos(np.pi * (u + 6e-3) / 1e-3)), 0.0)
    return 50e-6 * np.sin(2 * np.pi * u / 8e-3) + bump


def test_hfield_of_a_tabulated_surface(monkeypatch):
    """model.py builds the hfield of a TABULATED surface from surface.heights / hfield_samples / margin
    alone (the tab branch supplies the real table and heights; a stand-in here). Ray casts onto the hfield
    against the true profile: within the chord error dx^2 max|h''| / 8, max|h''| <= 50 um (2 pi / 8 mm)^2
    + 10 um (pi / 1 mm)^2 (the two terms' peak curvatures; no stretch: the samples span their own range),
    plus float32 storage; the tip starts initial_gap above the profile under it."""
    name = "tabulated_standin"

    @surf.kind(name)
    def _lower(d):
        return surf.Surface(kind=surf.TABULATED, amplitudes=(), wavelengths=(), wavenumbers=(), phases=(),
                            table=(), tab_u0=-0.03, tab_du=1e-5, tab_period=0.0, crest=70e-6, trough=-50e-6,
                            period=math.nan, margin=surf.SURFACE_MARGIN)

    real_heights = surf.heights

    def stand_in(sp, u):
        return _bumpy(u) if sp.kind == surf.TABULATED else real_heights(sp, u)
    for owner in (surf, surface_description):  # the facade model.py asks, and hfield_samples' own module
        monkeypatch.setattr(owner, "heights", stand_in)
    try:
        sc = make_scenario(contact__model="mujoco")
        d = {k: (dict(v) if isinstance(v, dict) else v) for k, v in sc.data.items()}
        d["surface"] = {**d["surface"], "kind": name}
        _, m, info = model_mod.build(d)
    finally:
        surf.unregister(name)
    assert info.pivot_z - info.tip_radius - (info.surface_z + _bumpy(0.0)) == pytest.approx(
        sc["replica.initial_gap"], abs=1e-15)
    data = mujoco.MjData(m)
    mujoco.mj_forward(m, data)
    dx = info.hfield_dx
    curv = 50e-6 * (2 * np.pi / 8e-3) ** 2 + 10e-6 * (np.pi / 1e-3) ** 2
    bound = dx * dx * curv / 8 + 120e-6 * 2.0 ** -23 + 1e-12
    geomid = np.zeros(1, dtype=np.int32)
    arm = m.body("replica/arm").id
    us = np.arange(-0.025, 0.004, 0.37e-4)  # off the sample grid too
    z = np.empty_like(us)
    for i, u in enumerate(us):
        dist = mujoco.mj_ray(m, data, np.array([u, 1.3e-3, 0.2]), np.array([0.0, 0.0, -1.0]), None, 1, arm,
                             geomid)
        assert geomid[0] == info.surface_geom
        z[i] = 0.2 - dist - info.surface_z
    err = np.abs(z - _bumpy(us))
    assert err.max() <= bound
    assert err.max() > 0.05 * bound  # faceted between the samples: the rays did not only hit sample points
    assert z.max() > 60e-6  # the bump's crest is there (sine 50 um + bump 20 um at u = -6 mm)
