"""The surface has one owner: a new kind added through the registry alone (blocks/surface.py's `kind`
decorator, nothing edited elsewhere) validates, has the closed-form heights and derivatives, drives the
analytic contact, the plant and the mujoco route's hfield, and the analysis finds its characteristic
frequency. The toy kind is removed again after each test (fixture), so no other test sees it."""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import make_scenario
from hapamp_sim import api
from hapamp_sim.blocks import model, plant, surface
from hapamp_sim.blocks import surface_checks, surface_registry
from hapamp_sim.blocks.contact import sphere_contact
from hapamp_sim.config import schema
from hapamp_sim.errors import ScenarioError
from hapamp_sim.loop import fastloop
from hapamp_sim.results import analysis

TOY = "two_tone"


@pytest.fixture
def two_tone():
    """h = A sin(k u + phi) + (A / 4) sin(2 k u): the sinusoid plus its second harmonic, from the
    existing keys (amplitude, wavelength, phase). Characteristic period: lambda (the larger term)."""
    @surface.kind(TOY, requires=("surface.amplitude", "surface.wavelength"), doc="toy: a tone and its octave")
    def _lower(d):
        s = d["surface"]
        return surface.harmonics([s["amplitude"], 0.25 * s["amplitude"]], [s["wavelength"], 0.5 * s["wavelength"]],
                                 [s["phase"], 0.0])
    yield
    surface.unregister(TOY)


def closed_form(u, A, lam, phi):
    """(h, h', h'') of the toy profile."""
    k = 2 * math.pi / lam
    h = A * np.sin(k * u + phi) + 0.25 * A * np.sin(2 * k * u)
    hp = A * k * np.cos(k * u + phi) + 0.5 * A * k * np.cos(2 * k * u)
    hpp = -A * k * k * np.sin(k * u + phi) - A * k * k * np.sin(2 * k * u)
    return h, hp, hpp


A, LAM, PHI, V = 0.3e-3, 5e-3, 0.4, 5e-3
# 1 Hz; curvature bound R (A k^2 + A/4 (2k)^2) = 0.47 < 1; window 3.5 s = 3.5 periods
SHORT = dict(surface__kind=TOY, surface__wavelength=LAM, surface__phase=PHI, duration=5.0, platform__start="time",
             platform__start_time=0.5, analysis__settle_time=1.0)


def test_the_registry_is_the_schemas_kind_list_and_the_toy_validates(two_tone):
    key = schema.KEY_BY_PATH["surface.kind"]
    assert TOY in key.choices and list(key.choices) == list(surface.KINDS)
    sc = make_scenario(**SHORT)
    assert sc["surface.kind"] == TOY
    # its own geometry is checked: at lambda = 3 mm the curvature bound 1.3 is refused, naming the key
    with pytest.raises(ScenarioError, match=r"surface\.wavelength: .*may not follow the troughs"):
        make_scenario(**dict(SHORT, surface__wavelength=3e-3))
    # and the run must hold two of its periods (lambda / v = 1 s)
    with pytest.raises(ScenarioError, match=r"duration: .*two surface periods"):
        make_scenario(**dict(SHORT, duration=3.0))


def test_gone_after_the_test():
    assert TOY not in surface.KINDS and TOY not in schema.KEY_BY_PATH["surface.kind"].choices
    with pytest.raises(ScenarioError, match="surface.kind"):
        make_scenario(surface__kind=TOY)


