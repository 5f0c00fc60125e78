"""What the hand feels, in the spatial domain (spec section 8; docs/felt-profile.md).

Over the steady window of a run, on a uniform grid of platform position x (m):

- the grid: the nodes of the realised profile (blocks.envelope.run_profile, spacing du) that lie inside the
  window's platform travel, every k-th one with k = max(1, round(dx_log / du)), dx_log = v / (log rate) the
  platform travel between logged samples: no finer than the log, no interpolation of the reference profiles;
- the felt profile z_felt(x) = -(x_m(t(x)) - trend) / s_x from the TRUE master position x_m (t(x): the time
  the platform passes x, by linear interpolation of the logged x_platform, which is monotonic in the steady
  window; x_m at that time by linear interpolation); trend is the least-squares line over the window;
- the true surface h(x) and the tip envelope C(x) (the ISO 16610-41 closing) at the same nodes;
- the lag d (m): the felt profile is the master's response to the tip, so z_felt(x) ~ L(x - d) - R, L the
  tip centre's height (run_profile's locus). d is the shift maximising the cross-correlation of z_felt and
  the detrended L - R, searched over |d| <= MAX_LAG
  (refined by the parabola through the best three shifts). ISO amplitude parameters do not depend on it;
  defect positions do, and are reported corrected (position in the felt profile minus d);
- ISO 21920-2 parameters (results.iso) of all three with ONE cutoff: ``analysis.roughness_cutoff``, or the
  ISO 21920-3 rule (iso.default_cutoff) from the true surface's RSm, found by iteration: RSm at the longest
  series cutoff the window holds, then at the cutoff it selects, until the selection repeats (at most 4);
  never a shorter cutoff in place of one the window cannot hold (2 lc: run-in, section, run-out): then all
  null, and the reason gives the duration t_steady + 2 lc / v that holds it (cutoff_choice, needed_duration);
- the reproduction transfer H(q) = P_CF(q) / P_CC(q), C here the tip centre's locus L - R, not the closing:
  the closing is the surface the tip touches in SURFACE coordinates, the contact point lying
  R h' / sqrt(1 + h'^2) from the centre on a slope h'; the master follows the centre. Against the closing a
  steep base (surface 1: R h' up to 94 um) phase-modulates every finer component by 2 pi q R h'(x), which
  cuts the gain by J0(2 pi q R h'_max) and the coherence with it (fabricated_surface1: 0.69 at 10 Hz,
  J0 = 0.68; the "bandwidth" fell to 5.9 Hz, 'content') although the loop reproduces the centre's motion
  to 40 Hz (coherence 1.0). Welch H1 estimate, as scipy.signal.csd / welch compute it: Hann
  segments chosen from the content (welch_segment: whole surface periods with a constant detrend, so the
  lines fall on bins; for a random surface at least its long cutoff; else N // WELCH_SEGMENTS with a linear
  detrend), half overlap, at least MIN_AVERAGES of them for a bandwidth) and the coherence
  |P_CF|^2 / (P_CC P_FF), against q (cycles/m) and f = v q (Hz); the reproduction bandwidth is the highest
  bin q_b such that every bin from the first up to q_b where the coherence is >= 0.9 (where the envelope has
  content) has |H| within +-3 dB of 1 (``limited_by``: 'gain' when a coherent bin above q_b leaves the band,
  'content' when no coherent bin is left above it); null for a single-component surface;
- defects (detect_defects): a matched filter on the residual of the felt profile from a periodic model;
  each found one with its 1-sigma height noise, each true one not found (or found on fewer than 10 periods)
  with why (a least-squares fold over N periods takes 1/N of a defect: it reads |H| (1 - 1/N) against
  sigma_0 sqrt(1 + 1/N); periods_needed) and the run length that would read it.
"""
from __future__ import annotations

import math
from typing import Any, Dict, List, Mapping, Optional

import numpy as np

from . import iso

__all__ = ["analyse", "unavailable", "SIGNALS", "felt_grid", "lag", "select_cutoff", "cutoff_choice", "needed_duration", "transfer", "bandwidth", "detect_defects",
           "periodic_residual", "match_defects", "rice_false_alarms", "template_rate", "band_limited", "tip_limit_per_m", "COHERENCE_MIN"]

#: Coherence at or above which a bin has content (spec section 8).
COHERENCE_MIN = 0.9
#: +-3 dB: the gain band of the reproduction bandwidth.
GAIN_BAND_DB = 3.0
#: The window is cut into this many segment lengths for Welch's estimate (with half overlap: 15 averages).
WELCH_SEGMENTS = 8
#: The largest lag searched (m) (and at most 0.45 of the surface period, a quarter of the window).
MAX_LAG = 2e-3
#: The fewest Welch averages the reproduction bandwidth is read from: the coherence of a bin without content
#: exceeds 0.9 with probability 0.1^(K - 1) (independent segments), 1e-4 at K = 5.
MIN_AVERAGES = 5
#: The periodic model's share 1/N of a defect's height accepted without a note (defects.truth reason): 10 %.
HEIGHT_BIAS_MAX = 0.1
#: Matched-filter detection threshold (robust standard deviations of the filter output). NOT a controlled
#: false-alarm rate: by Rice's formula (rice_false_alarms) the outputs of the 10 widths of a 47 mm window
#: (R .. 2.5 mm) cross +-3.5 sigma about 4 times per window on a Gaussian texture (union bound; 0.65 at 4,
#: 0.08 at 4.5); 0.05 per window needs 4.6. Kept at 3.5 because the bump on fabricated_surface1 reads
#: 3.6 sigma (the 5 um roughness is its noise): see docs/felt-profile.md "Defects", an open decision.
DEFECT_SNR = 3.5
#: Master-encoder counts (divided by s_x) below which a defect is not reported, whatever its SNR.
DEFECT_FLOOR_COUNTS = 10.0
#: At most this many defects are reported (largest SNR first).
MAX_DEFECTS = 20
#: Harmonics of the surface period fitted by the periodic model (down to 2 tip radii in wavelength).
MAX_HARMONICS = 64
#: Samples per shortest fitted wavelength the periodic model's fit reads (periodic_residual).
FIT_SAMPLES = 16


