"""Where the mujoco contact route stops being faithful: its tip trajectory against the analytic route's.

    python tools/route_limits.py [paper|resolution|wavelength|height|size|force|all]

Every case is the paper's SBC scenario (surface 1 unless changed), the platform started at 0.5 s, the
window from 1.5 s, run on both routes. Printed per case (markdown rows; um unless said):
- offset: mean of x_r(analytic) - x_r(mujoco) over the window; F/k: the analytic compliance at the
  window's mean contact force (the offset the two contact laws predict, MuJoCo's own being sub-nm);
- ripple: max |diff - offset| (what is not a constant offset: faceting, dynamics);
- facet: the faceting bound dx^2 max|h''| / 8 of the piecewise-linear hfield;
- amp: |X_mj| / |X_an| - 1 at the surface frequency v / lambda (the felt texture's amplitude error);
- ncon: tip contacts MuJoCo makes with the tip on a crest (1 um into the hfield, beyond its faceting);
- wall: seconds of the mujoco run (this machine; the analytic run's in brackets).
`paper` runs the four paper scenarios for 20 s as the paper does; `force` the contact force's vertex spikes
against dx and solref (docs/contact-routes.md).
"""
from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper"
SHORT = {"platform.start": "time", "platform.start_time": 0.5, "analysis.settle_time": 1.0}
T_WINDOW = 1.5


def _contacts_at_crest(sc) -> int:
    import mujoco

    from hapamp_sim.blocks import model as model_mod
    from hapamp_sim.blocks import surface as surf
    _, m, info = model_mod.build(sc)
    d = mujoco.MjData(m)
    sp = surf.params(sc.data)
    lam = sp.wavelengths[0]
    xp = -0.25 * lam  # crest of A sin(k u) at u = lambda / 4
    h = float(surf.heights(sp, np.array([-xp]))[0])
    d.qpos[info.qadr_p] = xp
    # 1 um into the hfield's own crest (the facets there lie up to dx^2 |h''| / 8 below the true one)
    depth = 1e-6 + sc["contact.hfield_resolution"] ** 2 * surf.curvature_bound(sp) / 8
    d.qpos[info.qadr_r] = math.asin((info.pivot_z - (info.surface_z + h + info.tip_radius - depth)) / info.arm_radius)
    mujoco.mj_forward(m, d)
    return int(d.ncon)


def pair(file="sbc_surface1.yaml", short=True, **over):
    """Both routes of one scenario; returns the measured row (SI units)."""
    import hapamp_sim as hs
    from hapamp_sim import api
    from hapamp_sim.blocks import surface as surf
    from hapamp_sim.dotted import flatten
    from hapamp_sim.results import analysis
    over = {k.replace("__", "."): v for k, v in over.items()}
    base = {**(SHORT if short else {}), **over}
    runs, wall, summ = {}, {}, {}
    for route in ("analytic", "mujoco"):
        sc = hs.load_scenario(PAPER / file, overrides={**base, "contact.model": route})
        t0 = time.perf_counter()
        if short:
            runs[route], _ = api.simulate_scenario(sc)
        else:  # whole runs: their summary too
            res = hs.run(sc)
            runs[route], summ[route] = res.signals, flatten(res.summary)
        wall[route] = time.perf_counter() - t0
    a, m = runs["analytic"], runs["mujoco"]
    if short:
        w = a.t >= T_WINDOW
    else:  # the paper runs: their own window, from the platform's start plus the settle time
        w = a.t >= a.t[np.nonzero(a["x_platform"])[0][0]] + sc["analysis.settle_time"]
    diff = a["x_r"][w] - m["x_r"][w]
    sp = surf.params(sc.data)
    dx = sc["contact.hfield_resolution"]
    curv = surf.curvature_bound(sp)
    fs = analysis.sample_rate(a.t)
    f0 = sc["platform.velocity"] / sp.period if surf.is_textured(sp) else math.nan
    amp = math.nan
    if math.isfinite(f0):
        xa, xm = abs(analysis.dtft(a["x_r"][w], fs, f0)), abs(analysis.dtft(m["x_r"][w], fs, f0))
        amp = xm / xa - 1.0
    return {"offset": diff.mean(), "F/k": a["f_contact"][w].mean() / sc["contact.stiffness"],
            "max": np.abs(diff).max(), "ripple": np.abs(diff - diff.mean()).max(), "facet": dx * dx * curv / 8,
            "amp": amp, "ncon": _contacts_at_crest(sc), "wall": wall["mujoco"], "wall_an": wall["analytic"],
            "f_an": a["f_contact"][w].mean(), "f_mj": m["f_contact"][w].mean(),
            "df_rms": float(np.sqrt(np.mean((a["f_contact"][w] - m["f_contact"][w]) ** 2))),
            "df_max": float(np.abs(a["f_contact"][w] - m["f_contact"][w]).max()),
            "f_mj_min": float(m["f_contact"][w].min()), "f_mj_max": float(m["f_contact"][w].max()),
            "cols": (sc["platform.velocity"] * sc["duration"] + 2 * surf.margin(sp)) / dx,
            "scales": {k: (summ["analytic"][k], summ["mujoco"][k]) for k in summ.get("analytic", {})
                       if k.endswith("scale_realized")}}


