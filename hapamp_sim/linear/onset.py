"""The chatter onset as a growth rate: the linear loop's least-stable mode against its envelope in a simulation.

Linear: the mode of the loop (contact or approach operating point) with the largest |z| other than the neutral
ones; growth rate sigma = ln|z| / T (1/s, > 0 unstable) and frequency f = |arg z| / (2 pi T) (Hz).
Simulation: a logged signal band-passed around f (4th-order Butterworth, zero phase), its Hilbert envelope
e(t), and sigma_sim = the least-squares slope of ln e(t) over a window (1/s) where the oscillation neither
starts from the initial transient nor has reached its limit cycle (current saturation, contact).
A run that keeps the tip in the air (replica.initial_gap = 1 cm: the SBC holds the tip ~4 mm above the
surface, it never touches) shows the approach loop's mode for as long as the run lasts.
"""
from __future__ import annotations

import numpy as np

AIRBORNE = {"replica.initial_gap": 0.01, "duration": 7.0}


def least_stable_mode(loop) -> dict:
    """{'growth_rate_per_s', 'frequency_hz', 'eigenvalue'} of the loop's least stable non-neutral mode."""
    from .analysis import neutral_and_other
    _, other = neutral_and_other(loop)
    z = other[int(np.argmax(np.abs(other)))]
    return {"growth_rate_per_s": float(np.log(abs(z)) / loop.dt),
            "frequency_hz": float(abs(np.angle(z)) / (2 * np.pi * loop.dt)), "eigenvalue": complex(z)}


def envelope_growth(t, x, f_hz, window, half_band=0.33):
    """(growth rate 1/s, frequency Hz) of the oscillation near f_hz in x(t) over window = (t0, t1) s:
    band-pass f (1 -+ half_band), Hilbert envelope, slope of its log; frequency from the zero crossings."""
    from scipy.signal import butter, hilbert, sosfiltfilt
    t = np.asarray(t, dtype=float)
    dt = t[1] - t[0]
    sos = butter(4, [f_hz * (1 - half_band), f_hz * (1 + half_band)], btype="band", fs=1 / dt, output="sos")
    y = sosfiltfilt(sos, np.asarray(x, dtype=float))
    env = np.abs(hilbert(y))
    m = (t >= window[0]) & (t <= window[1])
    rate = float(np.polyfit(t[m], np.log(env[m]), 1)[0])
    ym, tm = y[m], t[m]
    zc = np.flatnonzero(np.diff(np.sign(ym)) != 0)
    freq = float((len(zc) - 1) / 2 / (tm[zc[-1]] - tm[zc[0]]))
    return rate, freq


def saturation_free_window(t, x, f_hz, t0=0.1, t_max=None, step=0.25, drop=0.5):
    """(t0, t1): from t0 to where the envelope's log slope per `step` s first falls below `drop` times the
    first step's (the limit cycle reached); for a decaying or slowly growing mode, the whole run."""
    t = np.asarray(t, dtype=float)
    t_max = t[-1] - 0.1 if t_max is None else t_max
    first = None
    a = t0
    while a + step <= t_max:
        r, _ = envelope_growth(t, x, f_hz, (a, a + step))
        if first is None:
            first = r
        elif first > 1.0 and r < drop * first:
            return t0, a
        a += step
    return t0, a
