"""What the hand feels (results/spatial.py; spec section 8, docs/felt-profile.md): closed forms on synthetic
profiles, then the paper's surfaces in closed loop."""
import math
import os

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from conftest import LoggedSignals
from hapamp_sim.results import iso, spatial

DX = 5e-6  # m: the tip envelope's spacing on surface 1 (R / 100)


def _raised_cosine(x, centre, width, height):
    return np.where(np.abs(x - centre) < 0.5 * width, 0.5 * height * (1 + np.cos(2 * np.pi * (x - centre) / width)),
                    0.0)


# --------------------------------------------------------------------------- the transfer
def test_welch_transfer_is_scipys_h1_estimate():
    """The numpy Welch estimate is scipy.signal's (same segments, Hann, linear detrend): to rounding."""
    sps = pytest.importorskip("scipy.signal")
    rng = np.random.default_rng(1)
    z = rng.standard_normal(20000).cumsum()
    y = np.convolve(z, [0.5, 0.3, 0.2], "same") + rng.standard_normal(z.size)
    tr = spatial.transfer(z, y, DX, 5e-3)
    kw = dict(fs=1 / DX, nperseg=z.size // spatial.WELCH_SEGMENTS, detrend="linear")
    _, pzz = sps.welch(z, **kw)
    _, pyy = sps.welch(y, **kw)
    _, pzy = sps.csd(z, y, **kw)
    np.testing.assert_allclose(tr["psd_envelope"], pzz, rtol=1e-10)
    np.testing.assert_allclose(tr["gain"], np.abs(pzy / pzz), rtol=1e-9)
    np.testing.assert_allclose(tr["coherence"], np.abs(pzy) ** 2 / (pzz * pyy), rtol=1e-9, atol=1e-12)


def _filtered(z, dx, h_of_q):
    q = np.fft.rfftfreq(z.size, dx)
    return np.fft.irfft(np.fft.rfft(z) * h_of_q(q), z.size)


def test_bandwidth_of_a_first_order_low_pass_is_its_3_db_point():
    """felt = envelope through 1 / (1 + j q / q_c) (periodic, noise-free: coherence 1): |H| = 1/sqrt2 at
    q_c (exactly -3.0103 dB, so the +-3 dB band ends at q_c sqrt(10^0.3 - 1) = 0.9976 q_c); the bandwidth is
    the last bin below it, within one bin spacing 1 / segment length (Welch's resolution)."""
    rng = np.random.default_rng(2)
    z = rng.standard_normal(2 ** 15)
    q_c = 3000.0
    y = _filtered(z, DX, lambda q: 1.0 / (1.0 + 1j * q / q_c))
    tr = spatial.transfer(z, y, DX, 5e-3)
    qb, why = spatial.bandwidth(tr)
    edge = q_c * math.sqrt(10 ** 0.3 - 1)
    bin_ = 1.0 / (z.size // spatial.WELCH_SEGMENTS * DX)
    assert why == "gain"
    assert edge - 1.5 * bin_ <= qb <= edge + 0.5 * bin_


def test_bandwidth_ends_with_the_envelopes_content():
    """Gain 1 where the envelope has content (q < q_e), nothing above it plus independent noise in the felt:
    the bandwidth is the last coherent bin at q_e within two bins either side (the Hann window's main lobe
    is two bins wide each side; with the noise at -30 dB of the content, the leaked content's coherence falls
    below 0.9 (content 9 x noise, -20.5 dB) within it: the first side lobe is -31 dB), ended by 'content'."""
    rng = np.random.default_rng(3)
    n = 2 ** 15
    q_e = 4000.0
    z = _filtered(rng.standard_normal(n), DX, lambda q: (q < q_e).astype(float))
    y = z + 0.03 * rng.standard_normal(n)
    qb, why = spatial.bandwidth(spatial.transfer(z, y, DX, 5e-3))
    bin_ = 1.0 / (n // spatial.WELCH_SEGMENTS * DX)
    assert why == "content"
    assert q_e - 2 * bin_ <= qb <= q_e + 2 * bin_


def test_bandwidth_needs_two_coherent_frequencies():
    x = np.arange(2 ** 14) * DX
    z = np.sin(2 * np.pi * x / 10e-3)
    qb, why = spatial.bandwidth(spatial.transfer(z, np.zeros_like(z) + 1e-9 * np.cos(x), DX, 5e-3))
    assert math.isnan(qb)
    assert "fewer than 2" in why


def test_lag_recovers_a_known_shift():
    """response(x) = reference(x - d) by a Fourier shift (d = 3.3 samples): the correlation peak refined by a
    parabola, within 0.1 sample (the parabola's error on a peak as wide as the band-limited profile's
    correlation, ~100 samples here)."""
    rng = np.random.default_rng(4)
    ref = _filtered(rng.standard_normal(2 ** 14), DX, lambda q: (q < 2000.0).astype(float))
    d = 3.3 * DX
    resp = _filtered(ref, DX, lambda q: np.exp(-2j * np.pi * q * d))
    assert spatial.lag(ref, resp, DX, 1e-3) == pytest.approx(d, abs=0.1 * DX)
    assert spatial.lag(resp, ref, DX, 1e-3) == pytest.approx(-d, abs=0.1 * DX)


# --------------------------------------------------------------------------- ISO cutoff and band limit
@pytest.mark.parametrize("wavelength, expected", [(10e-3, 25e-3), (1e-3, 2.5e-3), (0.2e-3, 0.8e-3)])
def test_the_iso_rule_picks_the_cutoff_from_rsm(wavelength, expected):
    """A sine has RSm = lambda: the cutoff is the smallest series value >= 2.5 lambda (ISO 21920-3)."""
    x = np.arange(int(0.09 / DX)) * DX
    z = 1e-4 * np.sin(2 * np.pi * x / wavelength)
    assert spatial.select_cutoff(z, DX) == expected


def test_band_limited_keeps_what_is_below_the_limit():
    """Two cosines (A1 at q1, A2 at q2 > q_max), whole numbers of periods (orthogonal to the detrend): it leaves
    the first alone, Rq = A1 / sqrt 2 (to rounding)."""
    n = 2 ** 14
    x = np.arange(n) * DX
    a1, a2 = 3e-6, 1e-6
    z = a1 * np.cos(2 * np.pi * 20 * x / (n * DX)) + a2 * np.cos(2 * np.pi * 400 * x / (n * DX))
    out = spatial.band_limited(z, DX, 100 / (n * DX))
    assert np.sqrt(np.mean(out ** 2)) == pytest.approx(a1 / math.sqrt(2), rel=1e-9)


# --------------------------------------------------------------------------- defects
@pytest.mark.parametrize("height", [20e-6, -8e-6])
def test_matched_filter_reads_a_raised_cosine_exactly_on_any_straight_line(height):
    """a_W = sum r t / sum b t is exactly H for r = H b_W + c0 + c1 x (t sums to zero and is symmetric)."""
    x = np.arange(int(0.05 / DX)) * DX
    w = 2e-3
    r = _raised_cosine(x, 0.02, w, height) + 3e-6 + 1e-3 * x
    found = spatial.detect_defects(x, r, DX, w, w, snr=0.0)
    assert found[0]["height"] == pytest.approx(height, rel=1e-9)
    assert found[0]["position"] == pytest.approx(0.02, abs=0.5 * DX)
    assert found[0]["width"] == pytest.approx(w)


@settings(max_examples=int(os.environ.get("HAPAMP_PROPERTY_EXAMPLES", "25")), deadline=None,
          derandomize=os.environ.get("HAPAMP_FUZZ_RANDOM") != "1")
@given(height=st.floats(1e-7, 1e-4), sign=st.sampled_from([1.0, -1.0]), centre=st.floats(0.01, 0.04),
       offset=st.floats(-1e-3, 1e-3), slope=st.floats(-0.2, 0.2), k=st.integers(0, 8))
def test_matched_filter_estimate_ignores_any_line(height, sign, centre, offset, slope, k):
    """Property: for each width of the set (0.5 mm 2^(k/4)) the estimate at the centre sample is the bump's
    height whatever line is added: to the rounding of sums of ~1e3 products of terms up to |line| ~ 1e-2 m
    (1e-13 m absolute, plus 1e-9 relative)."""
    x = np.arange(int(0.05 / DX)) * DX
    w = 0.5e-3 * 2 ** (k / 4)
    c = x[int(round(centre / DX))]
    r = _raised_cosine(x, c, w, sign * height) + offset + slope * x
    found = spatial.detect_defects(x, r, DX, w, w, snr=0.0)
    assert found[0]["position"] == pytest.approx(c, abs=0.5 * DX)
    assert found[0]["height"] == pytest.approx(sign * height, rel=1e-9, abs=1e-13)


def test_rice_false_alarm_count_bounds_the_simulated_crossing_count():
    """White Gaussian residual through one raised-cosine template (np.convolve, an independent route),
    crossings of +-u (u = 2 output sigmas) over 4 windows of 0.33 m. The sampled sequence crosses at
    2 arccos(rho1) / (2 pi) exp(-u^2 / 2) per sample (rho1 its lag-1 correlation: the discrete form of Rice's
    formula), matched within 4 sqrt(N) / N (Poisson-like counts, ~13 % for N ~ 930); rice_false_alarms, the
    continuous process's count, lies above it (the template's jumps at +-W add crossings between samples):
    a bound, within 20 % here. A rate off by 2 pi, or one sign only, is far outside."""
    w, u = 0.5e-3, 2.0
    m = int(math.floor(w / DX))
    s = np.arange(-m, m + 1) * DX
    b = np.where(np.abs(s) < 0.5 * w, 0.5 * (1 + np.cos(2 * np.pi * s / w)), 0.0)
    t = b - b.mean()
    n, count = 2 ** 16, 0
    for seed in range(4):
        c = np.convolve(np.random.default_rng(10 + seed).standard_normal(n), t, "valid")
        z = c / c.std()
        count += int(np.sum((z[1:] > u) & (z[:-1] <= u)) + np.sum((z[1:] < -u) & (z[:-1] >= -u)))
    rho1 = float(np.dot(t[1:], t[:-1]) / np.dot(t, t))
    discrete = 4 * 2 * (n - 2 * m) * math.acos(rho1) / (2 * math.pi) * math.exp(-0.5 * u * u)
    assert count == pytest.approx(discrete, rel=4 / math.sqrt(discrete))
    rice = 4 * spatial.rice_false_alarms((n - 2 * m) * DX, [w], DX, u)
    assert discrete <= rice <= 1.2 * discrete


def test_defects_on_a_sine_are_found_at_their_positions():
    """Surface 1 (300 um, 10 mm) with a 20 um bump (2 mm) and a 6 um pit (1.5 mm), 0.05 um white noise: the
    periodic model removes the sine; both are found within 2 samples of their centres, heights within 5 %
    (the width grid's ratio 2^(1/4): a template up to 2^(1/8) off the defect's width reads its height within
    a few %), signs right, and nothing else (the noise sits 100 x below the threshold's floor)."""
    x = np.arange(int(0.087 / DX)) * DX + 0.01
    rng = np.random.default_rng(5)
    z = (3e-4 * np.sin(2 * np.pi * x / 10e-3 + 0.3) + _raised_cosine(x, 0.025, 2e-3, 20e-6)
         - _raised_cosine(x, 0.06, 1.5e-3, 6e-6) + 5e-8 * rng.standard_normal(x.size))
    r = spatial.periodic_residual(x, z, 10e-3, 1e-3)
    found = spatial.detect_defects(x, r, DX, 0.5e-3, 2.5e-3, floor=3.3e-7)
    assert len(found) == 2
    bump, pit = found
    assert bump["position"] == pytest.approx(0.025, abs=2 * DX)
    assert bump["height"] == pytest.approx(20e-6, rel=0.05)
    assert pit["position"] == pytest.approx(0.06, abs=2 * DX)
    assert pit["height"] == pytest.approx(-6e-6, rel=0.05)


def test_a_defect_outside_the_window_is_not_covered():
    truth = [{"kind": "bump", "position": 0.025, "width": 2e-3, "height": 2e-5},
             {"kind": "pit", "position": 0.005, "width": 1e-3, "height": 1e-5}]
    found = [{"position": 0.0251, "width": 2e-3, "height": 1.9e-5}]
    out = spatial.match_defects(found, truth, 0.01, 0.09, 0.5e-3)
    assert out[0]["covered"] and out[0]["detected"] == 0 and found[0]["true_index"] == 0
    assert out[0]["position_error"] == pytest.approx(1e-4)
    assert out[0]["height_error"] == pytest.approx(-0.05)
    assert out[1]["covered"] is False and out[1]["detected"] is None and out[1]["height"] == -1e-5


# --------------------------------------------------------------------------- closed loop
def _run(path, **over):
    import hapamp_sim as hs
    sc = hs.load_scenario(path, overrides=over)
    return sc, hs.run(sc)


def test_surface1_bump_is_found_by_sbc():
    """SBC at s_x = 3 on surface 1 with the 20 um, 2 mm bump at 25 mm (12 s: the window covers 10-57 mm):
    found within one tip radius of its position (the felt profile follows the tip centre, which meets a
    feature on a slope h' a distance R h' / sqrt(1 + h'^2) early: up to 94 um here), height within 20 %."""
    sc, res = _run("scenarios/surfaces/surface1_bump.yaml", duration=12.0)
    truth = res.summary["defects"]["truth"]
    found = res.summary["defects"]["detected"]
    assert truth[0]["covered"] and truth[0]["detected"] is not None
    hit = found[truth[0]["detected"]]
    assert abs(hit["position"] - 25e-3) <= sc.data["replica"]["tip_radius"]
    assert hit["height"] == pytest.approx(20e-6, rel=0.2)
    assert max(found, key=lambda d: abs(d["height"])) is hit


@pytest.mark.slow
def test_fabricated_surface1_bump_is_the_largest_defect():
    """Surface 1 plus 5 um rms roughness plus the bump: the bump is the largest defect found. And the
    roughness riding on the steep sine is reproduced as on broadband_random: the transfer's reference is the
    tip centre's locus, so the bandwidth ends by the gain within 25 % of the linear model's, as there (against
    the closing, the slope-dependent contact offset R h' up to 94 um cut it to 5.9 Hz, 'content')."""
    sc, res = _run("scenarios/surfaces/fabricated_surface1.yaml", duration=12.0)
    rep = res.summary["reproduction"]
    assert rep["limited_by"] == "gain"
    assert rep["bandwidth_hz"] == pytest.approx(res.summary["amplification"]["bandwidth_hz"], rel=0.25)
    found = res.summary["defects"]["detected"]
    assert found, "nothing found"
    top = max(found, key=lambda d: abs(d["height"]))
    assert abs(top["position"] - 25e-3) <= sc.data["replica"]["tip_radius"]
    assert top["true_index"] == 0


def test_sbc_surface1_iso_parameters_match_the_sine_closed_forms():
    """sbc_surface1 (24 s: a 107 mm window) at a cutoff of 50 mm = 5 lambda. The tip follows the sine
    (R A k^2 = 0.06 < 1), so surface and envelope are A sin: Ra = 2A/pi, Rq = A/sqrt2, Rsk = 0, Rku = 1.5,
    RSm = lambda, Rdq = A k / sqrt2. The filter passes a sine at 1 - T, T the truncated Gaussian's own
    transmission at lambda (computed from its weights); the felt one is the envelope times the loop's
    measured scale g = (true position scale) / s_x; its distortion (harmonics, quantisation) is bounded
    by the distance of its Rku from 1.5."""
    a, lam, lc = 0.3e-3, 10e-3, 50e-3
    sc, res = _run("scenarios/paper/sbc_surface1.yaml", duration=24.0, **{"analysis.roughness_cutoff": lc})
    s = res.summary
    assert s["roughness_cutoff_m"] == lc and s["spatial"]["reason"] is None
    dx = 5e-6  # the envelope's spacing (R / 100 < lambda / 200): the grid's
    k = np.arange(-(len(iso.gaussian_weights(dx, lc)) // 2), len(iso.gaussian_weights(dx, lc)) // 2 + 1)
    t = abs(float(np.dot(iso.gaussian_weights(dx, lc), np.cos(2 * np.pi * k * dx / lam))))
    tol = t + 1e-4  # + the sampled sine's mean over a whole-ish number of periods
    for prof, amp in (("surface", a), ("envelope", a)):
        p = s[prof]["iso"]
        assert p["Ra"] == pytest.approx(2 * amp / math.pi, rel=tol)
        assert p["Rq"] == pytest.approx(amp / math.sqrt(2), rel=tol)
        assert p["Rku"] == pytest.approx(1.5, abs=1e-3)
        assert abs(p["Rsk"]) < 1e-2
        assert p["RSm"] == pytest.approx(lam, rel=1e-3)
        assert p["Rdq"] == pytest.approx(amp * 2 * math.pi / lam / math.sqrt(2), rel=tol + 1e-3)
    g = s["truth"]["position_scale_realized"] / s["position_scale_target"]
    felt = s["felt"]["iso"]
    distortion = abs(felt["Rku"] - 1.5)
    assert distortion < 0.01
    assert felt["Rq"] == pytest.approx(g * a / math.sqrt(2), rel=tol + distortion)
    assert felt["Ra"] == pytest.approx(g * 2 * a / math.pi, rel=tol + distortion)
    assert felt["RSm"] == pytest.approx(lam, rel=1e-3)
    assert s["reproduction"]["bandwidth_hz"] is None or math.isnan(s["reproduction"]["bandwidth_hz"])
    assert "single-component" in s["reproduction"]["reason"]


@pytest.mark.slow
def test_broadband_reproduction_bandwidth_and_band_limited_rq():
    """broadband_random with the paper's SBC gains: the measured reproduction bandwidth is ended by the gain
    (the loop's resonance leaves +3 dB) within 25 % of the linear model's amplification bandwidth (its
    definition is the same 3 dB band on abs(X_m / X_r), which omits the contact and the replica's following
    of the tip, and Welch bins are 0.46 Hz), and felt Rq is within 10 % of envelope Rq when both are
    band-limited to it."""
    from hapamp_sim.blocks import envelope
    sc, res = _run("scenarios/surfaces/broadband_random.yaml")
    s = res.summary
    bw, lin = s["reproduction"]["bandwidth_hz"], s["amplification"]["bandwidth_hz"]
    assert s["reproduction"]["limited_by"] == "gain"
    assert bw == pytest.approx(lin, rel=0.25)
    sp = spatial.analyse(res.signals, sc.data, envelope.run_profile(sc.data), res.signals.meta["t_steady_start"])
    g, q_b = sp["grid"], s["reproduction"]["bandwidth_per_m"]
    lc = s["roughness_cutoff_m"]
    rq = {name: iso.parameters(spatial.band_limited(g[name], g["dx"], q_b), g["dx"], lc)["Rq"]
          for name in ("envelope", "felt")}
    shift = sp["lag_m"]
    assert abs(shift) < 1e-4
    assert rq["felt"] == pytest.approx(rq["envelope"], rel=0.10)


# --------------------------------------------------------------------------- report.md and results.csv
def _summary_with(**kw):
    s = {"roughness_cutoff_m": 25e-3, "spatial": {"reason": None},
         "amplification": {"bandwidth_hz": 41.07},
         "reproduction": {"bandwidth_hz": 40.3, "bandwidth_per_m": 8060.0, "limited_by": "gain", "reason": None},
         "defects": {"detected": [{"position": 0.0249, "width": 2e-3, "height": 2.05e-5, "snr": 9.0,
                                   "true_index": 0}],
                     "truth": [{"kind": "bump", "position": 0.025, "width": 2e-3, "height": 2e-5, "covered": True,
                                "detected": 0},
                               {"kind": "pit", "position": 0.005, "width": 1e-3, "height": -1e-5, "covered": False,
                                "detected": None}]}}
    for prof, scale in (("surface", 1.0), ("envelope", 1.0), ("felt", 0.99)):
        s[prof] = {"iso": {p: scale * (i + 1) * 1e-6 for i, p in enumerate(iso.PARAMETER_NAMES)}}
    s.update(kw)
    return s


def test_report_section_has_the_iso_table_the_bandwidths_and_the_defects():
    from hapamp_sim.results import report_md
    md = "\n".join(report_md.felt_report_lines(_summary_with()))
    assert "| parameter | true surface | tip envelope | felt |" in md
    for p in iso.PARAMETER_NAMES:
        assert f"| {p} |" in md
    assert "| Ra | 1 um | 1 um | 0.99 um |" in md  # 1e-6 m printed in um
    assert "40.3 Hz (8.06 cycles/mm; ended by gain)" in md and "amplification bandwidth: 41.07 Hz" in md
    assert "| bump | 25 mm | 2 mm | 20 um | 24.9 mm | 2 mm | 20.5 um |" in md
    assert "| pit | 5 mm | 1 mm | -10 um | not covered (outside the steady window) | - | - |" in md
    # the figures are linked by report.md's RUN_FIGURES section (only where drawn), not by this section
    assert "figures/" not in md
    from hapamp_sim.results.figures import RUN_FIGURES
    assert {"profile.png", "psd.png"} <= {f.file for f in RUN_FIGURES}


def test_a_list_valued_key_is_one_json_cell_of_results_csv():
    import json

    from hapamp_sim.batch.results import _csv_value
    cell = _csv_value([{"position": 0.025, "width": 0.002, "height": 2e-5, "true_index": None}])
    assert json.loads(cell) == [{"position": 0.025, "width": 0.002, "height": 2e-5, "true_index": None}]
    assert "\n" not in cell




def test_felt_profile_is_minus_the_master_over_s_x_less_its_trend():
    """A master that moves exactly -s_x (L - R) plus a drift line (s_x = 2 != beta = 3, so a felt profile
    scaled by the wrong gain is caught): the felt profile is the tip centre's locus less its line, to the
    log's linear interpolation (|L''| dx_log^2 / 8, under 1e-3 of Rq here), so its ISO parameters are the
    locus's and the lag is 0. A sign error, the wrong scale (force_scale) or no trend removal each break the
    first assertion by the whole Rq."""
    import hapamp_sim as hs
    from hapamp_sim.blocks import envelope
    sc = hs.load_scenario("scenarios/surfaces/fabricated_surface1.yaml",
                          overrides={"duration": 14.0, "controller.position_scale": 2.0})
    d = sc.data
    prof = envelope.run_profile(d)
    v, s_x = d["platform"]["velocity"], 2.0
    t = np.arange(0.0, 14.0, 1e-3)  # a 60 mm window: surface 1's 25 mm cutoff fits (2 lc = 50 mm)
    xp = v * t
    loc = np.interp(xp, prof["x"], prof["locus_minus_radius"])
    xm = -s_x * loc + 3e-4 + 2e-5 * t
    sp = spatial.analyse(LoggedSignals(t, x_platform=xp, x_m=xm), d, prof, 2.0)
    g = sp["grid"]
    ref = spatial._detrend(g["x"], g["locus"])
    rq = math.sqrt(np.mean(ref ** 2))
    assert np.max(np.abs(g["felt"] - ref)) < 1e-3 * rq
    assert abs(sp["lag_m"]) < 0.5 * g["dx"]
    lc = sp["cutoff_m"]
    p_ref = iso.parameters(g["locus"], g["dx"], lc)
    for k in ("Rq", "Ra", "Rz"):
        assert sp["iso"]["felt"][k] == pytest.approx(p_ref[k], rel=2e-3)
    assert sp["iso"]["felt"]["Rsk"] == pytest.approx(p_ref["Rsk"], abs=0.02)