def test_heights_and_derivatives_match_the_closed_form(two_tone):
    d = make_scenario(**SHORT).data
    sf, sp = surface.params(d), surface.make_params(d)  # the description and the kernel's tuple
    assert len(sf.amplitudes) == 2 and sf.kind == sp.kind == surface.HARMONICS and len(sp.data) == 6
    k = 2 * math.pi / LAM
    u = np.linspace(-2 * LAM, 2 * LAM, 41) + 1e-4
    h, hp, hpp = closed_form(u, A, LAM, PHI)
    # a few ulps of each term's scale: A, A k, A k^2
    got = np.array([surface.height_derivatives(sp, x) for x in u])
    assert np.allclose(got[:, 0], h, rtol=0, atol=4e-16 * A)
    assert np.allclose(got[:, 1], hp, rtol=0, atol=4e-16 * A * k)
    assert np.allclose(got[:, 2], hpp, rtol=0, atol=1e-15 * A * k * k)
    assert np.allclose([surface.height(sp, x) for x in u], h, rtol=0, atol=4e-16 * A)
    assert np.allclose(surface.heights(sf, u), h, rtol=0, atol=4e-16 * A)
    # the crest is the bound A + A/4 of the profile (with these phases the peaks miss each other: max 0.97 of it)
    dense = closed_form(np.linspace(0, LAM, 100001), A, LAM, PHI)[0]
    assert surface.crest_height(sf) == surface.crest_height(sp) == pytest.approx(1.25 * A, rel=1e-15)
    assert 0.95 * sf.crest < dense.max() <= sf.crest and sf.trough <= dense.min()
    assert surface.min_radius_of_curvature(sf) == pytest.approx(1 / (2 * A * k * k), rel=1e-15)
    assert surface.temporal_frequency(sf, V) == V / LAM


@pytest.mark.parametrize("cu", [-1.3e-3, 0.2e-3, 1.9e-3])
def test_the_analytic_contact_uses_the_toy_profile(two_tone, cu):
    """Sphere pressed 2 um into the toy curve below it: the penetration is R minus the distance to the
    closed-form curve (brute force on a 1e-8 m grid: distance error < 1e-12 m at this curvature)."""
    sp = surface.make_params(make_scenario(**SHORT).data)
    R = 0.5e-3
    uu = np.arange(cu - R, cu + R, 1e-8)
    hh = closed_form(uu, A, LAM, PHI)[0]
    h0 = closed_form(np.array([cu]), A, LAM, PHI)[0][0]
    cz = h0 + R - 2e-6
    d_true = np.hypot(uu - cu, hh - cz).min()
    fn, nu, nz, pen, u = sphere_contact(cu, cz, 0.0, 0.0, R, sp, 3e6, 0.0, cu)
    assert pen == pytest.approx(R - d_true, abs=1e-12) and fn == pytest.approx(3e6 * (R - d_true), abs=1e-5)
    # above the crest bound (1.25 A) the clearance test answers without a search
    fn, _, _, pen, u = sphere_contact(cu, 1.25 * A + R + 1e-6, 0.0, 0.0, R, sp, 3e6, 0.0, cu)
    assert fn == 0.0 and pen == pytest.approx(-1e-6, abs=1e-15) and u == cu


def test_the_mujoco_hfield_samples_the_toy_profile(two_tone):
    sc = make_scenario(**dict(SHORT, contact__model="mujoco"))
    _, m, info = model.build(sc)
    ncol, half = int(m.hfield_ncol[0]), float(m.hfield_size[0, 0])
    g = m.geom("platform/surface").id
    u = float(m.geom_pos[g, 0]) + np.linspace(-half, half, ncol)
    got = m.hfield_data[:ncol] * m.hfield_size[0, 2] + (m.geom_pos[g, 2] - info.surface_z)
    want = closed_form(u, A, LAM, PHI)[0]
    # MuJoCo rescales the data to [0, 1]: the range is the samples' own (not the crest bound 2.5 A), and
    # the elevations are float32 of (h - low) / relief: rounding < 2^-24 relief (< 2^-23 with the rescaling)
    assert m.hfield_size[0, 2] == pytest.approx(want.max() - want.min(), rel=1e-12) and m.hfield_size[0, 2] < 2.5 * A
    assert np.abs(got - want).max() < m.hfield_size[0, 2] * 2.0 ** -23


