"""The surface's validation: what config/cross_checks.py runs before anything simulates (exit 2, naming the key).

- `check(f, err)` first (the section's own input: grating shape, duty and edge radius, the random keys,
  defects on the travelled surface, the mujoco route's hfield against every feature, the table built, and
  the rise the tip rides, `check_locus`);
- `check_multisine`, `check_extent` (the hfield's size), `check_profile` (the tip follows the troughs, two
  periods in the run), `check_sampling` (hfield lambda / 8, the arm's reach, finite sine arguments) and
  `check_lookup` (the analytic route's locus lookup error against the contact's penetration), at the places
  the checks always ran; `hfield_columns` for the run-cost estimate.

Rises the tip cannot ride: one rule on the lowered locus (check_locus). The arm moves only normal to the
surface and the contact force acts along the normal (-L', 1) of the tip-centre locus L(p), so where the
locus rises the force pushes the platform back L' = dL/dp times as hard as it lifts the arm; the tip is
taken to ride while L' <= MAX_RISE_SLOPE = 1 (45 degrees), less the locus's sampling error
(1 + L'^2) du / R. It covers every wall, flank, a pit's or scratch's far wall, a triangle and a profile
file alike. A vertical wall of height H rounded by r_e <= R meets the sphere first at its top arc with an
upward normal component c = (R - (H - r_e)) / (R + r_e) (L' = sqrt(1 - c^2) / c): it rides iff
c >= 1 / sqrt 2, stricter than the old vertical-edge rule H - r_e < R (square_edge_jams, kept for
reference), under which L' approached infinity. Bridging narrow troughs, pits and scratches is physics
(the tip traces the envelope), not an error.

Validation also refuses, on the mujoco route, an hfield coarser than (shortest feature) / 8 over
surface_lowering.feature_list (the features of the sampling rule; a profile file stands for 64 times its
spacing), and defects outside [0, v (duration - platform.start_time)], the most the platform travels.
"""
from __future__ import annotations

import math
import threading
from contextlib import contextmanager
from typing import Callable, Mapping, Optional

from ..dotted import nest
from .surface_description import (HARMONICS, LOOKUP_TARGET, SURFACE_MARGIN, TABULATED, Surface, curvature_bound,
                                  is_textured, margin)
from .surface_input import MAX_PROFILE_HEIGHT, SurfaceInputError, _opt, _travel
from .surface_kinds import params
from .surface_lowering import feature_list, lower
from .surface_overlays import _check_defect, defects_of, has_overlays, roughness_of
from .surface_registry import KINDS
from .surface_shapes import SHAPES, _check_random, _random_keys

#: MuJoCo's mjMAXVAL: it resets a position beyond it, so |u| stays below it (m).
MJ_MAXVAL = 1e10

#: The lookup error a run may have, as a fraction of the contact's penetration F / k (check_lookup).
LOOKUP_FRACTION = 0.1

# --------------------------------------------------------------------------- the scenario's checks (flat values f)


def lowered(f: Mapping) -> Surface:
    """The lowered surface of flat {dotted: value} scenario values (lowered once for the mapping f of an enclosing
    `lowering_once(f)`)."""
    slot = getattr(_ONCE, "slot", None)
    if slot is not None and slot[0] is f:
        if slot[1] is None:
            slot[1] = params(nest(f))
        return slot[1]
    return params(nest(f))


_ONCE = threading.local()  # .slot: [f, its Surface or None] inside lowering_once(f), on this thread


@contextmanager
def lowering_once(f: Mapping):
    """Within: `lowered(f)` of this very mapping lowers it once and returns that Surface (an immutable NamedTuple)
    to every check (config/cross_checks.py: its checks read f and never write it; a sweep's case lowered its
    surface three times)."""
    outer = getattr(_ONCE, "slot", None)
    _ONCE.slot = [f, None]
    try:
        yield
    finally:
        _ONCE.slot = outer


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
    sp = lowered(f)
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
    span = f["platform.velocity"] * f["duration"] + 2.0 * margin(lowered(f))
    return span / f["contact.hfield_resolution"]


