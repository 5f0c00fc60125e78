"""The vibration tip friction and the tip's lateral compliance bring to Fig. 11's force response (issue 29).

    python tools/friction_figure.py [--out docs/img/fig11_friction_vibration.png]

Runs scenarios/paper/sbc_surface1.yaml three times (20 s, analytic route): the ideal rig; Coulomb tip friction
mu = 0.3 (rigid arm); and scenarios/effects/sbc_surface1_stick_slip.yaml's tip (mu_k 0.3, mu_s 0.4 on a Stribeck
curve, v_S = 5 mm/s, the arm's bending along the travel, 1.7e5 N/m and 5.4 N s/m). Panels: (a) Fig. 11b, f_m and
-beta f_r over two surface periods; (b) 60 ms of the RFOB's f_r and the true normal force; (c) the spectra of f_r
and f_m (Hann, whole window). Prints the high-pass (> 50 Hz) rms of f_r, f_m, f_contact, f_h and x_m of each run.
"""
from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
RUNS = (("ideal rig", ROOT / "scenarios/paper/sbc_surface1.yaml", {}),
        ("Coulomb mu = 0.3, rigid arm", ROOT / "scenarios/effects/sbc_surface1_friction.yaml", {}),
        ("Stribeck + lateral compliance", ROOT / "scenarios/effects/sbc_surface1_stick_slip.yaml", {}))


def high_pass_rms(x, n=57):
    """rms of x less its n-sample moving mean (n = 57 samples at 2.86 kHz: about 50 Hz)."""
    hp = x - np.convolve(x, np.ones(n) / n, mode="same")
    return float(hp[n:-n].std())


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=str(ROOT / "docs/img/fig11_friction_vibration.png"))
    args = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import hapamp_sim as hs
    res = []
    for label, path, over in RUNS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            r = hs.run(hs.load_scenario(path, overrides=over or None), figures=False)
        res.append((label, r))
        s = r.signals
        w = s.t >= r.summary["window_start"]
        print(f"{label}: high-pass rms f_r {high_pass_rms(s['f_r'][w]):.2e} N, f_m {high_pass_rms(s['f_m'][w]):.2e} N, "
              f"f_contact {high_pass_rms(s['f_contact'][w]):.2e} N, f_h {high_pass_rms(s['f_h'][w]):.2e} N, "
              f"x_m {high_pass_rms(s['x_m'][w]):.2e} m; force scale "
              f"{r.summary['force_scale_realized']:.4f}, phase {r.summary['force_phase_deg']:.2f} deg")
    fig, ax = plt.subplots(3, 1, figsize=(9, 10))
    beta = 3.0
    colours = ("k", "tab:blue", "tab:red")
    for (label, r), c in reversed(list(zip(res, colours))):  # the ideal rig drawn last, on top
        s = r.signals
        t = s.t
        t0 = r.summary["window_start"]
        w = (t >= t0) & (t < t0 + 4.0)
        if c != "tab:blue":
            ax[0].plot(t[w], s["f_m"][w], color=c, lw=0.6, label=f"f_m, {label}")
            ax[0].plot(t[w], -beta * s["f_r"][w], color="tab:orange" if c == "tab:red" else "0.6", lw=0.8,
                       ls="--", label=f"-beta f_r, {label}")
        z = (t >= t0 + 1.0) & (t < t0 + 1.06)
        ax[1].plot(t[z] * 1e3, s["f_r"][z], color=c, lw=1.0, label=f"f_r (RFOB), {label}")
        ax[1].plot(t[z] * 1e3, s["f_contact"][z], color=c, lw=0.6, ls=":", label=f"f_contact (truth), {label}")
        win = t >= t0
        x = s["f_r"][win] - np.polyval(np.polyfit(t[win], s["f_r"][win], 1), t[win])
        spec = np.abs(np.fft.rfft(x * np.hanning(x.size))) * 2 / np.hanning(x.size).sum()
        f = np.fft.rfftfreq(x.size, t[1] - t[0])
        ax[2].loglog(f[1:], spec[1:], color=c, lw=0.7, label=f"f_r, {label}")
    ax[0].set(xlabel="t (s)", ylabel="force (N)", title="(a) Fig. 11b: master force and scaled replica force")
    ax[1].set(xlabel="t (ms)", ylabel="force (N)", title="(b) 60 ms: the RFOB's f_r and the true normal force")
    ax[2].set(xlabel="frequency (Hz)", ylabel="|F_r| (N)", title="(c) spectrum of f_r over the window",
              ylim=(1e-7, 1.0))
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