# --------------------------------------------------------------------------- the grid
def felt_grid(signals, t_start: float, profile: Mapping, s_x: float, v: float) -> Dict[str, Any]:
    """The three profiles over the steady window on one grid (see the module docstring).

    Returns {x (m), dx (m), felt (m, mean-free, detrended), height (m), envelope (m, the closing), locus (m,
    the tip centre's height less R: run_profile's locus_minus_radius; the envelope where a profile lacks
    it)}; x is empty when the
    window holds fewer than 2 logged samples or no profile node.
    """
    w = signals.window(t_start)
    xp = np.asarray(w["x_platform"], dtype=float)
    t = np.asarray(w.t, dtype=float)
    px = np.asarray(profile["x"], dtype=float)
    du = float(profile["spacing"])
    if xp.size < 2 or px.size < 2:
        return {"x": np.empty(0), "dx": du, "felt": np.empty(0), "height": np.empty(0), "envelope": np.empty(0),
                "locus": np.empty(0)}
    # the platform servo holds x_platform monotonic in the window; a running maximum guards np.interp
    xp = np.maximum.accumulate(xp)
    dx_log = (xp[-1] - xp[0]) / max(xp.size - 1, 1)
    k = max(1, int(round(dx_log / du)))
    keep = np.flatnonzero((px >= xp[0]) & (px <= xp[-1]))[::k]
    x = px[keep]
    tg = np.interp(x, xp, t)
    xm = np.interp(tg, t, np.asarray(w["x_m"], dtype=float))
    felt = -_detrend(x, xm) / float(s_x)
    return {"x": x, "dx": du * k, "felt": felt, "height": np.asarray(profile["height"], dtype=float)[keep],
            "envelope": np.asarray(profile["envelope"], dtype=float)[keep],
            # the tip centre's height (less R) at x: what the replica, hence the master, moves with
            "locus": np.asarray(profile.get("locus_minus_radius", profile["envelope"]), dtype=float)[keep]}


def _detrend(x, z):
    """z minus its least-squares line over x."""
    if z.size < 2:
        return z - (z.mean() if z.size else 0.0)
    a = np.polyfit(x - x.mean(), z, 1)
    return z - np.polyval(a, x - x.mean())