def check_profile(f: Mapping, err: Callable[[str, str], Exception]) -> None:
    """The tip can follow the profile (curvature), and the run holds enough surface periods."""
    sp = lowered(f)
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
                      f"{start:g} + {settle:g} + 2 * {lam / v:.4g} s; the minimum duration is {need:.4g} s"
                      + _unit_hint(f, lam, v))
    elif f["duration"] <= start + settle:
        raise err("duration", f"{f['duration']!r} s leaves no steady window: it must exceed "
                              f"platform.start_time + analysis.settle_time = {start + settle:.4g} s")


def _unit_hint(f: Mapping, period: float, v: float) -> str:
    """A hint for a unit slip where the surface period is longer than the platform's whole travel in the run
    (v * duration): the lengths are in metres, the velocity in m/s (surface.wavelength = 10 meant as mm)."""
    travel = v * f["duration"]
    if not period > travel:
        return ""
    lam = f.get("surface.wavelength")
    if lam is not None and lam == period:
        return (f" (surface.wavelength = {lam!r} m is longer than the platform's travel in the run, "
                f"platform.velocity * duration = {travel:.4g} m: the key is in metres; {lam!r} mm is {lam * 1e-3:g})")
    return (f" (the surface period {period:.4g} m is longer than the platform's travel in the run, "
            f"platform.velocity * duration = {travel:.4g} m: lengths are in metres, platform.velocity in m/s)")


def check_sampling(f: Mapping, err: Callable[[str, str], Exception]) -> None:
    """The hfield resolves the shortest component, the arm reaches the relief, the kernel's
    sine arguments stay finite."""
    sp = lowered(f)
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
    """The contact's own penetration F / k (m) the lookup error is judged against: F the steady replica contact
    force the chosen law declares (blocks/declare.py, `LAWS[kind].steady_force` of the nested scenario:
    F_r^ref for the force and position laws, F_op / beta for the SBC), or operator.force for a law that
    declares none; over contact.stiffness, 0 when F is not positive."""
    from . import laws  # noqa: F401  (registers the built-in laws)
    from .declare import LAWS
    law = LAWS.get(f.get("controller.kind"))
    if law is not None and law.steady_force is not None:
        force = law.steady_force(nest(f))
    else:
        force = f.get("operator.force")
    return (force if force is not None and force > 0.0 else 0.0) / f["contact.stiffness"]


def check_lookup(f: Mapping, err: Callable[[str, str], Exception]) -> None:
    """Analytic route on a tabulated surface: the locus lookup error bound is at most LOOKUP_FRACTION of
    the contact's penetration F / k (or 10 nm where no force is asked); the tip radius matches the table."""
    if f["contact.model"] != "analytic":
        return
    sp = lowered(f)
    if sp.kind != TABULATED:
        return
    pen = lookup_penetration(f)
    allowed = LOOKUP_FRACTION * pen if pen > 0.0 else LOOKUP_TARGET
    if not sp.lookup_error <= allowed:
        import numpy as np
        from . import locus as loc
        periodic = sp.tab_period > 0.0
        lo, lp = np.asarray(sp.table[2::4]), np.asarray(sp.table[3::4])
        cells = loc.lookup_bound(lo, lp, sp.tab_du, periodic, sp.tab_radius)
        i = int(np.argmax(cells))
        p = -(sp.tab_u0 + (i + 0.5) * sp.tab_du)  # the worst cell's middle, along the travel
        if periodic:
            p %= sp.tab_period
        raise err(_feature_at(nest(f), p),
                  f"the tip-centre locus table's lookup error bound {sp.lookup_error:.3g} m, worst at "
                  f"{p:.6g} m along the travel, exceeds {LOOKUP_FRACTION:g} of the contact's penetration "
                  f"F / k = {pen:.3g} m: the locus has too sharp a crease there (where the tip leaves one "
                  f"feature for the next) for the table to refine; a rounder or wider feature there, or a "
                  f"larger contact force, fixes it")


