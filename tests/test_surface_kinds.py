"""The surface kinds of spec section 8 (blocks/surface_kinds.py) against their closed forms.

Positions p are along the travel (u = -p). Tolerances: exact shapes are compared to rounding (a few ulp
of the amplitude: 1e-12 relative); sampled quantities carry their derived sampling error, written where
they are used.
"""
import math

import numpy as np
import pytest

from hapamp_sim.blocks import surface
from hapamp_sim.blocks import surface_checks, surface_input, surface_lowering, surface_overlays, surface_shapes

TIP = 0.5e-3
EPS = 1e-12


def scen(section, duration=2.0, velocity=5e-3, seed=1, **extra):
    d = {"surface": section, "replica": {"tip_radius": TIP}, "platform": {"velocity": velocity},
         "duration": duration, "seed": seed}
    d.update(extra)
    return d


# --------------------------------------------------------------------------- gratings

def test_square_levels_and_duty():
    """A sharp square grating takes only the levels +-A; the raised fraction of a period is the duty
    (to one sample of the grid: 1 / n)."""
    A, lam, duty = 1e-4, 2e-3, 0.3
    n = 10000
    p = (np.arange(n) + 0.5) * lam / n
    z = surface_shapes.grating_heights(p, "square", A, lam, duty=duty)
    assert set(np.unique(z)) == {-A, A}
    assert abs(np.mean(z == A) - duty) <= 1.0 / n
    assert np.all(z[p < duty * lam] == A) and np.all(z[p > duty * lam] == -A)
    # the phase shifts it by phase / (2 pi) of a period
    zs = surface_shapes.grating_heights(p, "square", A, lam, phase=math.pi / 2, duty=duty)
    assert np.array_equal(zs, surface_shapes.grating_heights(p + lam / 4, "square", A, lam, duty=duty))


def test_square_edge_arcs():
    """Rounded corners are the arcs of radius r_e tangent to both sides: centres (r_e, A - r_e) and
    (d lam - r_e, A - r_e) at the crest, (d lam + r_e, -A + r_e) and (lam - r_e, -A + r_e) at the trough;
    the walls keep their vertical part (2A - 2 r_e: the jump at each wall)."""
    A, lam, duty, r = 1e-4, 2e-3, 0.5, 3e-5
    s = np.linspace(0.0, lam, 20001)[:-1]
    z = surface_shapes.grating_heights(s, "square", A, lam, duty=duty, edge_radius=r)
    dl = duty * lam

    def arc(cx, cz, sign, m):
        return cz + sign * np.sqrt(np.maximum(r * r - (s[m] - cx) ** 2, 0.0))
    for cx, cz, sign, m in ((r, A - r, 1, s < r), (dl - r, A - r, 1, (s > dl - r) & (s < dl)),
                            (dl + r, -A + r, -1, (s >= dl) & (s < dl + r)),
                            (lam - r, -A + r, -1, s > lam - r)):
        assert m.sum() > 100
        assert np.max(np.abs(z[m] - arc(cx, cz, sign, m))) <= EPS * A
    flat_top = (s >= r) & (s < dl - r)
    assert np.all(z[flat_top] == A)
    assert np.all(z[(s >= dl + r) & (s < lam - r)] == -A)
    # the vertical part of each wall: the values either side of it (eps before the wall the fillet has
    # risen by r - sqrt(r^2 - (r - eps)^2) < sqrt(2 r eps) above its foot)
    eps = 1e-12
    lo, hi = surface_shapes.grating_heights(np.array([-eps, 0.0]), "square", A, lam, duty=duty, edge_radius=r)
    assert abs((hi - lo) - (2 * A - 2 * r)) <= math.sqrt(2 * r * eps)


def test_triangle_and_sawtooth():
    """Triangle: linear from -A to A over half a period and back; its rounded apex sits
    r_e (1 / cos(alpha) - 1) below A, alpha = atan(4A / lam) (the arc's centre is r_e / cos(alpha) below the
    corner on its bisector). Sawtooth: A (2 xi - 1), rising over the period, falling at once at xi = 0."""
    A, lam = 1e-4, 2e-3
    s = np.linspace(0.0, lam, 4001)[:-1]
    z = surface_shapes.grating_heights(s, "triangle", A, lam)
    ref = np.where(s < lam / 2, -A + 4 * A * s / lam, 3 * A - 4 * A * s / lam)
    assert np.max(np.abs(z - ref)) <= EPS * A
    r = 2e-4
    alpha = math.atan(4 * A / lam)
    apex = surface_shapes.grating_heights(np.array([lam / 2]), "triangle", A, lam, edge_radius=r)[0]
    assert abs(apex - (A - r * (1 / math.cos(alpha) - 1))) <= EPS * A
    z = surface_shapes.grating_heights(s, "sawtooth", A, lam)
    assert np.max(np.abs(z - A * (2 * s / lam - 1))) <= EPS * A
    # in the travel direction (p increasing) it rises slowly, then falls at once
    assert surface_shapes.grating_heights(np.array([lam - 1e-12]), "sawtooth", A, lam)[0] > 0.99 * A
    assert surface_shapes.grating_heights(np.array([lam]), "sawtooth", A, lam)[0] == -A


