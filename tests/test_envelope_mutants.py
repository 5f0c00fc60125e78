"""envelope.py's table helpers (slope, hermite, lookup_bound, cell_extremes) against closed forms.

Written for the mutants of envelope.py that the locus/closing tests (test_envelope.py) let through: each
test pins one helper to an exact property of the cubic Hermite cell or of finite differences.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from hapamp_sim.blocks import envelope as env
from hapamp_sim.blocks import locus

R = 0.5e-3
EPS = np.finfo(float).eps


def test_hermite_reproduces_a_cubic_and_holds_the_ends():
    """A C1 cubic Hermite cell is exact for a cubic sampled with its exact slopes (values and slopes, to
    rounding: a few ulps of the largest term). Non-periodic: beyond the ends it holds the end node's value
    and slope (x clipped to [0, n - 1]). Periodic: u and u + period give the same point."""
    du, u0 = 2e-6, -3e-6
    n = 11
    un = u0 + du * np.arange(n)
    p = lambda x: 1e-6 + 0.3 * x - 4e2 * x * x + 7e7 * x ** 3  # noqa: E731
    dp = lambda x: 0.3 - 8e2 * x + 2.1e8 * x * x  # noqa: E731
    u = np.linspace(un[0], un[-1], 997)
    y, yp = locus.hermite(p(un), dp(un), u0, du, 0.0, u)
    scale = 1e-6 + 0.3 * 25e-6
    np.testing.assert_allclose(y, p(u), rtol=0, atol=64 * EPS * scale)
    np.testing.assert_allclose(yp, dp(u), rtol=0, atol=64 * EPS * scale / du)
    y_out, yp_out = locus.hermite(p(un), dp(un), u0, du, 0.0, np.array([un[0] - 5 * du, un[-1] + 5 * du]))
    np.testing.assert_allclose(y_out, [p(un[0]), p(un[-1])], rtol=0, atol=64 * EPS * scale)
    np.testing.assert_allclose(yp_out, [dp(un[0]), dp(un[-1])], rtol=0, atol=64 * EPS * scale / du)
    # periodic: the same cubic on the interior cells, and the wrap by one period (n du)
    inner = u[u < un[-2]]
    y, yp = locus.hermite(p(un), dp(un), u0, du, n * du, inner)
    np.testing.assert_allclose(y, p(inner), rtol=0, atol=64 * EPS * scale)
    y2, yp2 = locus.hermite(p(un), dp(un), u0, du, n * du, inner + 3 * n * du)
    np.testing.assert_allclose(y2, y, rtol=0, atol=64 * EPS * scale)
    np.testing.assert_allclose(yp2, yp, rtol=0, atol=1e-6 * np.max(np.abs(yp)))


def test_hermite_last_periodic_cell_joins_the_last_node_to_the_first():
    """Periodic table: the cell [n - 1, 0] runs from the last node to the first; at its middle, with zero
    slopes, the cubic is the mean of the two values (t = 1/2: 1/2 + 1/2 weights)."""
    vals = np.array([2.0, 5.0, 7.0, 11.0])
    y, yp = locus.hermite(vals, np.zeros(4), 0.0, 1.0, 4.0, np.array([3.5, -0.5, 1.5]))
    np.testing.assert_allclose(y, [6.5, 6.5, 6.0], rtol=1e-15)
    # slope at the middle of a cell with zero end slopes: 1.5 dy / du
    np.testing.assert_allclose(yp, [1.5 * (2.0 - 11.0), 1.5 * (2.0 - 11.0), 1.5 * 2.0], rtol=1e-15)
    # just below u0: x / n floors to -1 and x + n rounds to n itself; the lookup stays on the table (node 0)
    y, yp = locus.hermite(vals, np.zeros(4), 0.0, 1.0, 4.0, np.array([-1e-20]))
    assert y[0] == 2.0 and yp[0] == 0.0


def test_lookup_bound_is_the_kink_error_plus_the_arcs_term_and_bounds_the_hermite_error():
    """A locus crease at a node (slopes 0 then Delta either side: f = Delta max(0, u - u_k)): the cell after
    it has the Hermite error 4/27 Delta du exactly (test_envelope: the worst case), so the bound
    KINK_CONSTANT du |Delta| + du^2 / (8 R) (docstring) holds it with the arcs' du^2 / (8 R) to spare. The
    cells with no jump get du^2 / (8 R) alone. Periodic: the last cell's jump is L'_0 - L'_{n-1}."""
    du, delta = 1e-6, 0.4
    n, k = 8, 3
    un = du * np.arange(n)
    f = delta * np.maximum(0.0, un - un[k])
    fp = np.where(np.arange(n) > k, delta, 0.0)
    cells = locus.lookup_bound(f, fp, du, False, R)
    assert len(cells) == n - 1
    arcs = du * du / (8.0 * R)
    want = np.full(n - 1, arcs)
    want[k] += 4.0 / 27.0 * du * delta
    np.testing.assert_allclose(cells, want, rtol=1e-12)
    t = np.linspace(0.0, 1.0, 2001)
    y, _ = locus.hermite(f, fp, 0.0, du, 0.0, un[k] + t * du)
    err = np.max(np.abs(y - delta * t * du))
    assert err == pytest.approx(4.0 / 27.0 * delta * du, rel=1e-5)
    assert err <= cells[k]
    # periodic: n cells, the wrap cell n - 1 -> 0 carries the jump Delta - 0
    cells_p = locus.lookup_bound(f, fp, du, True, R)
    assert len(cells_p) == n
    np.testing.assert_allclose(cells_p[:-1], want, rtol=1e-12)
    assert cells_p[-1] == pytest.approx(4.0 / 27.0 * du * delta + arcs, rel=1e-12)


