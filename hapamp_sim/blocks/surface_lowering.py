"""The tabulated lowering: a scenario's true profile on its uniform grid (the sampling rule), cached.

Sampling rule (the TRUE profile is resolved): du <= (shortest feature) / SAMPLES_PER_FEATURE (64), where the
features are every wavelength of the base (sinusoid components, the grating's wavelength, the square's
plateau and trough widths d lam and (1 - d) lam, the edge radius when > 0), the random and roughness short
cutoffs and every defect's width; du <= EDGE_SPACING (1 um) when the profile has a wall or a sharp corner
(square and sawtooth always, triangle without edge_radius, a scratch); a profile file's own median spacing
instead of a feature / 64. A periodic table (a grating, a random surface, a periodic profile, without
overlays) is one period: du = period / ceil(period / du_max). Any overlay makes it one table over the whole
travel [-M, v duration + M] (M = SURFACE_MARGIN). More than MAX_TABLE_SAMPLES samples is an exit-2 error.

`samples(d)` builds the grid and the heights (surface_shapes' kinds, a harmonic kind through the registry,
surface_overlays' roughness and defects), `lower(d)` the TABULATED Surface (surface_description.tabulated),
cached on the surface section, the tip radius, the travel and the seed; `overlaid(d, sp)` lowers a harmonic
surface that carries an overlay. Light: numpy is imported inside the functions.
"""
from __future__ import annotations

import math
import threading
from collections import OrderedDict
from typing import Any, List, Mapping, NamedTuple, Tuple

from .surface_description import HARMONICS, SURFACE_MARGIN, TIP_RADIUS_DEFAULT, Surface, heights, tabulated
from .surface_input import EDGE_SPACING, SAMPLES_PER_FEATURE, SurfaceInputError, _check_extent_cap, _check_features, \
    _count, _opt, _travel
from .surface_overlays import _check_defect, defect_heights, defects_of, has_overlays, roughness_of
from .surface_registry import KINDS
from .surface_shapes import (RANDOM_STREAM, ROUGHNESS_STREAM, _check_random, _fillets, _grating_vertices,
                             _periodic_lookup, _profile_points, _random_keys, grating_heights, random_profile)


class Samples(NamedTuple):
    """The arguments of tabulated: true heights h (m, numpy) at u = u0 + i du (m); periodic (h is
    one period); period (m, the characteristic period, NaN for none); margin (m)."""

    u0: float
    du: float
    h: Any
    periodic: bool
    period: float
    margin: float


def _wavelength_key(kind: str, i: int) -> str:
    return f"surface.components[{i}].wavelength" if kind == "multisine" else "surface.wavelength"


def feature_list(d: Mapping) -> List[Tuple[float, str]]:
    """The profile's features (length in m, the dotted key driving it), as samples() resolves them: the
    base's wavelengths (a square's plateau and trough, an edge radius), the random and roughness short
    cutoffs, every defect's width; a profile file stands for a feature SAMPLES_PER_FEATURE times its median
    spacing (samples() takes the file's spacing as it is)."""
    import numpy as np
    s = d["surface"]
    kind = s["kind"]
    out: List[Tuple[float, str]] = []
    if kind == "grating":
        lam, duty, r_e = float(s["wavelength"]), float(_opt(s, "duty", 0.5)), float(_opt(s, "edge_radius", 0.0))
        out.append((lam, "surface.wavelength"))
        if _opt(s, "shape", "square") == "square":
            out.append((min(duty, 1.0 - duty) * lam, "surface.duty"))
        if r_e > 0.0:
            out.append((r_e, "surface.edge_radius"))
    elif kind == "random":
        out.append((float(s["short_cutoff"]), "surface.short_cutoff"))
    elif kind != "profile":
        sp = KINDS[kind].lower(d)
        for i, (a_i, lam_i) in enumerate(zip(sp.amplitudes, sp.wavelengths)):
            if a_i != 0.0:
                out.append((lam_i, _wavelength_key(kind, i)))
    rough = roughness_of(d)
    if rough is not None:
        out.append((rough["short_cutoff"], "surface.roughness.short_cutoff"))
    for i, df in enumerate(defects_of(d)):
        out.append((float(df["width"]), f"surface.defects[{i}].width"))
    if kind == "profile":
        x, _ = _profile_points(s)
        out.append((SAMPLES_PER_FEATURE * float(np.median(np.diff(x))), "surface.file"))
    return out