def test_a_short_run_on_the_toy_surface_and_its_analysis(two_tone):
    """The plant's profile under the tip is the toy's, the tip stays in contact, and the summary's
    surface frequency is the toy's characteristic v / lambda, where the spectra peak."""
    sc = make_scenario(**SHORT)
    info = type("Info", (), dict(arm_radius=0.05, pivot_z=0.1, surface_z=0.0, tip_radius=0.5e-3))
    pp = plant.make_params(sc.data, info)
    for x_p in (-2e-3, 1e-3, 4.2e-3):
        assert plant.surface_under_tip(pp, x_p) == pytest.approx(closed_form(np.array([-x_p]), A, LAM, PHI)[0][0],
                                                                 abs=4e-16 * A)
    sig, _ = api.simulate_scenario(sc, engine="compiled" if fastloop.available() else "reference")
    w = sig.window(sig.meta["t_steady_start"])
    assert np.allclose(w["surface_height"], closed_form(-w["x_platform"], A, LAM, PHI)[0], rtol=0, atol=4e-16 * A)
    assert np.all(w["f_contact"] > 0.0)
    s = analysis.summarize(sig, sc.data)
    assert s["surface_kind"] == TOY and s["surface_frequency_hz"] == V / LAM
    # the peak search refines the frequency; 3.5 periods in the window: within 2 % (as the paper test)
    for side in ("master", "replica"):
        assert s[side]["position"]["peak_frequency_hz"] == pytest.approx(V / LAM, abs=0.02)


def test_a_key_only_one_kind_requires_is_asked_for_that_kind_alone():
    """`requires` beyond the keys every kind needs: surface.phase (default 0 in the schema) demanded by a
    toy kind only, named in the one-line error, and still optional for the sinusoid."""
    @surface.kind("phased", requires=("surface.amplitude", "surface.wavelength", "surface.phase"))
    def _lower(d):
        s = d["surface"]
        return surface.harmonics([s["amplitude"]], [s["wavelength"]], [s["phase"]])
    try:
        assert not schema.KEY_BY_PATH["surface.phase"].required
        with pytest.raises(ScenarioError, match=r"surface\.phase: required key missing for surface.kind phased"):
            make_scenario(surface__kind="phased")
        assert make_scenario(surface__kind="phased", surface__phase=0.5)["surface.phase"] == 0.5
        assert make_scenario()["surface.phase"] == 0.0
    finally:
        surface.unregister("phased")


# --------------------------------------------------------------------------- pinned by mutation testing
# (docs/mutation.md: the surface's survivors; each test names the behaviour, from a closed form)

def _err(key, msg):
    """check_* report through err(key, message): a plain exception naming the key."""
    return ValueError(f"{key}: {msg}")


def _flat(**kw):
    """Flat scenario values (the checks' input) of MINIMAL with dotted-key overrides ('__' for dots)."""
    f = make_scenario().flat
    f.update({k.replace("__", "."): v for k, v in kw.items()})
    return f


THREE = dict(amplitudes=[0.2e-3, -0.1e-3, 0.05e-3], wavelengths=[10e-3, 10e-3 / 3, 10e-3 / 7],
             phases=[0.3, 1.1, -2.0])


