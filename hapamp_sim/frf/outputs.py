"""`hapamp frf`'s folder (spec section 9; docs/transparency.md):

    DIR/
      scenario.yaml                    the resolved scenario given (its excitation keys as used)
      operator_experiment.yaml         the resolved scenario of each experiment (`hapamp run` reproduces it)
      environment_experiment.yaml
      versions.json
      frf.json                         per-line arrays (spec keys and more, below); NaN written as null
      frf.npz                          the same arrays, complex where complex, and dense_* (the prediction on a
                                       400-point log grid)
      figures/hybrid.png               Bode of h11, h12, h21, h22: identified (dots; hollow = a bad bin) and
                                       predicted (line, the dense grid)
      figures/felt_impedance.png       |Z_t| and its phase against the ideal (beta / s_x) Z_e, identified and
                                       predicted; |Z_t / ideal| with the +-3 dB band; Llewellyn's margin
      .hapamp-run                      the marker (kind "frf"), written last
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ..results.runfolder import FIGURES, MARKER, Layout

FRF = Layout("frf folder", frozenset({MARKER, "scenario.yaml", "operator_experiment.yaml",
                                      "environment_experiment.yaml", "versions.json", "frf.json", "frf.npz"}),
             frozenset({"hybrid.png", "felt_impedance.png"}), (MARKER, "scenario.yaml", "frf.json", "frf.npz"),
             kind="frf")

NAMES = (("h11", 0, 0), ("h12", 0, 1), ("h21", 1, 0), ("h22", 1, 1))
UNITS = {"h11": "N s/m", "h12": "-", "h21": "-", "h22": "m/(N s)"}


def _l(a):
    return [None if not math.isfinite(float(x)) else float(x) for x in np.asarray(a, dtype=float)]


def _c(z):
    return {"re": _l(np.real(z)), "im": _l(np.imag(z))}


def band(f, ok):
    """[lowest, highest] frequency of the longest run of consecutive True in ok (None when none)."""
    best, cur = None, None
    for i, v in enumerate(ok):
        if v:
            cur = (cur[0], i) if cur else (i, i)
            if best is None or cur[1] - cur[0] > best[1] - best[0]:
                best = cur
        else:
            cur = None
    return None if best is None else [float(f[best[0]]), float(f[best[1]])]


def _min(margin, f, mask):
    m = np.where(mask & np.isfinite(margin), margin, np.inf)
    if not np.isfinite(m).any():
        return {"value": None, "frequency_hz": None}
    i = int(np.argmin(m))
    return {"value": float(margin[i]), "frequency_hz": float(f[i])}


def frf_doc(r) -> dict:
    """frf.json's content from an experiment.FrfResult."""
    f = r.frequency_hz
    doc = {"frequency_hz": _l(f)}
    for n, i, j in NAMES:
        doc[n] = _c(r.H[:, i, j])
    doc["coherence"] = {k: _l(v) for k, v in r.coherence.items()}
    worst = np.maximum(r.distortion_db["operator"], r.distortion_db["environment"])
    doc["distortion_db"] = _l(worst)
    doc["distortion_db_per_experiment"] = {k: _l(v) for k, v in r.distortion_db.items()}
    doc["llewellyn_margin"] = _l(r.margin)
    from .estimate import llewellyn
    _, holds = llewellyn(r.H)
    _, holds_p = llewellyn(r.H_pred)
    doc["llewellyn_holds"] = [bool(x) for x in holds]
    doc["llewellyn_min"] = _min(r.margin, f, r.good)
    doc["llewellyn_min_all_bins"] = _min(r.margin, f, np.ones(len(f), bool))
    doc["good"] = [bool(x) for x in r.good]
    doc["bad_bins"] = {"low_coherence": [bool(x) for x in ((r.coherence["operator"] < 0.99)
                                                          | (r.coherence["environment"] < 0.99))],
                       "high_distortion": [bool(x) for x in (worst >= -40.0)]}
    doc["z_t"] = _c(r.z_t)
    doc["z_t_ideal"] = _c(r.z_t_ideal)
    doc["z_e"] = _c(r.z_e)
    ratio_db = 20 * np.log10(np.abs(r.z_t / r.z_t_ideal))
    doc["transparency_db"] = _l(ratio_db)
    doc["transparent_band_hz"] = band(f, r.good & (np.abs(ratio_db) <= 3.0))
    doc["llewellyn_band_hz"] = band(f, r.good & holds)
    doc["prediction"] = {n: _c(r.H_pred[:, i, j]) for n, i, j in NAMES}
    doc["prediction"].update({"z_t": _c(r.z_t_pred), "z_t_ideal": _c(r.z_t_ideal_pred), "z_e": _c(r.z_e_pred),
                              "llewellyn_margin": _l(r.margin_pred), "llewellyn_holds": [bool(x) for x in holds_p],
                              "llewellyn_min": _min(r.margin_pred, f, np.ones(len(f), bool))})
    doc["units"] = dict(UNITS, frequency_hz="Hz", z_t="N s/m", z_e="N s/m", llewellyn_margin="-",
                        distortion_db="dB")
    doc["conventions"] = ("[F_h; -V_e] = H [V_h; F_e]; V_h = dx_m/dt, F_h = f_h (operator force on the master), "
                          "V_e = dx_r/dt (tip-equivalent, + toward the surface), F_e = f_r_true; "
                          "margin = (2 Re h11 Re h22 - Re(h12 h21) - |h12 h21|) / |h12 h21|")
    meta = {k: v for k, v in r.meta.items() if k != "scenarios"}
    doc["experiment"] = meta
    doc["thresholds"] = {"min_coherence": 0.99, "max_distortion_db": -40.0}
    return doc


