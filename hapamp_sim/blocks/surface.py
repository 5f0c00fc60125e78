"""The surface, one owner: every kind of profile, what the kernel evaluates and what is derived from it.

u is the coordinate along +x in the platform frame (m); h(u) is the height above the surface's mean
level (m, up positive). The tip sits at u = -x_platform, so at platform velocity v a spatial
frequency 1 / lambda is felt at the temporal frequency v / lambda.

Every kind lowers to one parameter tuple, `SurfaceParams`, of one of two forms (`kind` code):
- HARMONICS: h(u) = sum_i A_i sin(k_i u + phi_i), k_i = 2 pi / lambda_i (at least one term;
  the sinusoid is one term, flat is one term of amplitude 0);
- TABULATED: a sampled profile and the locus of the tip centre over it (the profile dilated by
  the tip disc), on a uniform grid; room for the next issue's profile, random and defect kinds
  (empty arrays here, and the kernel has no tabulated evaluation yet).
Precomputed scalars go with it: the crest (an upper bound of max h, exact for one term, used by
the contact's clearance test), the trough (lower bound of min h), the characteristic spatial
period (the dominant component's wavelength; NaN when there is none, e.g. flat) and the margin of
profile shown beyond the travel at each end (hfield, drawings).

This module is the only code that knows heights and their derivatives (`height`,
`height_derivatives`: jitable, O(terms) a call), vectorised heights (`heights`), the minimum
radius of curvature, the characteristic frequencies, the hfield samples, the margin and the
surface's own validation (`check_extent`, `check_profile`, `check_sampling`, called by
config/scenario.py). Contact, plant, model, analysis, report and render ask it.

Kinds are registered with `@kind(name, requires=...)`: a function from the resolved nested
scenario to a `SurfaceParams` (usually through `harmonics(...)`). The schema's `surface.kind`
choices and its "required" marks come from this registry.

Light: imports without numpy (it is imported inside `as_arrays` and `heights`), so scenario
validation stays light; the kernel gets the tuple with float64 arrays (`make_params`).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Callable, Dict, Mapping, NamedTuple, Optional, Tuple

from ..loop.jit import jitable

#: kind codes of SurfaceParams.kind
HARMONICS = 0
TABULATED = 1

#: m of surface beyond the platform's travel on each side (the hfield and the drawn profile), at least.
SURFACE_MARGIN = 5e-3
#: MuJoCo needs a positive hfield elevation range even for a flat surface (m).
MIN_RELIEF = 1e-6
#: MuJoCo's mjMAXVAL: it resets a position beyond it, so |u| stays below it (m).
MJ_MAXVAL = 1e10


class SurfaceParams(NamedTuple):
    """What every kind lowers to (SI units).

    kind: HARMONICS or TABULATED. Harmonics (one entry per term, at least one):
    amplitudes A_i (m), wavenumbers k_i (rad/m), phases phi_i (rad), wavelengths lambda_i (m, the
    exact values the wavenumbers were made from). Tabulated (empty unless kind == TABULATED):
    tab_u0 (m, first sample), tab_du (m, spacing), tab_h (m, profile heights), tab_dh (profile
    slopes), tab_env (m, tip-centre locus: profile dilated by the tip disc), tab_denv (its slopes),
    tab_period (m, 0 when not periodic). Scalars: crest (m, >= max h), trough (m, <= min h),
    period (m, characteristic spatial period; NaN when there is none), margin (m, profile shown
    beyond each end of the travel).
    """

    kind: int
    amplitudes: Any
    wavenumbers: Any
    phases: Any
    wavelengths: Any
    tab_u0: float
    tab_du: float
    tab_h: Any
    tab_dh: Any
    tab_env: Any
    tab_denv: Any
    tab_period: float
    crest: float
    trough: float
    period: float
    margin: float


# --------------------------------------------------------------------------- kernel (jitable)

@jitable
def height(sp, u):
    """h(u) in m."""
    a, k, p = sp.amplitudes, sp.wavenumbers, sp.phases
    # The first term alone, as the single sinusoid always computed it (bit for bit), then the rest.
    h = a[0] * math.sin(k[0] * u + p[0])
    for i in range(1, len(a)):
        h += a[i] * math.sin(k[i] * u + p[i])
    return h


@jitable
def height_derivatives(sp, u):
    """(h, dh/du, d2h/du2) at u (m, -, 1/m)."""
    a, k, p = sp.amplitudes, sp.wavenumbers, sp.phases
    s = math.sin(k[0] * u + p[0])
    c = math.cos(k[0] * u + p[0])
    h = a[0] * s
    hp = a[0] * k[0] * c
    hpp = -a[0] * k[0] * k[0] * s
    for i in range(1, len(a)):
        s = math.sin(k[i] * u + p[i])
        c = math.cos(k[i] * u + p[i])
        h += a[i] * s
        hp += a[i] * k[i] * c
        hpp += -a[i] * k[i] * k[i] * s
    return h, hp, hpp


# --------------------------------------------------------------------------- building the tuple

def harmonics(amplitudes, wavelengths, phases, period: Optional[float] = None) -> SurfaceParams:
    """A HARMONICS tuple from its terms (Python floats; at least one term).

    wavenumbers are 2 pi / lambda_i. period: the characteristic spatial period; by default the
    wavelength of the largest-amplitude term, NaN when every amplitude is 0. The margin is
    SURFACE_MARGIN or the longest wavelength if longer (a whole period of profile beyond each end).
    """
    amps = tuple(float(a) for a in amplitudes)
    lams = tuple(float(x) for x in wavelengths)
    phis = tuple(float(p) for p in phases)
    if not amps or not len(amps) == len(lams) == len(phis):
        raise ValueError("harmonics need as many amplitudes, wavelengths and phases, at least one")
    ks = tuple(2.0 * math.pi / lam for lam in lams)
    crest = abs(amps[0])
    for a in amps[1:]:
        crest += abs(a)
    if period is None:
        top = max(range(len(amps)), key=lambda i: abs(amps[i]))
        period = lams[top] if amps[top] != 0.0 else math.nan
    return SurfaceParams(kind=HARMONICS, amplitudes=amps, wavenumbers=ks, phases=phis, wavelengths=lams,
                         tab_u0=0.0, tab_du=0.0, tab_h=(), tab_dh=(), tab_env=(), tab_denv=(), tab_period=0.0,
                         crest=crest, trough=-crest, period=period, margin=max(SURFACE_MARGIN, max(lams)))


def sine(amplitude: float, wavenumber: float, phase: float = 0.0) -> SurfaceParams:
    """The kernel's tuple (arrays) of A sin(k u + phi) given by its wavenumber (rad/m): for tests and tools."""
    sp = harmonics([amplitude], [2.0 * math.pi / wavenumber], [phase])
    return as_arrays(sp._replace(wavenumbers=(float(wavenumber),)))


