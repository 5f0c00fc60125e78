"""The TABULATED surface (surface.tabulated, the kernel's Hermite branch, contact's O(1) locus branch).

Test surfaces are stand-in kinds registered here (the real tabulated kinds come from surface_kinds.py):
`tabsine` lowers a sinusoid's samples through tabulated(), so the tabulated route can be held against the
harmonic (Newton) route on the same profile; `tabgroove` is a square grating whose narrow troughs the
tip bridges (creases in the locus). Error bounds: docs/envelope.md.
"""
from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from conftest import make_scenario
from hapamp_sim.blocks import locus
from hapamp_sim.blocks import surface
from hapamp_sim.blocks.contact import sphere_contact
from hapamp_sim.config.scenario import ScenarioError

R = 0.5e-3
K_C, C_C = 3e6, 150.0


@functools.lru_cache(maxsize=8)
def _tabsine_surface(amp, lam, phase, radius, spacing=1e-6):
    n = int(math.ceil(lam / spacing))
    du = lam / n
    u = np.arange(n) * du
    return surface.tabulated(0.0, du, amp * np.sin(2 * math.pi * u / lam + phase), periodic=True,
                             tip_radius=radius, period=lam)


@functools.lru_cache(maxsize=8)
def _groove_surface(depth, lam, width, radius, spacing):
    n = int(round(lam / spacing))
    u = np.arange(n) * spacing
    h = np.where(np.abs(u - lam / 2) < width / 2, -depth, 0.0)
    return surface.tabulated(0.0, spacing, h, periodic=True, tip_radius=radius, period=lam)


@pytest.fixture(scope="module", autouse=True)
def stand_in_kinds():
    """Register the stand-in kinds for this module; unregister after."""
    @surface.kind("tabsine", requires=("surface.amplitude", "surface.wavelength"), doc="test: tabulated sine")
    def _tabsine(d):
        s = d["surface"]
        return _tabsine_surface(s["amplitude"], s["wavelength"], s.get("phase", 0.0), d["replica"]["tip_radius"])

    @surface.kind("tabgroove", requires=("surface.amplitude", "surface.wavelength"), doc="test: bridged grooves")
    def _tabgroove(d):
        s = d["surface"]
        return _groove_surface(s["amplitude"], s["wavelength"], 0.4e-3, d["replica"]["tip_radius"],
                               GROOVE_SPACING[0])

    yield
    surface.unregister("tabsine")
    surface.unregister("tabgroove")


GROOVE_SPACING = [1e-6]  # the tabgroove kind's sample spacing (a test may coarsen it)


def _sine_pair(amp=0.3e-3, lam=10e-3):
    tab = surface.kernel_params(_tabsine_surface(amp, lam, 0.0, R))
    return tab, surface.sine(amp, 2 * math.pi / lam), _tabsine_surface(amp, lam, 0.0, R)


def test_tabulated_builds_the_documented_table():
    """Layout h, h', L, L' per node; L is envelope.locus of the samples; bounds enclose the interpolants."""
    sf = _tabsine_surface(0.3e-3, 10e-3, 0.0, R)
    du = 10e-3 / 10000
    h = 0.3e-3 * np.sin(2 * math.pi * (np.arange(10000) * du) / 10e-3 + 0.0)
    lo, lp = locus.locus(h, du, R, True)
    np.testing.assert_array_equal(sf.table[0::4], h)
    np.testing.assert_array_equal(sf.table[2::4], lo)
    np.testing.assert_array_equal(sf.table[3::4], lp)
    assert sf.kind == surface.TABULATED and sf.tab_period == pytest.approx(10e-3) and sf.period == 10e-3
    assert not sf.table.flags.writeable
    u = np.linspace(-0.02, 0.02, 200_001)
    assert np.max(surface.heights(sf, u)) <= sf.crest and np.min(surface.heights(sf, u)) >= sf.trough
    assert np.max(surface.table_heights(sf, u, 2)[0]) - R <= sf.crest
    assert sf.crest - 0.3e-3 < 1e-9  # and tight: the sine's crest within a nanometre


