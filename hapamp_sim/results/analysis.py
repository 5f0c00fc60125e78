"""Spectral analysis of a run and its summary (docs/contract.md, "summary.json").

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

Summary
-------
:func:`summarize` measures what the paper measured: positions from the
encoders (``x_m_enc``, ``x_r_enc``), forces from the RFOB estimates
(``f_m``, ``f_r``), over the steady window from ``meta['t_steady_start']``
to the end. A ``truth`` block repeats the scale and phase numbers from the
true signals (``x_m``, ``x_r``, ``f_m_true``, ``f_r_true``). NaN (and inf)
values mean "not defined" (e.g. scales on a flat surface) and become
``null`` through :func:`to_jsonable`. :func:`flatten` turns the nested
summary into ``{"master.position.peak_frequency_hz": ...}`` for CSV tables.
"""
from __future__ import annotations

import functools
import math
import platform
import sys
from typing import Any, Dict, Mapping, Optional, Tuple

import numpy as np

from ..blocks import surface
from ..errors import ScenarioError, SimulationError
from ..shared import Held

__all__ = [
    "amplitude_spectrum", "dtft", "find_peak", "relative_response", "wrap180", "rms",
    "sample_rate", "summarize", "to_jsonable", "versions",
]

#: Minimum number of surface periods the steady window must hold.
MIN_SURFACE_PERIODS = 2.0
#: Minimum number of samples of any analysis window.
MIN_WINDOW_SAMPLES = 8


# --------------------------------------------------------------------------- spectra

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


def find_peak(x, fs: float, fmin: float = 0.1) -> Tuple[float, float]:
    """Largest spectral peak at or above ``fmin`` (Hz), refined between bins.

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
    usable = np.flatnonzero((freqs >= fmin) & (np.arange(freqs.size) >= 1))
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
    lo = max(f0 - 0.5 * df, freqs[max(k - 1, 0)])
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


# --------------------------------------------------------------------------- summary
def _get(d: Mapping, dotted: str, default: Any = KeyError):
    cur: Any = d
    for part in dotted.split("."):
        if not isinstance(cur, Mapping) or part not in cur:
            if default is KeyError:
                raise ScenarioError(None, dotted, "needed by the analysis but missing from the scenario")
            return default
        cur = cur[part]
    return cur


def surface_params(scenario_data: Mapping) -> "surface.Surface":
    """The scenario's lowered surface (blocks/surface.py), or ScenarioError naming the key it lacks."""
    kind = str(_get(scenario_data, "surface.kind"))
    if kind not in surface.KINDS:
        raise ScenarioError(None, "surface.kind", f"{kind!r} is not a surface kind ({' | '.join(surface.KINDS)})")
    try:
        return surface.params(scenario_data)
    except KeyError as e:
        raise ScenarioError(None, f"surface.{e.args[0]}", "needed by the analysis but missing from the scenario") \
            from None


def versions() -> Dict[str, Optional[str]]:
    """Versions of the package and its main dependencies (None where not installed).

    A module this process has not imported (matplotlib in a run that draws no figure) is read from its
    installed distribution's metadata rather than imported (~0.3 s); tests/test_overhead.py checks the two
    agree (versions.json of a run with and without figures). Read once per process (the metadata costs
    ~0.1 s: every case of a batch worker would pay it)."""
    return dict(_versions())


@functools.lru_cache(maxsize=1)
def _versions() -> Tuple[Tuple[str, Optional[str]], ...]:
    import sys
    from importlib import metadata

    from ..version import __version__

    out: Dict[str, Optional[str]] = {"package": __version__}
    for mod in ("mujoco", "numpy", "scipy", "matplotlib"):
        try:
            out[mod] = str(sys.modules[mod].__version__) if mod in sys.modules else metadata.version(mod)
        except Exception:  # noqa: BLE001 - a missing or broken optional import is reported as None
            out[mod] = None
    out["python"] = platform.python_version()
    return tuple(out.items())


def _require(signals, *names):
    """SimulationError naming every one of `names` the log lacks, in the log's row order
    (loop.layout.SIGNALS; a name not declared there last, as given), whatever order `names` come in."""
    from ..loop.layout import SIGNAL_INDEX

    order = {n: i for i, n in enumerate(names)}
    missing = sorted((n for n in names if n not in signals),
                     key=lambda n: (n not in SIGNAL_INDEX, SIGNAL_INDEX.get(n, order[n])))
    if missing:
        raise SimulationError(f"signals lack {', '.join(missing)}, needed by the analysis")