def as_arrays(sp: SurfaceParams) -> SurfaceParams:
    """The same tuple with float64 numpy arrays (what the compiled kernel takes)."""
    import numpy as np
    arr = {f: np.ascontiguousarray(getattr(sp, f), dtype=np.float64)
           for f in ("amplitudes", "wavenumbers", "phases", "wavelengths", "tab_h", "tab_dh", "tab_env", "tab_denv")}
    return sp._replace(kind=int(sp.kind), **arr)


# --------------------------------------------------------------------------- the registry of kinds

class Kind(NamedTuple):
    """A registered kind: name, the scenario keys it requires, its lowering d -> SurfaceParams, a doc line."""

    name: str
    requires: Tuple[str, ...]
    lower: Callable[[Mapping], SurfaceParams]
    doc: str


#: name -> Kind, in registration order (the schema's choices order).
KINDS: Dict[str, Kind] = {}


def kind(name: str, requires: Tuple[str, ...] = (), doc: str = ""):
    """Decorator registering `lower(d) -> SurfaceParams` as surface kind `name`.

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


def params(d: Mapping) -> SurfaceParams:
    """The lowered surface of a resolved nested scenario d (Python sequences: light)."""
    return KINDS[d["surface"]["kind"]].lower(d)


def make_params(d: Mapping) -> SurfaceParams:
    """The kernel's surface tuple (float64 arrays) of a resolved nested scenario d."""
    return as_arrays(params(d))


def _nested(f: Mapping) -> Dict[str, Any]:
    """A flat {dotted: value} mapping as the nested dict the lowerings read."""
    out: Dict[str, Any] = {}
    for path, v in f.items():
        if "." in path:
            section, leaf = path.split(".", 1)
            out.setdefault(section, {})[leaf] = v
        else:
            out[path] = v
    return out


# --------------------------------------------------------------------------- derived quantities

def heights(sp: SurfaceParams, u):
    """Vectorised h(u) (numpy array in m) for the model's hfield, analysis and drawings."""
    import numpy as np
    u = np.asarray(u, dtype=float)
    a, k, p = sp.amplitudes, sp.wavenumbers, sp.phases
    h = a[0] * np.sin(k[0] * u + p[0])
    for i in range(1, len(a)):
        h = h + a[i] * np.sin(k[i] * u + p[i])
    return h


def crest_height(sp: SurfaceParams) -> float:
    """Highest point of the profile above its mean level (m; an upper bound for several terms)."""
    return sp.crest


def curvature_bound(sp: SurfaceParams) -> float:
    """Largest curvature of the profile (1/m): A k^2 for one term, sum A_i k_i^2 (a bound) for more."""
    a, k = sp.amplitudes, sp.wavenumbers
    curv = abs(a[0]) * k[0] * k[0]
    for i in range(1, len(a)):
        curv += abs(a[i]) * k[i] * k[i]
    return curv


def min_radius_of_curvature(sp: SurfaceParams) -> float:
    """Smallest radius of curvature of the profile, 1 / (A k^2) for a sinusoid, in m (inf if flat)."""
    curv = curvature_bound(sp)
    return math.inf if curv == 0.0 else 1.0 / curv


