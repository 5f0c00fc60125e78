"""The ISO 16610-41 closing envelope of a sampled profile, and a run's realised profile (surface.npz).

The profile the tip of radius R traces (its lowest point) is the erosion of its centre's locus L (blocks/
locus.py, (1)) by the same disc, the morphological closing of h (ISO 16610-41, disc of radius R):

    C(x) = min over |s - x| < R of  L(s) - sqrt(R^2 - (x - s)^2).                      (3)

C = h wherever the tip touches (everywhere when the profile's smallest radius of curvature exceeds
R); over a pit narrower than the tip C is the lower arc of the tip bridging it. It is computed over the
samples as the locus is (locus.dilate of -L: the sample minimum, refined by the parabola's vertex where
smooth), and clamped to C >= h (`closing`, `clamp_bound`).

`run_profile(d)`: the realised profile of a run over its travel (true height, closing, locus), what the
run folder's surface.npz holds (`write_run_profile`) and the spatial analysis reads. It lowers the scenario's
surface (blocks/surface.py), so this module sits above the surface's own.

Light: numpy is imported inside the functions.
"""
from __future__ import annotations

import math

from .locus import REFINE_CURVATURE, dilate


def erosion(centre, du: float, radius: float, periodic: bool):
    """The erosion (3) of locus samples L (m) at spacing du by the disc of radius R, unclamped (m)."""
    import numpy as np
    value, _ = dilate(-np.asarray(centre, dtype=np.float64), du, radius, periodic)
    return -value


def clamp_bound(du: float, radius: float) -> float:
    """Bound (m) of how far the sampled erosion of the samples' own locus can dip below h (closing's clamp).

    At sample i the refined locus is at least h_i + disc at every sample (a refinement only raises the
    sample maximum), so the unrefined erosion is >= h_i; only the erosion's parabolic vertex can go lower,
    by 0.25 |diff dj| <= |den| / 8 <= REFINE_CURVATURE du^2 / (8 R) (den: its second difference, which the
    refinement allows up to REFINE_CURVATURE du^2 / R). 1e-9 m at du = 1 um, R = 0.5 mm."""
    return REFINE_CURVATURE * du * du / (8.0 * radius)


def closing(h, du: float, radius: float, periodic: bool, centre=None, moved: bool = False):
    """The closing envelope (3) of samples h (m) at spacing du by a disc of radius R: the profile the
    tip traces, at the same samples (m). centre: the locus values if already computed. moved: also
    return how far the clamp C >= h raised the erosion (m; clamp_bound bounds it for the samples'
    own locus)."""
    import numpy as np
    h = np.asarray(h, dtype=np.float64)
    if centre is None:
        centre, _ = dilate(h, du, radius, periodic)
    value = erosion(centre, du, radius, periodic)
    # C >= h holds for the exact closing (every disc under L lies above h); a refining parabola can dip
    # below h where the erosion's f is flat (the tip on one sample: f = h_i) or cornered: keep the theorem
    out = np.maximum(value, h)
    if moved:
        return out, float(np.max(h - value, initial=0.0))
    return out

# --------------------------------------------------------------------------- a run's realised profile

#: At most this many samples in a run folder's surface.npz (the envelope's cost and the file's size).
MAX_PROFILE_SAMPLES = 1_000_000


def run_profile(d):
    """The realised profile of a run (resolved nested scenario d) over its travel, as surface.npz holds it.

    Returns {x (m, platform travel 0 .. v duration, increasing), height (m, the true profile under the
    tip at x: u = -x), envelope (m, the closing (3): the profile the tip traces), locus_minus_radius
    (m, L - R: the tip centre's height less its radius), tip_radius (m), lookup_error (m, the locus
    table's bound; 0 for harmonics), spacing (m), envelope_clamp (m, how far the clamp C >= h moved the
    erosion)}.

    A tabulated surface: L is the table's own locus (surface.table_locus, the kernel's lookup: one owner),
    read at every k-th node, k the largest with k du <= max(du, R / 100) (and the travel within
    MAX_PROFILE_SAMPLES); the closing is the erosion of those L samples. Its error: the sampled minimum of
    f = L - disc lies above the continuous one by at most |f''| dx^2 / 8 <= (1 + L'^2)^(3/2) dx^2 / (4 R)
    (12 nm at dx = 5 um, R = 0.5 mm, L' small; the parabolic vertex removes the leading term where f is
    smooth), plus the table's lookup_error. Cost O(N R / dx): 200 operations a sample at R / 100.
    Harmonics (no table): L is the dilation of samples at min(R / 100, shortest wavelength / 200), with
    the same closing error. The profile is sampled 2 R + a spacing beyond each end, so the closing over
    the travel sees every sample it needs.
    """
    import numpy as np
    from . import surface as surf
    sf = surf.params(d)
    radius = d.get("replica", {}).get("tip_radius")
    if radius is None:  # a partial scenario (tests hand the writer one): the schema's default tip
        radius = surf.TIP_RADIUS_DEFAULT
    radius = float(radius)
    travel = float(d["platform"]["velocity"]) * float(d["duration"])
    pad = 2.0 * radius
    if sf.kind == surf.TABULATED:
        k = max(1, int(math.floor(radius / 100.0 / sf.tab_du * (1.0 + 1e-12))))
        while (travel + 2.0 * pad) / (k * sf.tab_du) > MAX_PROFILE_SAMPLES:
            k += 1
        dx = k * sf.tab_du
        # on table nodes, the one nearest u = 0 among them, so a table's own samples come back unchanged
        near0 = round((0.0 - sf.tab_u0) / sf.tab_du)
        steps = np.arange(-int(math.ceil((travel + pad) / dx)), int(math.ceil(pad / dx)) + 1)
        u = sf.tab_u0 + (near0 + k * steps) * sf.tab_du
        h = surf.heights(sf, u)
        centre, _ = surf.table_locus(sf, u)
        low = _crease_arcs(sf, u, dx, radius)
    else:
        dx = min(radius / 100.0, min(sf.wavelengths) / 200.0)
        dx = max(dx, (travel + 2.0 * pad) / MAX_PROFILE_SAMPLES)
        start = -travel - pad
        count = int(math.ceil((pad - start) / dx)) + 1  # up to u = +pad
        u = start + dx * np.arange(count)
        h = surf.heights(sf, u)
        centre, _ = dilate(h, dx, radius, False)
        low = None
    value = erosion(centre, dx, radius, False)
    if low is not None:  # the creases of L between the samples: the tip's arcs from them (_crease_arcs)
        value = np.minimum(value, low)
    env = np.maximum(value, h)  # as closing(): C >= h
    moved = float(np.max(h - value, initial=0.0))
    x = 0.0 - u[::-1]  # 0.0 -: no -0.0
    keep = (x >= -0.5 * dx) & (x <= travel + 0.5 * dx)
    return {"x": x[keep], "height": h[::-1][keep], "envelope": env[::-1][keep],
            "locus_minus_radius": centre[::-1][keep] - radius, "tip_radius": np.float64(radius),
            "lookup_error": np.float64(sf.lookup_error), "spacing": np.float64(dx),
            "envelope_clamp": np.float64(moved)}


