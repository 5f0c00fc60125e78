"""What every surface kind lowers to: the description `Surface`, its two builders, and what is derived from it.

`Surface` (Python numbers: light) has one of two forms (its `kind` code, surface_kernel's):
- HARMONICS (`harmonics`): h(u) = sum_i A_i sin(k_i u + phi_i), k_i = 2 pi / lambda_i (at least one term;
  the sinusoid is one term, flat is one term of amplitude 0);
- TABULATED (`tabulated`): a sampled profile and the locus of the tip centre over it (the profile dilated by
  the tip disc, blocks/locus.py), on a uniform grid: the kernel interpolates both with C1 cubic Hermite
  polynomials on (value, slope) at the nodes, and the contact reads the locus in O(1) (contact.py; lookup
  error bound in `Surface.lookup_error`, docs/envelope.md).
Precomputed scalars go with it: the crest (an upper bound of max h, exact for one term, used by the contact's
clearance test), the trough (lower bound of min h), the characteristic spatial period (the dominant
component's wavelength; NaN when there is none, e.g. flat) and the margin of profile shown beyond the travel
at each end (hfield, drawings).

`kernel_params` gives the kernel's `SurfaceParams` of a Surface. Derived here, from the tuple alone:
vectorised heights (`heights`, `table_heights`, `table_locus`), the crest, the curvature bound and minimum
radius of curvature, the characteristic frequencies, the display length, the margin and the hfield samples.

Light: numpy is imported inside the functions that need it, so scenario validation stays light.
"""
from __future__ import annotations

import math
from typing import Any, NamedTuple, Optional, Tuple

from .surface_kernel import CELL_RECORD, HARMONICS, TABULATED, SurfaceParams, tip_locus

#: m of surface beyond the platform's travel on each side (the hfield and the drawn profile), at least.
SURFACE_MARGIN = 5e-3

#: The read-head sphere's radius (m) where a scenario gives none: replica.tip_radius's default (config/schema.py
#: reads it), and the tip a partial scenario's surface locus is built for (envelope, surface_kinds).
TIP_RADIUS_DEFAULT = 0.5e-3

#: MuJoCo needs a positive hfield elevation range even for a flat surface (m).
MIN_RELIEF = 1e-6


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
#: surface_checks.check_lookup (not a limit a scenario meets: surface_input.MAX_TABLE_SAMPLES, 2e6, refuses larger inputs).
MAX_REFINE = 16
MAX_REFINED_SAMPLES = 4_000_000