def test_kernel_height_is_the_hermite_of_the_samples_and_matches_the_sine():
    """height/height_derivatives of the table against the sine: the Hermite remainder du^4 A k^4 / 384 plus
    the central-difference slopes' error du^2 A k^3 / 6 weighted by the cubic's slope basis (8/27 du);
    heights() (vectorised) equals the kernel's height at every point to rounding."""
    tab, sine, sf = _sine_pair()
    amp, k, du = 0.3e-3, 2 * math.pi / 10e-3, sf.tab_du
    tol = du ** 4 * amp * k ** 4 / 384 + 8 / 27 * du * du * du * amp * k ** 3 / 6 + 4e-19
    rng = np.random.default_rng(2)
    u = rng.uniform(-0.3, 0.3, 3000)
    got = np.array([surface.height(tab, x) for x in u])
    np.testing.assert_allclose(got, amp * np.sin(k * u), rtol=0, atol=tol)
    np.testing.assert_allclose(surface.heights(sf, u), got, rtol=0, atol=1e-19)
    for x in u[:300]:
        h, hp, hpp = surface.height_derivatives(tab, x)
        assert h == surface.height(tab, x)
        assert hp == pytest.approx(amp * k * math.cos(k * x), abs=du * du * amp * k ** 3)
        assert hpp == pytest.approx(-amp * k * k * math.sin(k * x), abs=2 * du * amp * k ** 3)


def test_tabulated_contact_agrees_with_the_newton_route_within_the_lookup_error():
    """sphere_contact on the tabulated sine against the harmonic route's Newton search on the sine.

    Penetration: the locus's value error (lookup bound + sampling, both in sf.lookup_error's smooth part)
    plus the first-order distance's own error kappa_L (pen tan alpha)^2 / 2 (kappa_L <= A k^2 / (1 - R A k^2),
    tan alpha <= A k). Force: k times that plus the damping times the speed (1 mm/s) times the normal's
    error. Normal: first order reads the locus slope at c_u, the exact one at the foot of the
    perpendicular, pen sin(alpha) away: kappa_L pen tan(alpha). u*: c - (R - pen) n on both routes."""
    tab, sine, sf = _sine_pair()
    amp, k = 0.3e-3, 2 * math.pi / 10e-3
    rng = np.random.default_rng(7)
    worst_pen = worst_fn = worst_n = worst_u = 0.0
    kappa = amp * k * k / (1 - R * amp * k * k)
    for _ in range(3000):
        cu = rng.uniform(-0.05, 0.05)
        lo, _ = surface.tip_locus(tab, cu)
        pen = rng.uniform(-1e-6, 1.5e-6)
        cz = lo - pen
        a = sphere_contact(cu, cz, 1e-3, -2e-4, R, tab, K_C, C_C, cu)
        b = sphere_contact(cu, cz, 1e-3, -2e-4, R, sine, K_C, C_C, cu)
        assert (a[0] > 0) == (b[0] > 0) or abs(b[3]) < 1e-9
        if b[3] > 0:
            worst_pen = max(worst_pen, abs(a[3] - b[3]) - kappa * (b[3] * amp * k) ** 2 / 2)
            worst_fn = max(worst_fn, abs(a[0] - b[0]))
            worst_n = max(worst_n, abs(a[1] - b[1]), abs(a[2] - b[2]))
            worst_u = max(worst_u, abs(a[4] - b[4]))
    eps = sf.lookup_error
    assert eps < 1e-9  # far below F / k = 0.27 um
    assert worst_pen <= eps
    # normal: the locus's at c_u, not at the foot of the perpendicular, pen sin(alpha) along the tangent:
    # kappa_L pen tan(alpha); plus the table slope's error (test_envelope's bound at 1 um: 1.1e-6)
    tol_n = kappa * 1.5e-6 * amp * k + 1.1e-6
    assert worst_n <= tol_n
    assert worst_fn <= K_C * eps + C_C * 1.1e-3 * tol_n + K_C * kappa * (1.5e-6 * amp * k) ** 2 / 2
    assert worst_u <= R * tol_n + 1e-9


def test_tabulated_contact_apart_and_deep():
    """Apart: no force, negative penetration = -(gap along the normal); far above: the same, no NaN.
    Deep (centre below the profile): the locus normal still points up and the penetration exceeds R."""
    tab, _, _ = _sine_pair()
    lo, lp = surface.tip_locus(tab, 1.234e-3)
    fn, nu, nz, pen, _ = sphere_contact(1.234e-3, lo + 1e-6, 0.0, 0.0, R, tab, K_C, C_C, 0.0)
    assert fn == 0.0 and pen == pytest.approx(-1e-6 / math.sqrt(1 + lp * lp), rel=1e-9)
    assert nz > 0 and nu == pytest.approx(-lp * nz, rel=1e-12)
    fn, _, nz, pen, _ = sphere_contact(1.234e-3, lo - 1.2 * R, 0.0, 0.0, R, tab, K_C, C_C, 0.0)
    assert fn > 0 and pen > R and nz > 0
    fn, _, _, pen, _ = sphere_contact(1.234e-3, 1.0, 0.0, 0.0, R, tab, K_C, C_C, 0.0)
    assert fn == 0.0 and math.isfinite(pen)


