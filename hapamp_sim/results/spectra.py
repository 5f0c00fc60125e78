"""Spectra of a run's signals: the one estimator every spectral quantity uses (results/analysis.py's summary,
perception, spatial).

Spectra
-------
Every spectral quantity here is computed the same way, on a uniformly
sampled window of N samples at rate fs:

1. remove the least-squares straight line (linear detrend);
2. multiply by the periodic Hann window w[n] = 0.5 - 0.5 cos(2 pi n / N);
3. X(f) = (2 / sum(w)) * sum_n w[n] x[n] exp(-j 2 pi f n / fs).

Step 3 evaluated on the FFT grid f_k = k fs / N is :func:`amplitude_spectrum`
(one-sided; the DC and Nyquist bins use 1/sum(w) so a constant would read its
value); evaluated at any f it is :func:`dtft`. The 2/sum(w) correction makes a
sine x = A cos(2 pi f0 t + phi) read X(f0) = A exp(j phi) (t measured from
the window's first sample), up to leakage from its negative-frequency image,
which for a Hann window over P periods is below 1/(2 pi P (4 P^2 - 1))
relative (8e-5 at P = 8). :func:`find_peak` refines the peak between bins
(parabola on the log magnitude, then golden-section maximisation of |X(f)|),
so peak frequency and amplitude are not limited by the bin spacing fs / N.
"""
from __future__ import annotations

import functools
import math
from typing import Tuple

import numpy as np

def _detrend_linear(x):
    """x minus its least-squares straight line (numpy only: scipy.signal costs ~1 s to import)."""
    x = np.asarray(x, dtype=float)
    n = x.size
    if n < 2:
        return x - x.mean() if n else x.copy()
    s = np.arange(n, dtype=float)
    s -= 0.5 * (n - 1)  # centred ramp: orthogonal to the constant
    slope = np.dot(s, x) / np.dot(s, s)
    s *= -slope  # in place: full-rate windows are ~5e5 samples
    s += x
    s -= x.mean()
    return s

def prepare(x) -> Tuple[np.ndarray, float]:
    """Detrended, Hann-windowed copy of x, and the amplitude correction 2/sum(w)."""
    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 1:
        raise ValueError(f"expected a 1-D signal, got shape {x.shape}")
    n = x.size
    if n < 4:
        raise ValueError(f"a spectrum needs at least 4 samples, got {n}")
    if not np.all(np.isfinite(x)):
        raise ValueError("signal contains non-finite values")
    w = _hann(n)
    out = _detrend_linear(x)
    out *= w
    return out, 2.0 / float(np.sum(w))


@functools.lru_cache(maxsize=4)
def _hann(n: int) -> np.ndarray:
    """Periodic Hann window of length n (read-only; cached: every signal of a window shares it)."""
    w = 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(n) / n)
    w.setflags(write=False)
    return w


def amplitude_spectrum(x, fs: float, oversample: int = 1, fast_length: bool = False
                       ) -> Tuple[np.ndarray, np.ndarray]:
    """One-sided amplitude spectrum of the linearly detrended, Hann-windowed signal.

    Parameters
    ----------
    x : array_like, shape (N,)
        Uniformly sampled signal (any unit U).
    fs : float
        Sample rate (Hz).
    oversample : int, optional
        Evaluate on a grid ``oversample`` times finer than fs / N (zero
        padding; the same |X(f)| as :func:`dtft` on that grid). Only for
        display: it adds no resolution. Default 1: the plain FFT grid.
    fast_length : bool, optional
        Round the padded length M up to a 2^a 3^b 5^c length (a slightly finer
        grid; much less memory and time for awkward N). Default False.

    Returns
    -------
    freqs : ndarray, shape (M//2 + 1,), M = N * oversample
        Bin frequencies k fs / M (Hz).
    amps : ndarray, shape (M//2 + 1,)
        Amplitudes (U): a sine of amplitude A centred on a bin reads A there
        (off-bin it reads down to 0.85 A at the bin, the Hann scalloping loss;
        use :func:`find_peak` or :func:`dtft` for exact values).
    """
    oversample = int(oversample)
    if oversample < 1:
        raise ValueError(f"oversample must be a positive integer, got {oversample}")
    return prepared_spectrum(*prepare(x), fs, oversample, fast=fast_length)