def tabulated(u0: float, du: float, h, *, periodic: bool, tip_radius: float, period: float = math.nan,
              margin: float = SURFACE_MARGIN) -> Surface:
    """A TABULATED surface of the true heights h (m, numpy float64) at u = u0 + i du (m).

    periodic: h is one period (len(h) du long) and repeats; tip_radius R (m): the locus is the profile
    dilated by the disc of radius R (locus.py, exact over the samples). period: the characteristic
    spatial period (m; NaN for none); margin (m): profile shown beyond each end of the travel.
    The table holds h, h' (central differences) and the locus L, L' at every node. Where a cell's
    lookup bound (locus.lookup_bound: a crease of the locus, where the tip bridges a trough) exceeds
    LOOKUP_TARGET, the table is refined by an integer factor (at most MAX_REFINE, MAX_REFINED_SAMPLES):
    the new nodes take the coarse cubic (which the finer Hermite reproduces exactly) except in the
    flagged cells, whose nodes get the exact locus. Where no factor within those caps reaches the target
    (a fall, a trough bridged sharply), the flagged cells are split at their creases instead
    (locus.crease_cells: each side the exact circle of one sample or a Hermite cubic to the crease;
    tab_cells holds the cell map and records the kernel reads, docs/envelope.md). lookup_error is the
    bound that remains, the node values' own sampling error (locus.node_error) included.
    """
    import numpy as np
    from . import locus as loc
    h = np.array(h, dtype=np.float64).ravel()
    du, radius = float(du), float(tip_radius)
    if not (du > 0.0 and math.isfinite(du) and radius > 0.0 and math.isfinite(radius)):
        raise ValueError(f"tabulated: du = {du!r} m and tip_radius = {radius!r} m must be positive and finite")
    if len(h) < 2 or not np.all(np.isfinite(h)):
        raise ValueError("tabulated: h needs at least two finite samples")
    n = len(h)
    hp = loc.slope(h, du, periodic)
    lo, lp, refined = loc.locus_refined(h, du, radius, periodic)
    ends = int(math.ceil(radius / du)) + 1
    if not periodic:
        # within R of a non-periodic table's ends the locus is not the profile's (no samples beyond them;
        # the lowerings pad the travel by more): its node values' error is not counted there
        refined[:ends] = True
        refined[-ends:] = True
    cells = loc.lookup_bound(lo, lp, du, periodic, radius, sample_du=du, refined=refined)
    worst = float(cells.max()) if len(cells) else 0.0
    m = 1
    if worst > LOOKUP_TARGET:
        # refinement divides the Hermite part of a cell's bound by m at least (m^2 where smooth); the node
        # values' error stays: leave room for it
        kink = loc.lookup_bound(lo, lp, du, periodic, radius)
        room = LOOKUP_TARGET - float((cells - kink).max())
        m_need = math.ceil(float(kink.max()) / room) if room > 0.0 else math.ceil(worst / LOOKUP_TARGET)
        m = int(min(MAX_REFINE, m_need, max(1, MAX_REFINED_SAMPLES // n)))
    extra = np.zeros(0)
    refined_table = None
    if m > 1:
        flagged = np.nonzero(cells > LOOKUP_TARGET)[0]
        nf = n * m if periodic else (n - 1) * m + 1
        uf = np.arange(nf) * (du / m)
        hf, hpf = loc.hermite(h, hp, 0.0, du, n * du if periodic else 0.0, uf)
        lf, lpf = loc.hermite(lo, lp, 0.0, du, n * du if periodic else 0.0, uf)
        hf[::m], hpf[::m], lf[::m], lpf[::m] = h, hp, lo, lp  # the coarse nodes exactly
        rf = np.ones(nf, dtype=bool)  # nodes off the flagged cells keep their coarse cells' bounds (below)
        rf[::m] = refined
        for q in range(1, m):  # the exact locus at the nodes inside the flagged cells
            lq, lpq, rq = loc.locus_refined(h, du, radius, periodic, frac=q / m, rows=flagged)
            if not periodic:
                rq |= (flagged < ends) | (flagged >= n - 1 - ends)
            lf[flagged * m + q] = lq
            lpf[flagged * m + q] = lpq
            rf[flagged * m + q] = rq
        fine = loc.lookup_bound(lf, lpf, du / m, periodic, radius, sample_du=du, refined=rf)
        # unflagged cells keep the coarse cubic, so the coarse bound of each such cell stands
        coarse_of_fine = np.arange(len(fine)) // m
        keep = cells[coarse_of_fine] <= LOOKUP_TARGET
        fine[keep] = cells[coarse_of_fine[keep]]
        refined_table = (hf, hpf, lf, lpf, du / m, float(fine.max()))
    if worst > LOOKUP_TARGET and (refined_table is None or refined_table[5] > LOOKUP_TARGET):
        # no refinement the caps allow reaches the target: try splitting the cells at their creases instead
        flagged = np.nonzero(cells > LOOKUP_TARGET)[0]
        rec, where, bound = loc.crease_cells(h, lo, lp, du, radius, periodic, flagged)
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
    hi_h, lo_h = loc.cell_extremes(h, hp, du, periodic)
    hi_l, _ = loc.cell_extremes(lo, lp, du, periodic)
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
    from .locus import hermite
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