def test_compiled_matches_reference_bit_exact_on_a_tabulated_surface():
    """The kernel functions compiled by numba from the same source give the reference's bits: height,
    height_derivatives, tip_locus and sphere_contact at many points on a tabulated periodic table and a
    non-periodic one (held ends included)."""
    import numba
    from hapamp_sim import jit
    jit.enable()

    @numba.njit
    def evaluate(sp, us, cz):
        out = np.empty((len(us), 11))
        for i in range(len(us)):
            h, hp, hpp = surface.height_derivatives(sp, us[i])
            lo, lp = surface.tip_locus(sp, us[i])
            fn, nu, nz, pen, ustar = sphere_contact(us[i], cz[i], 1e-3, -1e-4, R, sp, K_C, C_C, us[i])
            out[i] = (surface.height(sp, us[i]), h, hp, hpp, lo, lp, fn, nu, nz, pen, ustar)
        return out

    rng = np.random.default_rng(5)
    periodic = surface.kernel_params(_tabsine_surface(0.3e-3, 10e-3, 0.4, R))
    h = 1e-5 * np.cumsum(rng.normal(size=4000)) * 1e-2
    open_sf = surface.tabulated(-2e-3, 1e-6, h, periodic=False, tip_radius=R)
    for sp in (periodic, surface.kernel_params(open_sf)):
        us = np.concatenate([rng.uniform(-0.05, 0.05, 500), rng.uniform(-3e-3, 3e-3, 500), [-1e10, 1e10, 0.0]])
        cz = np.array([surface.tip_locus(sp, x)[0] for x in us]) - rng.uniform(-1e-6, 2e-6, len(us))
        fast = evaluate(sp, us, cz)
        for i, x in enumerate(us):
            h, hp, hpp = surface.height_derivatives(sp, x)
            lo, lp = surface.tip_locus(sp, x)
            ref = (surface.height(sp, x), h, hp, hpp, lo, lp,
                   *sphere_contact(x, cz[i], 1e-3, -1e-4, R, sp, K_C, C_C, x))
            np.testing.assert_array_equal(fast[i], np.array(ref), err_msg=f"u = {x!r}")


SHORT = dict(duration=1.7, platform__start="time", platform__start_time=0.4, analysis__settle_time=0.0,
             surface__wavelength=3e-3)


def test_closed_loop_on_a_tabulated_sine_follows_the_sine():
    """A short SBC run on the tabulated sine against the sinusoid (compiled, encoders made ideal so a
    sub-count difference cannot flip a count and become a controller step).

    The contact stiffness (3e6 N/m) dwarfs the loop's own stiffness on the arm, so the tip rides the locus:
    its position differs by the locus's error, eps = lookup_error (which bounds the tabulated route's
    penetration error, test above); the SBC master follows the replica scaled by s_x = 3: 3 eps."""
    from hapamp_sim.loop import fastloop, simulate
    ideal = dict(master__encoder_resolution=1e-13, replica__encoder_resolution=1e-13, **SHORT)
    runs = {}
    for kind in ("sinusoid", "tabsine"):
        runs[kind] = fastloop.run_compiled(simulate.prepare(make_scenario(surface__kind=kind, **ideal)))
    eps = surface.params(make_scenario(surface__kind="tabsine", **ideal).data).lookup_error
    assert eps < 1e-9
    idx = simulate.SIGNAL_INDEX
    a, b = runs["sinusoid"].log, runs["tabsine"].log
    assert np.max(a[idx["f_contact"]]) > 0.5  # in contact, over the relief
    assert np.max(np.abs(a[idx["x_r"]] - b[idx["x_r"]])) <= eps
    assert np.max(np.abs(a[idx["x_m"]] - b[idx["x_m"]])) <= 3.0 * eps


def test_compiled_loop_matches_the_reference_loop_on_a_tabulated_surface():
    """The whole closed loop, compiled and reference, on the tabulated sine: every logged signal bit for bit."""
    from hapamp_sim.loop import fastloop, simulate
    sc = make_scenario(surface__kind="tabsine", surface__amplitude=0.05e-3, duration=1.0,
                       platform__start="time", platform__start_time=0.4, analysis__settle_time=0.0,
                       surface__wavelength=1.5e-3)
    setup = simulate.prepare(sc)
    ref = simulate.run_reference(setup)
    fast = fastloop.run_compiled(setup)
    for i, (name, _, _) in enumerate(simulate.SIGNALS):
        np.testing.assert_array_equal(fast.log[i], ref.log[i], err_msg=name)
    assert np.max(ref.log[simulate.SIGNAL_INDEX["f_contact"]]) > 0


