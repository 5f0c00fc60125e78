"""The tip-centre locus of a sampled profile, and the bounds of its table's lookup (surface_description.tabulated's).

A sphere of radius R (the read-head tip) resting on a profile h(s) (m, up positive, s along the
profile coordinate u of the kernel) has its centre on the locus, the profile dilated by the tip disc:

    L(u) = max over |s - u| < R of  h(s) + sqrt(R^2 - (u - s)^2)                        (1)

with slope, by the envelope theorem at the maximising contact point s*,

    L'(u) = (s* - u) / sqrt(R^2 - (s* - u)^2)    (= h'(s*) where the contact is smooth). (2)

The profile the tip traces, the closing (3), is the erosion of L by the same disc: blocks/envelope.py.

L is computed exactly over the samples h_i = h(u0 + i du): the maximum is taken over every sample inside the
disc, then refined by the vertex of the parabola through the best sample and its two neighbours where f is
smooth on the sample scale (|f''| <= REFINE_CURVATURE / R; at a corner or a crease the sample extremum
stands: a parabola would overshoot it). The sample maximum of f(s) = h(s) + sqrt(R^2 - (u - s)^2) lies below
the continuous one by at most max|f''| du^2 / 8, |f''| <= |h''| + (1 + L'^2)^(3/2) / R (2.5e-10 m at
du = 1 um, R = 0.5 mm and a gentle profile); the parabolic vertex removes that leading term (error
O(du^3 f''')). Periodic profiles wrap; otherwise the profile is taken as absent beyond its ends (the
locus is then only valid one tip radius inside them: the lowerings pad the travel).

The table's side: slopes (`slope`), the C1 Hermite interpolation the kernel does (`hermite`, vectorised), the
lookup bound of each cell (`lookup_bound`, `node_error`), the cells' extremes (`cell_extremes`) and the split
of creased cells (`crease_cells`; docs/envelope.md).

Cost: (2 R / du + 1) operations per sample per pass: a numba loop (hapamp_sim/morphology.py, outside the
blocks: compiled on first use, cached on disk) when numba is installed, else chunked numpy, the same bits
(2e5 samples at du = 1 um with R = 0.5 mm: about 0.8 s a pass compiled, 2.3 s in numpy, on this shared
2-core VM; benchmarks/bench_tabulated.py measures it).

Light: numpy is imported inside the functions.
"""
from __future__ import annotations

import math

from ..jit import HAVE_NUMBA

#: The parabolic refinement applies where |f''| <= REFINE_CURVATURE / R (f smooth on the sample scale: the
#: disc's own curvature is (1 + f'^2)^(3/2) / R, 2.8 / R at slope 1); elsewhere the sample extremum stands.
REFINE_CURVATURE = 4.0

#: elements of one chunk's (rows x window) array (16 MB of float64): bounds the memory of a pass.
CHUNK_ELEMENTS = 1 << 21


def _half_width(radius: float, du: float, frac: float) -> int:
    """Samples each side of an output point at fraction frac of a cell that the disc can reach."""
    return int(math.ceil(radius / du + abs(frac))) + 1