def _crease_arcs(sf, u, dx: float, radius: float):
    """min over the locus's creases s_c near the grid u (spacing dx) of L(s_c) - sqrt(R^2 - (u - s_c)^2).

    The erosion's f = L - disc is kinked where L creases (the tip bridging two contacts), and a grid of
    spacing dx misses the kink's minimum by up to |f'| dx / 2 (1e-6 m at dx = 5 um over a grating's edge).
    Adding the creases' own arcs closes that: a creased table's crease points exactly, else both nodes of
    every table cell whose slope jump exceeds twice what the tip's own disc bends over it
    (2 (1 + L'^2)^(3/2) du / R): there the residue is |Delta L'| du / 2 at most (du the table's spacing).
    Returns an array like u (+inf away from every crease)."""
    import numpy as np
    from . import surface as surf
    t = sf.table
    n = len(t) // 4
    lp = np.asarray(t[3::4])
    periodic = sf.tab_period > 0.0
    nxt = np.roll(lp, -1) if periodic else np.append(lp[1:], lp[-1])
    bend = 2.0 * (1.0 + np.maximum(lp * lp, nxt * nxt)) ** 1.5 * sf.tab_du / radius
    cells = np.nonzero(np.abs(nxt - lp) > bend)[0]
    pos = [cells * sf.tab_du, (cells + 1) * sf.tab_du]  # offsets from u0 (m)
    if len(sf.tab_cells):
        cmap = np.asarray(sf.tab_cells[:n])
        where = np.nonzero(cmap >= 0.0)[0]
        tc = np.asarray(sf.tab_cells)[cmap[where].astype(np.int64) - 4 * n]
        c = tc < 1.0
        pos.append((where[c] + tc[c]) * sf.tab_du)
    base = np.unique(np.concatenate(pos)) + sf.tab_u0
    out = np.full(len(u), np.inf)
    if len(base) == 0:
        return out
    if periodic:  # every copy of the period over the grid
        first = math.floor((u[0] - radius - sf.tab_u0) / sf.tab_period)
        last = math.ceil((u[-1] + radius - sf.tab_u0) / sf.tab_period)
        base = (base[None, :] + sf.tab_period * np.arange(first, last + 1)[:, None]).ravel()
    base = base[(base > u[0] - radius) & (base < u[-1] + radius)]
    # the locus just left and right of each (a crease may be a step of L where the tip drops off an edge)
    eps = 1e-9 * sf.tab_du
    w = int(math.ceil(radius / dx)) + 1
    o = np.arange(-w, w + 1)
    for side in (-eps, 0.0):
        s = base + side
        ls, _ = surf.table_locus(sf, s)
        for a in range(0, len(s), 4096):
            sa, la = s[a:a + 4096], ls[a:a + 4096]
            i0 = np.rint((sa - u[0]) / dx).astype(np.int64)
            idx = i0[:, None] + o[None, :]
            ok = (idx >= 0) & (idx < len(u))
            idx = np.clip(idx, 0, len(u) - 1)
            d = u[idx] - sa[:, None]
            ok &= np.abs(d) < radius
            val = np.where(ok, la[:, None] - np.sqrt(np.where(ok, radius * radius - d * d, 1.0)), np.inf)
            np.minimum.at(out, idx.ravel(), val.ravel())
    return out


def write_run_profile(path, d, profile=None) -> None:
    """Write run_profile(d) to path (a .npz; the run folder's staging folder: published atomically);
    profile: run_profile(d) when the caller has computed it already (the analysis' Run.profile)."""
    import numpy as np
    with open(path, "wb") as fh:
        np.savez(fh, **(run_profile(d) if profile is None else profile))