def check_multisine(f: Mapping, err: Callable[[str, str], Exception]) -> None:
    """A multisine has at least one component (flat scenario values f; before anything lowers it)."""
    if f["surface.kind"] == "multisine" and not f.get("surface.components"):
        raise err("surface.components", "a multisine needs at least one component "
                                        "[{amplitude: m, wavelength: m, phase: rad}, ...]")

# --------------------------------------------------------------------------- the section's input and the rise the tip rides (nested d)

#: the steepest rise of the tip-centre locus the tip rides, dL/dp (m / m): 45 degrees (module docstring).
MAX_RISE_SLOPE = 1.0


def square_edge_jams(amplitude: float, wavelength: float, duty: float, edge_radius: float,
                     tip_radius: float) -> bool:
    """The square grating's rising wall (2 amplitude high) jams a tip of tip_radius by the vertical-edge
    rule alone (H - r_e >= R, unless the trough is bridged); the validation uses the locus rule
    (check_locus), which refuses these and more."""
    if edge_radius <= tip_radius and (1.0 - duty) * wavelength <= 2.0 * tip_radius:
        return False  # the tip bridges the trough: it never reaches the wall's foot
    return 2.0 * amplitude - edge_radius >= max(tip_radius, edge_radius)


def _feature_at(d: Mapping, p: float) -> str:
    """The dotted key of the feature at position p (m along the travel): a defect that covers p (or lies
    within a tip radius of it), else the base kind's height key (roughness: its rms_height)."""
    s = d["surface"]
    tip = float(d["replica"]["tip_radius"])
    for i, df in enumerate(defects_of(d)):
        c, w = float(df["position"]), float(df["width"])
        lo, hi = (c, c + w) if df["kind"] == "step" else (c - 0.5 * w, c + 0.5 * w)
        if lo - tip <= p <= hi + tip:
            return f"surface.defects[{i}].height"
    kind = s["kind"]
    if kind == "profile":
        return "surface.file"
    if kind == "random":
        return "surface.rms_height"
    if kind == "grating":
        return "surface.amplitude"
    if roughness_of(d) is not None:
        return "surface.roughness.rms_height"
    if kind in ("sinusoid", "flat"):
        return "surface.amplitude"
    return "surface.components" if kind == "multisine" else "surface.kind"  # a kind registered elsewhere


def check_locus(d: Mapping, sp: Surface) -> None:
    """The tip rides the lowered locus: its rise dL/dp (m / m) in the travel direction is at most
    MAX_RISE_SLOPE everywhere on the table (any kind, any overlay: walls, flanks, a pit's far wall).
    Raises SurfaceInputError naming the feature at the steepest rise."""
    import numpy as np
    lp = np.asarray(sp.table[3::4], dtype=float)
    if not len(lp):
        return
    rise = -lp  # u = -p: dL/dp = -dL/du
    # The table's locus is that of the sampled profile: its contact point is within a spacing du of the
    # true one, so its normal turns by up to du / R more and its slope s by up to (1 + s^2) du / R
    # (ds = (1 + s^2) d theta). Refused only beyond that sampling error (tab_du: at most the profile's
    # spacing, so the allowance is never larger than the error).
    excess = rise - (1.0 + rise * rise) * sp.tab_du / float(d["replica"]["tip_radius"])
    i = int(np.argmax(excess))
    if not excess[i] > MAX_RISE_SLOPE:
        return
    p = -(sp.tab_u0 + i * sp.tab_du)
    if sp.tab_period > 0.0:
        p = p % sp.tab_period
    tip = float(d["replica"]["tip_radius"])
    raise SurfaceInputError(_feature_at(d, p),
                            f"the rise at {p:.6g} m along the travel jams the tip (radius {tip:.6g} m): its "
                            f"centre would climb {rise[i]:.6g} m per m travelled, more than "
                            f"{MAX_RISE_SLOPE:g} (45 degrees: the contact force would push the platform back "
                            f"harder than it lifts the arm, which moves only normal to the surface); lower "
                            f"or widen the feature, or round its edge")


