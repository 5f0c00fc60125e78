"""The tabulated surface's costs against the sinusoid's, from one process and one run.

    python benchmarks/bench_tabulated.py [--rounds 5] [--samples 200000]

Prints:
- the exact envelope over the samples (blocks/envelope.py): the locus (dilation) and the closing (its
  erosion) of `--samples` samples at du = 1 um with R = 0.5 mm, and tabulated() whole (slopes, locus,
  bounds, table), the best of --rounds;
- the kernel: sphere_contact per call, compiled, on the paper's surface 1 (0.3 mm, 10 mm) tabulated at
  1 um (O(1) locus lookup) against the same sine on the harmonic route (Newton search, warm-started
  as the plant does), the median of the per-round ratios (this 2-core VM's timing noise is large);
- the compiled closed loop per control step on the SBC paper scenario, 6 s, tabulated vs sinusoid,
  alternated, the median ratio.
Timings are ratios measured here, never asserted by the tests.
"""
from __future__ import annotations

import argparse
import functools
import math
import statistics
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
R = 0.5e-3


def _best(fn, rounds):
    best = math.inf
    for _ in range(rounds):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--samples", type=int, default=200_000)
    args = ap.parse_args(argv)

    from hapamp_sim.blocks import envelope as env, locus
    from hapamp_sim.blocks import surface
    from hapamp_sim.blocks.contact import sphere_contact

    du = 1e-6
    u = np.arange(args.samples) * du
    h = 0.3e-3 * np.sin(2 * math.pi * u / 10e-3) + 2e-6 * np.sin(2 * math.pi * u / 0.37e-3)
    t_locus = _best(lambda: locus.locus(h, du, R, False), args.rounds)
    lo, _ = locus.locus(h, du, R, False)
    t_close = _best(lambda: env.closing(h, du, R, False, centre=lo), args.rounds)
    t_tab = _best(lambda: surface.tabulated(0.0, du, h, periodic=False, tip_radius=R), args.rounds)
    print(f"envelope, {args.samples} samples at 1 um, R = 0.5 mm: locus {t_locus:.3f} s, closing "
          f"{t_close:.3f} s, tabulated() {t_tab:.3f} s (best of {args.rounds})")

    import numba
    from hapamp_sim import jit
    jit.enable()

    @numba.njit
    def contacts(sp, cu, cz, n):
        acc = 0.0
        us = cu[0]
        for i in range(n):
            fn, nu, nz, pen, us = sphere_contact(cu[i], cz[i], 5e-3, 0.0, R, sp, 3e6, 150.0, us)
            acc += fn
        return acc

    lam, amp = 10e-3, 0.3e-3
    m = int(round(lam / du))
    sf = surface.tabulated(0.0, lam / m, amp * np.sin(2 * math.pi * (np.arange(m) * (lam / m)) / lam),
                           periodic=True, tip_radius=R, period=lam)
    tab = surface.kernel_params(sf)
    sine = surface.sine(amp, 2 * math.pi / lam)
    n = 2_000_000
    cu = -np.arange(n) * (5e-3 * 35e-6)  # the tip's path at 5 mm/s, one call per 35 us step
    cz = surface.table_heights(sf, cu, 2)[0] - 0.27e-6  # in contact, pressed F / k in
    contacts(tab, cu[:10], cz[:10], 10)
    contacts(sine, cu[:10], cz[:10], 10)
    ratios, t_t, t_s = [], [], []
    for _ in range(args.rounds):
        a = _best(lambda: contacts(tab, cu, cz, n), 1)
        b = _best(lambda: contacts(sine, cu, cz, n), 1)
        t_t.append(a / n * 1e9)
        t_s.append(b / n * 1e9)
        ratios.append(a / b)
    print(f"sphere_contact, compiled: tabulated {min(t_t):.1f} ns/call, sinusoid (Newton) {min(t_s):.1f} ns/call "
          f"(fastest); median ratio tabulated / sinusoid {statistics.median(ratios):.3f}")

    from hapamp_sim.config.scenario import load_scenario
    from hapamp_sim.loop import fastloop, simulate

    @functools.lru_cache(maxsize=4)
    def lowered(amplitude, wavelength, phase, radius):
        k = int(math.ceil(wavelength / du))
        x = np.arange(k) * (wavelength / k)
        return surface.tabulated(0.0, wavelength / k, amplitude * np.sin(2 * math.pi * x / wavelength + phase),
                                 periodic=True, tip_radius=radius, period=wavelength)

    @surface.kind("bench_tabsine", requires=("surface.amplitude", "surface.wavelength"))
    def _bench(d):
        s = d["surface"]
        return lowered(s["amplitude"], s["wavelength"], s.get("phase", 0.0), d["replica"]["tip_radius"])

    try:
        sc = load_scenario(REPO / "scenarios/paper/sbc_surface1.yaml", overrides={"duration": 6.0,
                                                                                   "analysis.settle_time": 0.5})
        setups = {k: simulate.prepare(sc.with_overrides({"surface.kind": k})) for k in ("bench_tabsine", "sinusoid")}
        for s in setups.values():
            fastloop.run_compiled(s)  # warm: the kernel from the disk cache or compiled
        per, ratios = {k: [] for k in setups}, []
        for _ in range(args.rounds):
            t = {k: _best(lambda s=s: fastloop.run_compiled(s), 1) / s.n_steps * 1e6 for k, s in setups.items()}
            for k in t:
                per[k].append(t[k])
            ratios.append(t["bench_tabsine"] / t["sinusoid"])
        print(f"closed loop (SBC, 6 s), compiled: tabulated {min(per['bench_tabsine']):.3f} us/step, sinusoid "
              f"{min(per['sinusoid']):.3f} us/step (fastest); median ratio {statistics.median(ratios):.3f}")
    finally:
        surface.unregister("bench_tabsine")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