def save_npz(r, path) -> None:
    arrays = {"frequency_hz": r.frequency_hz, "H": r.H, "H_pred": r.H_pred, "z_t": r.z_t, "z_t_pred": r.z_t_pred,
              "z_t_ideal": r.z_t_ideal, "z_t_ideal_pred": r.z_t_ideal_pred, "z_e": r.z_e, "z_e_pred": r.z_e_pred,
              "llewellyn_margin": r.margin, "llewellyn_margin_pred": r.margin_pred, "good": r.good}
    for k, v in r.coherence.items():
        arrays[f"coherence_{k}"] = v
    for k, v in r.distortion_db.items():
        arrays[f"distortion_db_{k}"] = v
    for k, v in r.dense.items():
        arrays[f"dense_{k}"] = v
    np.savez_compressed(path, **arrays)


def _bode(ax_m, ax_p, f, z, fd, zp, good, label, unit):
    """Identified dots at the lines f (hollow red where bad), the prediction zp on the dense grid fd."""
    ax_m.loglog(fd, np.abs(zp), "-", color="C0", label="predicted (linear model)")
    ax_m.loglog(f[good], np.abs(z[good]), "o", color="C1", ms=4, label="identified")
    ax_m.loglog(f[~good], np.abs(z[~good]), "o", mfc="none", color="C3", ms=5, label="identified, bad bin")
    ax_m.set_ylabel(f"|{label}| ({unit})")
    ax_p.semilogx(fd, np.angle(zp, deg=True), "-", color="C0", lw=0.8)
    ax_p.semilogx(f[good], np.angle(z[good], deg=True), "o", color="C1", ms=4)
    ax_p.semilogx(f[~good], np.angle(z[~good], deg=True), "o", mfc="none", color="C3", ms=5)
    ax_p.set_ylabel("phase (deg)")
    ax_p.set_xlabel("frequency (Hz)")


