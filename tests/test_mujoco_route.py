"""The mujoco contact route: its contact parameters, its compliance, and its agreement with the analytic route
for every surface kind (docs/contact-routes.md).

To add a kind: append a `KindCase` to KIND_SCENARIOS (its scenario overrides; `register` for a kind the test
registers itself). The agreement bound is derived from the lowered Surface and the two runs' logs, so nothing
else needs to change for a HARMONICS kind; a TABULATED kind needs `curvature` and `slope` (below) for its table.
"""
from __future__ import annotations

import math
from typing import Callable, NamedTuple, Optional

import mujoco
import numpy as np
import pytest

from conftest import make_scenario
from hapamp_sim import api
from hapamp_sim.blocks import model as model_mod
from hapamp_sim.blocks import surface as surf

START, SETTLE = 0.5, 1.0  # s: platform start and settling before the compared window


class KindCase(NamedTuple):
    """One kind's agreement run: id, scenario overrides (dotted keys), an optional registration
    (a context manager factory for a kind the test adds), and the run's duration (s; None: the
    shortest the scenario accepts, start + settle + 2 periods, at least 3 s)."""

    id: str
    overrides: dict
    register: Optional[Callable] = None
    duration: Optional[float] = None


STANDIN_MULTISINE = "multisine_standin"


class _standin_multisine:
    """A two-term multisine registered for the test (the `multisine` kind comes with another branch):
    A sin(k u) + A/3 sin(4 k u + 0.5), through surface.harmonics like the real one."""

    def __enter__(self):
        @surf.kind(STANDIN_MULTISINE, requires=("surface.amplitude", "surface.wavelength"))
        def _lower(d):
            s = d["surface"]
            return surf.harmonics([s["amplitude"], s["amplitude"] / 3.0],
                                  [s["wavelength"], s["wavelength"] / 4.0], [0.0, 0.5])
        return self

    def __exit__(self, *exc):
        surf.unregister(STANDIN_MULTISINE)


KIND_SCENARIOS = [
    KindCase("flat", {"surface.kind": "flat"}),
    KindCase("sinusoid", {}),  # the paper's surface 1: A = 0.3 mm, lambda = 10 mm
    KindCase("sinusoid_5mm", {"surface.wavelength": 5e-3}),  # surface 2's wavelength: 4x the faceting
    KindCase("multisine", {"surface.kind": STANDIN_MULTISINE, "surface.amplitude": 0.2e-3},
             register=_standin_multisine),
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


# --------------------------------------------------------------------------- route agreement per kind

def _slope_curvature(sp):
    """(max |h'|, max |h''|) bounds of a lowered surface (HARMONICS: sum A k, sum A k^2)."""
    if sp.kind == surf.HARMONICS:
        slope = sum(abs(a) * k for a, k in zip(sp.amplitudes, sp.wavenumbers))
        return slope, surf.curvature_bound(sp)
    raise NotImplementedError("a tabulated kind: max |h'| and |h''| of its table")


def agreement_bound(sp, dx, f_max, k_analytic, k_mujoco, dxp_max, relief):
    """Bound (m) on |x_r(analytic) - x_r(mujoco)| while both tips ride the surface (test docstring below)."""
    slope, curv = _slope_curvature(sp)
    e_geom = 2.0 * dx * dx * curv / 8.0
    e_pen = 1.02 * max(f_max / k_analytic, f_max / k_mujoco) * math.sqrt(1.0 + slope * slope)
    e_plat = slope * dxp_max
    e_f32 = relief * 2.0 ** -23
    return e_geom + e_pen + e_plat + e_f32


@pytest.mark.parametrize("case", KIND_SCENARIOS, ids=[c.id for c in KIND_SCENARIOS])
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

    The mean difference is also checked against F/k: that is the route's constant offset (the analytic
    compliance), which the averaged solref of the old model (0.01 s) turned into -1.6 um.
    """
    ctx = case.register() if case.register else None
    if ctx:
        ctx.__enter__()
    try:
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
        _, m, info = model_mod.build(sc)
    finally:
        if ctx:
            ctx.__exit__(None, None, None)
    a, mj = runs["analytic"], runs["mujoco"]
    np.testing.assert_array_equal(a.t, mj.t)
    w = a.t >= START + SETTLE
    assert np.all(a["f_contact"][w] > 0) and np.all(mj["f_contact"][w] > 0)  # both ride the surface throughout
    diff = a["x_r"][w] - mj["x_r"][w]
    f_max = max(a["f_contact"][w].max(), mj["f_contact"][w].max())
    k = probe["contact.stiffness"]
    k_mj = model_mod.contact_stiffness(m, info)
    dxp = np.abs(a["x_platform"][w] - mj["x_platform"][w]).max()
    _, relief = surf.hfield_range(sp)
    bound = agreement_bound(sp, info.hfield_dx, f_max, k, k_mj, dxp, relief)
    assert np.abs(diff).max() <= bound, (np.abs(diff).max(), bound)
    # The offset: mean(diff) = mean(F)/k (analytic compliance) - MuJoCo's (sub-nm), give or take the
    # faceting, whose mean over whole periods is smaller than its peak; bounded by the same terms.
    slope, curv = _slope_curvature(sp)
    offset = a["f_contact"][w].mean() / k
    assert abs(diff.mean() - offset) <= 2.0 * info.hfield_dx ** 2 * curv / 8.0 + f_max / k_mj \
        + slope * dxp + 0.02 * offset + relief * 2.0 ** -23
    if surf.is_textured(sp):  # the texture was followed, not skipped
        assert np.ptp(a["x_r"][w]) > 1.5 * sp.amplitudes[0]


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
    monkeypatch.setattr(surf, "heights", lambda sp, u: _bumpy(u) if sp.kind == surf.TABULATED
                        else real_heights(sp, u))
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
