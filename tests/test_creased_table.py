"""Creased locus tables (surface.tabulated's crease split, envelope.crease_cells): gratings with falls.

The reference is brute force over the samples: the exact sphere-on-samples locus
L(u) = max_k h_k + sqrt(R^2 - (u - s_k)^2) (no refinement, no interpolation) and the exact penetration
R - min_k |c - (s_k, h_k)|.
"""
import math

import numpy as np
import pytest

from conftest import make_scenario
from hapamp_sim.blocks import surface_checks
from hapamp_sim.blocks import surface
from hapamp_sim.blocks.contact import sphere_contact

R = 0.5e-3
K_C, C_C = 3e6, 0.0
SAWTOOTH = dict(surface__kind="grating", surface__shape="sawtooth", surface__amplitude=0.3e-3,
                surface__wavelength=10e-3)
SQUARE = dict(surface__kind="grating", surface__shape="square", surface__amplitude=0.07e-3,
              surface__wavelength=4e-3)


def _nodes(sf):
    """The true samples of the table (unrefined: the creased path keeps the sample grid)."""
    h = np.asarray(sf.table[0::4])
    return h, sf.tab_du


def _brute_locus(h, du, u0, u, periodic=True):
    """max_k h_k + sqrt(R^2 - (u - s_k)^2) over every sample within R (m), s_k = u0 + k du."""
    n = len(h)
    x = (u - u0) / du
    w = int(R / du) + 2
    k = np.floor(x).astype(np.int64)[:, None] + np.arange(-w, w + 2)[None, :]
    d = (k * du + u0) - u[:, None]
    g = h[k % n] if periodic else h[np.clip(k, 0, n - 1)]
    inside = np.abs(d) < R
    return np.max(np.where(inside, g + np.sqrt(np.where(inside, R * R - d * d, 0.0)), -np.inf), axis=1)


@pytest.mark.parametrize("kw, creased", [(SAWTOOTH, True), (SQUARE, False)], ids=["sawtooth", "square_0p14mm"])
def test_grating_with_a_fall_validates_on_the_analytic_route(kw, creased):
    """The default sawtooth (0.6 mm fall) and a 0.14 mm square grating (about the highest wall the 45-degree rise rule lets a sharp-cornered square have: H <= R (1 - 1/sqrt 2) = 0.146 mm): no uniform refinement within
    MAX_REFINE reaches the target, so their creases are split; the bound then meets check_lookup's
    LOOKUP_FRACTION of F / k = 2.7e-8 m."""
    sc = make_scenario(**kw)  # validation raises on a bound above the allowed one
    sf = surface.params(sc.data)
    # the square's wall is low enough for the rise rule, and a uniform refinement reaches the target there
    assert sf.kind == surface.TABULATED and (len(sf.tab_cells) > 0) == creased
    assert sf.lookup_error <= surface_checks.LOOKUP_FRACTION * 0.8 / 3e6


# the sawtooth only: under the 45-degree rise rule a square grating low enough to ride needs no creases
@pytest.mark.parametrize("kw", [SAWTOOTH], ids=["sawtooth"])
def test_creased_locus_matches_the_brute_force_sphere_on_samples(kw):
    """The kernel's locus (plain Python tip_locus) at 20 points in every cell near each crease, and 4000
    points over the period, against the brute-force sampled locus: within lookup_error, which holds
    the Hermite bound of the smooth sides (KINK_CONSTANT w |Delta L'| + w^2 / (8R)) plus the node
    values' sampling error (1 + L'^2)^(3/2) du^2 / (8R) (the brute force is the unrefined maximum, the
    nodes the refined one: their difference is that sampling error at most). Circle sides are exact."""
    sf = surface.params(make_scenario(**kw).data)
    sp = surface.kernel_params(sf)
    h, du = _nodes(sf)
    n = len(h)
    cmap = np.asarray(sf.tab_cells[:n])
    special = np.nonzero(cmap >= 0)[0]
    cells = np.unique(np.concatenate([special + d for d in (-2, -1, 0, 1, 2)]) % n)
    u = (sf.tab_u0 + (cells[:, None] + np.linspace(0, 1, 20, endpoint=False)[None, :]) * du).ravel()
    u = np.concatenate([u, sf.tab_u0 + np.random.default_rng(3).uniform(0, n * du, 4000)])
    got = np.array([surface.tip_locus(sp, x)[0] for x in u])
    want = _brute_locus(h, du, sf.tab_u0, u)
    err = np.abs(got - want)
    assert np.max(err) <= sf.lookup_error, (np.max(err), sf.lookup_error)