# --------------------------------------------------------------------------- lag
def lag(reference, response, dx: float, max_lag: float) -> float:
    """Shift d (m) with response(x) ~ reference(x - d): the cross-correlation maximum over |d| <= max_lag.

    Both are detrended; the peak is refined by the parabola through the best shift and its neighbours.
    NaN when either is flat or the window is too short.
    """
    a = _detrend(np.arange(len(reference)) * dx, np.asarray(reference, float))
    b = _detrend(np.arange(len(response)) * dx, np.asarray(response, float))
    n = a.size
    m = int(min(max_lag / dx, n // 4))
    if n < 8 or m < 1 or not (np.any(a) and np.any(b)):
        return math.nan
    nfft = 1 << (2 * n - 1).bit_length()
    cc = np.fft.irfft(np.conj(np.fft.rfft(a, nfft)) * np.fft.rfft(b, nfft), nfft)
    shifts = np.arange(-m, m + 1)
    vals = cc[shifts % nfft]  # cc[s] = sum a[i] b[i + s]: b lags a by s samples
    i = int(np.argmax(vals))
    frac = 0.0
    if 0 < i < vals.size - 1:
        y0, y1, y2 = vals[i - 1], vals[i], vals[i + 1]
        den = y0 - 2.0 * y1 + y2
        if den < 0:
            frac = float(np.clip(0.5 * (y0 - y2) / den, -0.5, 0.5))
    return float((shifts[i] + frac) * dx)


# --------------------------------------------------------------------------- ISO parameters
def select_cutoff(z, dx: float) -> float:
    """ISO 21920-3's cutoff (m) for heights z on spacing dx (m): :func:`cutoff_choice`'s cutoff, NaN when the
    rule's cutoff does not fit the window (never a shorter one in its place)."""
    return cutoff_choice(z, dx)[0]


def cutoff_choice(z, dx: float):
    """(lc, wanted, why): ISO 21920-3's cutoff (iso.default_cutoff of RSm), iterated from the longest series
    cutoff z holds.

    From the longest cutoff lc the window holds (2 lc <= window): RSm there selects the next cutoff, until
    the selection repeats (at most 4 steps; between two alternating ones, the longer, which satisfies
    lc >= 2.5 RSm(lc)). Where RSm is undefined at that longest cutoff (elements narrower than its width
    discrimination, 1 % of lc), the series is searched upward instead: the first lc with lc >= 2.5 RSm(lc).

    lc is NaN (never a shorter cutoff in its place: that would keep part of the texture out of the roughness
    profile) when the rule selects a cutoff the window cannot hold (``wanted``: that cutoff, m; NaN where the RSm
    that selected it was read through a cutoff passing more than RSM_TRUST of its wavelength), when no
    series cutoff fits (``wanted`` NaN), or when no cutoff satisfies the rule; ``why`` then says which
    (None with a number). A selection that steps DOWN to a cutoff where RSm is undefined keeps the longer one,
    which satisfies lc >= 2.5 RSm(lc) (the rule's condition, though not its smallest cutoff)."""
    window = len(z) * dx
    fits = [lc for lc in iso.CUTOFFS_M if 2.0 * lc <= window]
    if not fits:
        return math.nan, math.nan, (f"the window ({window * 1e3:.4g} mm) is shorter than the shortest series "
                                    f"cutoff's run-in, run-out and one section ({2 * iso.CUTOFFS_M[0] * 1e3:g} mm)")
    lc = fits[-1]
    seen: List[float] = []
    rsm_of: Dict[float, Optional[float]] = {}
    for _ in range(4):
        rsm = rsm_of[lc] = iso.parameters(z, dx, lc)["RSm"]
        nxt = iso.default_cutoff(rsm) if rsm is not None else math.nan
        if not math.isfinite(nxt):
            if not seen:
                up = _cutoff_upward(z, dx, fits)
                return up, math.nan, (None if math.isfinite(up) else
                                      "no series cutoff lc the window holds has lc >= 2.5 RSm(lc)")
            if lc not in fits:  # the rule asks for a cutoff longer than the window holds
                rsm_prev = rsm_of[seen[-1]]
                # RSm read through a filter taking much of the texture at RSm does not say what a longer
                # window would select: no `wanted` then (the caller asks the surface)
                trusted = iso.transmission(rsm_prev, seen[-1]) <= RSM_TRUST
                return math.nan, (lc if trusted else math.nan), (
                    f"RSm {_mm(rsm_prev)} mm at the {_mm(seen[-1])} mm cutoff selects {_mm(lc)} mm, which needs a "
                    f"window of {_mm(2 * lc)} mm; the window holds {window * 1e3:.4g} mm")
            if lc < seen[-1]:  # stepped down to where RSm is undefined: the longer one meets lc >= 2.5 RSm(lc)
                return seen[-1], math.nan, None
            return math.nan, math.nan, (f"RSm {_mm(rsm_of[seen[-1]])} mm at the {_mm(seen[-1])} mm cutoff selects "
                                        f"{_mm(lc)} mm, where RSm is undefined (fewer than two profile elements)")
        if nxt == lc:
            return lc, math.nan, None
        if nxt in seen:  # alternating between two: the longer is the safer (the roughness passes)
            return max(lc, nxt), math.nan, None
        seen.append(lc)
        lc = nxt
    if lc not in fits:
        return math.nan, lc, (f"the selection ends at {_mm(lc)} mm, which needs a window of {_mm(2 * lc)} mm; "
                              f"the window holds {window * 1e3:.4g} mm")
    rsm = iso.parameters(z, dx, lc)["RSm"]
    if rsm is not None and lc >= 2.5 * rsm * (1.0 - 1e-12):
        return lc, math.nan, None
    return math.nan, math.nan, f"the ISO 21920-3 selection does not settle in 4 steps (last {_mm(lc)} mm)"


#: RSm measured at a cutoff whose mean line passes more than this share of a sine of wavelength RSm
#: (iso.transmission: 0.64 for 10 mm at 8 mm, 0.013 at 25 mm) is not trusted to say which cutoff a longer
#: window would select (cutoff_choice's `wanted` is then NaN).
RSM_TRUST = 0.1


def _mm(v) -> str:
    return "n/a" if v is None or not math.isfinite(v) else f"{v * 1e3:.4g}"


def needed_duration(cutoff: float, t_start: float, v: float) -> float:
    """Shortest run duration (s, rounded up to 0.1 s with at least 0.05 s to spare) whose steady window from
    t_start (s) at platform velocity v (m/s) holds the cutoff's run-in, run-out and one section, 2 lc (m)."""
    if not (math.isfinite(cutoff) and v > 0 and math.isfinite(t_start)):
        return math.nan
    return math.ceil((t_start + 2.0 * cutoff / v) * 10.0 + 0.5) / 10.0


def _cutoff_upward(z, dx, fits):
    for lc in fits:
        rsm = iso.parameters(z, dx, lc)["RSm"]
        if rsm is not None and lc >= 2.5 * rsm * (1.0 - 1e-12):
            return lc
    return math.nan


def _surface_cutoff(profile: Mapping, sf, fallback: float) -> float:
    """The cutoff (m) the ISO rule would select on this surface where the steady window holds too little: the
    rule on the true height over the run's whole travel (the profile's nodes), else default_cutoff of the
    surface period (a sine's RSm is its wavelength), else `fallback` (what the window's selection asked for);
    a hint for the message, never a value the parameters are computed with."""
    px = np.asarray(profile.get("x", ()), dtype=float)
    if px.size > 16:
        lc = select_cutoff(np.asarray(profile["height"], dtype=float), float(profile["spacing"]))
        if math.isfinite(lc):
            return lc
    period = float(getattr(sf, "period", math.nan))
    lc = iso.default_cutoff(period) if math.isfinite(period) else math.nan
    return lc if math.isfinite(lc) else fallback


def _n_segments(n: int, nper: int) -> int:
    """Welch segments of nper samples, half overlap, in n samples (as _segments cuts them)."""
    return 0 if n < nper else (n - nper) // (nper // 2) + 1


# --------------------------------------------------------------------------- transfer
def welch_segment(n: int, dx: float, period: float = math.nan, longest: float = math.nan):
    """(nper samples, detrend, why) of the Welch segments for a window of n samples on spacing dx (m), chosen
    from the surface's content (why: None, or what the window cannot give):

    - periodic (period, m): k whole periods, k = max(1, floor(window / (WELCH_SEGMENTS period))) (the
      N // WELCH_SEGMENTS rule rounded down to whole periods): the surface's lines fall exactly on bins k, 2k ...
      (a line on a bin leaks, through the periodic Hann window, into its two neighbours only), and each
      segment loses only its mean ('constant' detrend: a whole-period sine has zero mean, whereas a linear
      detrend takes 24 / (4 pi^2 k^2) of its power, 61 % for one period); needs two periods;
    - random with a longest wavelength of interest (longest, m, the roughness's long cutoff): segments at
      least that long, so the first bin resolves it (q_1 = 1 / L <= 1 / longest), else N // WELCH_SEGMENTS;
      at most N // 3 (five half-overlapping averages, the fewest the coherence of a bin without content
      stays below 0.9 in: P = 0.1^(K - 1)); why says when that cap leaves the longest wavelength unresolved;
    - neither: N // WELCH_SEGMENTS, linear detrend (scipy.signal.welch(detrend='linear')).
    """
    base = max(8, n // WELCH_SEGMENTS)
    window = n * dx
    if math.isfinite(period) and period > 0 and window >= 2.0 * period:
        k = max(1, int(math.floor(window / (WELCH_SEGMENTS * period) * (1.0 + 1e-9))))
        return max(8, int(round(k * period / dx))), "constant", None
    if math.isfinite(longest) and longest > 0:
        want = int(math.ceil(longest / dx * (1.0 - 1e-9)))
        cap = max(8, n // 3)
        if want <= base:
            return base, "linear", None
        if want <= cap:
            return want, "linear", None
        return cap, "linear", (f"the window ({window * 1e3:.4g} mm) is too short for segments of the longest "
                               f"wavelength {longest * 1e3:.4g} mm with 5 averages (needs {3 * longest * 1e3:.4g} mm)")
    return base, "linear", None


def transfer(envelope, felt, dx: float, v: float, segments: int = WELCH_SEGMENTS, nper: Optional[int] = None,
             detrend: str = "linear") -> Dict[str, np.ndarray]:
    """Welch H1 transfer felt / envelope and coherence (see the module docstring).

    Segments of nper samples (default N // segments; welch_segment chooses them from the content), each
    detrended ('linear' or 'constant'). Returns {q (cycles/m), f (Hz, v q), gain |H|, phase (rad), coherence,
    psd_envelope, psd_felt (m^2 m), nper, detrend}.
    """
    if nper is None:
        nper = max(8, len(envelope) // segments)
    q, spec_c = _segments(envelope, nper, dx, detrend)
    _, spec_f = _segments(felt, nper, dx, detrend)
    pcc = np.mean(np.abs(spec_c) ** 2, axis=0)
    pff = np.mean(np.abs(spec_f) ** 2, axis=0)
    pcf = np.mean(np.conj(spec_c) * spec_f, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        h = pcf / pcc
        coh = np.abs(pcf) ** 2 / (pcc * pff)
    coh = np.where(np.isfinite(coh), coh, 0.0)
    return {"q": q, "f": q * v, "gain": np.abs(h), "phase": np.angle(h), "coherence": coh,
            "psd_envelope": pcc, "psd_felt": pff, "nper": int(nper), "detrend": detrend}


def _segments(z, nper: int, dx: float, detrend: str = "linear"):
    """Welch's segments of z (half overlap, each detrended: 'linear' or 'constant', periodic Hann window):
    (q, their rfft), scaled so that mean |X|^2 is the one-sided PSD (m^2 m), as scipy.signal.welch gives."""
    z = np.asarray(z, float)
    step = nper // 2
    starts = np.arange(0, z.size - nper + 1, step)
    seg = np.stack([z[i:i + nper] for i in starts])
    s = np.arange(nper) - 0.5 * (nper - 1)
    seg = seg - seg.mean(axis=1, keepdims=True)
    if detrend == "linear":
        seg -= np.outer(seg @ s / (s @ s), s)
    win = 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(nper) / nper)
    spec = np.fft.rfft(seg * win, axis=1)
    scale = np.full(spec.shape[1], 2.0 * dx / np.sum(win * win))
    scale[0] *= 0.5
    if nper % 2 == 0:
        scale[-1] *= 0.5
    return np.fft.rfftfreq(nper, dx), spec * np.sqrt(scale)


def bandwidth(tr: Mapping, coherence_min: float = COHERENCE_MIN, band_db: float = GAIN_BAND_DB):
    """(q_b cycles/m, limited_by) of a transfer (see the module docstring); (nan, reason) where undefined."""
    q, g, c = tr["q"], tr["gain"], tr["coherence"]
    lo, hi = 10.0 ** (-band_db / 20.0), 10.0 ** (band_db / 20.0)
    good = np.flatnonzero((c >= coherence_min) & (q > 0))
    if good.size < 2:
        return math.nan, "the envelope has coherent content (coherence >= 0.9) at fewer than 2 frequencies"
    qb = math.nan
    for k in good:
        if lo <= g[k] <= hi:
            qb = float(q[k])
        else:
            return (qb, "gain") if math.isfinite(qb) else \
                (math.nan, f"the gain {g[k]:.3g} at the first coherent bin ({q[k]:.4g} cycles/m) is outside +-3 dB")
    return qb, "content"


def band_limited(z, dx: float, q_max: float) -> np.ndarray:
    """z with every spatial frequency above q_max (cycles/m) removed (FFT brick wall; z detrended first)."""
    z = _detrend(np.arange(len(z)) * dx, np.asarray(z, float))
    spec = np.fft.rfft(z)
    spec[np.fft.rfftfreq(z.size, dx) > q_max] = 0.0
    return np.fft.irfft(spec, z.size)


def tip_limit_per_m(amplitude: float, radius: float) -> float:
    """Spatial frequency (cycles/m) above which a sine of this amplitude is bridged by the tip: R A k^2 = 1,
    q = 1 / (2 pi sqrt(R A)) (docs/envelope.md); NaN for a zero amplitude."""
    if not (amplitude > 0 and radius > 0):
        return math.nan
    return 1.0 / (2.0 * math.pi * math.sqrt(radius * amplitude))


# --------------------------------------------------------------------------- defects
def periodic_residual(x, z, period: float, min_wavelength: float, exclude=None, iterations: int = 3):
    """z minus its least-squares Fourier series of the given period (harmonics down to min_wavelength, at
    most MAX_HARMONICS) and a line; robust: samples more than 6 robust sigma off the fit (and `exclude`, a
    boolean mask) are left out of the next fit. period NaN or longer than half the window: z detrended.

    Cost: the fit reads every k-th sample, k = floor(min_wavelength / (FIT_SAMPLES dx)) (at least 1, and
    at least 8 rows a column left): FIT_SAMPLES samples on the shortest fitted wavelength, far above its
    Nyquist 2, so the coefficients are those of the full fit to the noise's 1 / sqrt(rows) (the residual is
    still every sample's); the harmonics by the recurrence e^(i n k x) = e^(i k x) e^(i (n-1) k x)."""
    x = np.asarray(x, float)
    z = np.asarray(z, float)
    xc = x - x.mean()
    cols = [np.ones_like(x), xc]
    nh = 0
    if math.isfinite(period) and period > 0 and x.size and period <= 0.5 * (x[-1] - x[0]):
        nh = int(min(MAX_HARMONICS, max(1, math.floor(period / max(min_wavelength, 1e-12)))))
        e1 = np.exp(2j * math.pi * x / period)
        e = np.ones_like(e1)
        for _ in range(nh):
            e = e * e1
            cols += [e.real.copy(), e.imag.copy()]
    a = np.column_stack(cols)
    a[:, 1] /= max(float(np.max(np.abs(xc))), 1e-300)  # balanced columns: the normal equations stay well posed
    dx = (x[-1] - x[0]) / max(x.size - 1, 1) if x.size > 1 else 0.0
    step = 1
    if nh and dx > 0:
        step = max(1, min(int(math.floor(min_wavelength / (FIT_SAMPLES * dx))), x.size // (8 * a.shape[1])))
    rows = np.zeros(x.size, bool)
    rows[::step] = True
    use = np.ones(x.size, bool) if exclude is None else ~np.asarray(exclude, bool)
    r = z
    for _ in range(iterations):
        fit = use & rows
        au = a[fit]
        coef = np.linalg.solve(au.T @ au, au.T @ z[fit])  # 2 nh + 2 columns, nearly orthogonal
        r = z - a @ coef
        s = _robust_sigma(r[use])
        if not (s > 0):
            break
        new = use & (np.abs(r) <= 6.0 * s)
        if (new & rows).sum() < a.shape[1] * 2 or np.array_equal(new, use):
            break
        use = new
    return r


def _robust_sigma(r) -> float:
    r = np.asarray(r, float)
    if r.size == 0:
        return math.nan
    return float(1.4826 * np.median(np.abs(r - np.median(r))))


def _widths(dx: float, w_min: float, w_max: float) -> np.ndarray:
    w_min = max(w_min, 8 * dx)
    if w_max < w_min:
        return np.empty(0)
    n = int(math.floor(math.log(w_max / w_min) / math.log(2 ** 0.25))) + 1
    return w_min * (2 ** 0.25) ** np.arange(n)


def template_rate(wd: float, dx: float) -> float:
    """Zero up-crossing rate (1/m) of the raised-cosine template's output on white noise: sqrt(l2 / l0) / (2 pi)
    with l_k the k-th spectral moment (angular) of |T(q)|^2, i.e. sqrt(sum q^2 |T|^2 / sum |T|^2), q cycles/m."""
    m = int(math.floor(wd / dx))
    s = np.arange(-m, m + 1) * dx
    b = np.where(np.abs(s) < 0.5 * wd, 0.5 * (1.0 + np.cos(2.0 * np.pi * s / wd)), 0.0)
    t = b - b.mean()
    nfft = 1 << (8 * (2 * m + 1)).bit_length()
    sp = np.abs(np.fft.rfft(t, nfft)) ** 2
    q = np.fft.rfftfreq(nfft, dx)
    return math.sqrt(float(np.sum(q * q * sp)) / float(np.sum(sp)))


def rice_false_alarms(window: float, widths, dx: float, u: float) -> float:
    """Expected number of crossings of +-u (u in the output's sigmas) over a window (m) by the matched-filter
    outputs of these widths on a stationary Gaussian residual: 2 window rate_W exp(-u^2 / 2) summed over the
    widths (Rice's formula; a union bound, since neighbouring widths are correlated). The output spectrum is
    |T|^2 P(q): for a white residual as template_rate; a red one (texture) lowers the rate, so this bounds it."""
    return float(sum(2.0 * window * template_rate(w, dx) * math.exp(-0.5 * u * u) for w in widths))


def detect_defects(x, r, dx: float, w_min: float, w_max: float, floor: float = 0.0,
                   snr: float = DEFECT_SNR) -> List[Dict[str, float]]:
    """Defects in a residual profile r (m) on grid x (m): matched filter with raised-cosine templates.

    For each width W of a geometric set (ratio 2^(1/4), w_min .. w_max) the template is the raised cosine
    b_W(s) = (1 + cos(2 pi s / W)) / 2 over |s| < W/2 (0 beyond), less its mean over |s| < W, so it sums
    to zero and is symmetric: the estimate a_W(x) = sum r t / sum b t is exactly H for r = H b_W + any
    straight line (a local trend of the texture passes through). Its noise sigma_W is the robust (MAD)
    spread of a_W over the window. At each position the width is the one of the largest |a_W| among
    those with |a_W| / sigma_W >= snr and |a_W| >= floor; defects are taken greedily, largest |a_W| first,
    skipping a candidate whose support (W) overlaps one already taken (the template's side lobes). Each: {position (m, the template centre,
    parabola-refined), width (m, W: the full width of a raised-cosine bump; a V-groove of width W reads about
    W), height (m, a_W, signed: + up), snr (|a_W| / sigma_W), height_sigma (m, sigma_W: the estimate's
    1-sigma noise, the texture's and the sensor's under this template)}, largest |height| first.
    """
    x = np.asarray(x, float)
    r = np.asarray(r, float)
    n = r.size
    ws = _widths(dx, w_min, w_max)
    if n < 16 or ws.size == 0:
        return []
    est = np.full((ws.size, n), np.nan)
    score = np.zeros((ws.size, n))
    nfft = 1 << (n + int(2 * ws[-1] / dx) + 2).bit_length()
    rf = np.fft.rfft(r, nfft)
    for i, wd in enumerate(ws):
        m = int(math.floor(wd / dx))  # template half-support: |s| < W (m samples)
        s = np.arange(-m, m + 1) * dx
        b = np.where(np.abs(s) < 0.5 * wd, 0.5 * (1.0 + np.cos(2.0 * np.pi * s / wd)), 0.0)
        t = b - b.mean()  # zero-sum over |s| < W (b's mean there is about 1/4)
        norm = float(np.dot(b, t))
        if norm <= 0 or n <= 2 * m:
            continue
        # correlation: c[j] = sum_k r[j + k] t[k]  (k = -m..m); t symmetric, so a convolution
        c = np.fft.irfft(rf * np.fft.rfft(t, nfft), nfft)[m:m + n] / norm  # centred on sample j
        c[:m] = np.nan
        c[n - m:] = np.nan
        sig = _robust_sigma(c[np.isfinite(c)])
        est[i] = c
        if sig > 0:
            score[i] = np.where(np.isfinite(c), np.abs(c) / sig, 0.0)
    found: List[Dict[str, float]] = []
    mag = np.where((score >= snr) & np.isfinite(est), np.abs(np.nan_to_num(est)), 0.0)
    mag[mag < floor] = 0.0
    best_w = np.argmax(mag, axis=0)  # at each position the width of the largest estimate that is significant
    best = mag[best_w, np.arange(n)]
    while len(found) < MAX_DEFECTS:
        j = int(np.argmax(best))
        if best[j] <= 0:
            break
        i = int(best_w[j])
        wd = float(ws[i])
        best[j] = 0.0
        if any(abs(x[j] - f["position"]) < wd + f["width"] for f in found):
            continue  # its support overlaps a larger one's (e.g. the matched filter's side lobes)
        frac = 0.0
        row = np.abs(est[i])
        if 0 < j < n - 1 and np.all(np.isfinite(row[j - 1:j + 2])):
            y0, y1, y2 = row[j - 1], row[j], row[j + 1]
            den = y0 - 2.0 * y1 + y2
            if den < 0:
                frac = float(np.clip(0.5 * (y0 - y2) / den, -0.5, 0.5))
        found.append({"position": float(x[j] + frac * dx), "width": wd, "height": float(est[i, j]),
                      "snr": float(score[i, j]), "height_sigma": float(abs(est[i, j]) / score[i, j])})
        lo, hi = np.searchsorted(x, [x[j] - wd, x[j] + wd])
        best[lo:hi] = 0.0
    found.sort(key=lambda d: -abs(d["height"]))
    return found


def filter_noise(r, dx: float, width: float) -> float:
    """Robust spread (m) of the matched filter's output at template width `width` (m) over the residual r: the
    1-sigma noise a defect of that width is read against (detect_defects' sigma_W); NaN when r is too short."""
    r = np.asarray(r, float)
    n = r.size
    m = int(math.floor(width / dx))
    if m < 1 or n <= 2 * m + 16:
        return math.nan
    s = np.arange(-m, m + 1) * dx
    b = np.where(np.abs(s) < 0.5 * width, 0.5 * (1.0 + np.cos(2.0 * np.pi * s / width)), 0.0)
    t = b - b.mean()
    c = np.convolve(r, t[::-1], mode="valid") / float(np.dot(b, t))
    return _robust_sigma(c)


def periods_needed(height: float, sigma: float, periods: float, snr: float = DEFECT_SNR, most: float = 200.0):
    """Surface periods (a window length) at which a defect of this height (m) would read `snr` sigma, from the
    noise sigma (m) measured over a window of `periods` periods: the periodic model (a least-squares fold
    over N periods) takes 1/N of a defect with it and adds its own noise sigma_0 / sqrt(N) to the residual, so
    the defect reads |H| (1 - 1/N) against sigma_0 sqrt(1 + 1/N); sigma_0 = sigma / sqrt(1 + 1/periods).
    NaN where even `most` periods do not reach it (or the inputs are not finite)."""
    if not (math.isfinite(height) and sigma > 0 and periods > 1):
        return math.nan
    s0 = sigma / math.sqrt(1.0 + 1.0 / periods)
    n = max(periods, 1.5)
    while n <= most:
        if abs(height) * (1.0 - 1.0 / n) >= snr * s0 * math.sqrt(1.0 + 1.0 / n):
            return n
        n += 0.25
    return math.nan


def match_defects(detected: List[Dict[str, Any]], truth, x_lo: float, x_hi: float, radius: float):
    """Pair each true defect with the nearest detected one within max(its width, tip radius) of it.

    truth: the scenario's defects ({kind, position, width, height}; a pit's or scratch's height is a depth:
    its signed height is -height). Returns the true list, each with ``covered`` (its extent lies in the
    window [x_lo, x_hi]), ``detected`` (index into `detected`, or None), ``position_error`` (m) and
    ``height_error`` (relative, signed), and marks each detected entry's ``true_index``.
    """
    out = []
    for d in detected:
        d["true_index"] = None
    for ti, t in enumerate(truth):
        pos, wd, h = float(t["position"]), float(t["width"]), float(t["height"])
        signed = -h if t["kind"] in ("pit", "scratch") else h
        lo, hi = (pos, pos + wd) if t["kind"] == "step" else (pos - 0.5 * wd, pos + 0.5 * wd)
        covered = bool(lo >= x_lo and hi <= x_hi)
        entry = {"kind": t["kind"], "position": pos, "width": wd, "height": signed, "covered": covered,
                 "detected": None, "position_error": None, "height_error": None}
        if covered:
            tol = max(wd, radius)
            cands = [(abs(dd["position"] - pos), k) for k, dd in enumerate(detected)
                     if dd["true_index"] is None and abs(dd["position"] - pos) <= tol]
            if cands:
                _, k = min(cands)
                detected[k]["true_index"] = ti
                entry.update(detected=k, position_error=detected[k]["position"] - pos,
                             height_error=detected[k]["height"] / signed - 1.0)
        out.append(entry)
    return out


# --------------------------------------------------------------------------- the whole analysis
def _iso_block(z, dx, lc):
    p = iso.parameters(z, dx, lc)
    return {k: p[k] for k in iso.PARAMETER_NAMES}, p["reason"]


def unavailable(reason: str, scenario_data: Mapping) -> Dict[str, Any]:
    """The analysis's result where it cannot be made (e.g. a log without x_platform): every value null,
    ``reason`` set, the true defects listed as not covered."""
    from ..blocks import surface_overlays
    try:
        truth = surface_overlays.defects_of(scenario_data)
    except (KeyError, TypeError, AttributeError):
        truth = ()
    names = ("surface", "envelope", "felt")
    return {"grid": None, "lag_m": math.nan, "cutoff_m": math.nan, "reason": reason,
            "iso": {k: {p: None for p in iso.PARAMETER_NAMES} for k in names}, "transfer": None,
            "bandwidth_per_m": math.nan, "bandwidth_hz": math.nan, "limited_by": None,
            "reproduction_reason": reason, "defects": [],
            "defects_truth": match_defects([], truth, math.inf, -math.inf, 0.0)}


#: The logged signals the spatial analysis reads (a log without them gets `unavailable`).
SIGNALS = ("x_platform", "x_m")


def analyse(signals, scenario_data: Mapping, profile: Mapping, t_start: float) -> Dict[str, Any]:
    """The spatial analysis of one run (see the module docstring): everything the summary, the figures and
    report.md read. Keys: grid (felt_grid), lag_m, cutoff_m, reason, iso {surface, envelope, felt},
    transfer, bandwidth_per_m, bandwidth_hz, limited_by, reproduction_reason, defects, defects_truth."""
    from ..blocks import surface as surf, surface_overlays

    d = scenario_data
    s_x = float(d["controller"]["position_scale"])
    v = float(d["platform"]["velocity"])
    radius = float(profile["tip_radius"])
    g = felt_grid(signals, t_start, profile, s_x, v)
    x, dx = g["x"], g["dx"]
    sf = surf.params(d)
    period = float(sf.period)
    out: Dict[str, Any] = {"grid": g, "lag_m": math.nan, "cutoff_m": math.nan, "reason": None,
                           "iso": {}, "transfer": None, "bandwidth_per_m": math.nan, "bandwidth_hz": math.nan,
                           "limited_by": None, "reproduction_reason": None, "defects": [], "defects_truth": []}
    names = ("surface", "envelope", "felt")
    if x.size < 16:
        out = unavailable(f"the steady window holds {x.size} profile samples; at least 16 are needed", d)
        out["grid"] = g
        return out
    max_lag = min(MAX_LAG, 0.45 * period if math.isfinite(period) else MAX_LAG, 0.25 * (x[-1] - x[0]))
    d_lag = lag(g["locus"], g["felt"], dx, max_lag)
    out["lag_m"] = d_lag
    shift = d_lag if math.isfinite(d_lag) else 0.0

    given = (d.get("analysis") or {}).get("roughness_cutoff")
    if given is not None:
        lc, wanted, why_lc = float(given), math.nan, None
        if 2.0 * lc > x.size * dx:
            wanted, why_lc = lc, (f"analysis.roughness_cutoff = {_mm(lc)} mm needs a window of {_mm(2 * lc)} mm; "
                                  f"the window holds {x.size * dx * 1e3:.4g} mm")
    elif not np.ptp(g["height"]) > 0.0:  # a flat surface has no roughness profile, at any cutoff
        lc, wanted, why_lc = math.nan, math.nan, "the true surface is flat over the window"
    else:
        lc, wanted, why_lc = cutoff_choice(g["height"], dx)
        if not math.isfinite(lc) and not math.isfinite(wanted):
            # RSm read through a too-short cutoff is biased (surface 1 at 8 mm: 10.35 mm, selecting 80 mm): the
            # rule on the run's whole travel, or the period's, says what a longer window would select
            wanted = _surface_cutoff(profile, sf, wanted)
    out["cutoff_m"] = lc
    reasons = []
    if why_lc is not None:
        t_need = needed_duration(wanted, t_start, v)
        if math.isfinite(t_need):
            reasons.append(f"no ISO parameters: the {_mm(wanted)} mm cutoff this surface needs takes a window of "
                           f"{_mm(2 * wanted)} mm (run-in, one section, run-out) and the steady window holds "
                           f"{x.size * dx * 1e3:.4g} mm: run at least {t_need:.4g} s (`duration`; the steady window "
                           f"starts at {t_start:.4g} s) or set a shorter `analysis.roughness_cutoff` ({why_lc})")
        else:
            reasons.append(f"no ISO parameters: {why_lc}")
    for name, z in zip(names, (g["height"], g["envelope"], g["felt"])):
        params, why = _iso_block(z, dx, lc) if math.isfinite(lc) else ({p: None for p in iso.PARAMETER_NAMES}, None)
        out["iso"][name] = params
        if why_lc is None and (why and name == "surface" or (why and not reasons)):
            reasons.append(f"{name}: {why}")
    out["reason"] = "; ".join(reasons) if reasons else None

    # one component: a sinusoid (or flat), whatever defects are overlaid (they add no band of content)
    single = (sf.kind == surf.HARMONICS and len(sf.amplitudes) == 1) or \
        (d["surface"]["kind"] in ("sinusoid", "flat") and surface_overlays.roughness_of(d) is None)
    rough = surface_overlays.roughness_of(d) if "surface" in d else None
    longest = float(rough["long_cutoff"]) if rough else \
        float(d["surface"].get("long_cutoff", math.nan)) if d["surface"].get("kind") == "random" else math.nan
    nper, how, why_seg = welch_segment(x.size, dx, period, longest)
    # the loop's input: the tip centre (module docstring); a whole-period segment loses only its mean, so
    # both profiles lose their line over the window first
    loc, felt_d = (g["locus"], g["felt"]) if how == "linear" else (_detrend(x, g["locus"]), _detrend(x, g["felt"]))
    tr = transfer(loc, felt_d, dx, v, nper=nper, detrend=how)
    tr["reason"] = why_seg
    out["transfer"] = tr
    if single:
        out["reproduction_reason"] = "a single-component surface: the transfer is known at one frequency only"
    elif _n_segments(x.size, nper) < MIN_AVERAGES:
        need = math.ceil((t_start + 0.5 * (MIN_AVERAGES + 1) * nper * dx / v) * 10.0 + 0.5) / 10.0
        out["reproduction_reason"] = (
            f"window too short for the coherence: {_n_segments(x.size, nper)} Welch segments of "
            f"{nper * dx * 1e3:.4g} mm, at least {MIN_AVERAGES} are needed (a bin without content then stays "
            f"under 0.9 but with probability 0.1^(K - 1)): run at least {need:.4g} s (`duration`)")
    else:
        qb, why = bandwidth(tr)
        out["bandwidth_per_m"], out["bandwidth_hz"] = qb, qb * v
        if math.isfinite(qb):
            out["limited_by"] = why
        else:
            out["reproduction_reason"] = why

    # defects: residual from the periodic model, matched filter; positions corrected by the lag
    res = periodic_residual(x, g["felt"], period, 2.0 * radius)
    w_max = min(0.25 * period if math.isfinite(period) else 10e-3, 0.1 * (x[-1] - x[0]), 10e-3)
    enc = float(d["master"]["encoder_resolution"]) if "master" in d and "encoder_resolution" in d["master"] \
        else 1e-7
    found = detect_defects(x, res, dx, w_min=radius, w_max=w_max, floor=DEFECT_FLOOR_COUNTS * enc / s_x)
    for f in found:
        f["position"] -= shift
    out["residual"] = res
    out["defects"] = found
    out["defects_truth"] = match_defects(found, surface_overlays.defects_of(d), float(x[0]) - shift,
                                         float(x[-1]) - shift, radius)
    n_per = (x[-1] - x[0]) / period if math.isfinite(period) and period > 0 else math.nan
    for t in out["defects_truth"]:
        t["reason"] = _truth_reason(t, res, dx, n_per, period, float(x[0]) - shift, float(x[-1]) - shift,
                                    t_start, v, float(d.get("duration", math.nan)), w_max, radius)
    return out


def _truth_reason(t, res, dx, n_per, period, x_lo, x_hi, t_start, v, duration, w_max, radius) -> Optional[str]:
    """Why a true defect has no detected match (None when it has one): outside the window (with the duration
    that covers it), wider than the templates, or too small against the texture's noise at its width (with the
    run length at which it would read DEFECT_SNR sigma, periods_needed)."""
    if t.get("detected") is not None:
        if math.isfinite(n_per) and n_per < 1.0 / HEIGHT_BIAS_MAX and v > 0:
            need = math.ceil((t_start + period / HEIGHT_BIAS_MAX / v) * 10.0 + 0.5) / 10.0
            return (f"found; window too short for its height within {100 * HEIGHT_BIAS_MAX:g} %: the periodic model "
                    f"over {n_per:.3g} periods takes up to 1/N = {100 / n_per:.2g} % of a defect with it; "
                    f"{1.0 / HEIGHT_BIAS_MAX:g} periods: run at least {need:.4g} s (`duration`)")
        return None
    lo, hi = (t["position"], t["position"] + t["width"]) if t["kind"] == "step" else \
        (t["position"] - 0.5 * t["width"], t["position"] + 0.5 * t["width"])
    if not t.get("covered"):
        if lo < x_lo:
            return (f"window too short: the defect starts at {lo * 1e3:.4g} mm, before the steady window's "
                    f"{x_lo * 1e3:.4g} mm (a shorter `analysis.settle_time` or a later position covers it)")
        need = math.ceil((duration + (hi - x_hi) / v) * 10.0 + 0.5) / 10.0 if v > 0 else math.nan
        return (f"window too short: the defect ends at {hi * 1e3:.4g} mm, after the steady window's end "
                f"{x_hi * 1e3:.4g} mm: run at least {need:.4g} s (`duration`)")
    if t["width"] > 1.19 * w_max:  # the widest template 2^(1/4) short of it
        text = (f"wider ({t['width'] * 1e3:.4g} mm) than the widest template {w_max * 1e3:.4g} mm (a quarter "
                "period, a tenth of the window, at most 10 mm)")
        window_bound = 0.1 * (x_hi - x_lo)
        if math.isclose(w_max, window_bound, rel_tol=1e-9) and t["width"] <= min(10e-3, 0.25 * period if math.isfinite(period) else 10e-3) \
                and v > 0:
            need = math.ceil((t_start + 10.0 * t["width"] / v) * 10.0 + 0.5) / 10.0
            text += f"; window too short: run at least {need:.4g} s (`duration`)"
        return text
    sig = filter_noise(res, dx, max(t["width"], radius))
    if not math.isfinite(sig) or sig <= 0:
        return None
    snr = abs(t["height"]) / sig
    text = (f"not found: its {abs(t['height']) * 1e6:.3g} um is {snr:.2g} sigma of the matched filter's noise "
            f"at its width ({sig * 1e6:.3g} um, the texture's roughness and the periodic model's), the threshold "
            f"is {DEFECT_SNR:g}")
    if not (math.isfinite(n_per) and v > 0):
        return text
    s_inf = abs(t["height"]) / (sig / math.sqrt(1.0 + 1.0 / n_per))  # its reading on a long window
    if s_inf >= DEFECT_SNR + 1.0:  # clearly above the noise on a longer window: how long
        n = periods_needed(t["height"], sig, n_per)
        if math.isfinite(n) and n > n_per:
            need = math.ceil((t_start + n * period / v) * 10.0 + 0.5) / 10.0
            text += (f"; window too short: the steady window holds {n_per:.3g} periods and the periodic model "
                     f"takes 1/N of a defect with it: about {n:.3g} periods would read it, run at least "
                     f"{need:.4g} s (`duration`)")
    elif s_inf > DEFECT_SNR - 1.0:  # within the estimate's own 1 sigma of the threshold at any length
        need = math.ceil((t_start + 10.0 * period / v) * 10.0 + 0.5) / 10.0
        text += (f"; marginal on this texture: on a long window it would read {s_inf:.2g} +- 1 sigma against the "
                 f"threshold {DEFECT_SNR:g}, found or not by the roughness under it; 10 periods (run at least "
                 f"{need:.4g} s, `duration`) keep the periodic model's share of it under 10 %")
    else:
        text += f"; below this texture's noise at any window length ({s_inf:.2g} sigma on a long window)"
    return text
