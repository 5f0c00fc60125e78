"""The tip-centre locus and the closing envelope (blocks/envelope.py) against closed forms.

Notation of envelope.py: L(u) = max_s h(s) + sqrt(R^2 - (u - s)^2) (the locus), C = the erosion of L by
the same disc (the ISO 16610-41 closing). The sampled extremum of a smooth f errs by at most
max|f''| du^2 / 8 before the parabolic refinement; tolerances below are that bound (or exactness where
the extremum falls on a sample).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from hapamp_sim.blocks import envelope as env
from hapamp_sim.blocks import locus

R = 0.5e-3


def _sine(n_per_period=2000, amp=0.3e-3, lam=10e-3):
    du = lam / n_per_period
    u = np.arange(n_per_period) * du
    k = 2 * math.pi / lam
    return u, du, amp * np.sin(k * u), amp, k


def _sample_bound(du, curvature, slope):
    """max|f''| du^2 / 8 with |f''| <= curvature + (1 + slope^2)^(3/2) / R (the disc's own curvature)."""
    return du * du / 8.0 * (curvature + (1.0 + slope * slope) ** 1.5 / R)


def test_flat_profile_locus_is_the_profile_raised_by_the_radius():
    """h = c: every window's best sample is the one under the centre, sqrt(R^2 - 0) = R: exact, slope 0."""
    h = np.full(3000, 1.7e-4)
    for periodic in (True, False):
        lo, lp = locus.locus(h, 1e-6, R, periodic)
        np.testing.assert_array_equal(lo, h + R)
        np.testing.assert_array_equal(lp, 0.0)
        np.testing.assert_array_equal(env.closing(h, 1e-6, R, periodic), h)


def test_locus_of_a_single_peak_is_a_circle():
    """One sample at height 0 on a floor far below (-10 R): within R of the peak the locus is its circle
    0 + sqrt(R^2 - (u - s0)^2) with slope (s0 - u) / sqrt(R^2 - (u - s0)^2). The peak sample wins at every
    node and the three-point pattern is a corner (|f''| du^2 ~ 10 R, far above REFINE_CURVATURE du^2 / R),
    so the extremum is the sample's own: exact to the rounding of the sqrt (a few ulps of R)."""
    du = 1e-6
    n = 4001
    h = np.full(n, -10 * R)
    s0 = 2000
    h[s0] = 0.0
    lo, lp = locus.locus(h, du, R, False)
    d = (np.arange(n) - s0) * du
    near = np.abs(d) < 0.999 * R
    circle = np.sqrt(R * R - d[near] ** 2)
    np.testing.assert_allclose(lo[near], circle, rtol=0, atol=8 * np.finfo(float).eps * R)
    np.testing.assert_allclose(lp[near], -d[near] / circle, rtol=1e-9)
    assert np.all(lo[~near] <= np.sqrt(R * R - (0.999 * R) ** 2) + 1e-18)


def test_a_sine_gentler_than_the_tip_is_its_own_closing():
    """A sin(k u) with R A k^2 = 0.059 < 1: the tip touches everywhere, C = h. Two sampled passes, each
    within the sample bound (|f''| <= A k^2 / (1 - R A k^2) + (1 + (A k)^2)^(3/2) / R), before refinement."""
    u, du, h, amp, k = _sine(2000)
    assert R * amp * k * k < 1
    c = env.closing(h, du, R, True)
    tol = 2 * _sample_bound(du, amp * k * k / (1 - R * amp * k * k), amp * k)
    assert np.max(np.abs(c - h)) <= tol
    assert tol < 2e-8  # a bound that says something at this 5 um spacing


def test_a_sine_locus_is_its_parallel_curve_with_the_profile_slope():
    """Where the tip touches at s, the centre is at (s - R h' / q, h + R / q), q = sqrt(1 + h'^2), and the
    locus slope there is h'(s) (the envelope theorem). The table's C1 Hermite interpolant at those centres
    (envelope.hermite) must give both within the sample bound plus the lookup bound."""
    u, du, h, amp, k = _sine(4000)
    lo, lp = locus.locus(h, du, R, True)
    s = np.linspace(0, 10e-3, 777, endpoint=False)
    hs, hps = amp * np.sin(k * s), amp * k * np.cos(k * s)
    q = np.sqrt(1 + hps ** 2)
    uc, zc = s - R * hps / q, hs + R / q
    got, got_slope = locus.hermite(lo, lp, 0.0, du, 10e-3, uc)
    lookup = float(locus.lookup_bound(lo, lp, du, True, R).max())
    tol = _sample_bound(du, amp * k * k, amp * k) + lookup
    assert np.max(np.abs(got - zc)) <= tol
    # Slope: the parabola's vertex misplaces the contact point of a cubic f by du^2 |f'''| / (6 |f''|), and
    # L' = off / sqrt(R^2 - off^2) turns that into (1 + s^2)^(3/2) / R times it (s = A k the largest slope);
    # |f'''| <= 3 s (1 + s^2)^2 / R^2 + A k^3 (the disc's and the sine's), |f''| >= 1 / R - A k^2. The
    # vertex's value errs by |f'''| du^3 / 12 from node to node, which the Hermite slope turns (weights up
    # to 3 / 2 on two nodes, over du) into another |f'''| du^2 / 4.
    s_max = amp * k
    f3 = 3 * s_max * (1 + s_max ** 2) ** 2 / R ** 2 + amp * k ** 3
    f2 = 1 / R - amp * k * k
    tol_slope = du * du * f3 / (6 * f2) * (1 + s_max ** 2) ** 1.5 / R + du * du * f3 / 4
    assert np.max(np.abs(got_slope - hps)) <= tol_slope
    assert tol_slope < 1e-5


@pytest.mark.parametrize("shape", ["rectangular", "v"])
def test_a_pit_narrower_than_the_tip_is_bridged_by_the_exact_arc(shape):
    """A groove of width w = 0.4 mm < 2 R, depth 0.1 mm, in a flat surface (h = 0), edges on samples. The
    tip resting on both edges has its centre at z0 = sqrt(R^2 - w^2 / 4), its lowest point z0 - R = -42 um
    above the bottom: the closing over the pit is that disc's arc, C(x) = z0 - sqrt(R^2 - x^2) for
    |x| <= w / 2, and h elsewhere. The extremum sits on a sample (x = 0 for the locus crease; the edges),
    where the corner is no smooth parabola: the sampled value is exact up to the arcs' own sampling, the
    sample bound with the disc's curvature, 2 (du^2 / 8)(1 + (w / 2 / z0)^2)^(3/2) / R."""
    du = 1e-6
    w, depth = 0.4e-3, 0.1e-3
    n = 6001
    x = (np.arange(n) - n // 2) * du
    inside = np.abs(x) < w / 2 - du / 2
    h = np.zeros(n)
    if shape == "rectangular":
        h[inside] = -depth
    else:
        h[inside] = -depth * (1 - np.abs(x[inside]) / (w / 2))
    c = env.closing(h, du, R, False)
    z0 = math.sqrt(R * R - w * w / 4)
    arc = np.abs(x) <= w / 2
    want = np.where(arc, z0 - np.sqrt(np.maximum(R * R - x * x, 0.0)), h)
    slope_edge = (w / 2) / z0
    tol = 2 * du * du / 8 * (1 + slope_edge ** 2) ** 1.5 / R
    body = np.abs(x) < 2.2e-3  # one tip radius inside the sampled ends at least
    assert np.max(np.abs(c[body] - want[body])) <= tol
    assert c[n // 2] == pytest.approx(z0 - R, abs=tol)  # bridged: 42 um above the 100 um bottom
    assert np.all(c >= h - 1e-15)  # the closing never cuts into the profile


def test_closing_is_idempotent_and_between_profile_and_locus():
    """Morphological closing: C >= h, C(C) = C (to the sampling), and the locus of C is the locus of h."""
    rng = np.random.default_rng(4)
    du = 2e-6
    h = np.cumsum(rng.normal(0, 1e-6, 5000))
    h -= np.linspace(h[0], h[-1], len(h))
    lo, _ = locus.locus(h, du, R, True)
    c = env.closing(h, du, R, True, centre=lo)
    assert np.all(c >= h - 1e-15)
    lo2, _ = locus.locus(c, du, R, True)
    np.testing.assert_allclose(lo2, lo, rtol=0, atol=2 * _sample_bound(du, 4 / R, 1.0))
    c2 = env.closing(c, du, R, True)
    np.testing.assert_allclose(c2, c, rtol=0, atol=4 * _sample_bound(du, 4 / R, 1.0))


def test_kink_constant_is_the_worst_hermite_error_of_a_slope_jump():
    """KINK_CONSTANT = 4/27: the Hermite cubic of f = Delta max(0, t - theta) on a unit cell errs by at most
    Delta 4/27 (kink at a node, t = 1/3), 1/8 with the kink mid-cell (2 theta^2 (1 - theta)^2)."""
    t = np.linspace(0, 1, 3001)
    worst = 0.0
    for theta in np.linspace(0, 1, 401):
        cubic = (1 - theta) * (3 * t ** 2 - 2 * t ** 3) + t ** 3 - t ** 2
        worst = max(worst, np.max(np.abs(cubic - np.maximum(0.0, t - theta))))
    assert worst == pytest.approx(locus.KINK_CONSTANT, rel=1e-6)



def test_compiled_and_numpy_passes_give_the_same_bits():
    """envelope.dilate's numba loop (hapamp_sim/morphology.py) and its chunked numpy pass: the same
    arithmetic in the same order, on a rough profile (refined and unrefined rows, ties, -inf ends)."""
    rng = np.random.default_rng(9)
    du = 1e-6
    h = 1e-4 * np.sin(np.arange(20000) * du / 1e-3) + 1e-7 * rng.normal(size=20000)
    h[5000:5200] = -1e-4  # a groove: corners and a crease
    for periodic in (True, False):
        for frac, rows in ((0.0, None), (0.37, np.arange(3, 20000, 11))):
            a = locus.dilate(h, du, R, periodic, frac, rows, compiled=False)
            b = locus.dilate(h, du, R, periodic, frac, rows, compiled=True)
            np.testing.assert_array_equal(a[0], b[0])
            np.testing.assert_array_equal(a[1], b[1])