def test_edge_radius_too_large_is_refused():
    with pytest.raises(surface_input.SurfaceInputError) as e:
        surface_shapes.grating_heights(np.zeros(3), "square", 1e-4, 2e-3, edge_radius=2e-4)  # wall 2e-4 < 2 r_e
    assert e.value.key == "surface.edge_radius"


# --------------------------------------------------------------------------- defects

@pytest.mark.parametrize("kind,sign", [("bump", 1), ("pit", -1)])
def test_bump_and_pit(kind, sign):
    """Raised cosine: peak H at the centre, 0 at +-w/2 and beyond, area H w / 2. The trapezoid rule's
    error over the bump is at most w du^2 max|z''| / 12 = w du^2 H (2 pi / w)^2 / 24."""
    c, w, H = 0.01, 2e-3, 2e-5
    p = np.linspace(0.0, 0.02, 200001)
    du = p[1] - p[0]
    z = surface_overlays.defect_heights(p, [{"kind": kind, "position": c, "width": w, "height": H}])
    assert abs(z[np.argmin(np.abs(p - c))] - sign * H) <= EPS * H
    assert np.all(z[np.abs(p - c) >= w / 2] == 0.0)
    area = np.trapezoid(z, p)
    assert abs(area - sign * H * w / 2) <= w * du ** 2 * H * (2 * math.pi / w) ** 2 / 24 + 1e-15
    assert np.all(sign * z >= 0.0)


def test_scratch_and_step():
    """Scratch: V of depth H at the centre, width w, area H w / 2 (exact for the trapezoid rule when the
    grid holds its three corners). Step: 0 before its start c, H beyond c + w, H / 2 half way up."""
    c, w, H = 0.01, 2e-3, 2e-5
    p = np.linspace(0.0, 0.02, 20001)  # the corners c, c +- w/2 are grid points
    z = surface_overlays.defect_heights(p, [{"kind": "scratch", "position": c, "width": w, "height": H}])
    assert abs(z.min() + H) <= EPS * H and abs(np.trapezoid(z, p) + H * w / 2) <= 1e-9 * H * w
    z = surface_overlays.defect_heights(p, [{"kind": "step", "position": c, "width": w, "height": H}])
    assert np.all(z[p <= c] == 0.0) and np.all(z[p >= c + w] == H)
    assert abs(z[np.argmin(np.abs(p - (c + w / 2)))] - H / 2) <= EPS * H
    assert np.all(np.diff(z) >= 0.0)


# --------------------------------------------------------------------------- random

RANDOM = {"kind": "random", "rms_height": 2e-6, "hurst": 0.8, "short_cutoff": 1e-4, "long_cutoff": 1e-2,
          "length": 0.05}


def _band_periodogram(z, du, short, long):
    n = len(z)
    length = n * du
    c = np.fft.rfft(z)
    m = np.arange(len(c))
    band = (m >= length / long * (1 - 1e-9)) & (m <= length / short * (1 + 1e-9))
    return m, band, np.abs(c) ** 2