def test_three_phased_terms_match_numpys_closed_form():
    """h = sum A_i sin(k_i u + phi_i) with three terms, every phase nonzero (so each term's phase sign
    and the stride over the terms show), against numpy; a few ulps of each derivative's scale."""
    sf = surface.harmonics(**THREE)
    sp = surface.kernel_params(sf)
    a = np.array(THREE["amplitudes"])
    k = 2 * np.pi / np.array(THREE["wavelengths"])
    p = np.array(THREE["phases"])
    assert list(sp.data) == [x for i in range(3) for x in (a[i], k[i], p[i])]
    u = np.linspace(-0.02, 0.02, 97)[:, None]
    arg = k * u + p
    h = (a * np.sin(arg)).sum(axis=1)
    hp = (a * k * np.cos(arg)).sum(axis=1)
    hpp = (-a * k * k * np.sin(arg)).sum(axis=1)
    scale = [np.abs(a * k ** n).sum() for n in range(3)]
    got = np.array([surface.height_derivatives(sp, x) for x in u[:, 0]])
    for n, want in enumerate((h, hp, hpp)):
        assert np.allclose(got[:, n], want, rtol=0, atol=1e-15 * scale[n])
    assert np.allclose([surface.height(sp, x) for x in u[:, 0]], h, rtol=0, atol=1e-15 * scale[0])
    assert np.allclose(surface.heights(sf, u[:, 0]), h, rtol=0, atol=1e-15 * scale[0])


def test_harmonics_refuse_no_terms_or_unequal_lists():
    with pytest.raises(ValueError, match="as many amplitudes, wavelengths and phases, at least one"):
        surface.harmonics([], [], [])
    with pytest.raises(ValueError, match="as many amplitudes, wavelengths and phases, at least one"):
        surface.harmonics([1e-4, 2e-4], [1e-3], [0.0, 0.0])


def test_period_is_the_largest_terms_wavelength_and_nan_without_relief():
    assert surface.harmonics([0.1e-3, -0.3e-3, 0.05e-3], [8e-3, 2e-3, 1e-3], [0, 0, 0]).period == 2e-3
    assert math.isnan(surface.harmonics([0.0], [7e-3], [0.0]).period)
    assert math.isnan(surface.harmonics([0.0, 0.0], [7e-3, 3e-3], [0.0, 1.0]).period)


def test_margin_is_surface_margin_or_the_longest_wavelength():
    assert surface.SURFACE_MARGIN == 5e-3
    assert surface.margin(surface.harmonics([1e-4], [2e-3], [0.0])) == 5e-3
    assert surface.margin(surface.harmonics([1e-4], [12e-3], [0.0])) == 12e-3
    assert surface.margin(surface.harmonics([1e-4, 1e-4], [2e-3, 9e-3], [0.0, 0.0])) == 9e-3


def test_frequencies_and_display_length():
    d = make_scenario().data  # sinusoid, lambda 10 mm, v 5 mm/s
    sf = surface.params(d)
    assert surface.spatial_frequency(sf) == 1.0 / 0.01
    assert surface.characteristic_frequency(d) == 0.005 / 0.01
    assert surface.characteristic_frequency(d, velocity=2e-3) == 2e-3 / 0.01
    assert math.isnan(surface.spatial_frequency(surface.params(make_scenario(surface__kind="flat").data)))
    # textured: the characteristic period, even where a longer, smaller term exists
    assert surface.display_length(surface.harmonics([0.1e-3, 0.3e-3], [8e-3, 2e-3], [0.0, 0.0])) == 2e-3
    # flat: its unused wavelength
    assert surface.display_length(surface.params(make_scenario(surface__kind="flat",
                                                               surface__wavelength=7e-3).data)) == 7e-3


def test_sinusoid_and_sine_default_to_phase_zero():
    # a partial section (as the analysis may be handed): phase 0
    sf = surface.params({"surface": {"kind": "sinusoid", "amplitude": 2e-4, "wavelength": 4e-3}})
    assert sf.phases == (0.0,) and sf.period == 4e-3
    sp = surface.sine(2e-4, 1500.0)
    assert list(sp.data) == [2e-4, 1500.0, 0.0]
    assert surface.height(sp, 1e-3) == 2e-4 * math.sin(1.5)