def test_cell_extremes_bound_the_interpolant_and_are_reached_by_a_symmetric_bump():
    """Equal values y, slopes +s, -s: H = y + t (1 - t) s du, its top y + s du / 4 at t = 1/2, which the bound
    max(y0, y1) + max(|m0 - dy|, |m1 - dy|) / 4 reaches exactly; the opposite slopes give the dip
    y - s du / 4. A straight table (slopes = dy / du) has no bulge: its extremes are its end values."""
    du, s, c = 1e-6, 0.25, 3e-6
    y = np.full(4, c)
    m = np.array([s, -s, s, -s])
    for periodic in (True, False):
        hi, lo = locus.cell_extremes(y, m, du, periodic)
        assert hi == pytest.approx(c + s * du / 4, rel=1e-15)
        assert lo == pytest.approx(c - s * du / 4, rel=1e-15)
        u = np.linspace(0.0, 3 * du, 3001)
        h, _ = locus.hermite(y, m, 0.0, du, 4 * du if periodic else 0.0, u)
        assert np.max(h) <= hi * (1 + 1e-15) and np.min(h) >= lo * (1 - 1e-15)
        assert np.max(h) == pytest.approx(hi, rel=1e-12) and np.min(h) == pytest.approx(lo, rel=1e-12)
    # periodic, one slope against its cell's rise: y = (0, a, 0), slopes (0, -a / du, 0). Cell 0 has dy = a and
    # m1 = -a: bulge |m1 - dy| / 4 = a / 2 over max(y0, y1) = a; the others bulge less (cell 1: |m0 - dy| = 0,
    # |m1 - dy| = a; cell 2 (wrap): none); lower: cell 1's min 0 - a / 4... and cell 0's 0 - a / 2.
    a = 2e-6
    hi, lo = locus.cell_extremes(np.array([0.0, a, 0.0]), np.array([0.0, -a / du, 0.0]), du, True)
    assert hi == pytest.approx(1.5 * a, rel=1e-12) and lo == pytest.approx(-0.5 * a, rel=1e-12)
    b = 0.1
    line = c + b * du * np.arange(5)
    hi, lo = locus.cell_extremes(line, np.full(5, b), du, False)
    assert hi == pytest.approx(line[-1], rel=1e-12) and lo == pytest.approx(line[0], rel=1e-12)
    # periodic: the wrap cell (last node -> first) drops by 4 b du against slope b: bulge (b du + 4 b du) / 4
    hi, lo = locus.cell_extremes(line, np.full(5, b), du, True)
    assert hi == pytest.approx(line[-1] + 5 * b * du / 4, rel=1e-12)
    assert lo == pytest.approx(line[0] - 5 * b * du / 4, rel=1e-12)


def test_slope_is_the_central_difference():
    """Periodic sine A sin(k u): the central difference errs by du^2 A k^3 / 6 at most (Taylor, plus
    rounding of h / du). Non-periodic quadratic a u^2: central differences are exact inside, the one-sided
    ends err by a du (numpy.gradient, first order)."""
    n, lam, amp = 400, 1e-3, 1e-5
    du = lam / n
    k = 2 * math.pi / lam
    u = du * np.arange(n)
    got = locus.slope(amp * np.sin(k * u), du, True)
    tol = du * du * amp * k ** 3 / 6 + 8 * EPS * amp / du
    assert np.max(np.abs(got - amp * k * np.cos(k * u))) <= tol
    assert tol < 1e-4 * amp * k
    a = 3e2
    q = a * u * u
    got = locus.slope(q, du, False)
    np.testing.assert_allclose(got[1:-1], 2 * a * u[1:-1], rtol=0, atol=1e-9 * 2 * a * u[-1])
    assert got[0] == pytest.approx(a * du, rel=1e-9)
    assert got[-1] == pytest.approx(2 * a * u[-1] - a * du, rel=1e-9)