@pytest.mark.parametrize("hurst", [0.5, 0.8])
def test_random_rms_and_psd_slope(hurst):
    """The realised rms is rms_height over the whole band (the generator scales it so: exact, to
    rounding). The PSD slope: each in-band periodogram bin |c_m|^2 is E|c_m|^2 ~ m^-(1+2H) times an
    Exp(1) variable (|complex Gaussian|^2, chi-square with 2 degrees of freedom / 2), whose log has the
    variance pi^2 / 6 and a constant mean; the least-squares slope of log|c_m|^2 on log m then has the
    standard error se = sqrt(pi^2 / 6 / sum (log m - mean)^2). Each seed's slope is within 4 se of
    -(1 + 2H) (P = 6e-5 each); the mean of 6 seeds within 4 se / sqrt(6). Nothing outside the band."""
    slopes = []
    for seed in range(6):
        du, z = surface_shapes.random_profile(**{**{k: v for k, v in RANDOM.items() if k != "kind"}, "hurst": hurst},
                                  seed=seed)
        assert abs(math.sqrt(np.mean(z ** 2)) - 2e-6) <= 1e-12 * 2e-6
        assert abs(z.mean()) <= 1e-12 * 2e-6
        m, band, pg = _band_periodogram(z, du, 1e-4, 1e-2)
        assert pg[~band].max() <= 1e-20 * pg[band].max()
        x = np.log(m[band])
        y = np.log(pg[band])
        slope = np.polyfit(x, y, 1)[0]
        se = math.sqrt(math.pi ** 2 / 6 / np.sum((x - x.mean()) ** 2))
        assert abs(slope + (1 + 2 * hurst)) < 4 * se, (seed, slope, se)
        slopes.append(slope)
    assert abs(np.mean(slopes) + (1 + 2 * hurst)) < 4 * se / math.sqrt(len(slopes))


def test_random_same_seed_same_surface_whatever_the_duration():
    a = surface_lowering.samples(scen(dict(RANDOM, seed=7), duration=2.0))
    b = surface_lowering.samples(scen(dict(RANDOM, seed=7), duration=20.0))
    c = surface_lowering.samples(scen(dict(RANDOM, seed=8), duration=2.0))
    assert a.periodic and np.array_equal(a.h, b.h) and (a.u0, a.du) == (b.u0, b.du)
    assert not np.array_equal(a.h, c.h)
    assert math.isnan(a.period)
    # the seed defaults to the scenario's top-level seed
    assert np.array_equal(surface_lowering.samples(scen(dict(RANDOM), seed=7)).h, a.h)
    # an overlay over the travel: the shorter run's profile is the start of the longer one's
    sec = {"kind": "sinusoid", "amplitude": 1e-4, "wavelength": 1e-2, "roughness": {"rms_height": 1e-6, "seed": 3}}
    s2, s20 = surface_lowering.samples(scen(sec, duration=2.0)), surface_lowering.samples(scen(sec, duration=20.0))
    p2 = -(s2.u0 + np.arange(len(s2.h)) * s2.du)
    p20 = -(s20.u0 + np.arange(len(s20.h)) * s20.du)
    assert s2.du == s20.du
    j = np.searchsorted(-p20, -p2[0])
    assert np.allclose(p20[j:j + len(p2)], p2, rtol=0, atol=1e-15)
    assert np.max(np.abs(s20.h[j:j + len(p2)] - s2.h)) <= 1e-18


# --------------------------------------------------------------------------- profile files

def _sine_file(tmp_path, name, x, A, lam):
    z = -A * np.sin(2 * math.pi * x / lam)  # the paper's sinusoid A sin(k u) at u = -x
    path = tmp_path / name
    if name.endswith(".npy"):
        np.save(path, np.column_stack([x, z]))
    else:
        np.savetxt(path, np.column_stack([x, z]), delimiter=",", header="x_m,z_m", comments="", fmt="%.17g")
    return str(path)


def test_profile_of_the_paper_sine_reads_back(tmp_path):
    """A CSV of the paper's sine (A 0.3 mm, lambda 10 mm) sampled at dx = 0.1 mm reads back to the sine
    within the linear resampling error A k^2 dx^2 / 8 (1.5e-7 m) everywhere on the travel; at the file's
    own points (the grid is aligned with them) to rounding. Not periodic: no characteristic period."""
    A, lam, dx = 3e-4, 1e-2, 1e-4
    x = np.arange(-20, 1021) * dx  # [-2 mm, 102 mm]: the travel 0.1 m, inside the margins
    path = _sine_file(tmp_path, "sine.csv", x, A, lam)
    sm = surface_lowering.samples(scen({"kind": "profile", "file": path}, duration=20.0))
    assert not sm.periodic and math.isnan(sm.period)
    p = -(sm.u0 + np.arange(len(sm.h)) * sm.du)
    on = (p >= x[0]) & (p <= x[-1])
    err = np.abs(sm.h[on] - (-A * np.sin(2 * math.pi * p[on] / lam)))
    assert err.max() <= A * (2 * math.pi / lam) ** 2 * dx ** 2 / 8
    assert abs(sm.du - dx) <= 1e-12 * dx
    # held beyond the file's ends (the margins)
    z = -A * np.sin(2 * math.pi * x / lam)
    assert (p > x[-1]).sum() > 10 and (p < x[0]).sum() > 10
    assert np.all(sm.h[p > x[-1]] == z[-1]) and np.all(sm.h[p < x[0]] == z[0])
    # periodic: one period of an .npy file, the last point where the next period starts
    xp = np.linspace(0.0, lam, 101)
    pth = _sine_file(tmp_path, "one.npy", xp, A, lam)
    sp = surface_lowering.samples(scen({"kind": "profile", "file": pth, "periodic": True}, duration=20.0))
    assert sp.periodic and abs(len(sp.h) * sp.du - lam) <= 1e-12 * lam
    pp = -(sp.u0 + np.arange(len(sp.h)) * sp.du)
    assert np.max(np.abs(sp.h - (-A * np.sin(2 * math.pi * pp / lam)))) <= A * (2 * math.pi / lam) ** 2 * (lam / 100) ** 2 / 8