def _row(label, r):
    um = 1e6
    return (f"| {label} | {r['offset'] * um:.3f} | {r['F/k'] * um:.3f} | {r['ripple'] * um:.3f} | "
            f"{r['facet'] * um:.3f} | {r['amp'] * 100:+.2f} % | {r['ncon']} | {r['cols']:.0f} | "
            f"{r['wall']:.1f} ({r['wall_an']:.1f}) |")


HEAD = ("| case | offset | F/k | ripple | facet | amp | ncon | samples | wall s |\n"
        "|---|---|---|---|---|---|---|---|---|")


def paper():
    print("| scenario | offset | F/k | max diff | ripple | f_contact an / mj (N) | rms df (N) | scales an / mj |\n"
          "|---|---|---|---|---|---|---|---|")
    for f in ("sbc_surface1.yaml", "sbc_surface2.yaml", "position_surface1.yaml", "force_surface1.yaml"):
        r = pair(f, short=False)
        print(f"| {f[:-5]} | {r['offset'] * 1e6:.3f} | {r['F/k'] * 1e6:.3f} | {r['max'] * 1e6:.3f} | "
              f"{r['ripple'] * 1e6:.3f} | {r['f_an']:.4f} / {r['f_mj']:.4f} | {r['df_rms']:.4f} | "
              + "; ".join(f"{k}: {x:.4f} / {y:.4f}" for k, (x, y) in r["scales"].items()) + " |", flush=True)


def resolution():
    """dx against lambda (surface 2's lambda = 5 mm, A = 0.3 mm): faceting ~ dx^2."""
    print(HEAD)
    for n in (8, 12, 25, 50, 100, 200):
        lam = 5e-3
        print(_row(f"lambda 5 mm, dx = lambda/{n}", pair(duration=3.6, surface__wavelength=lam,
                                                        contact__hfield_resolution=lam / n)), flush=True)


def wavelength():
    """Wavelengths down to the tip radius (0.5 mm); the amplitude kept where the tip can follow
    (R A k^2 = 0.5), dx = 0.1 mm and lambda / 50."""
    print(HEAD)
    R = 0.5e-3
    for lam in (5e-3, 2e-3, 1e-3, 0.5e-3):
        amp = min(0.3e-3, 0.5 * lam * lam / (4 * math.pi ** 2 * R))
        dur = max(3.0, 1.5 + 2 * lam / 5e-3 + 0.1)
        for dx in sorted({min(0.1e-3, lam / 8), lam / 50}, reverse=True):
            print(_row(f"lambda {lam * 1e3:g} mm, A {amp * 1e6:.3g} um, dx {dx * 1e6:.3g} um",
                       pair(duration=dur, surface__wavelength=lam, surface__amplitude=amp,
                            contact__hfield_resolution=dx)), flush=True)


def height():
    """Small features: A = 1, 5, 30, 300 um at lambda = 5 mm, dx = 0.1 mm."""
    print(HEAD)
    for amp in (1e-6, 5e-6, 30e-6, 300e-6):
        print(_row(f"A {amp * 1e6:g} um, lambda 5 mm", pair(duration=3.6, surface__wavelength=5e-3,
                                                           surface__amplitude=amp)), flush=True)


def size():
    """hfield samples against run time (3.6 s runs of surface 2's wavelength)."""
    print(HEAD)
    for dx in (100e-6, 20e-6, 5e-6, 1e-6, 0.25e-6):
        print(_row(f"dx {dx * 1e6:g} um", pair(duration=3.6, surface__wavelength=5e-3,
                                              contact__hfield_resolution=dx)), flush=True)


def force():
    """The contact force at the hfield's vertices: each is a slope step of up to dx max|h''|, which the
    stiff contact (solref = 2 dt) turns into a force spike; a softer solref low-passes it (and sinks more)."""
    print("| case | offset | ripple | max df (N) | rms df (N) | f_mj min / max (N) |\n|---|---|---|---|---|---|")
    for dx in (100e-6, 50e-6, 25e-6):
        for tc in (None, 1e-3):
            over = {"duration": 3.6, "surface.wavelength": 5e-3, "contact.hfield_resolution": dx}
            if tc:
                over["contact.solref_timeconst"] = tc
            r = pair(**{k.replace(".", "__"): v for k, v in over.items()})
            print(f"| dx {dx * 1e6:g} um, solref {tc or '2 dt'} | {r['offset'] * 1e6:.3f} | {r['ripple'] * 1e6:.3f} | "
                  f"{r['df_max']:.3f} | {r['df_rms']:.4f} | {r['f_mj_min']:.3f} / {r['f_mj_max']:.3f} |", flush=True)


if __name__ == "__main__":
    which = sys.argv[1] if len(sys.argv) > 1 else "all"
    for name in (("paper", "resolution", "wavelength", "height", "size", "force") if which == "all" else (which,)):
        print(f"\n## {name}\n", flush=True)
        globals()[name]()