def samples(d: Mapping) -> Samples:
    """The true profile of scenario d (resolved nested) on its uniform grid: the arguments of
    tabulated. Raises SurfaceInputError for what cannot be simulated as asked."""
    import numpy as np
    s = d["surface"]
    kind = s["kind"]
    travel = _travel(d)
    margin = SURFACE_MARGIN
    features: List[Tuple[float, str]] = []  # (length, key driving it)
    edges = False
    period = math.nan
    base_period = math.nan  # the base's own period (its table's period when it has no overlay)
    own_spacing = None  # a profile file's spacing (used as is)
    if kind == "grating":
        shape = _opt(s, "shape", "square")
        a, lam = float(s["amplitude"]), float(s["wavelength"])
        duty, r_e, phase = float(_opt(s, "duty", 0.5)), float(_opt(s, "edge_radius", 0.0)), float(_opt(s, "phase", 0.0))
        features.append((lam, "surface.wavelength"))
        if shape == "square":
            features.append((min(duty, 1.0 - duty) * lam, "surface.duty"))
        if r_e > 0.0:
            features.append((r_e, "surface.edge_radius"))
        _check_features(features)
        edges = shape in ("square", "sawtooth") or r_e == 0.0
        _fillets(_grating_vertices(shape, a, lam, duty), r_e)  # the arcs fit (else SurfaceInputError)

        def base(p):
            return grating_heights(p, shape, a, lam, phase, duty, r_e)
        period = base_period = lam
    elif kind == "random":
        rk = _random_keys(d)
        _check_random(rk, "surface")
        du_r, zr = random_profile(**rk, stream=RANDOM_STREAM)
        features.append((rk["short_cutoff"], "surface.short_cutoff"))
        base_period = rk["length"]

        def base(p):
            return _periodic_lookup(du_r, zr, p)
    elif kind == "profile":
        x, z = _profile_points(s)
        periodic = bool(_opt(s, "periodic", False))
        own_spacing = float(np.median(np.diff(x)))
        if periodic:
            base_period = float(x[-1] - x[0])
            x0 = float(x[0])

            def base(p):
                return np.interp(np.mod(np.asarray(p, float) - x0, base_period) + x0, x, z)
        else:
            if x[0] > 0.0 or x[-1] < travel:
                raise SurfaceInputError("surface.file", f"{s['file']}: x_m spans [{x[0]:.6g}, {x[-1]:.6g}] m; the "
                                                        f"run travels [0, {travel:.6g}] m (platform.velocity * "
                                                        f"duration): set surface.periodic: true to repeat it, or "
                                                        f"shorten duration")

            def base(p):
                return np.interp(p, x, z)  # end heights held beyond the file (the margins)
    else:
        sp = KINDS[kind].lower(d)
        if sp.kind != HARMONICS:
            raise ValueError(f"surface kind {kind!r} lowers to a table itself")
        period = sp.period
        for i, (a_i, lam_i) in enumerate(zip(sp.amplitudes, sp.wavelengths)):
            if a_i != 0.0:
                features.append((lam_i, _wavelength_key(kind, i)))

        def base(p):
            return heights(sp, -np.asarray(p, dtype=float))
    rough = roughness_of(d)
    defects = defects_of(d)
    if rough is not None:
        _check_random(rough, "surface.roughness")
        du_g, zg = random_profile(**{k: rough[k] for k in ("rms_height", "hurst", "short_cutoff", "long_cutoff",
                                                           "length", "seed")}, stream=ROUGHNESS_STREAM)
        features.append((rough["short_cutoff"], "surface.roughness.short_cutoff"))
    for i, df in enumerate(defects):
        _check_defect(df, i, travel)
        features.append((float(df["width"]), f"surface.defects[{i}].width"))
        edges = edges or df["kind"] == "scratch"
    _check_features(features)
    if own_spacing is not None:
        features.append((SAMPLES_PER_FEATURE * own_spacing, "surface.file"))
    assert features == feature_list(d), "samples() and feature_list() must agree"
    du_max = math.inf
    key = "surface.kind"
    for length, k in features:
        if length / SAMPLES_PER_FEATURE < du_max:
            du_max, key = length / SAMPLES_PER_FEATURE, k
    if own_spacing is not None and own_spacing < du_max:
        du_max, key = own_spacing, "surface.file"
    if edges and EDGE_SPACING < du_max:
        du_max = EDGE_SPACING
    if not math.isfinite(du_max):  # flat with nothing on it cannot come here (no overlay); a guard
        du_max = SURFACE_MARGIN / SAMPLES_PER_FEATURE
    overlays = rough is not None or bool(defects)
    if math.isfinite(base_period) and not overlays:
        n = _count(base_period, du_max, key, f"one period ({base_period:.6g} m)")
        du = base_period / n
        if kind == "random":  # the generator's own samples, as they are
            n, du = len(zr), du_r
        p = np.arange(n) * du
        if kind == "profile":
            p = p + float(x[0])
        periodic = True
    else:
        what = f"the travel and its margins ({travel + 2.0 * margin:.6g} m)"
        _check_extent_cap((travel + 2.0 * margin) / du_max, key, what)
        if rough is not None:  # the roughness's own grid, so that its samples are taken as they are
            du = du_g / _count(du_g, du_max, key, what)
        elif kind == "profile":
            du = own_spacing if own_spacing <= du_max else own_spacing / _count(own_spacing, du_max, key, what)
        else:
            du = du_max
        n = _count(travel + 2.0 * margin, du, key, what) + 2
        origin = float(x[0]) if kind == "profile" else 0.0  # the grid through the file's points
        i0 = math.ceil((margin + origin) / du)
        p = origin + (np.arange(n) - i0) * du
        periodic = False
    h = base(p)
    if rough is not None:
        h = h + _periodic_lookup(du_g, zg, p)
    if defects:
        h = h + defect_heights(p, defects)
    h = np.ascontiguousarray(h[::-1], dtype=np.float64)
    if not np.isfinite(h).all():  # e.g. a harmonic base of absurd amplitude under an overlay
        raise SurfaceInputError("surface.components" if kind == "multisine" else "surface.amplitude",
                                "the profile's heights are not all finite numbers")
    return Samples(u0=float(-p[-1]), du=float(du), h=h, periodic=periodic, period=float(period), margin=margin)

