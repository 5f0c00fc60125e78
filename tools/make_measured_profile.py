"""Write scenarios/surfaces/measured_trace.csv: a measured-looking stylus trace of the paper's surface 1.

What a profilometer would return from a machined surface 1 (the library's `measured_profile.yaml`):
- the intended sinusoid, amplitude 0.3 mm, wavelength 10 mm;
- form error: a bow of 20 um over the trace (a parabola) and a tilt of 1e-4 (fixturing), which the
  felt-profile analysis removes as a trend;
- machining roughness: Gaussian, 1 um rms, spectrum flat between 0.2 mm and 2 mm wavelengths (a plain
  random-phase FFT synthesis, independent of the `random` kind's generator, so the two are not checked
  against the same code);
- a scratch: a V-groove 60 um wide and 8 um deep at 40 mm along the travel;
- instrument noise: 20 nm rms white, and heights rounded to 1 nm (the instrument's resolution).

Sampled every 5 um from -20 mm to 130 mm along the travel (the 20 s run at 5 mm/s travels under
100 mm; the rest covers the margins the hfield and drawings show). Deterministic (seed 2026):
rerunning rewrites the same bytes.

    python tools/make_measured_profile.py [OUT]
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

SEED = 2026
DX = 5e-6  # m, stylus sampling step
X0, X1 = -20e-3, 130e-3  # m, along the travel


def trace(seed: int = SEED):
    """(x, z) in m of the measured-looking trace."""
    rng = np.random.default_rng(seed)
    n = int(round((X1 - X0) / DX)) + 1
    x = X0 + DX * np.arange(n)
    z = 0.3e-3 * np.sin(2.0 * np.pi * x / 10e-3)
    mid, half = 0.5 * (X0 + X1), 0.5 * (X1 - X0)
    z += 20e-6 * ((x - mid) / half) ** 2 + 1e-4 * (x - X0)
    # roughness: random phases, flat amplitude spectrum between the two wavelengths
    q = np.fft.rfftfreq(n, DX)  # cycles/m
    band = (q >= 1.0 / 2e-3) & (q <= 1.0 / 0.2e-3)
    spec = np.zeros(q.size, dtype=complex)
    spec[band] = np.exp(2j * np.pi * rng.random(band.sum()))
    rough = np.fft.irfft(spec, n)
    z += 1e-6 * rough / np.sqrt(np.mean(rough ** 2))
    # scratch: V-groove, width 60 um, depth 8 um, centred 40 mm along the travel
    z -= 8e-6 * np.clip(1.0 - np.abs(x - 40e-3) / 30e-6, 0.0, None)
    z += 20e-9 * rng.standard_normal(n)
    return x, np.round(z / 1e-9) * 1e-9


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    out = Path(argv[0]) if argv else Path(__file__).resolve().parents[1] / "scenarios/surfaces/measured_trace.csv"
    x, z = trace()
    tmp = out.with_suffix(".tmp")
    with open(tmp, "w") as fh:
        fh.write("x_m,z_m\n")
        for xi, zi in zip(x, z):
            fh.write(f"{xi:.9g},{zi:.9g}\n")
    tmp.replace(out)
    print(f"{out}: {x.size} samples, {x[0]:g} to {x[-1]:g} m")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