# --------------------------------------------------------------------------- lowering and sampling rule

def test_sampling_rule():
    """du <= shortest feature / 64, <= 1 um with walls or corners; a periodic table's du divides its period."""
    g = {"kind": "grating", "shape": "triangle", "amplitude": 1e-4, "wavelength": 2e-3, "edge_radius": 2e-4}
    sm = surface_lowering.samples(scen(g))
    assert sm.periodic and sm.du <= 2e-4 / 64 and abs(len(sm.h) * sm.du - 2e-3) <= 1e-15
    assert sm.period == 2e-3
    sm = surface_lowering.samples(scen(dict(g, shape="square", edge_radius=0.0)))
    assert sm.du <= 1e-6
    sm = surface_lowering.samples(scen({"kind": "sinusoid", "amplitude": 1e-4, "wavelength": 1e-2,
                          "defects": [{"kind": "bump", "position": 5e-3, "width": 3.2e-4, "height": 1e-5}]}))
    assert not sm.periodic and sm.du <= 3.2e-4 / 64 and sm.period == 1e-2
    p = -(sm.u0 + np.arange(len(sm.h)) * sm.du)
    assert p.max() >= 1e-2 + surface.SURFACE_MARGIN and p.min() <= -surface.SURFACE_MARGIN
    # the heights: the sinusoid A sin(k u) at u = -p plus the bump
    ref = 1e-4 * np.sin(2 * math.pi * (-p) / 1e-2) + surface_overlays.defect_heights(p, [{"kind": "bump", "position": 5e-3,
                                                                           "width": 3.2e-4, "height": 1e-5}])
    assert np.max(np.abs(sm.h - ref)) <= 1e-18


def test_lowering_kinds_and_cache():
    """Tabulated kinds and overlaid harmonic kinds lower to TABULATED (the base kind's period kept); a
    bare sinusoid stays HARMONICS (bit for bit); the lowering is cached."""
    sin = {"kind": "sinusoid", "amplitude": 3e-4, "wavelength": 1e-2, "phase": 0.0}
    assert surface.params(scen(sin)) == surface.harmonics([3e-4], [1e-2], [0.0], period=1e-2)
    fab = dict(sin, roughness={"rms_height": 5e-6},
               defects=[{"kind": "bump", "position": 0.005, "width": 2e-3, "height": 2e-5}])
    sp = surface.params(scen(fab))
    assert sp.kind == surface.TABULATED and sp.period == 1e-2 and sp.tab_period == 0.0
    assert surface.params(scen(fab)) is sp  # cached
    g = surface.params(scen({"kind": "grating", "amplitude": 1e-4, "wavelength": 2e-3}))
    assert g.kind == surface.TABULATED and g.period == 2e-3 and abs(g.tab_period - 2e-3) < 1e-15
    assert g.crest >= 1e-4 and g.trough <= -1e-4  # bounds (of the interpolant: tab's may overshoot at walls)
    r = surface.params(scen(dict(RANDOM, seed=1)))
    assert r.kind == surface.TABULATED and math.isnan(r.period)


# --------------------------------------------------------------------------- edges the tip rides

def _locus(p, z, radius):
    """The tip-centre locus max_s z(s) + sqrt(R^2 - (p - s)^2) (brute force, an independent route)."""
    out = np.full(p.shape, -np.inf)
    dp = p[1] - p[0]
    k = int(radius / dp)
    for j in range(-k, k + 1):
        off = j * dp
        shifted = np.roll(z, j)
        out = np.maximum(out, shifted + math.sqrt(max(radius * radius - off * off, 0.0)))
    return out


