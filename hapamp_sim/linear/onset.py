"""The chatter onset as a growth rate: the linear loop's least-stable mode against its envelope in a simulation.

Linear: the mode of the loop (contact or approach operating point) with the largest |z| other than the neutral
ones; growth rate sigma = ln|z| / T (1/s, > 0 unstable) and frequency f = |arg z| / (2 pi T) (Hz).
Simulation: a logged signal band-passed around f (4th-order Butterworth, zero phase), its envelope
e(t) (each half cycle's peak), and sigma_sim = the least-squares slope of ln e(t) over a window (1/s) where the oscillation neither
starts from the initial transient nor has reached its limit cycle (current saturation, contact).
A run that keeps the tip in the air (replica.initial_gap = 1 cm: the SBC holds the tip ~4 mm above the
surface, it never touches) shows the approach loop's mode for as long as the run lasts.
"""
from __future__ import annotations

import numpy as np

AIRBORNE = {"replica.initial_gap": 0.01, "duration": 7.0}
#: the chatter mode is the oscillatory one (~90 Hz); below the onset a slow real mode can be the least stable
CHATTER_MIN_HZ = 20.0


def least_stable_mode(loop, min_hz: float = 0.0) -> dict:
    """{'growth_rate_per_s', 'frequency_hz', 'eigenvalue'} of the loop's least stable non-neutral mode among
    those at or above min_hz (Hz; e.g. 20 for the chatter mode when a slow real mode is the least stable)."""
    from .analysis import neutral_and_other
    _, other = neutral_and_other(loop)
    other = other[np.abs(np.angle(other)) / (2 * np.pi * loop.dt) >= min_hz]
    z = other[int(np.argmax(np.abs(other)))]
    return {"growth_rate_per_s": float(np.log(abs(z)) / loop.dt),
            "frequency_hz": float(abs(np.angle(z)) / (2 * np.pi * loop.dt)), "eigenvalue": complex(z)}


def envelope_growth(t, x, f_hz, window, half_band=0.33):
    """(growth rate 1/s, frequency Hz) of the oscillation near f_hz in x(t) over window = (t0, t1) s:
    band-pass f (1 -+ half_band), the envelope as each half cycle's peak |y| (a parabola through the
    samples about it), the slope of its log; frequency from the zero crossings. (Not a Hilbert envelope: its
    1/t kernel carries a growing signal's end into the whole record.)"""
    from scipy.signal import butter, sosfiltfilt
    t = np.asarray(t, dtype=float)
    dt = t[1] - t[0]
    sos = butter(4, [f_hz * (1 - half_band), f_hz * (1 + half_band)], btype="band", fs=1 / dt, output="sos")
    y = sosfiltfilt(sos, np.asarray(x, dtype=float))
    m = np.flatnonzero((t >= window[0]) & (t <= window[1]))
    ym, tm = y[m], t[m]
    a = np.abs(ym)
    i = np.flatnonzero((a[1:-1] >= a[:-2]) & (a[1:-1] > a[2:])) + 1  # local maxima of |y|: one a half cycle
    if i.size < 4:
        raise ValueError(f"fewer than 4 half cycles near {f_hz} Hz in {window}")
    den = a[i - 1] - 2 * a[i] + a[i + 1]
    off = np.where(den != 0, 0.5 * (a[i - 1] - a[i + 1]) / np.where(den != 0, den, 1.0), 0.0)
    peak = a[i] - 0.25 * (a[i - 1] - a[i + 1]) * off
    rate = float(np.polyfit(tm[i] + off * dt, np.log(peak), 1)[0])
    zc = np.flatnonzero(np.diff(np.sign(ym)) != 0)
    freq = float((len(zc) - 1) / 2 / (tm[zc[-1]] - tm[zc[0]]))
    return rate, freq


def saturation_free_window(t, x, f_hz, t0=0.02, t_max=None, span=30.0, ceiling=0.25):
    """(t0, t1) for envelope_growth: from t0 (two cycles: the band-pass's own transient) until the envelope
    (its peak over each cycle) first leaves [ref / span, min(span ref, ceiling * the largest after t0)]
    (ref: its value at t0; the ceiling only where the record grows past ref / ceiling): a decaying mode meets the quantisation's noise floor, a growing one its limit
    cycle (the current limit, ~2 A here, where it stops growing); at most t_max (the run's end - 0.1 s)."""
    from scipy.signal import butter, sosfiltfilt
    t = np.asarray(t, dtype=float)
    t_max = t[-1] - 0.1 if t_max is None else t_max
    dt = t[1] - t[0]
    sos = butter(4, [f_hz * 0.67, f_hz * 1.33], btype="band", fs=1 / dt, output="sos")
    a = np.abs(sosfiltfilt(sos, np.asarray(x, dtype=float)))
    k = int(round(1.0 / (f_hz * dt)))  # one period's samples: the running peak over a cycle
    m0 = int(np.searchsorted(t, t0))
    ref = a[m0:m0 + k].max()
    amax = a[m0:].max()
    # a record that grows past ref / ceiling has a limit cycle: stop at ceiling times it; else at span ref
    hi = min(span * ref, ceiling * amax) if amax > ref / ceiling else span * ref
    for j in range(m0 + k, int(np.searchsorted(t, t_max)) - k, k):
        e = a[j:j + k].max()
        if e > hi or e < ref / span:
            return t0, float(t[j])
    return t0, float(t_max)