def figures(r, folder, title: str = "") -> None:
    """figures/hybrid.png and figures/felt_impedance.png; title: the run's line (labels.title: the scenario's
    name and its changes), first in each figure's title."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    f, good, dn = r.frequency_hz, r.good, r.dense
    fd = dn["frequency_hz"]
    fig, axes = plt.subplots(4, 2, figsize=(11, 11), sharex=True)
    for k, (n, i, j) in enumerate(NAMES):
        col, row = k % 2, 2 * (k // 2)
        _bode(axes[row, col], axes[row + 1, col], f, r.H[:, i, j], fd, dn["H"][:, i, j], good, n, UNITS[n])
    axes[0, 0].legend(fontsize=8)
    fig.suptitle((title + "\n" if title else "") + "hybrid matrix [F_h; -V_e] = H [V_h; F_e] "
                 "(bad bin: coherence < 0.99 or distortion >= -40 dB)", fontsize=10)
    fig.tight_layout()
    fig.savefig(Path(folder) / "hybrid.png", dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(4, 1, figsize=(8, 12), sharex=True)
    _bode(ax[0], ax[1], f, r.z_t, fd, dn["z_t"], good, "Z_t", "N s/m")
    ax[0].loglog(fd, np.abs(dn["z_t_ideal"]), "--", color="k", label="ideal (beta / s_x) Z_e")
    ax[1].semilogx(fd, np.angle(dn["z_t_ideal"], deg=True), "--", color="k")
    ax[0].legend(fontsize=8)
    ratio, ratio_p = 20 * np.log10(np.abs(r.z_t / r.z_t_ideal)), 20 * np.log10(np.abs(dn["z_t"] / dn["z_t_ideal"]))
    ax[2].semilogx(fd, ratio_p, "-", color="C0")
    ax[2].semilogx(f[good], ratio[good], "o", color="C1", ms=4)
    ax[2].semilogx(f[~good], ratio[~good], "o", mfc="none", color="C3", ms=5)
    ax[2].axhspan(-3, 3, color="0.9", label="+-3 dB: transparent")
    ax[2].set_ylabel("|Z_t / ideal| (dB)")
    ax[2].legend(fontsize=8, loc="best")
    ax[3].semilogx(fd, dn["margin"], "-", color="C0")
    ax[3].semilogx(f[good], r.margin[good], "o", color="C1", ms=4)
    ax[3].semilogx(f[~good], r.margin[~good], "o", mfc="none", color="C3", ms=5)
    ax[3].axhline(0, color="k", lw=0.8)
    ax[3].set_ylabel("Llewellyn margin eta - 1")
    ax[3].set_xlabel("frequency (Hz)")
    ax[3].set_ylabel("Llewellyn margin eta - 1 (-)")
    fig.suptitle((title + "\n" if title else "") + "felt impedance Z_t against the ideal (beta / s_x) Z_e, "
                 "and Llewellyn's margin (> 0: absolutely stable)", fontsize=10)
    fig.tight_layout()
    fig.savefig(Path(folder) / "felt_impedance.png", dpi=110)
    plt.close(fig)


def write_frf(out, scenario, overwrite=False, **options):
    """Run both experiments and write the folder atomically; returns (path, frf.json content)."""
    from ..results import runfolder
    from ..linear.outputs import versions
    from . import experiment
    out = Path(out).absolute()
    runfolder.check_target(out, overwrite, FRF)
    r = experiment.run(scenario, **options)
    doc = frf_doc(r)
    op, env = r.meta["scenarios"]

    def fill(tmp: Path) -> None:
        (tmp / "scenario.yaml").write_text(scenario.to_yaml())
        (tmp / "operator_experiment.yaml").write_text(op.to_yaml())
        (tmp / "environment_experiment.yaml").write_text(env.to_yaml())
        (tmp / "versions.json").write_text(json.dumps(versions(), indent=2) + "\n")
        (tmp / "frf.json").write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n")
        save_npz(r, tmp / "frf.npz")
        (tmp / FIGURES).mkdir()
        from ..results import labels
        figures(r, tmp / FIGURES, labels.title("hapamp frf", scenario.name, scenario["controller.kind"],
                                                labels.describe(labels.changes(scenario))))

    return runfolder.publish(out, fill, overwrite, FRF), doc


def _band_text(b, none: str) -> str:
    """A band [lo, hi] (Hz) as '0.5 to 40 Hz'; for None, 'none' and why (none: the condition no bin met)."""
    return f"none ({none})" if b is None else f"{b[0]:.3g} to {b[1]:.3g} Hz"


def summary_lines(doc):
    """The console lines of `hapamp frf`: numbers to 3 significant digits with their units, a word for none."""
    lm = doc["llewellyn_min"]
    good = sum(doc["good"])
    at = ("no good bin" if lm["value"] is None
          else f"{lm['value']:.3g} at {lm['frequency_hz']:.3g} Hz")
    transparent = _band_text(doc["transparent_band_hz"], "no good bin within 3 dB")
    holds = _band_text(doc["llewellyn_band_hz"], "at no good bin")
    return [f"lines: {len(doc['frequency_hz'])} ({good} good: coherence >= 0.99, distortion < -40 dB)",
            f"transparent (|Z_t / ideal| within 3 dB, good bins): {transparent}",
            f"Llewellyn holds (good bins): {holds}; min margin (eta - 1) {at}",
            f"wall time: {doc['experiment']['wall_time_s']['total']:.3g} s"]