def test_keys_every_kind_requires(monkeypatch):
    # sinusoid and flat require the amplitude; multisine (issue 11) does not, so no longer every kind
    assert not surface.required_by_every_kind("surface.amplitude")
    assert "surface.amplitude" not in surface.KINDS["multisine"].requires
    monkeypatch.setattr(surface_registry, "KINDS", {k: surface.KINDS[k] for k in ("sinusoid", "flat")})
    assert surface.required_by_every_kind("surface.amplitude")
    assert not surface.required_by_every_kind("surface.phase")
    assert not surface.required_by_every_kind("surface.no_such_key")


def test_hfield_samples_range():
    """One term keeps the range of its bounds (-A, 2A) even where no sample reaches a crest; more
    terms take the samples' own range; the elevations are (h - low) / relief, spanning [0, 1]."""
    A, lam = 3e-4, 1e-2
    sf = surface.harmonics([A], [lam], [0.0])
    u = np.linspace(0.0, lam, 7)  # sin at multiples of pi/3: the samples peak at 0.87 A
    elev, low, relief = surface.hfield_samples(sf, u)
    assert (low, relief) == (-A, 2 * A)
    assert np.array_equal(elev, (surface.heights(sf, u) + A) / (2 * A))
    sf3 = surface.harmonics(**THREE)
    u = np.linspace(-0.02, 0.02, 4001)
    h = surface.heights(sf3, u)
    elev, low, relief = surface.hfield_samples(sf3, u)
    assert low == h.min() and relief == h.max() - h.min()
    assert np.array_equal(elev, (h - low) / relief) and elev.min() == 0.0 and elev.max() == 1.0


def test_hfield_columns_count_the_travel_and_both_margins():
    assert surface_checks.hfield_columns(_flat()) == 0.0  # the analytic route has no hfield
    # 5 mm/s for 10 s plus two margins (one wavelength, 10 mm; else SURFACE_MARGIN, 5 mm) at 0.1 mm
    assert surface_checks.hfield_columns(_flat(contact__model="mujoco")) == pytest.approx(700.0, rel=1e-12)
    assert surface_checks.hfield_columns(_flat(contact__model="mujoco", surface__wavelength=2e-3)) == pytest.approx(
        600.0, rel=1e-12)


def test_too_many_hfield_columns_name_the_key_to_change():
    """Travel 5 mm: a 2 mm wavelength pads SURFACE_MARGIN (the resolution is at fault); a 20 mm one
    pads a wavelength each side, more than the travel (the wavelength is)."""
    f = _flat(contact__model="mujoco", duration=1.0, surface__wavelength=2e-3)
    with pytest.raises(ValueError, match=r"^contact\.hfield_resolution: .* 150 hfield samples over the 0\.015 m"):
        surface_checks.check_extent(f, _err, 10)
    surface_checks.check_extent(f, _err, 150)  # exactly at the limit: accepted
    with pytest.raises(ValueError, match=r"^surface\.wavelength: .*0\.045 m in all, 450 samples"):
        surface_checks.check_extent(dict(f, **{"surface.wavelength": 20e-3}), _err, 10)


def _radius_for_exactly_one(product, r0):
    """A tip radius near r0 with product(radius) == 1.0 exactly (within 64 ulps; None if none)."""
    r_lo = r_hi = r0
    for _ in range(64):
        for r in (r_lo, r_hi):
            if product(r) == 1.0:
                return r
        r_lo, r_hi = math.nextafter(r_lo, 0.0), math.nextafter(r_hi, math.inf)
    return None