@pytest.mark.parametrize("frac", [0.37, 0.8])
def test_locus_between_samples_of_a_single_peak_is_its_circle(frac):
    """The locus at u = (i + frac) du (the refinement's in-cell nodes) of one sample at s0 on a floor -10 R
    below: the peak's circle sqrt(R^2 - (u - s0)^2), slope (s0 - u) / sqrt(.); the peak wins and is a corner
    (no refinement), so exact to the sqrt's rounding (test_envelope's frac = 0 case)."""
    du, n, s0 = 1e-6, 2001, 1000
    h = np.full(n, -10 * R)
    h[s0] = 0.0
    rows = np.arange(600, 1400)
    for compiled in (True, False):
        value, off = locus.dilate(h, du, R, False, frac, rows, compiled=compiled)
        d = (rows + frac - s0) * du
        np.testing.assert_allclose(value, np.sqrt(R * R - d * d), rtol=0, atol=8 * EPS * R)
        np.testing.assert_allclose(off, -d, rtol=0, atol=1e-9 * du)


def test_run_profile_of_a_gentle_sine_is_its_own_envelope_with_the_crests_under_the_centre():
    """run_profile on the minimal scenario's sine (A = 0.3 mm, lambda = 10 mm, R A k^2 = 0.059 < 1): x runs
    0 .. v T at dx = min(R / 100, lambda / 200) = 5 um (ending within dx / 2 of v T), height is h(u = -x), the closing is h itself (within
    twice the sample bound) and L - R >= h, with L - R = h at the crests and troughs (h' = 0: the centre right
    above the contact point; the grid misses the extremum by dx / 2, a (dx / 2)^2 R (A k^2)^2 difference)."""
    from conftest import make_scenario
    from hapamp_sim.blocks import surface
    sc = make_scenario()
    p = env.run_profile(sc.data)
    x, h, c, lr = p["x"], p["height"], p["envelope"], p["locus_minus_radius"]
    amp, lam, dx = 0.3e-3, 10e-3, 5e-6
    k = 2 * math.pi / lam
    assert float(p["spacing"]) == pytest.approx(dx, rel=1e-12)
    assert float(p["tip_radius"]) == R and float(p["lookup_error"]) == 0.0
    assert x[0] == 0.0 and abs(x[-1] - 5e-3 * 10.0) <= 0.5 * dx and np.all(np.diff(x) > 0)
    np.testing.assert_allclose(h, surface.heights(surface.params(sc.data), -x), rtol=0, atol=1e-18)
    bound = dx * dx / 8 * (amp * k * k / (1 - R * amp * k * k) + (1 + (amp * k) ** 2) ** 1.5 / R)
    assert np.max(np.abs(c - h)) <= 2 * bound
    assert np.all(lr >= h - bound)
    for i in (np.argmax(h), np.argmin(h)):
        assert lr[i] == pytest.approx(h[i], abs=bound + (dx / 2) ** 2 * R * (amp * k * k) ** 2)


def test_run_profile_of_a_table_starts_on_its_nodes_and_covers_the_travel():
    """A periodic table (a gentle sine, lambda = 10 mm, du = 5 um: no refinement, du^2 / (8 R) < LOOKUP_TARGET) whose first node is at u0 = 3.0003 mm, off
    the origin and off the du grid through 0: run_profile samples at the table's own nodes (u - u0 a whole
    number of du, so the heights are the table's samples) and still covers x = 0 .. v T, ending within
    dx / 2 of v T."""
    from conftest import make_scenario
    from hapamp_sim.blocks import surface
    amp, lam, du, u0 = 0.3e-3, 10e-3, 5e-6, 3.0003e-3
    n = int(round(lam / du))
    samples = amp * np.sin(2 * math.pi * (u0 + du * np.arange(n)) / lam)
    sf = surface.tabulated(u0, du, samples, periodic=True, tip_radius=R, period=lam)

    @surface.kind("tab_offset_test", requires=(), doc="test: a table off the origin")
    def _tab(d):
        return sf

    try:
        p = env.run_profile(make_scenario(surface__kind="tab_offset_test").data)
    finally:
        surface.unregister("tab_offset_test")
    x, h = p["x"], p["height"]
    assert sf.tab_du == du and float(p["spacing"]) == du
    assert x[0] == pytest.approx(0.0, abs=0.5 * du) and abs(x[-1] - 5e-3 * 10.0) <= 0.5 * du
    node = (-x - u0) / du
    np.testing.assert_allclose(node, np.round(node), rtol=0, atol=1e-6)
    np.testing.assert_allclose(h, samples[np.round(node).astype(np.int64) % n], rtol=0, atol=1e-15)