# --------------------------------------------------------------------------- the cache


def _freeze(v):
    """A hashable image of a nested section (mappings and sequences), that _thaw inverts."""
    if isinstance(v, Mapping):
        return ("__map__", tuple(sorted((str(k), _freeze(x)) for k, x in v.items())))
    if isinstance(v, (list, tuple)):
        return ("__seq__", tuple(_freeze(x) for x in v))
    return v


def _thaw(v):
    if isinstance(v, tuple) and len(v) == 2 and v[0] == "__map__":
        return {k: _thaw(x) for k, x in v[1]}
    if isinstance(v, tuple) and len(v) == 2 and v[0] == "__seq__":
        return [_thaw(x) for x in v[1]]
    return v


def _key(d: Mapping):
    """The lowering's cache key: the surface section, the tip radius, the travel, the top-level seed."""
    tip = d.get("replica", {}).get("tip_radius")
    if tip is None:  # a partial scenario (the analysis): the schema's default
        tip = TIP_RADIUS_DEFAULT
    return (_freeze(d["surface"]), float(tip), _travel(d), int(d.get("seed") or 0))


#: The lowering cache's budget (bytes of tables and crease records, the most recently used kept; the newest
#: always). A sweep revisits each of its surfaces once per value of its other keys (the classify sweeps: 24
#: rough or defected (class, seed) tables of ~1 MB, each wanted 8 times, cycled in an order that an LRU of
#: 4 entries missed every time: every case re-lowered). A table can be large (up to MAX_TABLE_SAMPLES
#: samples, 128 MB), so the bound is on bytes, not entries.
LOWER_CACHE_BYTES = 256 * 2**20

_LOWERED: "OrderedDict[tuple, Surface]" = OrderedDict()

_LOWERED_LOCK = threading.Lock()


def _table_bytes(sf: Surface) -> int:
    return int(getattr(sf.table, "nbytes", 0)) + int(getattr(sf.tab_cells, "nbytes", 0))


def _lower_cached(key) -> Surface:
    with _LOWERED_LOCK:
        hit = _LOWERED.get(key)
        if hit is not None:
            _LOWERED.move_to_end(key)
            return hit
    section, tip, travel, seed = key
    d = {"surface": _thaw(section), "replica": {"tip_radius": tip}, "travel": travel, "seed": seed}
    sm = samples(d)
    sf = tabulated(sm.u0, sm.du, sm.h, periodic=sm.periodic, tip_radius=tip, period=sm.period,
                           margin=sm.margin)
    with _LOWERED_LOCK:
        _LOWERED[key] = sf
        _LOWERED.move_to_end(key)
        total = sum(_table_bytes(v) for v in _LOWERED.values())
        while total > LOWER_CACHE_BYTES and len(_LOWERED) > 1:
            _, old = _LOWERED.popitem(last=False)
            total -= _table_bytes(old)
    return sf


def lower(d: Mapping) -> Surface:
    """The TABULATED Surface of scenario d (cached on the surface section, tip radius, travel, seed)."""
    return _lower_cached(_key(d))


def overlaid(d: Mapping, sp: Surface) -> Surface:
    """A HARMONICS surface with roughness or defects on it, as TABULATED (surface.params calls it)."""
    if sp.kind == HARMONICS and has_overlays(d):
        return lower(d)
    return sp