def test_refined_table_meets_its_stated_lookup_bound_at_creases():
    """Bridged grooves (w = 0.4 mm < 2 R): the locus creases over each groove (slope jump 2 (w/2) / z0 =
    0.87). At 1 um the coarse bound KINK_CONSTANT du |jump| = 0.13 um exceeds LOOKUP_TARGET, so the table
    is refined; the Hermite locus of the refined table then stays within its lookup_error of the exact
    sampled locus (dilation of the coarse samples, evaluated at 9 fractions of every coarse cell)."""
    du = 1e-6
    sf = _groove_surface(0.1e-3, 2e-3, 0.4e-3, R, du)
    assert sf.tab_du < du  # refined
    assert sf.lookup_error <= surface.LOOKUP_TARGET
    n = 2000
    h = np.where(np.abs(np.arange(n) * du - 1e-3) < 0.2e-3, -0.1e-3, 0.0)
    worst = 0.0
    for f in np.linspace(0.0, 1.0, 9, endpoint=False):
        exact, _ = locus.locus(h, du, R, True, frac=f)
        got, _ = surface.table_heights(sf, (np.arange(n) + f) * du, 2)
        worst = max(worst, float(np.max(np.abs(got - exact))))
    assert worst <= sf.lookup_error
    crease = 2 * 0.2e-3 / math.sqrt(R * R - 0.2e-3 ** 2)
    assert locus.KINK_CONSTANT * du * crease > surface.LOOKUP_TARGET  # the refinement was needed


def test_scenario_refuses_a_lookup_error_large_against_the_contact_penetration():
    """Grooves sampled at 20 um: even refined MAX_REFINE times the crease bound (0.148 * 1.25 um * 0.87 =
    0.16 um) exceeds LOOKUP_FRACTION of F / k (0.8 N / 3e6 N/m = 0.27 um): exit 2 naming surface.kind.
    At 1 um the same grooves pass; the mujoco route does not read the locus and passes either way."""
    common = dict(surface__kind="tabgroove", surface__amplitude=0.1e-3, surface__wavelength=2e-3)
    GROOVE_SPACING[0] = 20e-6
    try:
        with pytest.raises(ScenarioError) as exc:
            make_scenario(**common)
        assert exc.value.key == "surface.kind" and "lookup error" in str(exc.value)
        make_scenario(contact__model="mujoco", **common)
    finally:
        GROOVE_SPACING[0] = 1e-6
    make_scenario(**common)


def test_tabulated_surface_derived_quantities():
    """curvature_bound of the tabulated sine is the sine's A k^2 (to the cubic's h'' error, 2 du A k^3),
    display_length its period, the hfield samples span [0, 1] with the table's range."""
    _, _, sf = _sine_pair()
    amp, k = 0.3e-3, 2 * math.pi / 10e-3
    assert surface.curvature_bound(sf) == pytest.approx(amp * k * k, abs=2 * sf.tab_du * amp * k ** 3 + 1e-3)
    assert surface.display_length(sf) == 10e-3
    elev, low, relief = surface.hfield_samples(sf, np.linspace(-0.01, 0, 1001))
    assert elev.min() == 0.0 and elev.max() == pytest.approx(1.0) and relief == pytest.approx(2 * amp, rel=1e-6)
    sf_open = surface.tabulated(0.0, 1e-6, np.zeros(100), periodic=False, tip_radius=R)
    assert not surface.is_textured(sf_open) and surface.display_length(sf_open) == surface.SURFACE_MARGIN


def test_run_folder_keeps_the_realised_profile(tmp_path):
    """surface.npz: x over the travel, the true height under the tip (u = -x), the closing envelope (a sine
    gentler than the tip: its own envelope, to the sampling of envelope.run_profile) and L - R."""
    import hapamp_sim as hs
    sc = make_scenario(surface__kind="tabsine", duration=1.8, platform__start="time", platform__start_time=0.3,
                       analysis__settle_time=0.0, surface__wavelength=3e-3, surface__amplitude=0.1e-3)
    out = tmp_path / "run"
    hs.run(sc, out=out)
    with np.load(out / "surface.npz") as z:
        x, h, c, lr = z["x"], z["height"], z["envelope"], z["locus_minus_radius"]
        assert float(z["tip_radius"]) == R
    travel = 5e-3 * 1.8
    assert x[0] == 0.0 and x[-1] == pytest.approx(travel, abs=2e-6) and np.all(np.diff(x) > 0)
    sf = surface.params(sc.data)
    np.testing.assert_allclose(h, surface.heights(sf, -x), rtol=0, atol=1e-18)
    amp, k = 0.1e-3, 2 * math.pi / 3e-3
    assert R * amp * k * k < 1
    np.testing.assert_allclose(c, h, rtol=0, atol=2 * 1e-12 / 8 * (amp * k * k / (1 - R * amp * k * k) + 1.1 / R))
    assert np.all(lr >= h - 1e-15)