@pytest.mark.parametrize("over", [-0.1, 0.1])
def test_vertical_edge_rule_against_the_locus(over):
    """A square grating's rising wall of height H = 2A rounded by r_e rides iff H - r_e < R: the brute-force
    tip-centre locus jumps (by about H - r_e - R) exactly when the rule says it jams, and is continuous
    (steps no larger than its slope's reach, here < 0.03 R a grid step) when it rides."""
    R, r_e = TIP, 1e-4
    A = 0.5 * (R + r_e + over * R)
    lam = 20 * R  # a wide trough: the tip reaches the wall's foot
    p = np.linspace(-lam / 2, lam / 2, 40001)
    z = surface_shapes.grating_heights(p, "square", A, lam, edge_radius=r_e)  # the rising wall at p = 0
    c = _locus(p, z, R)
    core = slice(2000, -2000)
    jump = np.max(np.diff(c[core]))
    assert surface_checks.square_edge_jams(A, lam, 0.5, r_e, R) == (over > 0)
    if over > 0:
        assert jump > 0.05 * R
    else:
        assert jump < 0.03 * R


def test_square_trough_narrower_than_the_tip_is_bridged():
    R = TIP
    assert not surface_checks.square_edge_jams(2 * R, 1.8 * R, 0.5, 0.0, R)  # trough 0.9 R < 2 R
    assert surface_checks.square_edge_jams(2 * R, 10 * R, 0.5, 0.0, R)


@pytest.mark.parametrize("shape,r", [("triangle", 2e-4), ("sawtooth", 4e-5)])
def test_rounded_corners_have_curvature_one_over_r(shape, r):
    """A filleted polyline is made of straight lines (curvature 0) and arcs of radius r_e (curvature
    exactly 1 / r_e), joined with a continuous slope. The curvature z'' / (1 + z'^2)^1.5 from second
    differences on a grid of h carries an error of about h^2 z^(4) / 12 relative, far below 1e-3 where
    the slope stays below 1 (away from the sawtooth's wall, whose arcs turn vertical); a difference that
    straddles a joint (curvature jumping 0 <-> 1 / r_e) is neither: at most 2 samples a joint."""
    A, lam = 1e-4, 2e-3
    s = np.linspace(0.0, lam, 200001)
    h = s[1] - s[0]
    z = surface_shapes.grating_heights(s, shape, A, lam, edge_radius=r)
    zp = np.gradient(z, h)
    zpp = (z[2:] - 2 * z[1:-1] + z[:-2]) / h ** 2
    kappa = np.abs(zpp) / (1 + zp[1:-1] ** 2) ** 1.5
    gentle = (np.abs(zp[1:-1]) < 1.0) & (np.abs(zp[2:]) < 1.0) & (np.abs(zp[:-2]) < 1.0)
    k = kappa[gentle] * r
    on_arc, straight = np.abs(k - 1.0) < 1e-3, k < 1e-3
    joints = 4 if shape == "triangle" else 2  # the gentle parts: two arcs' two ends / one arc's end each
    assert on_arc.sum() > 100 and straight.sum() > 100
    assert (~(on_arc | straight)).sum() <= 2 * joints
    assert np.max(np.abs(np.diff(zp[1:-1][gentle]))) < 1e-2  # no kink: the slope is continuous


def test_multisine_with_roughness_keeps_its_dominant_period():
    """A multisine with an overlay lowers to TABULATED at the dominant component's period; its table's
    heights are the sum of sines A_i sin(k_i u + phi_i) plus the roughness (to rounding)."""
    comps = [{"amplitude": 1e-4, "wavelength": 2e-2, "phase": 0.0}, {"amplitude": 5e-5, "wavelength": 5e-3,
                                                                      "phase": 0.3}]
    sec = {"kind": "multisine", "components": comps, "roughness": {"rms_height": 1e-6, "seed": 2}}
    sm = surface_lowering.samples(scen(sec))
    assert not sm.periodic and sm.period == 2e-2
    u = sm.u0 + np.arange(len(sm.h)) * sm.du
    sines = sum(c["amplitude"] * np.sin(2 * math.pi / c["wavelength"] * u + c["phase"]) for c in comps)
    du_g, zg = surface_shapes.random_profile(1e-6, 0.8, 1e-4, 1e-2, 0.2, seed=2, stream=surface_shapes.ROUGHNESS_STREAM)  # the defaults
    p = -u
    # the grid divides the roughness's own spacing: its samples are taken as they are (up to p mod L rounding)
    assert abs(du_g / sm.du - round(du_g / sm.du)) < 1e-9
    np.testing.assert_allclose(sm.h - sines, surface_shapes._periodic_lookup(du_g, zg, p), rtol=0, atol=1e-17)
    assert surface.params(scen(sec)).period == 2e-2
