"""The closing's clamp and the run profile's closing, bounded by their derived sampling errors.

closing() clamps C >= h (the theorem for the exact closing). The clamp must not hide errors: the unclamped
erosion of the samples' own locus is tested against h with envelope.clamp_bound, and closing reports
how far it moved. run_profile reads L from the table (one owner) and closes at max(du, R / 100).
"""
import math

import numpy as np
import pytest

from hapamp_sim.blocks import envelope as env
from hapamp_sim.blocks import locus
from hapamp_sim.blocks import surface

R = 0.5e-3


def _profiles():
    rng = np.random.default_rng(4)
    du = 2e-6
    rough = np.cumsum(rng.normal(0, 1e-6, 5000))
    yield "random", rough - np.linspace(rough[0], rough[-1], len(rough)), du, True
    du = 1e-6
    x = (np.arange(6000) - 3000) * du
    yield "groove", np.where(np.abs(x) < 0.2e-3 - du / 2, -0.1e-3, 0.0), du, False
    yield "vgroove", np.where(np.abs(x) < 0.2e-3, -0.1e-3 * (1 - np.abs(x) / 0.2e-3), 0.0), du, False
    u = np.arange(10000) * 1e-6
    yield "sine", 0.3e-3 * np.sin(2 * math.pi * u / 10e-3), 1e-6, True


@pytest.mark.parametrize("name,h,du,periodic", list(_profiles()), ids=[p[0] for p in _profiles()])
def test_unclamped_erosion_stays_within_the_derived_bound_below_the_profile(name, h, du, periodic):
    """The refined locus is >= h_i + disc at every sample (refinement only raises a sample maximum), so the
    unrefined erosion is >= h; its parabolic vertex lowers it by at most REFINE_CURVATURE du^2 / (8 R)
    (clamp_bound; 4e-9 m at 2 um, 1e-9 m at 1 um). The clamp moves the closing by no more (plus float
    rounding of the heights, 4 ulp of 1e-4 m)."""
    lo, _ = locus.locus(h, du, R, periodic)
    e = env.erosion(lo, du, R, periodic)
    bound = env.clamp_bound(du, R) + 4 * np.spacing(1e-4)
    assert np.min(e - h) >= -bound
    c, moved = env.closing(h, du, R, periodic, centre=lo, moved=True)
    assert 0.0 <= moved <= bound
    np.testing.assert_array_equal(c, np.maximum(e, h))


def test_the_clamp_bound_is_reached_on_a_rough_profile():
    """The bound is not idle: on the random walk at 2 um the clamp moves by more than 90 % of it (the
    tip resting on one sample, f flat, the vertex's overshoot at its largest)."""
    name, h, du, periodic = next(_profiles())
    _, moved = env.closing(h, du, R, periodic, moved=True)
    assert moved > 0.9 * env.clamp_bound(du, R)


def _library(name, **over):
    from hapamp_sim.config.scenario import load_scenario
    return load_scenario(f"scenarios/surfaces/{name}.yaml", overrides=over or None).data


@pytest.mark.parametrize("name", ["fabricated_surface1", "square_grating"])
def test_run_profile_reads_the_table_locus_and_closes_within_its_stated_error(name):
    """L in surface.npz is the kernel's lookup at the same points (bit for bit: one owner). The closing
    at dx = k du (<= max(du, R / 100)) against the closing of the same table locus at k = 1 (every node,
    over a window of the travel): the sampled minimum of f = L - disc lies above the continuous one by
    at most |f''| dx^2 / 8 <= (1 + L'^2)^(3/2) dx^2 / (4 R), either vertex below it by clamp_bound."""
    d = _library(name, duration=7.0)
    sf = surface.params(d)
    p = env.run_profile(d)
    x, c, dx = p["x"], p["envelope"], float(p["spacing"])
    lo, _ = surface.table_locus(sf, -x)
    np.testing.assert_array_equal(p["locus_minus_radius"], lo - R)
    assert dx <= max(sf.tab_du, R / 100) * (1 + 1e-12)
    k = int(round(dx / sf.tab_du))
    assert abs(k * sf.tab_du - dx) <= 1e-12 * dx
    # reference: every node over 3 mm of travel (and the 2 R it needs on each side)
    x0 = x[len(x) // 2]
    i = np.arange(-int(math.ceil((1.5e-3 + 2 * R) / sf.tab_du)), int(math.ceil((1.5e-3 + 2 * R) / sf.tab_du)) + 1)
    uf = -x0 + i * sf.tab_du
    hf = surface.heights(sf, uf)
    lf, lpf = surface.table_locus(sf, uf)
    cf = env.closing(hf, sf.tab_du, R, False, centre=lf)
    inner = np.abs(i * sf.tab_du) <= 1.5e-3
    ref = np.interp(-x[np.abs(x - x0) <= 1.5e-3 - dx], uf[inner], cf[inner])
    got = c[np.abs(x - x0) <= 1.5e-3 - dx]
    slope = float(np.max(np.abs(lpf)))
    tol = (1 + slope ** 2) ** 1.5 * dx * dx / (4 * R) + env.clamp_bound(dx, R) + env.clamp_bound(sf.tab_du, R)
    assert np.max(np.abs(got - ref)) <= tol, (np.max(np.abs(got - ref)), tol)
    assert float(p["envelope_clamp"]) <= env.clamp_bound(dx, R) + sf.lookup_error
