"""The surface in the kernel: `SurfaceParams` and the jitable heights, derivatives and tip-centre locus.

u is the coordinate along +x in the platform frame (m); h(u) is the height above the surface's mean level
(m, up positive). The kernel gets `SurfaceParams` (built by surface_description.kernel_params): the kind
code, ONE float64 array `data` and the scalars it needs. Two forms, by the code:
- HARMONICS: data holds A, k, phi of each term in turn; h(u) = sum_i A_i sin(k_i u + phi_i);
- TABULATED: data holds h, h', L, L' of each sample in turn (the true profile and the tip-centre locus L,
  the profile dilated by the tip disc), read with C1 cubic Hermite interpolation in O(1); a creased table
  appends its cell map and records (CELL_RECORD floats each), the tip radius and the node count.
One array, because every array a numba named tuple carries costs its reference counting on each call it is
passed through: the contact's Newton search with eight arrays in the tuple took 600 ns a call against
235 ns with three scalars; one array 205 ns (a micro-benchmark of sphere_contact, this 2-core VM).

`height`, `height_derivatives` and `tip_locus` are the only kernel code that knows the surface (contact.py,
plant.py call them). Imports nothing heavy: the functions are plain Python until jit.enable() registers them.
"""
from __future__ import annotations

import math
from typing import Any, NamedTuple

from ..jit import jitable

#: kind codes of SurfaceParams.kind
HARMONICS = 0
TABULATED = 1


class SurfaceParams(NamedTuple):
    """The kernel's surface (SI units): kind code; data, a float64 array (HARMONICS: A (m), k (rad/m),
    phi (rad) of each term in turn; TABULATED: the table of `Surface`); tab_u0, tab_du, tab_period (m);
    crest (m, >= max h: the contact's clearance test)."""

    kind: int
    data: Any
    tab_u0: float
    tab_du: float
    tab_period: float
    crest: float


#: floats of one special cell's record in a creased table (tabulated: t_c, then each side's kind, a, b)
CELL_RECORD = 7


@jitable
def _tab_nodes(data):
    """Nodes of a TABULATED table: len / 4, or, for a creased table (length 1 mod 4), its last float."""
    m = len(data)
    if m % 4 == 1:
        return int(data[m - 1])
    return m // 4


@jitable
def _tab_cell(sp, u):
    """(i, j, t): the table cell [node i, node j] holding u and the fraction t of it (SurfaceParams of a
    TABULATED surface). Periodic tables wrap (j = 0 after the last node); others hold their end nodes
    beyond the ends (the lowerings pad the travel, so the tip never gets there)."""
    n = _tab_nodes(sp.data)
    x = (u - sp.tab_u0) / sp.tab_du
    if not x == x:  # NaN: a position gone bad upstream; the lookup stays in the table
        x = 0.0
    if sp.tab_period > 0.0:
        x -= n * math.floor(x / n)
        i = int(x)
        if i > n - 1:  # x / n rounded to 1
            i = n - 1
        t = x - i
        j = i + 1
        if j == n:
            j = 0
        return i, j, t
    if not x > 0.0:
        return 0, 1, 0.0
    if x >= n - 1:
        return n - 2, n - 1, 1.0
    i = int(x)
    return i, i + 1, x - i


@jitable
def _hermite(data, i, j, t, du, k):
    """C1 cubic Hermite interpolation of table column k (0: h, 2: the locus; the slope is column k + 1)
    between nodes i and j at fraction t: (y (m), y' (-), y'' (1/m))."""
    y0 = data[4 * i + k]
    m0 = data[4 * i + k + 1] * du
    m1 = data[4 * j + k + 1] * du
    dy = data[4 * j + k] - y0
    a = 3.0 * dy - 2.0 * m0 - m1
    b = m0 + m1 - 2.0 * dy
    return (y0 + t * (m0 + t * (a + t * b)), (m0 + t * (2.0 * a + 3.0 * t * b)) / du,
            (2.0 * a + 6.0 * t * b) / (du * du))


@jitable
def _piece(kind, a, b, y0, s0, y1, s1, w, t, x, radius):
    """One side of a creased cell: kind 1 the circle of one sample (a: its offset from the cell's first
    node, b: its height; exact), else the Hermite cubic from (y0, s0) to (y1, s1) over width w (m) at
    fraction t. x: the offset from the cell's first node (m). Returns (L, L')."""
    if kind > 0.5:
        d = x - a
        q = radius * radius - d * d
        if q < 1e-30 * radius * radius:  # the disc's edge: |d| < R holds at every point it covers
            q = 1e-30 * radius * radius
        r = math.sqrt(q)
        return b + r, -d / r
    m0 = s0 * w
    m1 = s1 * w
    dy = y1 - y0
    aa = 3.0 * dy - 2.0 * m0 - m1
    bb = m0 + m1 - 2.0 * dy
    return y0 + t * (m0 + t * (aa + t * bb)), (m0 + t * (2.0 * aa + 3.0 * t * bb)) / w


@jitable
def tip_locus(sp, u):
    """(L, L'): the tip-centre locus (m above the mean level) and its slope at u (TABULATED only)."""
    i, j, t = _tab_cell(sp, u)
    data = sp.data
    n = _tab_nodes(data)
    if len(data) > 4 * n:  # a creased table: cell i may hold a record (tabulated, docs/envelope.md)
        r = data[4 * n + i]
        if r >= 0.0:
            k = int(r)
            radius = data[len(data) - 2]
            du = sp.tab_du
            tc = data[k]
            if t < tc or tc >= 1.0:  # from node i to the crease (tc = 1: one circle over the whole cell)
                return _piece(data[k + 1], data[k + 2], data[k + 3], data[4 * i + 2], data[4 * i + 3],
                              data[k + 2], data[k + 3], tc * du, t / tc, t * du, radius)
            return _piece(data[k + 4], data[k + 5], data[k + 6], data[k + 5], data[k + 6],
                          data[4 * j + 2], data[4 * j + 3], (1.0 - tc) * du, (t - tc) / (1.0 - tc),
                          t * du, radius)
    y, yp, _ = _hermite(data, i, j, t, sp.tab_du, 2)
    return y, yp


@jitable
def height(sp, u):
    """h(u) in m (sp: SurfaceParams)."""
    if sp.kind == TABULATED:
        i, j, tt = _tab_cell(sp, u)
        return _hermite(sp.data, i, j, tt, sp.tab_du, 0)[0]
    t = sp.data
    # The first term alone, as the single sinusoid always computed it (bit for bit), then the rest.
    h = t[0] * math.sin(t[1] * u + t[2])
    for j in range(3, len(t), 3):
        h += t[j] * math.sin(t[j + 1] * u + t[j + 2])
    return h


@jitable
def height_derivatives(sp, u):
    """(h, dh/du, d2h/du2) at u (m, -, 1/m; sp: SurfaceParams)."""
    if sp.kind == TABULATED:
        i, j, tt = _tab_cell(sp, u)
        return _hermite(sp.data, i, j, tt, sp.tab_du, 0)
    t = sp.data
    s = math.sin(t[1] * u + t[2])
    c = math.cos(t[1] * u + t[2])
    h = t[0] * s
    hp = t[0] * t[1] * c
    hpp = -t[0] * t[1] * t[1] * s
    for j in range(3, len(t), 3):
        s = math.sin(t[j + 1] * u + t[j + 2])
        c = math.cos(t[j + 1] * u + t[j + 2])
        h += t[j] * s
        hp += t[j] * t[j + 1] * c
        hpp += -t[j] * t[j + 1] * t[j + 1] * s
    return h, hp, hpp