def spatial_frequency(sp: SurfaceParams) -> float:
    """Characteristic spatial frequency 1 / period (1/m); NaN when the surface has none (flat)."""
    return 1.0 / sp.period


def temporal_frequency(sp: SurfaceParams, velocity: float) -> float:
    """Characteristic frequency felt at platform velocity v (Hz): v / period; NaN when none (flat)."""
    return velocity / sp.period


def is_textured(sp: SurfaceParams) -> bool:
    """True when the surface has a characteristic period (the periodic summary keys apply)."""
    return math.isfinite(sp.period)


def characteristic_frequency(d: Mapping, velocity: Optional[float] = None) -> float:
    """Characteristic temporal frequency (Hz) of scenario d's surface at platform velocity
    (default d's platform.velocity): v / period, NaN when the surface has none (flat)."""
    v = d["platform"]["velocity"] if velocity is None else velocity
    return temporal_frequency(params(d), v)


def display_length(sp: SurfaceParams) -> float:
    """A length that shows the texture in a drawing (m): the characteristic period, else the
    longest component's wavelength (flat: its unused one), else SURFACE_MARGIN."""
    if is_textured(sp):
        return sp.period
    return max(sp.wavelengths) if len(sp.wavelengths) else SURFACE_MARGIN


def margin(sp: SurfaceParams) -> float:
    """Surface built beyond the travel on each side (m)."""
    return sp.margin


def hfield_range(sp: SurfaceParams) -> Tuple[float, float]:
    """(low, relief) from the bounds: the hfield's zero elevation relative to the mean level and
    its elevation range (m), relief = crest - trough (at least MIN_RELIEF), centred on the profile."""
    relief = max(sp.crest - sp.trough, MIN_RELIEF)
    low = 0.5 * (sp.crest + sp.trough) - 0.5 * relief
    return low, relief


def hfield_samples(sp: SurfaceParams, u):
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

def _lowered(f: Mapping) -> SurfaceParams:
    """The lowered surface of flat {dotted: value} scenario values."""
    return params(_nested(f))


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
            raise err("surface.wavelength",
                      f"{f['surface.wavelength']!r} m: the hfield shows a wavelength beyond each end of "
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
    if textured:
        # The sphere stays in the troughs only if its radius is below the trough
        # radius of curvature 1/(A k^2); otherwise it bridges them and the profile is lost.
        if len(sp.amplitudes) == 1:
            amp, k, lam = sp.amplitudes[0], sp.wavenumbers[0], sp.wavelengths[0]
            if not radius * amp * k * k < 1.0:  # NaN (0 * inf of an underflowed product) is refused too
                lam_min = 2.0 * math.pi * math.sqrt(radius * amp)
                raise err("surface.wavelength",
                          f"the tip (radius {radius:g} m) cannot follow the troughs: tip_radius * amplitude * "
                          f"(2 pi / wavelength)^2 = {radius * amp * k * k:.4g} >= 1; the minimum wavelength for "
                          f"this tip and amplitude is {lam_min:.4g} m (got {lam!r})")
        else:
            curv = curvature_bound(sp)
            if not radius * curv < 1.0:
                raise err("surface.wavelength",
                          f"the tip (radius {radius:g} m) may not follow the troughs: tip_radius * sum of "
                          f"amplitude * wavenumber^2 over the components = {radius * curv:.4g} >= 1")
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
    if f["contact.model"] == "mujoco" and textured:
        lam = min(sp.wavelengths)
        if f["contact.hfield_resolution"] > lam / 8.0:
            raise err("contact.hfield_resolution",
                      f"{f['contact.hfield_resolution']!r} m is too coarse for the profile: it must be "
                      f"<= wavelength / 8 = {lam / 8.0:.4g} m")
    if textured and not sp.crest <= f["replica.arm_radius"]:
        # The tip swings on a circle of radius arm_radius: it cannot reach a relief taller than that
        # (and 2 amplitude, MuJoCo's hfield elevation range, must be finite).
        raise err("surface.amplitude", f"{f['surface.amplitude']!r} m is more than the arm can reach "
                                       f"(replica.arm_radius = {f['replica.arm_radius']!r} m)")
    # The kernel evaluates sin(2 pi / wavelength * u + phase) for |u| up to MuJoCo's mjMAXVAL = 1e10
    # (it resets a larger position): sin of an infinite argument is an error (reference) or NaN (compiled).
    for i in range(len(sp.amplitudes)):
        arg = sp.wavenumbers[i] * MJ_MAXVAL + abs(sp.phases[i])
        if not math.isfinite(arg):
            raise err("surface.wavelength" if not math.isfinite(sp.wavenumbers[i] * MJ_MAXVAL) else "surface.phase",
                      f"the profile's argument 2 pi / wavelength * u + phase overflows for |u| up to 1e10 m "
                      f"(wavelength = {sp.wavelengths[i]!r} m, phase = {sp.phases[i]!r} rad)")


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
