"""Closed-form checks of the spectral analysis and the run summary.

Tolerances come from the Hann-window math (periodic Hann, P periods of the
sine in the window, T = window length):

* The windowed transform of A cos(2 pi f0 t + phi) evaluated at f0 is
  A e^{j phi} plus the negative-frequency image A e^{-j phi} W(2 f0)/W(0).
  For the Hann window |W(nu)/W(0)| = |sinc(nu T)| / |1 - (nu T)^2|, so at
  nu T = 2P the image is at most 1/(2 pi P (4 P^2 - 1)) = 7.8e-5 at P = 8.
* Linear detrending removes the least-squares line of the sine itself
  (amplitude O(A / P)); that line leaks into f0 through the Hann window's
  1/P^3 side-lobe decay, another O(1/P^4) ~ 1e-4 at P = 8.
  Over random phases and P in [8, 20] the observed worst error is 1.5e-4,
  so 1e-3 relative (amplitude) and 1e-3 rad (phase) leave a margin of > 5.
* The peak of |X(f)| is displaced from f0 by the same image term; the
  observed worst case is 2.3e-4 of a bin, we allow 2e-3 of a bin.
* Ratios of two signals that are exact multiples of each other are exact to
  round-off (the leakage scales with them), hence 1e-9 where so stated.
"""
import json
import math

import numpy as np
import pytest

from hapamp_sim.results import analysis
from hapamp_sim.dotted import flatten
from hapamp_sim.results.analysis import (amplitude_spectrum, dtft, find_peak, relative_response, summarize,
                                         to_jsonable, wrap180)
from hapamp_sim.errors import SimulationError
from hapamp_sim.results.signals import Signals

AMP_TOL = 1e-3     # relative, see module docstring
PHASE_TOL = 1e-3   # rad
FREQ_TOL_BINS = 2e-3


def _sine(fs, n, f0, amp, phi):
    t = np.arange(n) / fs
    return t, amp * np.cos(2 * np.pi * f0 * t + phi)


@pytest.mark.parametrize("periods", [8.0, 8.37, 11.61, 19.9])
@pytest.mark.parametrize("phi", [0.0, 0.9, -2.3])
def test_dtft_reads_amplitude_and_phase_off_bin(periods, phi):
    fs, f0, amp = 500.0, 0.73, 0.42
    n = int(round(periods / f0 * fs))
    _, x = _sine(fs, n, f0, amp, phi)
    X = dtft(x, fs, f0)
    assert abs(abs(X) / amp - 1) < AMP_TOL
    assert abs(np.angle(X * np.exp(-1j * phi))) < PHASE_TOL


def test_dtft_image_bound_is_what_limits_accuracy():
    # at P = 20 the bound 1/(2 pi P (4P^2-1)) is 5e-6; the detrend term is smaller still
    fs, f0, amp, phi = 1000.0, 1.1, 1.0, 0.4
    n = int(round(20.0 / f0 * fs))
    _, x = _sine(fs, n, f0, amp, phi)
    assert abs(abs(dtft(x, fs, f0)) - amp) < 5e-5


def test_dtft_on_bin_grid_equals_spectrum():
    rng = np.random.default_rng(1)
    fs, n = 100.0, 1000
    x = rng.normal(size=n)
    freqs, amps = amplitude_spectrum(x, fs)
    for k in (1, 7, 123, 499):
        assert abs(abs(dtft(x, fs, freqs[k])) - amps[k]) < 1e-12 * max(1.0, amps[k])


def test_oversampled_spectrum_is_dtft_on_a_finer_grid():
    rng = np.random.default_rng(2)
    fs, n = 100.0, 600
    x = rng.normal(size=n)
    freqs, amps = amplitude_spectrum(x, fs, oversample=8)
    assert freqs.size == 8 * n // 2 + 1 and freqs[1] == pytest.approx(fs / (8 * n))
    base_f, base_a = amplitude_spectrum(x, fs)
    np.testing.assert_allclose(amps[::8], base_a, rtol=1e-12, atol=1e-15)
    for k in (3, 77, 1001):
        assert abs(abs(dtft(x, fs, freqs[k])) - amps[k]) < 1e-12