def check_surface(d: Mapping) -> None:
    """Raise SurfaceInputError for a surface section (nested d) that cannot be simulated as asked."""
    s = d["surface"]
    kind = s["kind"]
    tip = float(d["replica"]["tip_radius"])
    mujoco = d.get("contact", {}).get("model") == "mujoco"
    res = d.get("contact", {}).get("hfield_resolution")
    if kind == "grating":
        shape = _opt(s, "shape", "square")
        if shape not in SHAPES:
            raise SurfaceInputError("surface.shape", f"{shape!r}: must be one of {', '.join(SHAPES)}")
        a, lam = float(s["amplitude"]), float(s["wavelength"])
        duty, r_e = float(_opt(s, "duty", 0.5)), float(_opt(s, "edge_radius", 0.0))
        if not 0.0 < duty < 1.0:
            raise SurfaceInputError("surface.duty", f"{duty:.6g}: must satisfy 0 < duty < 1")
        if not a > 0.0:
            raise SurfaceInputError("surface.amplitude", f"{a:.6g} m: a grating needs amplitude > 0")
        if a > MAX_PROFILE_HEIGHT:
            raise SurfaceInputError("surface.amplitude", f"{a:.6g} is above {MAX_PROFILE_HEIGHT:g} m: metres?")
        if not r_e >= 0.0:
            raise SurfaceInputError("surface.edge_radius", f"{r_e:.6g} m: must be >= 0")
    if kind == "random":
        rk = _random_keys(d)
        _check_random(rk, "surface")
    rough = roughness_of(d)
    if rough is not None:
        _check_random(rough, "surface.roughness")
    # The platform moves from platform.start_time on (start: time) or no earlier (start: contact, whose
    # start_time is the earliest start): it travels at most v (duration - start_time).
    plat = d.get("platform", {})
    start = float(plat.get("start_time") or 0.0)
    travelled = float(plat["velocity"]) * max(float(d["duration"]) - start, 0.0) if "duration" in d else _travel(d)
    how = (f"platform.velocity * (duration - platform.start_time), the most the platform travels "
           f"(start: {plat.get('start', 'contact')})")
    for i, df in enumerate(defects_of(d)):
        _check_defect(df, i, travelled, how)
    if mujoco and res is not None and (kind in ("grating", "random", "profile") or has_overlays(d)):
        # the hfield resolves every feature of the true profile by 8 samples (the harmonic kinds' lambda / 8)
        length, key = min(feature_list(d))
        if res > length / 8.0 * (1.0 + 1e-9):  # a file's median spacing carries its decimal rounding
            raise SurfaceInputError(key, f"{length:.6g} m is too short for the mujoco route's hfield: "
                                         f"contact.hfield_resolution = {res:.6g} m must be <= this / 8 = "
                                         f"{length / 8.0:.6g} m (set a finer contact.hfield_resolution)")

    if kind in ("grating", "random", "profile") or has_overlays(d):
        try:
            sp = lower(d)  # files, arcs, extents and sample counts; cached, so the model build reuses it
        except SurfaceInputError:
            raise
        except (ValueError, OverflowError, ZeroDivisionError) as e:  # the table refused absurd numbers: exit 2
            raise SurfaceInputError("surface.kind", f"{kind}: the profile cannot be tabulated: {e}") from None
        check_locus(d, sp)


def check(f: Mapping, err: Callable[[str, str], Exception]) -> None:
    """The new kinds' and overlays' input checks on flat scenario values f; raise err(key, message)."""
    try:
        check_surface(nest(f))
    except SurfaceInputError as e:
        raise err(e.key, e.message) from None
