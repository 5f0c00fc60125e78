"""The felt signals of a run for playback on a device (`hapamp export RUN_DIR --out FILE.csv|FILE.wav`).

Felt signals: the master's true position x_m (m) and the force the hand feels, f_h (N, the operator's force on
the master, +x push; the master pushes back with f_m_true = -f_h).

- CSV (`t_s,x_m_m,f_h_N`): the logged samples as they are (the log's rate, 1 / (control_period decimation)),
  full float64 precision (repr).
- WAV (IEEE float32, two channels: x_m, f_h): each channel with its mean removed and divided by its largest
  magnitude (peak 1: the scales are printed and returned), resampled from the log's rate f_log to the audio
  rate f_a by scipy.signal.resample_poly with up / down = f_a / f_log as the nearest fraction of denominator at
  most MAX_DENOMINATOR: a polyphase FIR, scipy's Kaiser-windowed (beta 5) low-pass at min(f_log, f_a) / 2, unit
  gain at DC. The file's rate is f_a rounded to whole Hz; the true rate is f_log up / down (its relative error is
  printed, below 1e-4 for the control periods the schema admits at the default 44.1 kHz).
"""
from __future__ import annotations

from fractions import Fraction
from pathlib import Path
from typing import Dict, Tuple

import numpy as np

#: The largest denominator of the resampling ratio up / down (the FIR's length grows with max(up, down)).
MAX_DENOMINATOR = 1000
#: The audio rate (Hz) by default, and the bounds --rate takes.
DEFAULT_RATE = 44100.0
MIN_RATE, MAX_RATE = 1000.0, 192000.0


def felt(signals) -> Tuple[np.ndarray, Dict[str, np.ndarray]]:
    """(t (s), {"x_m_m": x_m, "f_h_N": f_h}) of a run's Signals."""
    return np.asarray(signals.t), {"x_m_m": np.asarray(signals["x_m"]), "f_h_N": np.asarray(signals["f_h"])}


def write_csv(signals, path) -> Path:
    """The felt signals at the log's rate as CSV (t_s,x_m_m,f_h_N), through a temporary file."""
    from .runfolder import write_atomic
    t, cols = felt(signals)
    lines = ["t_s,x_m_m,f_h_N"]
    lines += [f"{a!r},{b!r},{c!r}" for a, b, c in zip(t.tolist(), cols["x_m_m"].tolist(), cols["f_h_N"].tolist())]
    return write_atomic(Path(path), "\n".join(lines) + "\n")


def resampling(log_rate: float, rate: float) -> Tuple[int, int, float]:
    """(up, down, the true output rate in Hz) of resample_poly from log_rate to about rate."""
    fr = Fraction(rate / log_rate).limit_denominator(MAX_DENOMINATOR)
    if fr.numerator == 0:
        fr = Fraction(1, MAX_DENOMINATOR)
    return fr.numerator, fr.denominator, log_rate * fr.numerator / fr.denominator


def write_wav(signals, path, rate: float = DEFAULT_RATE) -> dict:
    """The felt signals as a two-channel float32 WAV at about `rate` Hz (module docstring); returns
    {"rate_hz", "true_rate_hz", "up", "down", "x_m_full_scale_m", "f_h_full_scale_N", "x_m_mean_m",
    "f_h_mean_N"}."""
    from scipy.io import wavfile
    from scipy.signal import resample_poly

    from .runfolder import write_atomic
    t, cols = felt(signals)
    log_rate = 1.0 / float(signals.sample_period)
    up, down, true_rate = resampling(log_rate, rate)
    out, info = [], {"rate_hz": int(round(rate)), "true_rate_hz": true_rate, "up": up, "down": down}
    for name, short, unit in (("x_m_m", "x_m", "m"), ("f_h_N", "f_h", "N")):
        y = cols[name] - float(np.mean(cols[name]))
        y = resample_poly(y, up, down) if (up, down) != (1, 1) else y
        peak = float(np.max(np.abs(y))) or 1.0
        out.append((y / peak).astype(np.float32))
        info[f"{short}_full_scale_{unit}"] = peak
        info[f"{short}_mean_{unit}"] = float(np.mean(cols[name]))
    data = np.column_stack(out)

    def fill(tmp):
        wavfile.write(str(tmp), info["rate_hz"], data)
    write_atomic(Path(path), fill)
    return info


def rate_error(info: dict) -> float:
    """Relative error of the WAV header's whole-Hz rate against the true rate."""
    return abs(info["rate_hz"] - info["true_rate_hz"]) / info["true_rate_hz"]