class Run:
    """The analysis context a summary metric computes from (hapamp_sim.results.metrics).

    Attributes: ``signals`` (the whole log), ``w`` (the steady window), ``scenario`` (the resolved nested
    mapping), ``name``, ``kind`` (controller.kind), ``surface_kind``, ``s_x``, ``beta`` (the configured
    scales), ``v`` (m/s), ``surface`` (the lowered surface, blocks/surface.py), ``fmin`` (Hz), ``textured``
    (has a characteristic frequency), ``f_surf`` (Hz, v / its period, v / lambda for a sinusoid; NaN on a flat
    surface), ``window_start`` (s), ``duration`` (s), ``n`` (samples), ``fs`` (Hz).
    ``peak`` and ``relative`` are cached per signal, so metrics sharing a spectrum compute it once.
    """

    def __init__(self, signals, w, scenario_data: Mapping, **context: Any):
        self.signals, self.w, self.scenario = signals, w, scenario_data
        self.__dict__.update(context)
        self._cache: Dict[tuple, Any] = {}

    def peak(self, name: str) -> Tuple[float, float]:
        """(frequency Hz, amplitude) of the largest peak of window signal `name` (find_peak, fmin)."""
        key = ("peak", name)
        if key not in self._cache:
            self._cache[key] = find_peak(self.w[name], self.fs, self.fmin)
        return self._cache[key]

    def relative(self, num: str, den: str) -> Tuple[float, float]:
        """relative_response of window signals num over den at the surface frequency."""
        key = ("relative", num, den)
        if key not in self._cache:
            self._cache[key] = relative_response(self.w[num], self.w[den], self.fs, self.f_surf)
        return self._cache[key]

    @property
    def profile(self):
        """The realised profile over the travel (blocks.envelope.run_profile: x, height, envelope, ...), once per run."""
        key = ("profile",)
        if key not in self._cache:
            from ..blocks import envelope
            self._cache[key] = envelope.run_profile(self.scenario)
        return self._cache[key]

    rms = staticmethod(rms)
    wrap180 = staticmethod(wrap180)

    @staticmethod
    def mean(x) -> float:
        """Mean of x as a Python float."""
        return float(np.mean(x))


# --------------------------------------------------------------------------- BLAS threads
# The analysis is many matrix-vector products of ~1e4 samples (the DTFT blocks, the spatial fits). OpenBLAS
# threads them by default: on 2 cores that cost 1.5 s of thread wake-ups for a summarize that takes 0.4 s on
# one thread, and the thread count changes the last bits of the results (the summary depended on the
# machine's core count). So the analysis runs with BLAS on one thread, always: threadpoolctl's limit, process
# wide (OpenBLAS's setting is global), reference-counted so that overlapping analyses (api.run's ahead thread,
# a batch worker's threads) restore the caller's setting only when the last one ends.
_BLAS_STATE: Dict[str, Any] = {"controllers": {}}


def _blas_controller():
    """threadpoolctl's controller of the BLAS libraries loaded now; built once per set of them (scipy's own
    OpenBLAS is loaded with scipy.linalg, numba loads it with the kernel), ~20-40 ms a scan."""
    from threadpoolctl import ThreadpoolController
    key = "scipy.linalg" in sys.modules
    ctl = _BLAS_STATE["controllers"].get(key)
    if ctl is None:
        ctl = _BLAS_STATE["controllers"][key] = ThreadpoolController()
    return ctl


_ONE_BLAS_THREAD = Held(lambda: _blas_controller().limit(limits=1, user_api="blas"),
                        lambda limiter: limiter.restore_original_limits())


def single_threaded_blas():
    """Run the body with every loaded BLAS library on one thread (then restore the caller's setting):
    the analysis's results do not depend on the machine's core count, and are faster for it."""
    return _ONE_BLAS_THREAD.held()