# the sawtooth only: under the 45-degree rise rule a square grating low enough to ride needs no creases
@pytest.mark.parametrize("kw", [SAWTOOTH], ids=["sawtooth"])
def test_creased_contact_matches_the_brute_force_distance_near_the_creases(kw):
    """Centres a depth e = 0.27 um (F / k at the defaults) below the brute-force locus, at the creases
    and around them. Exact penetration p = R - min_k |c - P_k|. With c' = (c_u, L) at distance R from
    the maximising sample, |c - P_k*| = R - e cos(alpha) + O(e^2 / 2R), so e cos(alpha) - e^2 / (2R)
    <= p <= e (p never exceeds the vertical depth: the disc of radius p about c lies under L); the
    table's p_tab = (e +- eps) cos(alpha), eps = lookup_error. Hence |p_tab - p| <= eps + e (1 - cos
    alpha) + e^2 / (2R), and the force within K_C times it (no damping)."""
    sf = surface.params(make_scenario(**kw).data)
    sp = surface.kernel_params(sf)
    h, du = _nodes(sf)
    n = len(h)
    special = np.nonzero(np.asarray(sf.tab_cells[:n]) >= 0)[0]
    u = (sf.tab_u0 + (special[:, None] + np.linspace(0, 1, 7)[None, :]) * du).ravel()
    e = 0.27e-6
    cz = _brute_locus(h, du, sf.tab_u0, u) - e
    s = sf.tab_u0 + np.arange(n) * du
    worst = 0.0
    for x, z in zip(u, cz):
        fn, nu, nz, pen, _ = sphere_contact(x, z, 0.0, 0.0, R, sp, K_C, C_C, x)
        dd = (s - x + n * du / 2) % (n * du) - n * du / 2  # periodic offsets
        exact = R - np.min(np.hypot(dd, h - z))
        tol = sf.lookup_error + e * (1 - nz) + e * e / (2 * R)
        assert abs(pen - exact) <= tol, (x, pen, exact, tol)
        assert abs(fn - K_C * exact) <= K_C * tol
        worst = max(worst, abs(pen - exact))
    assert worst > 0.0  # the comparison saw the table, not a copy of the brute force


def test_creased_table_compiled_matches_reference_bit_exact():
    """tip_locus and sphere_contact compiled by numba from the same source give the reference's bits on
    the creased sawtooth table, at its special cells, their neighbours and random points."""
    import numba
    from hapamp_sim import jit
    jit.enable()

    @numba.njit
    def evaluate(sp, us, cz):
        out = np.empty((len(us), 7))
        for i in range(len(us)):
            lo, lp = surface.tip_locus(sp, us[i])
            fn, nu, nz, pen, ustar = sphere_contact(us[i], cz[i], 1e-3, -1e-4, R, sp, K_C, 10.0, us[i])
            out[i] = (lo, lp, fn, nu, nz, pen, ustar)
        return out

    sf = surface.params(make_scenario(**SAWTOOTH).data)
    sp = surface.kernel_params(sf)
    n = len(sf.table) // 4
    special = np.nonzero(np.asarray(sf.tab_cells[:n]) >= 0)[0]
    rng = np.random.default_rng(8)
    us = np.concatenate([(sf.tab_u0 + (special[:, None] + np.linspace(0, 1, 9)[None, :]) * sf.tab_du).ravel(),
                         rng.uniform(-0.05, 0.05, 300), [-1e10, 1e10, 0.0]])
    cz = np.array([surface.tip_locus(sp, x)[0] for x in us]) - rng.uniform(-1e-6, 2e-6, len(us))
    fast = evaluate(sp, us, cz)
    for i, x in enumerate(us):
        ref = (*surface.tip_locus(sp, x), *sphere_contact(x, cz[i], 1e-3, -1e-4, R, sp, K_C, 10.0, x))
        np.testing.assert_array_equal(fast[i], np.array(ref), err_msg=f"u = {x!r}")


@pytest.mark.parametrize("kw", [SAWTOOTH, SQUARE], ids=["sawtooth", "square_0p14mm"])
def test_grating_with_a_fall_runs_briefly_on_the_analytic_route(kw):
    """A compiled run past the first fall: finite, in contact, the contact force bounded."""
    from hapamp_sim.loop import fastloop, simulate
    lam = kw["surface__wavelength"]
    sc = make_scenario(**kw, duration=2 * lam / 5e-3 + 0.5, platform__start="time", platform__start_time=0.3,
                       analysis__settle_time=0.0)
    res = fastloop.run_compiled(simulate.prepare(sc))
    f = res.log[simulate.SIGNAL_INDEX["f_contact"]]
    assert np.all(np.isfinite(f)) and np.max(f) > 0.0