def _fast_len(n: int) -> int:
    """Smallest 2^a 3^b 5^c >= n: pocketfft falls back to Bluestein's algorithm (several times
    the memory and time) for lengths with large prime factors, e.g. a window of 499,125 samples."""
    best = 1 << max(0, (n - 1).bit_length())
    p5 = 1
    while p5 < best:
        p35 = p5
        while p35 < best:
            p = p35
            while p < n:
                p *= 2
            best = min(best, p)
            p35 *= 3
        p5 *= 5
    return best


def prepared_spectrum(xw, corr, fs, oversample, fast=False):
    """(frequencies, amplitudes) of a prepared signal (`prepare`: windowed xw, correction corr)."""
    m = xw.size * oversample
    if fast:
        m = _fast_len(m)
    amps = np.abs(np.fft.rfft(xw, n=m))
    amps *= corr
    amps[0] *= 0.5
    if m % 2 == 0:
        amps[-1] *= 0.5
    return np.fft.rfftfreq(m, d=1.0 / float(fs)), amps


_DTFT_BLOCK = 1024


def dtft_fn(x, fs: float, prepared=None):
    """Return f -> complex amplitude X(f) of x (see module docstring); precomputes the window.

    The sum over n = i B + j is split as sum_i e^{-jw B i} sum_j xw[iB + j] e^{-jw j}, so one
    evaluation costs two real matrix-vector products and B + N/B exponentials instead of N
    (a full-rate 20 s log has ~5e5 samples and find_peak evaluates X ~40 times).
    """
    xw, corr = prepare(x) if prepared is None else prepared
    n = xw.size
    rows = -(-n // _DTFT_BLOCK)
    mat = np.zeros(rows * _DTFT_BLOCK)
    mat[:n] = xw
    mat = mat.reshape(rows, _DTFT_BLOCK)
    j = np.arange(_DTFT_BLOCK)
    i = np.arange(rows) * float(_DTFT_BLOCK)

    def at(f: float) -> complex:
        w = 2.0 * np.pi * float(f) / float(fs)
        inner = mat @ np.cos(w * j) - 1j * (mat @ np.sin(w * j))
        return complex(corr * np.dot(inner, np.exp(-1j * w * i)))

    return at


def dtft(x, fs: float, f: float) -> complex:
    """Complex amplitude of x at an arbitrary frequency f (Hz).

    Same detrending, Hann window and 2/sum(w) correction as
    :func:`amplitude_spectrum`, so for x = A cos(2 pi f t + phi) (t from the
    first sample, over >= 8 periods) it returns A exp(j phi) to about 1e-4
    relative. Units: those of x.
    """
    return dtft_fn(x, fs)(f)


#: A spectral peak needs this many cycles over the window (the summary's rule for the surface period too):
#: one cycle is a drift the linear detrend leaves in the first bin, not a line.
MIN_PEAK_CYCLES = 2.0


def lowest_peak_frequency(n: int, fs: float) -> float:
    """The lowest frequency (Hz) find_peak reports in a window of n samples at fs (Hz): MIN_PEAK_CYCLES / T,
    T = n / fs the window's length."""
    return MIN_PEAK_CYCLES * float(fs) / max(int(n), 1)


def find_peak(x, fs: float, fmin: float = 0.1) -> Tuple[float, float]:
    """Largest spectral peak at or above ``fmin`` (Hz) and MIN_PEAK_CYCLES / T, refined between bins.

    The peak bin is the largest local maximum of :func:`amplitude_spectrum`
    at f >= fmin (a rising skirt of a component below fmin is not a peak; if
    there is no local maximum the largest bin is used). Its frequency is
    refined by a parabola through the log magnitudes of the three bins around
    it, then by golden-section maximisation of |dtft| within half a bin.

    Returns
    -------
    (f_peak, amplitude) : (float, float)
        Frequency (Hz) and |dtft(x, fs, f_peak)| (units of x).
    """
    prepared = prepare(x)
    freqs, amps = prepared_spectrum(*prepared, fs, 1, fast=True)  # a finer grid is as good for the search
    df = freqs[1] - freqs[0]
    # a component with fewer than MIN_PEAK_CYCLES cycles in the window is not told from a drift (the linear
    # detrend leaves its curvature in the lowest bins): no peak below MIN_PEAK_CYCLES / T
    f_low = max(float(fmin), lowest_peak_frequency(np.asarray(x).size, fs))
    usable = np.flatnonzero((freqs >= f_low * (1.0 - 1e-12)) & (np.arange(freqs.size) >= 1))
    if usable.size == 0:
        raise ValueError(f"no spectral bin at or above fmin = {fmin} Hz (Nyquist = {freqs[-1]} Hz)")
    k_all = usable[usable < freqs.size - 1]
    is_max = (amps[k_all] >= amps[k_all - 1]) & (amps[k_all] > amps[k_all + 1])
    peaks = k_all[is_max]
    k = int(peaks[np.argmax(amps[peaks])]) if peaks.size else int(usable[np.argmax(amps[usable])])
    if amps[k] <= 0.0:
        return float(freqs[k]), 0.0

    f0 = float(freqs[k])
    if 1 <= k < freqs.size - 1 and amps[k - 1] > 0 and amps[k + 1] > 0:
        a, b, c = np.log(amps[k - 1:k + 2])
        denom = a - 2.0 * b + c
        if denom < 0:
            f0 += float(np.clip(0.5 * (a - c) / denom, -0.5, 0.5)) * df

    at = dtft_fn(x, fs, prepared)
    del prepared, amps
    lo = max(f0 - 0.5 * df, freqs[max(k - 1, 0)], f_low - 0.5 * df)
    hi = min(f0 + 0.5 * df, freqs[min(k + 1, freqs.size - 1)])
    return golden_max(at, lo, hi, 1e-7 * df)


def golden_max(at, lo: float, hi: float, tol: float) -> Tuple[float, float]:
    """(f, |at(f)|) at the maximum of |at| on [lo, hi] by golden-section search, to a bracket of width tol (Hz);
    |at| is taken unimodal there (within one spectral peak's main lobe)."""
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c1, c2 = hi - g * (hi - lo), lo + g * (hi - lo)
    m1, m2 = abs(at(c1)), abs(at(c2))
    while hi - lo > tol:
        if m1 >= m2:
            hi, c2, m2 = c2, c1, m1
            c1 = hi - g * (hi - lo)
            m1 = abs(at(c1))
        else:
            lo, c1, m1 = c1, c2, m2
            c2 = lo + g * (hi - lo)
            m2 = abs(at(c2))
    f_peak = 0.5 * (lo + hi)
    return float(f_peak), float(abs(at(f_peak)))


def relative_response(num, den, fs: float, f: float) -> Tuple[float, float]:
    """Magnitude ratio |N(f)|/|D(f)| and phase of N relative to D (deg, in [0, 360)).

    ``num`` and ``den`` are signals on the same samples; N, D their
    :func:`dtft` at f (Hz). Returns (NaN, NaN) when |D(f)| is zero.
    """
    n_, d_ = dtft(num, fs, f), dtft(den, fs, f)
    if d_ == 0 or not np.isfinite(abs(d_)):
        return math.nan, math.nan
    r = n_ / d_
    return float(abs(r)), float(np.mod(np.degrees(np.angle(r)), 360.0))


def wrap180(deg: float) -> float:
    """Wrap an angle in degrees into (-180, 180]."""
    if not np.isfinite(deg):
        return math.nan
    w = float(np.mod(deg, 360.0))
    return w - 360.0 if w > 180.0 else w


def rms(x) -> float:
    """Root mean square of x (no detrending)."""
    x = np.asarray(x, dtype=np.float64)
    return float(np.sqrt(np.mean(x * x)))


def sample_rate(t) -> float:
    """Sample rate (Hz) of a uniformly sampled time vector; ValueError if it is not uniform."""
    t = np.asarray(t, dtype=np.float64)
    if t.size < 2:
        raise ValueError("need at least two samples for a sample rate")
    dt = np.diff(t)
    mean_dt = (t[-1] - t[0]) / (t.size - 1)
    if np.max(np.abs(dt - mean_dt)) > 1e-6 * mean_dt + 1e-12:
        raise ValueError("the analysis needs uniformly sampled t (the spacing varies by more than 1e-6)")
    return 1.0 / mean_dt