def test_a_tip_exactly_as_round_as_the_trough_is_refused():
    """R A k^2 = 1 (the tip's radius equals the trough's radius of curvature) is refused, as the
    message's '>= 1' says; the message's minimum wavelength is where R A (2 pi / lambda)^2 = 1."""
    A, lam = 3e-4, 2e-3
    k = 2.0 * math.pi / lam
    r = _radius_for_exactly_one(lambda r: r * A * k * k, 1.0 / (A * k * k))
    assert r is not None
    with pytest.raises(ValueError, match=r"^surface\.wavelength: .*cannot follow the troughs"):
        surface_checks.check_profile(_flat(surface__wavelength=lam, replica__tip_radius=r), _err)
    R = 0.5e-3
    with pytest.raises(ValueError) as e:
        surface_checks.check_profile(_flat(surface__wavelength=lam, replica__tip_radius=R), _err)
    import re
    got = re.search(r"= (\S+) >= 1; the minimum wavelength for this tip and amplitude is (\S+) m", str(e.value))
    assert float(got.group(1)) == pytest.approx(R * A * k * k, rel=1e-3)  # 4 digits
    lam_min = float(got.group(2))
    assert R * A * (2 * math.pi / lam_min) ** 2 == pytest.approx(1.0, rel=1e-3)


def test_several_terms_exactly_at_the_curvature_bound_are_refused(two_tone):
    sf = surface.params(make_scenario(**SHORT).data)
    curv = surface.curvature_bound(sf)
    r = _radius_for_exactly_one(lambda r: r * curv, 1.0 / curv)
    assert r is not None
    with pytest.raises(ValueError, match=r"^surface\.wavelength: .*may not follow the troughs.* = 1 >= 1"):
        surface_checks.check_profile(_flat(**SHORT, replica__tip_radius=r), _err)


def test_check_messages_give_the_numbers_to_meet():
    with pytest.raises(ValueError, match=r"^duration: .*analysis\.settle_time = 2\.5 s$"):
        surface_checks.check_profile(_flat(surface__kind="flat", duration=2.5, platform__start_time=0.5), _err)
    with pytest.raises(ValueError, match=r"^contact\.hfield_resolution: .*<= wavelength / 8 = 0\.00125 m$"):
        surface_checks.check_sampling(_flat(contact__model="mujoco", contact__hfield_resolution=2e-3), _err)


def test_flat_has_an_infinite_radius_of_curvature():
    assert surface.min_radius_of_curvature(surface.params(make_scenario(surface__kind="flat").data)) == math.inf
    assert surface.min_radius_of_curvature(surface.harmonics([1e-4], [2e-3], [0.0])) == pytest.approx(
        1.0 / (1e-4 * (2 * math.pi / 2e-3) ** 2), rel=1e-15)


@pytest.mark.parametrize("duration, key", [(6.0, "surface.wavelength"), (10.0, "contact.hfield_resolution")])
def test_the_wavelength_is_named_when_its_two_pads_outgrow_the_travel(duration, key):
    """20 mm wavelength: two pads of 40 mm against a travel of 30 mm (the wavelength is at fault) or of
    50 mm (the resolution is)."""
    f = _flat(contact__model="mujoco", duration=duration, surface__wavelength=20e-3)
    with pytest.raises(ValueError, match="^" + key.replace(".", r"\.") + ": "):
        surface_checks.check_extent(f, _err, 10)


def test_the_hfield_sampling_rule_is_wavelength_over_8_on_the_mujoco_route_only():
    lam = 10e-3
    between = lam / 7.5  # coarser than lambda / 8, finer than lambda / 7
    with pytest.raises(ValueError, match=r"^contact\.hfield_resolution: .*too coarse"):
        surface_checks.check_sampling(_flat(contact__model="mujoco", contact__hfield_resolution=between), _err)
    surface_checks.check_sampling(_flat(contact__model="mujoco", contact__hfield_resolution=lam / 8), _err)
    surface_checks.check_sampling(_flat(contact__hfield_resolution=2e-3), _err)  # analytic: no hfield to sample


def test_the_duration_message_gives_the_period_and_the_minimum():
    # lambda / v = 10 mm / 5 mm/s = 2 s; need 0.5 + 2 + 2 * 2 = 6.5 s
    with pytest.raises(ValueError, match=r"^duration: .*0\.5 \+ 2 \+ 2 \* 2 s; the minimum duration is 6\.5 s$"):
        surface_checks.check_profile(_flat(duration=5.0), _err)