def dilate(g, du: float, radius: float, periodic: bool, frac: float = 0.0, rows=None, compiled: bool = True):
    """max over samples of g(s) + sqrt(R^2 - (u - s)^2), at u = u0 + (i + frac) du for i in rows.

    g: float64 samples (m) at spacing du (m); radius R (m); frac in [0, 1); rows: sample indices
    (default all); compiled: use the numba loop when numba is installed (same bits as the numpy
    pass, faster). Returns (value, offset): the refined maximum (m) and the maximiser s* - u (m,
    |s* - u| < R). Beyond the ends of a non-periodic g nothing is there (-inf).
    """
    import numpy as np
    from numpy.lib.stride_tricks import sliding_window_view
    g = np.asarray(g, dtype=np.float64)
    n = len(g)
    w = _half_width(radius, du, frac)
    o = np.arange(-w, w + 1)
    d = (o - frac) * du
    inside = np.abs(d) < radius
    disc = np.full(len(o), -np.inf)
    disc[inside] = np.sqrt(radius * radius - d[inside] * d[inside])
    if periodic:
        gp = g[np.arange(-w, n + w) % n]
    else:
        gp = np.concatenate([np.full(w, -np.inf), g, np.full(w, -np.inf)])
    win = sliding_window_view(gp, 2 * w + 1)  # row i: g[i - w .. i + w]
    rows = np.arange(n) if rows is None else np.asarray(rows, dtype=np.int64)
    value = np.empty(len(rows))
    offset = np.empty(len(rows))
    step = max(1, CHUNK_ELEMENTS // (2 * w + 1))
    last = 2 * w
    smooth = REFINE_CURVATURE / radius * du * du
    if compiled and HAVE_NUMBA:  # the same arithmetic, row by row (hapamp_sim/morphology.py)
        from ..morphology import dilate_rows
        j = np.empty(len(rows), dtype=np.int64)
        dj = np.empty(len(rows))
        dilate_rows(np.ascontiguousarray(gp), disc, rows, smooth, value, j, dj)
        offset[:] = (j - w + dj - frac) * du
        return value, offset
    for a in range(0, len(rows), step):
        r = rows[a:a + step]
        v = win[r] + disc
        k = np.arange(len(r))
        j = np.argmax(v, axis=1)
        v0 = v[k, j]
        vm = v[k, np.maximum(j - 1, 0)]
        vp = v[k, np.minimum(j + 1, last)]
        den = vm - 2.0 * v0 + vp
        # refine only where f is smooth on the sample scale (|f''| du^2 = -den): at a corner of the profile
        # or a crease of the locus den is O(slope jump * du), and the parabola would overshoot the corner
        ok = (j > 0) & (j < last) & np.isfinite(vm) & np.isfinite(vp) & (den < 0.0) & (-den <= smooth)
        # v0 is the largest of the three, so |vm - vp| <= -den: the vertex stays within half a sample
        diff = np.where(ok, vm - vp, 0.0)  # (-inf) - (-inf) at an end is no refinement, not NaN
        dj = 0.5 * diff / np.where(ok, den, -1.0)
        value[a:a + step] = v0 - 0.25 * diff * dj
        offset[a:a + step] = (j - w + dj - frac) * du
    return value, offset


def locus(h, du: float, radius: float, periodic: bool, frac: float = 0.0, rows=None):
    """The tip-centre locus (1) and its slope (2) at u0 + (i + frac) du: (L (m), L' (-))."""
    value, slope, _ = locus_refined(h, du, radius, periodic, frac, rows)
    return value, slope


def locus_refined(h, du: float, radius: float, periodic: bool, frac: float = 0.0, rows=None):
    """locus(...) and which values the parabola refined (the maximiser off the sample grid): (L, L', mask)."""
    import numpy as np
    value, off = dilate(h, du, radius, periodic, frac, rows)
    # |off| < R: a disc-edge sample (off -> R) would be a vertical wall, excluded by construction
    slope = off / np.sqrt(radius * radius - off * off)
    # dilate's own test, at the maximising sample: f smooth on the sample scale, so the parabola refined it
    g = np.asarray(h, dtype=np.float64)
    n = len(g)
    rows = np.arange(n) if rows is None else np.asarray(rows, dtype=np.int64)
    o = np.round(off / du + frac).astype(np.int64)
    v = []
    for e in (-1, 0, 1):
        k = rows + o + e
        d = (o + e - frac) * du
        gk = g[k % n] if periodic else np.where((k >= 0) & (k < n), g[np.clip(k, 0, n - 1)], -np.inf)
        inside = np.abs(d) < radius
        v.append(np.where(inside, gk + np.sqrt(np.where(inside, radius * radius - d * d, 1.0)), -np.inf))
    with np.errstate(invalid="ignore"):  # (-inf) - (-inf) at an end: NaN, not refined
        den = v[0] - 2.0 * v[1] + v[2]
        ok = np.isfinite(den) & (den < 0.0) & (-den <= REFINE_CURVATURE / radius * du * du)
    return value, slope, ok


def slope(h, du: float, periodic: bool):
    """dh/du of samples h at spacing du: central differences (one-sided at the ends of a non-periodic
    profile). Error du^2 |h'''| / 6 where h is smooth; at an unresolved corner the slope is the chord's."""
    import numpy as np
    h = np.asarray(h, dtype=np.float64)
    if periodic:
        return (np.roll(h, -1) - np.roll(h, 1)) / (2.0 * du)
    return np.gradient(h, du)


#: Cubic Hermite interpolation of a function with a slope jump Delta inside a cell of width du errs by
#: at most (4/27) du |Delta| (the kink at a node; 2/16 with the kink mid-cell): see docs/envelope.md.
KINK_CONSTANT = 4.0 / 27.0


def lookup_bound(values, slopes, du: float, periodic: bool, radius: float, sample_du=None, refined=None):
    """Per-cell bound (m) of the C1 Hermite lookup error of a table (values, slopes) at spacing du.

    KINK_CONSTANT du |L'_{i+1} - L'_i| is the worst case of a slope jump inside the cell (a crease of
    the locus, where the tip bridges a trough), and for a smooth function it exceeds the Hermite
    remainder du^4 |L''''| / 384 (it is KINK_CONSTANT |L''| du^2); du^2 / (8 R) covers the curvature of
    the arcs meeting at a crease (at most 1 / R each). sample_du: the profile's sample spacing (m); when
    given, the node values' own error (node_error, the larger of the cell's two nodes; refined: which
    nodes the parabola refined, None for none) is added.
    Returns one bound per cell (n, or n - 1).
    """
    import numpy as np
    s = np.asarray(slopes, dtype=np.float64)
    jump = np.abs(np.roll(s, -1) - s) if periodic else np.abs(np.diff(s))
    out = KINK_CONSTANT * du * jump + du * du / (8.0 * radius)
    if sample_du is not None:
        e = node_error(s, sample_du, radius, refined)
        out = out + (np.maximum(e, np.roll(e, -1)) if periodic else np.maximum(e[:-1], e[1:]))
    return out


def hermite(values, slopes, u0: float, du: float, period: float, u):
    """Vectorised C1 cubic Hermite interpolation of a table (values, slopes) at spacing du from u0,
    wrapping with `period` (m) when > 0, held at the end values otherwise: (y, y') at u (numpy)."""
    import numpy as np
    y_tab = np.asarray(values, dtype=np.float64)
    m_tab = np.asarray(slopes, dtype=np.float64)
    n = len(y_tab)
    x = (np.asarray(u, dtype=np.float64) - u0) / du
    x = np.where(np.isfinite(x), x, 0.0)
    if period > 0.0:
        x = x - n * np.floor(x / n)
        i = np.minimum(x.astype(np.int64), n - 1)
        j = np.where(i + 1 < n, i + 1, 0)
        t = x - i
    else:
        x = np.clip(x, 0.0, n - 1)
        i = np.minimum(x.astype(np.int64), n - 2)
        j = i + 1
        t = x - i
    y0, y1 = y_tab[i], y_tab[j]
    m0, m1 = m_tab[i] * du, m_tab[j] * du
    dy = y1 - y0
    a = 3.0 * dy - 2.0 * m0 - m1
    b = m0 + m1 - 2.0 * dy
    return y0 + t * (m0 + t * (a + t * b)), (m0 + t * (2.0 * a + 3.0 * t * b)) / du


def cell_extremes(values, slopes, du: float, periodic: bool):
    """(upper, lower) bounds (m) of the Hermite interpolant of a table over every cell.

    On a cell H(t) = (1 - t) y0 + t y1 + t (1 - t) [(1 - t)(m0 - dy) - t (m1 - dy)] (m = slope du,
    dy = y1 - y0); the bracket is within max(|m0 - dy|, |m1 - dy|) and t (1 - t) <= 1/4."""
    import numpy as np
    y = np.asarray(values, dtype=np.float64)
    m = np.asarray(slopes, dtype=np.float64) * du
    if periodic:
        y1, m1 = np.roll(y, -1), np.roll(m, -1)
        y0, m0 = y, m
    else:
        y0, y1, m0, m1 = y[:-1], y[1:], m[:-1], m[1:]
    dy = y1 - y0
    bulge = 0.25 * np.maximum(np.abs(m0 - dy), np.abs(m1 - dy))
    return float(np.max(np.maximum(y0, y1) + bulge)), float(np.min(np.minimum(y0, y1) - bulge))


def node_error(slopes, du: float, radius: float, refined=None):
    """Bound (m) of a sampled node value's own error against the maximum over the continuous profile.

    Unrefined (a corner or crease, or refined=None): the sample maximum of f = h + disc lies below the
    continuous one by at most |f''| du^2 / 8, the disc's |f''| = (1 + L'^2)^(3/2) / R (3e-8 m at L' = 5,
    du = 1 um, R = 0.5 mm). Refined (refined[i] true: the parabola through three samples): its error
    f''' (x + du) x (x - du) / 6 is at most 0.385 du^3 |f'''| / 6 within a sample of the vertex, with
    the disc's |f'''| = 3 |L'| (1 + L'^2)^2 / R^2 (1.6e-13 m on surface 1 at 1 um).
    The profile's own h'', h''' are taken as resolved by its sampling (surface_kinds' rule)."""
    import numpy as np
    s = np.asarray(slopes, dtype=np.float64)
    q = 1.0 + s * s
    coarse = q ** 1.5 * du * du / (8.0 * radius)
    if refined is None:
        return coarse
    fine = (0.385 / 6.0) * 3.0 * np.abs(s) * q * q * du ** 3 / (radius * radius)
    return np.where(refined, fine, coarse)


def _sample_max(h, du: float, radius: float, periodic: bool, cells, frac):
    """Unrefined sample maximum of h_k + sqrt(R^2 - ((k - i - f) du)^2) at u = (i + f) du, for each cell i
    and its own fraction f: (k: the maximising sample, unwrapped; value (m); slope L' (-))."""
    import numpy as np
    h = np.asarray(h, dtype=np.float64)
    n = len(h)
    w = _half_width(radius, du, 1.0)
    o = np.arange(-w, w + 2)
    cells = np.asarray(cells, dtype=np.int64)
    frac = np.broadcast_to(np.asarray(frac, dtype=np.float64), cells.shape)
    k = cells[:, None] + o[None, :]
    d = (o[None, :] - frac[:, None]) * du
    inside = np.abs(d) < radius
    if periodic:
        g = h[k % n]
    else:
        g = np.where((k >= 0) & (k < n), h[np.clip(k, 0, n - 1)], -np.inf)
    v = np.where(inside, g + np.sqrt(np.where(inside, radius * radius - d * d, 1.0)), -np.inf)
    j = np.argmax(v, axis=1)
    r = np.arange(len(cells))
    dd = d[r, j]
    return k[r, j], v[r, j], -dd / np.sqrt(radius * radius - dd * dd)


#: bisection steps locating a crease inside a cell (2^-50 of a cell)
CREASE_STEPS = 50


def crease_cells(h, values, slopes, du: float, radius: float, periodic: bool, cells):
    """Records for cells whose locus is not one smooth cubic (tabulated's creased table; docs/envelope.md).

    For each cell i (from node i to node i + 1), the maximising sample k(f) of the sampled locus is
    followed across the cell: where it jumps (a crease: two arcs meet, where the tip bridges a trough or
    lands after a fall) the crease fraction t_c is found by bisection; each side of it is either the
    circle of one sample (the maximiser fixed on that side and the node value that circle's: exact) or a
    Hermite cubic between the node and the crease (bound KINK_CONSTANT w |Delta L'| + w^2 / (8R) +
    node_error over its width w). A cell with no jump whose maximiser is one sample is that sample's
    circle over the whole cell (t_c = 1). Returns (records (c, 7): t_c, kind_L, a_L, b_L, kind_R, a_R,
    b_R; kind 1: circle of the sample at offset a (m, from node i) and height b; kind 0: Hermite to
    (value a, slope b) at the crease), the cells they belong to, their bounds (m)).
    """
    import numpy as np
    h = np.asarray(h, dtype=np.float64)
    lo = np.asarray(values, dtype=np.float64)
    lp = np.asarray(slopes, dtype=np.float64)
    n = len(h)
    cells = np.asarray(cells, dtype=np.int64)
    if len(cells) == 0:
        return np.zeros((0, 7)), cells, np.zeros(0)
    k0, _, _ = _sample_max(h, du, radius, periodic, cells, 0.0)
    k1, _, _ = _sample_max(h, du, radius, periodic, cells, 1.0)
    # The maximiser k(f) never decreases along a cell (two equal circles, the later one's centre to the
    # right, differ by a decreasing function: once the later wins it keeps winning), so a cell holds a
    # crease only where |k1 - k0| > 2, and is whole only where k1 == k0; any other cell's record is
    # dropped (below), so it is not computed. The bisection runs on the |k1 - k0| > 2 cells alone; on a
    # k1 == k0 cell it would move fl only (right always true: fl -> 1 - 2^-50, fr = 1), given directly.
    # (A very rough profile flags tens of thousands of cells, each step a cells x 2R/du evaluation.)
    some = (k1 == k0) | (np.abs(k1 - k0) > 2)
    cells, k0, k1 = cells[some], k0[some], k1[some]
    nxt = (cells + 1) % n
    fl = np.zeros(len(cells))
    fr = np.ones(len(cells))
    kl, kr = k0.copy(), k1.copy()
    bis = np.nonzero(k1 != k0)[0]
    cb, flb, frb, klb, krb = cells[bis], fl[bis], fr[bis], kl[bis], kr[bis]
    f_same = 0.0
    for _ in range(CREASE_STEPS):
        f_same = 0.5 * (f_same + 1.0)
        if len(bis):
            fm = 0.5 * (flb + frb)
            km, _, _ = _sample_max(h, du, radius, periodic, cb, fm)
            right = np.abs(krb - km) >= np.abs(km - klb)  # the larger jump of the maximiser lies right of fm
            flb = np.where(right, fm, flb)
            klb = np.where(right, km, klb)
            frb = np.where(right, frb, fm)
            krb = np.where(right, krb, km)
    fl[:] = f_same
    fl[bis], fr[bis], kl[bis], kr[bis] = flb, frb, klb, krb
    crease = np.abs(kr - kl) > 2  # a contact point that jumps by more than the cell moves it
    _, vl, sl = _sample_max(h, du, radius, periodic, cells, fl)
    _, vr, sr = _sample_max(h, du, radius, periodic, cells, fr)

    def circle_value(k, f):
        d = (f - (k - cells)) * du
        return h[k % n] + np.sqrt(np.maximum(radius * radius - d * d, 0.0))

    def fixed(ka, fa, fb):  # the maximiser is sample ka at fa, fb and between
        kmid, _, _ = _sample_max(h, du, radius, periodic, cells, 0.5 * (fa + fb))
        return kmid == ka

    tol = 1e-13
    rec = np.zeros((len(cells), 7))
    bound = np.zeros(len(cells))
    # left side: node i .. t_c (t_c = 1 without a crease)
    tc = np.where(crease, fl, 1.0)
    left_circle = (k0 == kl) & fixed(k0, 0.0, tc) & (np.abs(circle_value(k0, 0.0) - lo[cells]) <= tol)
    right_circle = crease & (k1 == kr) & fixed(k1, fr, 1.0) & (np.abs(circle_value(k1, 1.0) - lo[nxt]) <= tol)
    whole = ~crease & left_circle & (k1 == k0) & (np.abs(circle_value(k0, 1.0) - lo[nxt]) <= tol)
    left_circle &= crease | whole
    keep = crease | whole
    rec[:, 0] = np.clip(tc, 1e-9, 1.0)
    rec[:, 1] = left_circle
    rec[:, 2] = np.where(left_circle, (k0 - cells) * du, vl)
    rec[:, 3] = np.where(left_circle, h[k0 % n], sl)
    rec[:, 4] = right_circle
    rec[:, 5] = np.where(right_circle, (k1 - cells) * du, vr)
    rec[:, 6] = np.where(right_circle, h[k1 % n], sr)
    wl, wr = tc * du, (1.0 - tc) * du
    bl = np.where(left_circle, 0.0, KINK_CONSTANT * wl * np.abs(sl - lp[cells]) + wl * wl / (8.0 * radius)
                  + np.maximum(node_error(sl, du, radius), node_error(lp[cells], du, radius)))
    br = np.where(right_circle | ~crease, 0.0,
                  KINK_CONSTANT * wr * np.abs(lp[nxt] - sr) + wr * wr / (8.0 * radius)
                  + np.maximum(node_error(sr, du, radius), node_error(lp[nxt], du, radius)))
    bound = np.maximum(bl, br)
    return rec[keep], cells[keep], bound[keep]