def test_amplitude_spectrum_reads_sine_on_bin():
    fs, n = 200.0, 4000            # 20 s, df = 0.05 Hz
    f0, amp = 1.5, 2.5             # bin 30
    _, x = _sine(fs, n, f0, amp, 0.3)
    freqs, amps = amplitude_spectrum(x, fs)
    assert freqs.shape == (n // 2 + 1,)
    k = int(np.argmax(amps))
    assert freqs[k] == pytest.approx(f0)
    assert amps[k] == pytest.approx(amp, rel=AMP_TOL)
    # Hann: the neighbours of an on-bin sine read exactly half
    assert amps[k - 1] == pytest.approx(amp / 2, rel=AMP_TOL)


@pytest.mark.parametrize("f0", [0.5137, 1.0, 2.271])
def test_find_peak_refines_between_bins(f0):
    fs, n = 250.0, 2600            # 10.4 s, df = 0.0962 Hz
    amp = 0.3e-3
    _, x = _sine(fs, n, f0, amp, 1.1)
    f_peak, a_peak = find_peak(x, fs, fmin=0.1)
    df = fs / n
    assert abs(f_peak - f0) < FREQ_TOL_BINS * df
    assert a_peak == pytest.approx(amp, rel=AMP_TOL)


def test_linear_trend_does_not_change_the_result():
    fs, n, f0, amp = 200.0, 3000, 0.61, 0.7
    t, x = _sine(fs, n, f0, amp, -0.5)
    trended = x + 4.0 + 2.5 * t    # trend far larger than the sine
    # detrending is linear and removes a line exactly: identical up to round-off
    assert abs(dtft(trended, fs, f0) - dtft(x, fs, f0)) < 1e-9 * amp
    fp1, ap1 = find_peak(trended, fs)
    fp2, ap2 = find_peak(x, fs)
    assert fp1 == pytest.approx(fp2, abs=1e-6 * fs / n)
    assert ap1 == pytest.approx(ap2, rel=1e-6)
    assert ap1 == pytest.approx(amp, rel=AMP_TOL)


def test_peaks_below_fmin_are_ignored():
    fs, n = 50.0, 5000             # 100 s, df = 0.01 Hz
    t = np.arange(n) / fs
    x = 10.0 * np.sin(2 * np.pi * 0.05 * t) + 1.0 * np.sin(2 * np.pi * 1.3 * t + 0.2)
    f_low, a_low = find_peak(x, fs, fmin=0.0)
    assert f_low == pytest.approx(0.05, abs=2e-3 * fs / n)
    f, a = find_peak(x, fs, fmin=0.1)
    assert f == pytest.approx(1.3, abs=FREQ_TOL_BINS * fs / n)
    assert a == pytest.approx(1.0, rel=AMP_TOL)


def test_relative_response_ratio_and_phase():
    fs, n, f0 = 400.0, 7000, 0.87  # 17.5 s, 15.2 periods
    t = np.arange(n) / fs
    den = 0.1 * np.cos(2 * np.pi * f0 * t + 0.3)
    # exact multiple: ratio 3, phase 180 to round-off
    ratio, phase = relative_response(-3.0 * den + 0.05 * t, den, fs, f0)
    assert ratio == pytest.approx(3.0, rel=1e-9)
    assert phase == pytest.approx(180.0, abs=1e-7)
    # a genuine phase shift of 60 deg and ratio 2.5: leakage-limited
    num = 0.25 * np.cos(2 * np.pi * f0 * t + 0.3 + math.radians(60))
    ratio, phase = relative_response(num, den, fs, f0)
    assert ratio == pytest.approx(2.5, rel=2 * AMP_TOL)
    assert phase == pytest.approx(60.0, abs=math.degrees(2 * PHASE_TOL))
    # lagging by 90 deg reads 270 in [0, 360)
    num = 0.1 * np.cos(2 * np.pi * f0 * t + 0.3 - math.pi / 2)
    _, phase = relative_response(num, den, fs, f0)
    assert phase == pytest.approx(270.0, abs=math.degrees(2 * PHASE_TOL))
    assert wrap180(phase) == pytest.approx(-90.0, abs=math.degrees(2 * PHASE_TOL))


# --------------------------------------------------------------------------- summarize
FS = 200.0                  # log rate (Hz)
N_ALL = 4000                # t = 0 .. 19.995 s
T_STEADY = 4.0              # sample 800: the window holds 3200 samples = 16 s
V, LAM = 5e-3, 9.3e-3       # surface frequency 0.5376 Hz, 8.6 periods: off the bin grid
A = 0.3e-3
NOISE = 1e-6
E_F = 0.02                  # amplitude of a 5 Hz force tracking error (80 whole cycles in the window)


def scenario(kind="sbc", surface="sinusoid"):
    return {
        "name": "synthetic",
        "controller": {"kind": kind, "position_scale": 3.0, "force_scale": 3.0},
        "platform": {"velocity": V},
        "surface": {"kind": surface, "wavelength": LAM, "amplitude": A},
        "analysis": {"min_peak_frequency": 0.1},
    }


def synthetic(t_steady=T_STEADY, seed=0):
    """x_r = A sin, x_m = 3 x_r + noise, f_r = 0.8 + 0.1 sin, f_m = -3 f_r + E_F cos(2 pi 5 t)."""
    rng = np.random.default_rng(seed)
    t = np.arange(N_ALL) / FS
    w = 2 * np.pi * V / LAM
    x_r = A * np.sin(w * t)
    noise = NOISE * rng.normal(size=N_ALL)
    x_m = 3.0 * x_r + noise
    f_r = 0.8 + 0.1 * np.sin(w * t)
    err = E_F * np.cos(2 * np.pi * 5.0 * t)
    f_m = -3.0 * f_r + err
    f_contact = f_r.copy()
    f_contact[100:150] = 0.0        # before the window: must not count
    f_contact[1000:1032] = 0.0      # 32 of the 3200 window samples
    f_contact[2000] = -1e-3
    data = {
        "x_m": x_m, "x_r": x_r,
        "x_m_enc": np.round(x_m / 1e-7) * 1e-7,
        "x_r_enc": np.round(x_r / 3e-7) * 3e-7,
        "f_m": f_m, "f_r": f_r, "f_m_true": -3.0 * f_r, "f_r_true": f_r,
        "f_contact": f_contact,
    }
    units = {"t": "s", "x_m": "m", "x_r": "m", "x_m_enc": "m", "x_r_enc": "m", "f_m": "N", "f_r": "N",
             "f_m_true": "N", "f_r_true": "N", "f_contact": "N"}
    meta = {"scenario": "synthetic", "controller": "sbc", "t_platform_start": 2.0, "t_steady_start": t_steady,
            "log_period": 1 / FS}
    return Signals(t, data, units, meta=meta), noise, err


def test_summarize_recovers_scales_phase_and_rms():
    sig, noise, err = synthetic()
    s = summarize(sig, scenario())
    f_surf = V / LAM
    assert s["scenario"] == "synthetic" and s["controller"] == "sbc" and s["surface_kind"] == "sinusoid"
    assert s["surface_frequency_hz"] == pytest.approx(f_surf, rel=1e-12)
    assert s["window_start"] == T_STEADY
    assert s["window_samples"] == 3200
    assert s["window_duration_s"] == pytest.approx(3199 / FS)
    assert s["sample_rate_hz"] == pytest.approx(FS)
    # scale: noise (1e-6) + quantisation (<= 1.5e-7) against 0.9 mm; their share at one frequency is
    # ~ sigma * sqrt(6 / N) = 4e-8 m -> 5e-5 relative; 1e-3 leaves margin
    assert s["position_scale_realized"] == pytest.approx(3.0, rel=1e-3)
    assert abs(s["position_phase_deg"]) < 0.05
    # f_m = -3 f_r + a 5 Hz term whose leakage at 0.54 Hz (> 70 bins away) is ~1e-6 of it
    assert s["force_scale_realized"] == pytest.approx(3.0, rel=1e-4)
    assert s["force_phase_deg"] == pytest.approx(180.0, abs=0.01)
    # rms over the window: x_m_enc - 3 x_r_enc is noise plus quantisation (uniform: q^2/12 each)
    w = slice(800, None)
    q_rms = math.sqrt(1e-7 ** 2 / 12 + 9 * (3e-7) ** 2 / 12)
    assert s["position_tracking_rms"] == pytest.approx(math.hypot(NOISE, q_rms), rel=0.05)
    # truth block: x_m - 3 x_r is exactly the noise; 80 whole cycles: rms(E cos) = E / sqrt(2) exactly
    assert s["truth"]["position_tracking_rms"] == pytest.approx(analysis.rms(noise[w]), rel=1e-9)
    assert s["force_tracking_rms"] == pytest.approx(E_F / math.sqrt(2), rel=1e-9)
    assert s["truth"]["force_tracking_rms"] == pytest.approx(0.0, abs=1e-12)
    assert s["truth"]["position_scale_realized"] == pytest.approx(3.0, rel=1e-3)
    assert s["truth"]["force_scale_realized"] == pytest.approx(3.0, rel=1e-9)
    assert s["truth"]["force_phase_deg"] == pytest.approx(180.0, abs=1e-7)
    assert s["contact_lost_fraction"] == pytest.approx(33 / 3200, rel=1e-12)
    # peaks: refined to the surface frequency, amplitudes 3A, A, 0.3 N, 0.1 N
    df = FS / 3200
    for side, amp_x, amp_f in (("master", 3 * A, 0.3), ("replica", A, 0.1)):
        assert s[side]["position"]["peak_frequency_hz"] == pytest.approx(f_surf, abs=0.01 * df)
        assert s[side]["position"]["peak_amplitude"] == pytest.approx(amp_x, rel=2e-3)
        assert s[side]["force"]["peak_frequency_hz"] == pytest.approx(f_surf, abs=0.01 * df)
        assert s[side]["force"]["peak_amplitude"] == pytest.approx(amp_f, rel=AMP_TOL)
    assert set(s["versions"]) >= {"package", "mujoco", "numpy", "scipy", "python"}


def test_summary_has_the_spec_keys_and_flattens():
    s = summarize(synthetic()[0], scenario())
    flat = flatten(s)
    spec_keys = [
        "scenario", "controller", "surface_frequency_hz",
        "master.position.peak_frequency_hz", "master.position.peak_amplitude",
        "master.force.peak_frequency_hz", "master.force.peak_amplitude",
        "replica.position.peak_frequency_hz", "replica.position.peak_amplitude",
        "replica.force.peak_frequency_hz", "replica.force.peak_amplitude",
        "position_scale_realized", "force_scale_realized", "force_phase_deg",
        "position_tracking_rms", "force_tracking_rms", "contact_lost_fraction",
        "versions.package", "versions.mujoco", "versions.numpy",
        "window_start", "window_duration_s", "surface_kind",
        "truth.position_scale_realized", "truth.force_scale_realized", "truth.force_phase_deg",
    ]
    for k in spec_keys:
        assert k in flat, k
    assert flat["master.position.peak_frequency_hz"] == s["master"]["position"]["peak_frequency_hz"]
    assert not any(isinstance(v, dict) for v in flat.values())


def test_flat_surface_gives_null_scales():
    s = summarize(synthetic()[0], scenario(surface="flat"))
    for k in ("surface_frequency_hz", "position_scale_realized", "force_scale_realized", "force_phase_deg"):
        assert math.isnan(s[k])
    text = json.dumps(to_jsonable(s), allow_nan=False)
    back = json.loads(text)
    assert back["position_scale_realized"] is None and back["force_phase_deg"] is None
    assert back["truth"]["force_scale_realized"] is None
    assert back["force_tracking_rms"] == pytest.approx(E_F / math.sqrt(2), rel=1e-9)


@pytest.mark.parametrize("t_steady", [math.nan, None])
def test_no_steady_window_is_a_simulation_error(t_steady):
    sig, _, _ = synthetic(t_steady=t_steady)
    with pytest.raises(SimulationError, match="platform never started"):
        summarize(sig, scenario())


def test_missing_t_steady_start_is_a_simulation_error():
    sig, _, _ = synthetic()
    meta = {k: v for k, v in sig.meta.items() if k != "t_steady_start"}
    sig = Signals(sig.t, sig.data, sig.units, meta=meta)
    with pytest.raises(SimulationError, match="no steady window"):
        summarize(sig, scenario())


def test_too_short_window_is_a_simulation_error():
    sig, _, _ = synthetic(t_steady=17.0)     # 3 s = 1.6 surface periods
    with pytest.raises(SimulationError, match="surface periods"):
        summarize(sig, scenario())
    sig, _, _ = synthetic(t_steady=25.0)
    with pytest.raises(SimulationError, match="after the run ends"):
        summarize(sig, scenario())


def test_to_jsonable_and_flatten_helpers():
    d = {"a": {"b": np.float64(np.nan), "c": np.int64(3), "d": (1.0, np.inf)}, "e": "x", "f": np.bool_(True)}
    j = to_jsonable(d)
    assert j == {"a": {"b": None, "c": 3, "d": [1.0, None]}, "e": "x", "f": True}
    assert type(j["a"]["c"]) is int
    assert flatten({"a": {"b": {"c": 1}}, "d": 2}) == {"a.b.c": 1, "d": 2}
