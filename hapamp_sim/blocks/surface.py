"""The surface, one owner: every kind of profile, what the kernel evaluates and what is derived from it.

u is the coordinate along +x in the platform frame (m); h(u) is the height above the surface's mean
level (m, up positive). The tip sits at u = -x_platform, so at platform velocity v a spatial
frequency 1 / lambda is felt at the temporal frequency v / lambda.

Every kind lowers to one description, `Surface` (Python numbers: light), of one of two forms
(`kind` code):
- HARMONICS: h(u) = sum_i A_i sin(k_i u + phi_i), k_i = 2 pi / lambda_i (at least one term;
  the sinusoid is one term, flat is one term of amplitude 0);
- TABULATED: a sampled profile and the locus of the tip centre over it (the profile dilated by
  the tip disc, blocks/envelope.py), on a uniform grid (`tabulated`): the kernel interpolates both
  with C1 cubic Hermite polynomials on (value, slope) at the nodes, and the contact reads the locus
  in O(1) (contact.py; lookup error bound in `Surface.lookup_error`, docs/envelope.md).
Precomputed scalars go with it: the crest (an upper bound of max h, exact for one term, used by
the contact's clearance test), the trough (lower bound of min h), the characteristic spatial
period (the dominant component's wavelength; NaN when there is none, e.g. flat) and the margin of
profile shown beyond the travel at each end (hfield, drawings).

The kernel gets `SurfaceParams` (`kernel_params`, `make_params`): the kind code, ONE float64
array `data` (HARMONICS: A, k, phi of each term in turn; TABULATED: h, h', envelope, envelope' of
each sample in turn) and the scalars it needs. One array, because every array a numba named
tuple carries costs its reference counting on each call it is passed through: the contact's
Newton search with eight arrays in the tuple took 600 ns a call against 235 ns with three
scalars; one array 205 ns (a micro-benchmark of sphere_contact, this 2-core VM).

This module is the only code that knows heights and their derivatives (`height`,
`height_derivatives`: jitable, O(terms) a call), vectorised heights (`heights`), the minimum
radius of curvature, the characteristic frequencies, the hfield samples, the margin and the
surface's own validation (`check_extent`, `check_profile`, `check_sampling`, called by
config/scenario.py). Contact, plant, model, analysis, report and render ask it.

Kinds are registered with `@kind(name, requires=...)`: a function from the resolved nested
scenario to a `Surface` (usually through `harmonics(...)`). The schema's `surface.kind`
choices and its "required" marks come from this registry.

Light: imports without numpy (it is imported inside `kernel_params` and `heights`), so scenario
validation stays light.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Callable, Dict, Mapping, NamedTuple, Optional, Tuple

from ..dotted import nest
from ..jit import jitable

#: kind codes of SurfaceParams.kind
HARMONICS = 0
TABULATED = 1

#: m of surface beyond the platform's travel on each side (the hfield and the drawn profile), at least.
SURFACE_MARGIN = 5e-3
#: The read-head sphere's radius (m) where a scenario gives none: replica.tip_radius's default (config/schema.py
#: reads it), and the tip a partial scenario's surface locus is built for (envelope, surface_kinds).
TIP_RADIUS_DEFAULT = 0.5e-3
#: MuJoCo needs a positive hfield elevation range even for a flat surface (m).
MIN_RELIEF = 1e-6
#: MuJoCo's mjMAXVAL: it resets a position beyond it, so |u| stays below it (m).
MJ_MAXVAL = 1e10


class Surface(NamedTuple):
    """What every kind lowers to (SI units; Python numbers, light).

    kind: HARMONICS or TABULATED. Harmonics (one entry per term, at least one): amplitudes A_i (m),
    wavelengths lambda_i (m), wavenumbers k_i = 2 pi / lambda_i (rad/m), phases phi_i (rad).
    Tabulated (empty unless kind == TABULATED): table (h, h', envelope, envelope' of each sample in
    turn: m, -, m, -; the envelope is the tip-centre locus, the profile dilated by the tip disc; a
    read-only float64 numpy array), tab_u0 (m, first sample), tab_du (m, spacing), tab_period (m, 0
    when not periodic), tab_radius (m, the tip radius of the locus), lookup_error (m, bound of the
    C1 lookup error of the locus), tab_cells (a creased table's cell map, records, R and n, appended to
    the kernel's data; () when none).
    Scalars: crest (m, >= max h and >= max locus - tip radius), trough (m, <= min h), period (m,
    characteristic spatial period; NaN when there is none), margin (m, profile shown beyond each end
    of the travel).
    """

    kind: int
    amplitudes: Tuple[float, ...]
    wavelengths: Tuple[float, ...]
    wavenumbers: Tuple[float, ...]
    phases: Tuple[float, ...]
    table: Any
    tab_u0: float
    tab_du: float
    tab_period: float
    crest: float
    trough: float
    period: float
    margin: float
    tab_radius: float = 0.0
    lookup_error: float = 0.0
    tab_cells: Any = ()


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


# --------------------------------------------------------------------------- kernel (jitable)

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


# --------------------------------------------------------------------------- building the tuples

def harmonics(amplitudes, wavelengths, phases, period: Optional[float] = None,
              wavenumbers=None) -> Surface:
    """A HARMONICS surface from its terms (at least one).

    wavenumbers: 2 pi / lambda_i unless given. period: the characteristic spatial period; by
    default the wavelength of the largest-amplitude term (on a tie the longest of their wavelengths),
    NaN when every amplitude is 0. The margin
    is SURFACE_MARGIN or the longest wavelength if longer (a whole period of profile beyond each end).
    """
    amps = tuple(float(a) for a in amplitudes)
    lams = tuple(float(x) for x in wavelengths)
    phis = tuple(float(p) for p in phases)
    if not amps or not len(amps) == len(lams) == len(phis):
        raise ValueError("harmonics need as many amplitudes, wavelengths and phases, at least one")
    ks = (tuple(2.0 * math.pi / lam for lam in lams) if wavenumbers is None
          else tuple(float(k) for k in wavenumbers))
    crest = abs(amps[0])
    for a in amps[1:]:
        crest += abs(a)
    if period is None:  # the dominant term: the largest amplitude, on a tie the longest wavelength
        top = max(range(len(amps)), key=lambda i: (abs(amps[i]), lams[i]))
        period = lams[top] if amps[top] != 0.0 else math.nan
    return Surface(kind=HARMONICS, amplitudes=amps, wavelengths=lams, wavenumbers=ks, phases=phis, table=(),
                   tab_u0=0.0, tab_du=0.0, tab_period=0.0, crest=crest, trough=-crest, period=period,
                   margin=max(SURFACE_MARGIN, max(lams)))


#: The C1 lookup error of the locus a tabulated surface aims at (m): 1/30 of the contact's own
#: penetration F / k at the defaults (0.8 N / 3e6 N/m = 0.27 um); `tabulated` refines its table to it.
LOOKUP_TARGET = 1e-8
#: Refinement factors and table sizes `tabulated` allows itself (samples) before handing the bound on to
#: check_lookup (not a limit a scenario meets: surface_kinds.MAX_TABLE_SAMPLES, 2e6, refuses larger inputs).
MAX_REFINE = 16
MAX_REFINED_SAMPLES = 4_000_000
#: The lookup error a run may have, as a fraction of the contact's penetration F / k (check_lookup).
LOOKUP_FRACTION = 0.1


def tabulated(u0: float, du: float, h, *, periodic: bool, tip_radius: float, period: float = math.nan,
              margin: float = SURFACE_MARGIN) -> Surface:
    """A TABULATED surface of the true heights h (m, numpy float64) at u = u0 + i du (m).

    periodic: h is one period (len(h) du long) and repeats; tip_radius R (m): the locus is the profile
    dilated by the disc of radius R (envelope.py, exact over the samples). period: the characteristic
    spatial period (m; NaN for none); margin (m): profile shown beyond each end of the travel.
    The table holds h, h' (central differences) and the locus L, L' at every node. Where a cell's
    lookup bound (envelope.lookup_bound: a crease of the locus, where the tip bridges a trough) exceeds
    LOOKUP_TARGET, the table is refined by an integer factor (at most MAX_REFINE, MAX_REFINED_SAMPLES):
    the new nodes take the coarse cubic (which the finer Hermite reproduces exactly) except in the
    flagged cells, whose nodes get the exact locus. Where no factor within those caps reaches the target
    (a fall, a trough bridged sharply), the flagged cells are split at their creases instead
    (envelope.crease_cells: each side the exact circle of one sample or a Hermite cubic to the crease;
    tab_cells holds the cell map and records the kernel reads, docs/envelope.md). lookup_error is the
    bound that remains, the node values' own sampling error (envelope.node_error) included.
    """
    import numpy as np
    from . import envelope as env
    h = np.array(h, dtype=np.float64).ravel()
    du, radius = float(du), float(tip_radius)
    if not (du > 0.0 and math.isfinite(du) and radius > 0.0 and math.isfinite(radius)):
        raise ValueError(f"tabulated: du = {du!r} m and tip_radius = {radius!r} m must be positive and finite")
    if len(h) < 2 or not np.all(np.isfinite(h)):
        raise ValueError("tabulated: h needs at least two finite samples")
    n = len(h)
    hp = env.slope(h, du, periodic)
    lo, lp, refined = env.locus_refined(h, du, radius, periodic)
    ends = int(math.ceil(radius / du)) + 1
    if not periodic:
        # within R of a non-periodic table's ends the locus is not the profile's (no samples beyond them;
        # the lowerings pad the travel by more): its node values' error is not counted there
        refined[:ends] = True
        refined[-ends:] = True
    cells = env.lookup_bound(lo, lp, du, periodic, radius, sample_du=du, refined=refined)
    worst = float(cells.max()) if len(cells) else 0.0
    m = 1
    if worst > LOOKUP_TARGET:
        # refinement divides the Hermite part of a cell's bound by m at least (m^2 where smooth); the node
        # values' error stays: leave room for it
        kink = env.lookup_bound(lo, lp, du, periodic, radius)
        room = LOOKUP_TARGET - float((cells - kink).max())
        m_need = math.ceil(float(kink.max()) / room) if room > 0.0 else math.ceil(worst / LOOKUP_TARGET)
        m = int(min(MAX_REFINE, m_need, max(1, MAX_REFINED_SAMPLES // n)))
    extra = np.zeros(0)
    refined_table = None
    if m > 1:
        flagged = np.nonzero(cells > LOOKUP_TARGET)[0]
        nf = n * m if periodic else (n - 1) * m + 1
        uf = np.arange(nf) * (du / m)
        hf, hpf = env.hermite(h, hp, 0.0, du, n * du if periodic else 0.0, uf)
        lf, lpf = env.hermite(lo, lp, 0.0, du, n * du if periodic else 0.0, uf)
        hf[::m], hpf[::m], lf[::m], lpf[::m] = h, hp, lo, lp  # the coarse nodes exactly
        rf = np.ones(nf, dtype=bool)  # nodes off the flagged cells keep their coarse cells' bounds (below)
        rf[::m] = refined
        for q in range(1, m):  # the exact locus at the nodes inside the flagged cells
            lq, lpq, rq = env.locus_refined(h, du, radius, periodic, frac=q / m, rows=flagged)
            if not periodic:
                rq |= (flagged < ends) | (flagged >= n - 1 - ends)
            lf[flagged * m + q] = lq
            lpf[flagged * m + q] = lpq
            rf[flagged * m + q] = rq
        fine = env.lookup_bound(lf, lpf, du / m, periodic, radius, sample_du=du, refined=rf)
        # unflagged cells keep the coarse cubic, so the coarse bound of each such cell stands
        coarse_of_fine = np.arange(len(fine)) // m
        keep = cells[coarse_of_fine] <= LOOKUP_TARGET
        fine[keep] = cells[coarse_of_fine[keep]]
        refined_table = (hf, hpf, lf, lpf, du / m, float(fine.max()))
    if worst > LOOKUP_TARGET and (refined_table is None or refined_table[5] > LOOKUP_TARGET):
        # no refinement the caps allow reaches the target: try splitting the cells at their creases instead
        flagged = np.nonzero(cells > LOOKUP_TARGET)[0]
        rec, where, bound = env.crease_cells(h, lo, lp, du, radius, periodic, flagged)
        split = cells.copy()
        split[where] = bound
        best = worst if refined_table is None else refined_table[5]
        if len(where) and float(split.max()) < best:
            worst, refined_table = float(split.max()), None
            cmap = np.full(len(cells) if periodic else n, -1.0)
            cmap[where] = 5 * n + CELL_RECORD * np.arange(len(where))
            pad = (-(n + CELL_RECORD * len(where) + 1)) % 4
            extra = np.concatenate([cmap, rec.ravel(), np.zeros(pad), [radius, float(n)]])
    if refined_table is not None:
        h, hp, lo, lp, du, worst = refined_table
    hi_h, lo_h = env.cell_extremes(h, hp, du, periodic)
    hi_l, _ = env.cell_extremes(lo, lp, du, periodic)
    table = np.empty(4 * len(h))
    table[0::4], table[1::4], table[2::4], table[3::4] = h, hp, lo, lp
    table.flags.writeable = False
    extra.flags.writeable = False
    return Surface(kind=TABULATED, amplitudes=(), wavelengths=(), wavenumbers=(), phases=(), table=table,
                   tab_u0=float(u0), tab_du=du, tab_period=len(h) * du if periodic else 0.0,
                   crest=max(hi_h, hi_l - radius), trough=lo_h, period=float(period), margin=float(margin),
                   tab_radius=radius, lookup_error=worst, tab_cells=extra)


def kernel_params(sf: Surface) -> SurfaceParams:
    """The kernel's SurfaceParams of a Surface (data as a float64 numpy array)."""
    import numpy as np
    if sf.kind == TABULATED:
        # a writable copy: numba types a read-only array apart, which would compile the loop a second time
        data = np.array(sf.table, dtype=np.float64, order="C")
        if len(sf.tab_cells):  # a creased table: the cell map, records, radius and node count follow
            data = np.concatenate([data, np.asarray(sf.tab_cells, dtype=np.float64)])
        return SurfaceParams(kind=TABULATED, data=data,
                             tab_u0=float(sf.tab_u0), tab_du=float(sf.tab_du),
                             tab_period=float(sf.tab_period), crest=float(sf.crest))
    flat = [x for i in range(len(sf.amplitudes)) for x in (sf.amplitudes[i], sf.wavenumbers[i], sf.phases[i])]
    return SurfaceParams(kind=int(sf.kind), data=np.ascontiguousarray(flat, dtype=np.float64),
                         tab_u0=float(sf.tab_u0), tab_du=float(sf.tab_du), tab_period=float(sf.tab_period),
                         crest=float(sf.crest))


def sine(amplitude: float, wavenumber: float, phase: float = 0.0) -> SurfaceParams:
    """The kernel's tuple of A sin(k u + phi) given by its wavenumber (rad/m): for tests and tools."""
    return kernel_params(harmonics([amplitude], [2.0 * math.pi / wavenumber], [phase], wavenumbers=[wavenumber]))


# --------------------------------------------------------------------------- the registry of kinds

class Kind(NamedTuple):
    """A registered kind: name, the scenario keys it requires, its lowering d -> SurfaceParams, a doc line."""

    name: str
    requires: Tuple[str, ...]
    lower: Callable[[Mapping], Surface]
    doc: str


#: name -> Kind, in registration order (the schema's choices order).
KINDS: Dict[str, Kind] = {}


def kind(name: str, requires: Tuple[str, ...] = (), doc: str = ""):
    """Decorator registering `lower(d) -> Surface` as surface kind `name`.

    d is the resolved nested scenario (d["surface"] its section). requires: dotted keys the
    scenario must give for this kind (a key every kind requires is marked required in the schema).
    """
    def register(lower):
        if name in KINDS:
            raise ValueError(f"surface kind {name!r} is already registered")
        KINDS[name] = Kind(name, tuple(requires), lower, doc)
        return lower
    return register


def unregister(name: str) -> None:
    """Remove a kind (tests that add a toy kind)."""
    del KINDS[name]


class _KindNames(Sequence):
    """The registered kind names, read live (schema's `surface.kind` choices)."""

    def __getitem__(self, i):
        return tuple(KINDS)[i]

    def __len__(self):
        return len(KINDS)

    def __repr__(self):
        return repr(tuple(KINDS))


KIND_NAMES = _KindNames()


def required_by_every_kind(path: str) -> bool:
    """True when every registered kind requires the dotted key (the schema marks it required)."""
    return bool(KINDS) and all(path in k.requires for k in KINDS.values())


def missing_keys(kind_name: str, given) -> Tuple[str, ...]:
    """The keys kind_name requires that `given` (a container of dotted keys) lacks."""
    return tuple(p for p in KINDS[kind_name].requires if p not in given)


def params(d: Mapping) -> Surface:
    """The lowered surface of a resolved nested scenario d (Python numbers: light)."""
    # roughness or defects on a harmonic kind lower it to TABULATED (surface_kinds)
    return surface_kinds.overlaid(d, KINDS[d["surface"]["kind"]].lower(d))


def make_params(d: Mapping) -> SurfaceParams:
    """The kernel's surface tuple of a resolved nested scenario d."""
    sf = params(d)
    if sf.kind == TABULATED and sf.tab_radius != d["replica"]["tip_radius"]:
        # the locus is the profile dilated by the tip: another tip would ride another locus
        raise ValueError(f"the tabulated surface's locus was built for a tip of radius {sf.tab_radius!r} m, "
                         f"the scenario's replica.tip_radius is {d['replica']['tip_radius']!r} m")
    return kernel_params(sf)


# --------------------------------------------------------------------------- derived quantities

def heights(sp: Surface, u):
    """Vectorised h(u) (numpy array in m) of a Surface, for the model's hfield, analysis and drawings."""
    import numpy as np
    if sp.kind == TABULATED:
        return table_heights(sp, u)[0]
    u = np.asarray(u, dtype=float)
    a, k, p = sp.amplitudes, sp.wavenumbers, sp.phases
    h = a[0] * np.sin(k[0] * u + p[0])
    for i in range(1, len(a)):
        h = h + a[i] * np.sin(k[i] * u + p[i])
    return h


def table_heights(sp: Surface, u, column: int = 0):
    """(y, y') of a TABULATED surface at u (numpy, m and -): column 0 the true profile h, 2 the locus L;
    the kernel's C1 Hermite interpolation, vectorised."""
    from .envelope import hermite
    t = sp.table
    return hermite(t[column::4], t[column + 1::4], sp.tab_u0, sp.tab_du, sp.tab_period, u)


def table_locus(sp: Surface, u):
    """(L, L') of a TABULATED surface at u (numpy, m and -): the kernel's tip_locus, vectorised (the Hermite
    of the locus column, and the kernel's own evaluation in the cells a creased table splits)."""
    import numpy as np
    u = np.asarray(u, dtype=np.float64)
    y, yp = table_heights(sp, u, 2)
    if len(sp.tab_cells):
        n = len(sp.table) // 4
        x = (u - sp.tab_u0) / sp.tab_du
        x = np.where(np.isfinite(x), x, 0.0)
        if sp.tab_period > 0.0:
            i = np.minimum((x - n * np.floor(x / n)).astype(np.int64), n - 1)
        else:
            i = np.clip(x, 0.0, n - 2).astype(np.int64)
        special = np.nonzero(np.asarray(sp.tab_cells[:n])[i] >= 0.0)[0]
        if len(special):
            kp = kernel_params(sp)
            for q in special:
                y[q], yp[q] = tip_locus(kp, float(u[q]))
    return y, yp


def crest_height(sp) -> float:
    """Highest point of the profile above its mean level (m; an upper bound for several terms)."""
    return sp.crest


def curvature_bound(sp: Surface) -> float:
    """Largest curvature of the profile (1/m): A k^2 for one term, sum A_i k_i^2 (a bound) for more;
    tabulated: the largest |h''| of the table's cubics (a sharp corner gives about slope jump / du)."""
    if sp.kind == TABULATED:
        import numpy as np
        h, s = np.asarray(sp.table[0::4]), np.asarray(sp.table[1::4])
        if sp.tab_period > 0.0:
            h1, s1, h0, s0 = np.roll(h, -1), np.roll(s, -1), h, s
        else:
            h0, h1, s0, s1 = h[:-1], h[1:], s[:-1], s[1:]
        mean = (h1 - h0) / sp.tab_du
        # h'' of a cell's cubic is linear in t: its ends (6 S - 4 s0 - 2 s1) / du and (-6 S + 2 s0 + 4 s1) / du
        ends = np.maximum(np.abs(6.0 * mean - 4.0 * s0 - 2.0 * s1), np.abs(-6.0 * mean + 2.0 * s0 + 4.0 * s1))
        return float(np.max(ends)) / sp.tab_du
    a, k = sp.amplitudes, sp.wavenumbers
    curv = abs(a[0]) * k[0] * k[0]
    for i in range(1, len(a)):
        curv += abs(a[i]) * k[i] * k[i]
    return curv


def min_radius_of_curvature(sp: Surface) -> float:
    """Smallest radius of curvature of the profile, 1 / (A k^2) for a sinusoid, in m (inf if flat)."""
    curv = curvature_bound(sp)
    return math.inf if curv == 0.0 else 1.0 / curv


def spatial_frequency(sp: Surface) -> float:
    """Characteristic spatial frequency 1 / period (1/m); NaN when the surface has none (flat)."""
    return 1.0 / sp.period


def temporal_frequency(sp: Surface, velocity: float) -> float:
    """Characteristic frequency felt at platform velocity v (Hz): v / period; NaN when none (flat)."""
    return velocity / sp.period


def is_textured(sp: Surface) -> bool:
    """True when the surface has a characteristic period (the periodic summary keys apply)."""
    return math.isfinite(sp.period)


def characteristic_frequency(d: Mapping, velocity: Optional[float] = None) -> float:
    """Characteristic temporal frequency (Hz) of scenario d's surface at platform velocity
    (default d's platform.velocity): v / period, NaN when the surface has none (flat)."""
    v = d["platform"]["velocity"] if velocity is None else velocity
    return temporal_frequency(params(d), v)


def display_length(sp: Surface) -> float:
    """A length that shows the texture in a drawing (m): the characteristic period, else the
    longest component's wavelength (flat: its unused one), else SURFACE_MARGIN."""
    if is_textured(sp):
        return sp.period
    if sp.kind == TABULATED:  # no period (random, profile): a margin's worth of it
        return SURFACE_MARGIN
    return max(sp.wavelengths) if len(sp.wavelengths) else SURFACE_MARGIN


def margin(sp: Surface) -> float:
    """Surface built beyond the travel on each side (m)."""
    return sp.margin


def hfield_range(sp: Surface) -> Tuple[float, float]:
    """(low, relief) from the bounds: the hfield's zero elevation relative to the mean level and
    its elevation range (m), relief = crest - trough (at least MIN_RELIEF), centred on the profile."""
    relief = max(sp.crest - sp.trough, MIN_RELIEF)
    low = 0.5 * (sp.crest + sp.trough) - 0.5 * relief
    return low, relief


def hfield_samples(sp: Surface, u):
    """(elevations 0..1 at the sample points u (m), low, relief): the hfield's data, its zero
    elevation relative to the mean level and its range (m).

    MuJoCo rescales an hfield's data to span [0, 1] when it compiles, so the range must be the
    samples' own: low = min h, relief = max h - min h. One term (sinusoid, flat) keeps the range
    of its bounds +-A (`hfield_range`), as it always had (results bit for bit): its samples reach
    the crests within A (pi dx / lambda)^2 / 2 (0.15 um at the paper's 0.1 mm for 10 mm), which is
    all MuJoCo's rescaling stretches it by."""
    h = heights(sp, u)
    if sp.kind == HARMONICS and len(sp.amplitudes) == 1:
        low, relief = hfield_range(sp)
    else:
        low = float(h.min())
        relief = max(float(h.max()) - low, MIN_RELIEF)
    return (h - low) / relief, low, relief


# --------------------------------------------------------------------------- validation

def _lowered(f: Mapping) -> Surface:
    """The lowered surface of flat {dotted: value} scenario values."""
    return params(nest(f))


def _base(f: Mapping) -> Surface:
    """The kind's own lowering before any roughness or defects overlay (flat values f): a sinusoid or
    multisine stays HARMONICS here, so its lambda / 8 and trough checks hold under an overlay too."""
    return KINDS[f["surface.kind"]].lower(nest(f))


def _term_key(f: Mapping, leaf: str, i: Optional[int] = None) -> str:
    """The dotted key of term i's `leaf` (amplitude, wavelength, phase) for an error message: surface.<leaf>,
    or for a multisine surface.components[i].<leaf> (surface.components when no one term is to blame)."""
    if f.get("surface.kind") == "multisine":
        return "surface.components" if i is None else f"surface.components[{i}].{leaf}"
    return f"surface.{leaf}"


def check_extent(f: Mapping, err: Callable[[str, str], Exception], max_columns: float) -> None:
    """The mujoco route's hfield sample count over the travel plus the margins (flat values f)."""
    if f["contact.model"] != "mujoco":
        return
    sp = _lowered(f)
    travel = f["platform.velocity"] * f["duration"]
    pad = margin(sp)
    span = travel + 2.0 * pad
    cols = span / f["contact.hfield_resolution"]
    if cols > max_columns * (1.0 + 1e-9):  # span / resolution exactly at the limit rounds either way
        if pad > SURFACE_MARGIN and 2.0 * pad > travel:
            # the wavelength of profile shown beyond each end alone needs too many samples
            i = max(range(len(sp.wavelengths)), key=lambda j: sp.wavelengths[j])
            raise err(_term_key(f, "wavelength", i),
                      f"{sp.wavelengths[i]!r} m: the hfield shows a wavelength beyond each end of "
                      f"the travel, {span:.6g} m in all, {cols:.6g} samples at contact.hfield_resolution = "
                      f"{f['contact.hfield_resolution']!r} m; the limit is {max_columns:.0e}")
        raise err("contact.hfield_resolution",
                  f"{f['contact.hfield_resolution']!r} m gives {cols:.6g} hfield samples over the "
                  f"{span:.6g} m surface; the limit is {max_columns:.0e} (at least "
                  f"{span / max_columns:.6g} m)")


def hfield_columns(f: Mapping) -> float:
    """Samples of the mujoco route's hfield (0 on the analytic route)."""
    if f["contact.model"] != "mujoco":
        return 0.0
    span = f["platform.velocity"] * f["duration"] + 2.0 * margin(_lowered(f))
    return span / f["contact.hfield_resolution"]


def check_profile(f: Mapping, err: Callable[[str, str], Exception]) -> None:
    """The tip can follow the profile (curvature), and the run holds enough surface periods."""
    sp = _lowered(f)
    radius = f["replica.tip_radius"]
    textured = is_textured(sp)
    base = _base(f) if sp.kind == TABULATED else sp
    if is_textured(base) and base.kind == HARMONICS:  # a tabulated profile's locus bridges what the tip cannot enter
        sp_own, sp = sp, base  # the harmonic base, under any overlay
        # The sphere stays in the troughs only if its radius is below the trough
        # radius of curvature 1/(A k^2); otherwise it bridges them and the profile is lost.
        if len(sp.amplitudes) == 1:
            amp, k, lam = sp.amplitudes[0], sp.wavenumbers[0], sp.wavelengths[0]
            if not radius * amp * k * k < 1.0:  # NaN (0 * inf of an underflowed product) is refused too
                lam_min = 2.0 * math.pi * math.sqrt(radius * amp)
                raise err(_term_key(f, "wavelength", 0),
                          f"the tip (radius {radius:g} m) cannot follow the troughs: tip_radius * amplitude * "
                          f"(2 pi / wavelength)^2 = {radius * amp * k * k:.4g} >= 1; the minimum wavelength for "
                          f"this tip and amplitude is {lam_min:.4g} m (got {lam!r})")
        else:
            curv = curvature_bound(sp)
            if not radius * curv < 1.0:
                raise err(_term_key(f, "wavelength"),
                          f"the tip (radius {radius:g} m) may not follow the troughs: tip_radius * sum of "
                          f"amplitude * wavenumber^2 over the components = {radius * curv:.4g} >= 1")
        sp = sp_own
    start = f["platform.start_time"]
    settle = f["analysis.settle_time"]
    v = f["platform.velocity"]
    if textured:
        lam = sp.period
        need = start + settle + 2.0 * lam / v
        if f["duration"] < need:
            raise err("duration",
                      f"{f['duration']!r} s is shorter than the settle window plus two surface periods: "
                      f"platform.start_time + analysis.settle_time + 2 * wavelength / velocity = "
                      f"{start:g} + {settle:g} + 2 * {lam / v:.4g} s; the minimum duration is {need:.4g} s")
    elif f["duration"] <= start + settle:
        raise err("duration", f"{f['duration']!r} s leaves no steady window: it must exceed "
                              f"platform.start_time + analysis.settle_time = {start + settle:.4g} s")


def check_sampling(f: Mapping, err: Callable[[str, str], Exception]) -> None:
    """The hfield resolves the shortest component, the arm reaches the relief, the kernel's
    sine arguments stay finite."""
    sp = _lowered(f)
    textured = is_textured(sp)
    base = _base(f) if sp.kind == TABULATED else sp  # the harmonic base, under any overlay
    if f["contact.model"] == "mujoco" and is_textured(base) and base.kind == HARMONICS:
        lam = min(base.wavelengths)
        if f["contact.hfield_resolution"] > lam / 8.0:
            raise err("contact.hfield_resolution",
                      f"{f['contact.hfield_resolution']!r} m is too coarse for the profile: it must be "
                      f"<= wavelength / 8 = {lam / 8.0:.4g} m")
    if textured and not sp.crest <= f["replica.arm_radius"]:
        # The tip swings on a circle of radius arm_radius: it cannot reach a relief taller than that
        # (and 2 amplitude, MuJoCo's hfield elevation range, must be finite).
        what = (f"{f['surface.amplitude']!r} m" if f.get("surface.kind") != "multisine" else
                f"the sum of the components' amplitudes, {sp.crest!r} m,")
        raise err(_term_key(f, "amplitude"), f"{what} is more than the arm can reach "
                                             f"(replica.arm_radius = {f['replica.arm_radius']!r} m)")
    # The kernel evaluates sin(2 pi / wavelength * u + phase) for |u| up to MuJoCo's mjMAXVAL = 1e10
    # (it resets a larger position): sin of an infinite argument is an error (reference) or NaN (compiled).
    for i in range(len(sp.amplitudes)):
        arg = sp.wavenumbers[i] * MJ_MAXVAL + abs(sp.phases[i])
        if not math.isfinite(arg):
            raise err(_term_key(f, "wavelength" if not math.isfinite(sp.wavenumbers[i] * MJ_MAXVAL) else "phase", i),
                      f"the profile's argument 2 pi / wavelength * u + phase overflows for |u| up to 1e10 m "
                      f"(wavelength = {sp.wavelengths[i]!r} m, phase = {sp.phases[i]!r} rad)")


def lookup_penetration(f: Mapping) -> float:
    """The contact's own penetration F / k (m) the lookup error is judged against: the smaller positive
    of the replica force reference and the operator's force over contact.stiffness."""
    forces = [x for x in (f.get("controller.replica_force_reference"), f.get("operator.force"))
              if x is not None and x > 0.0]
    return (min(forces) if forces else 0.0) / f["contact.stiffness"]


def check_lookup(f: Mapping, err: Callable[[str, str], Exception]) -> None:
    """Analytic route on a tabulated surface: the locus lookup error bound is at most LOOKUP_FRACTION of
    the contact's penetration F / k (or 10 nm where no force is asked); the tip radius matches the table."""
    if f["contact.model"] != "analytic":
        return
    sp = _lowered(f)
    if sp.kind != TABULATED:
        return
    pen = lookup_penetration(f)
    allowed = LOOKUP_FRACTION * pen if pen > 0.0 else LOOKUP_TARGET
    if not sp.lookup_error <= allowed:
        import numpy as np
        from . import envelope as env
        periodic = sp.tab_period > 0.0
        lo, lp = np.asarray(sp.table[2::4]), np.asarray(sp.table[3::4])
        cells = env.lookup_bound(lo, lp, sp.tab_du, periodic, sp.tab_radius)
        i = int(np.argmax(cells))
        p = -(sp.tab_u0 + (i + 0.5) * sp.tab_du)  # the worst cell's middle, along the travel
        if periodic:
            p %= sp.tab_period
        raise err(surface_kinds._feature_at(nest(f), p),
                  f"the tip-centre locus table's lookup error bound {sp.lookup_error:.3g} m, worst at "
                  f"{p:.6g} m along the travel, exceeds {LOOKUP_FRACTION:g} of the contact's penetration "
                  f"F / k = {pen:.3g} m: the locus has too sharp a crease there (where the tip leaves one "
                  f"feature for the next) for the table to refine; a rounder or wider feature there, or a "
                  f"larger contact force, fixes it")


# --------------------------------------------------------------------------- built-in kinds

@kind("sinusoid", requires=("surface.amplitude", "surface.wavelength"), doc="A sin(2 pi u / lambda + phase)")
def _sinusoid(d):
    s = d["surface"]
    # phase 0 when absent: the schema's default (the analysis may be handed a partial section)
    return harmonics([s["amplitude"]], [s["wavelength"]], [s.get("phase", 0.0)], period=s["wavelength"])


@kind("flat", requires=("surface.amplitude", "surface.wavelength"), doc="h = 0")
def _flat(d):
    # The sinusoid of amplitude 0 (same contact bits as ever), padded by its unused wavelength:
    # its contact depends on the hfield's extent, and runnable flat scenarios keep their results.
    s = d["surface"]
    sp = harmonics([0.0], [s["wavelength"]], [s.get("phase", 0.0)])
    return sp._replace(period=math.nan)


@kind("multisine", requires=("surface.components",),
      doc="sum over surface.components of A_i sin(2 pi u / lambda_i + phase_i)")
def _multisine(d):
    # harmonics(): its period is the dominant component's wavelength (largest amplitude, on a tie the
    # longest wavelength), NaN when every amplitude is 0; one component is the sinusoid's kernel data.
    comps = d["surface"]["components"]
    return harmonics([c["amplitude"] for c in comps], [c["wavelength"] for c in comps],
                     [c.get("phase", 0.0) for c in comps])


def check_multisine(f: Mapping, err: Callable[[str, str], Exception]) -> None:
    """A multisine has at least one component (flat scenario values f; before anything lowers it)."""
    if f["surface.kind"] == "multisine" and not f.get("surface.components"):
        raise err("surface.components", "a multisine needs at least one component "
                                        "[{amplitude: m, wavelength: m, phase: rad}, ...]")


from . import surface_kinds  # noqa: E402  (registers grating, random, profile; the overlays)