def summarize(signals, scenario_data: Mapping, cache: Optional[Dict[tuple, Any]] = None) -> Dict[str, Any]:
    """Summary numbers of one run (the ``summary.json`` content, docs/contract.md).

    Parameters
    ----------
    signals : Signals
        The logged run; needs the signals the registered metrics read (``metrics.needed_signals()``)
        and ``meta['t_steady_start']`` (s).
    scenario_data : mapping
        The resolved nested scenario: name, controller.kind,
        controller.position_scale (s_x), controller.force_scale (beta),
        platform.velocity (m/s), the surface section (surface.kind and the keys its kind needs),
        analysis.min_peak_frequency (Hz, default 0.1).
    cache : dict, optional
        The Run's cache of shared intermediate results (``("linear",)``: run_bandwidths, ``("profile",)``:
        blocks.envelope.run_profile, keyed as the Run computes them): api.run passes one, filled ahead
        with what it computed while the simulation ran, and reads back what the metrics computed
        (the profile surface.npz writes).

    Returns
    -------
    dict, nested (``summary["master"]["position"]["peak_frequency_hz"]``): one entry per metric
    registered in :mod:`hapamp_sim.results.metrics` (except its run metadata, which api.run fills), computed
    from a :class:`Run`, in declaration order. The keys, units and meanings are the registry's; the summary
    key table of docs/contract.md is generated from it.

    Raises
    ------
    SimulationError
        No steady window (t_steady_start missing or NaN: the platform never
        started), a window shorter than 2 surface periods or 8 samples, or
        missing signals.
    ScenarioError
        A needed scenario key is missing.
    """
    name = _get(scenario_data, "name")
    kind = _get(scenario_data, "controller.kind")
    s_x = float(_get(scenario_data, "controller.position_scale"))
    beta = float(_get(scenario_data, "controller.force_scale"))
    v = float(_get(scenario_data, "platform.velocity"))
    surface_kind = str(_get(scenario_data, "surface.kind"))
    fmin = float(_get(scenario_data, "analysis.min_peak_frequency", 0.1))
    # the surface's characteristic frequency v / period (sinusoid: v / lambda); NaN when it has none (flat)
    surf = surface_params(scenario_data)
    f_surf = surface.temporal_frequency(surf, v)
    textured = math.isfinite(f_surf)

    t_start = signals.meta.get("t_steady_start")
    if t_start is None or not isinstance(t_start, (int, float)) or not math.isfinite(t_start):
        raise SimulationError(
            f"scenario {name!r}: no steady window to analyse (t_steady_start = {t_start!r}); "
            "the platform never started, so contact was probably never made")
    if t_start > signals.t[-1]:
        raise SimulationError(
            f"scenario {name!r}: the steady window starts at {t_start:.6g} s, after the run ends "
            f"({signals.t[-1]:.6g} s); lengthen duration")
    from . import metrics

    _require(signals, *metrics.needed_signals())  # those the registered metrics read
    w = signals.window(t_start)
    n = len(w)
    duration = float(w.t[-1] - w.t[0]) if n > 1 else 0.0
    if n < MIN_WINDOW_SAMPLES:
        raise SimulationError(
            f"scenario {name!r}: the steady window from {t_start:.6g} s holds {n} samples; "
            f"at least {MIN_WINDOW_SAMPLES} are needed")
    if textured and duration * f_surf < MIN_SURFACE_PERIODS:
        raise SimulationError(
            f"scenario {name!r}: the steady window ({duration:.4g} s from {t_start:.6g} s) holds "
            f"{duration * f_surf:.3g} surface periods at {f_surf:.4g} Hz; at least "
            f"{MIN_SURFACE_PERIODS:g} are needed (lengthen duration or shorten analysis.settle_time)")
    fs = sample_rate(w.t)

    run = Run(signals, w, scenario_data, name=name, kind=kind, surface_kind=surface_kind, s_x=s_x, beta=beta,
              v=v, surface=surf, fmin=fmin, textured=textured, f_surf=f_surf, window_start=float(w.t[0]),
              duration=duration, n=n, fs=fs)
    if cache is not None:
        run._cache = cache
    out: Dict[str, Any] = {}
    with single_threaded_blas():  # results independent of the core count (see single_threaded_blas)
        for m in metrics.registered():
            if not m.run_meta:  # run metadata (wall_time_s, engine) is api.run's to fill
                metrics.put(out, m.key, m.compute(run))
    return out


# --------------------------------------------------------------------------- helpers

def to_jsonable(obj: Any) -> Any:
    """Copy of a nested summary that ``json.dumps(allow_nan=False)`` accepts.

    NaN and infinities become None (JSON null); NumPy scalars and arrays
    become Python numbers and lists; tuples become lists.
    """
    if isinstance(obj, Mapping):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        f = float(obj)
        return f if math.isfinite(f) else None
    return obj
