"""Speed of the linear tools (issue 12's targets; timings live here, never in tests).

    python benchmarks/bench_linear.py [--map-n 100] [--repeat 3] [--skip-map] [--skip-run]

1. `hapamp linear` on each paper scenario, as a user runs it (a fresh process: imports, build, analyse,
   linear.json / linear.npz / the Bode figure written): target < 2 s each.
2. `hapamp stability` over an N x N map (default 100 x 100: the paired observer cutoffs against the contact
   stiffness on the SBC paper scenario), a fresh process: target < 60 s on 2 cores; the in-process split
   (resolving the points, building and the modes) printed too.
3. The run summary's two keys (amplification.bandwidth_hz, force_bandwidth_hz): one simulated paper run,
   analysis.summarize timed first without the two keys (every other import warmed by it), then with them
   (their first call: hapamp_sim.linear's import, build and analyse); the difference is what the keys add to
   a run (target < 0.1 s), also as a ratio of the run's wall time.
"""
from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PAPER = sorted((REPO / "scenarios" / "paper").glob("*.yaml"))


def _cli(args, cwd, cpu=None):
    """Wall time (s) of one `hapamp` process; its CPU time (user + sys, s) appended to `cpu` (on a machine
    shared with other work the wall time includes waiting for a core; the CPU time does not)."""
    import resource
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "hapamp_sim", *args], cwd=cwd, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if cpu is not None:
        cpu.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    if r.returncode != 0:
        raise SystemExit(f"hapamp {' '.join(args)} failed ({r.returncode}): {r.stderr.strip()}")
    return dt


def bench_linear_cli(repeat: int) -> None:
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan
    print(f"1. hapamp linear on the paper scenarios (fresh process, s; target < 2 s; load average {load:.1f})")
    with tempfile.TemporaryDirectory() as tmp:
        for sc in PAPER:
            cpu = []
            times = [_cli(["linear", str(sc), "--out", str(Path(tmp) / f"{sc.stem}-{i}")], tmp, cpu)
                     for i in range(repeat)]
            print(f"   {sc.stem:<20s} wall best {min(times):.2f} median {statistics.median(times):.2f}; "
                  f"CPU best {min(cpu):.2f}")


def bench_map(n: int) -> None:
    grid = [f"observer.dob_cutoff,observer.rfob_cutoff=log:100:2000:{n}", f"contact.stiffness=log:1e5:1e7:{n}"]
    print(f"2. hapamp stability, {n} x {n} map (target < 60 s on 2 cores; this machine: {os.cpu_count()} cores)")
    base = REPO / "scenarios" / "paper" / "sbc_surface1.yaml"
    cpu = []
    with tempfile.TemporaryDirectory() as tmp:
        wall = _cli(["stability", str(base), "--grid", grid[0], "--grid", grid[1], "--out", str(Path(tmp) / "m")],
                    tmp, cpu)
    print(f"   CLI wall {wall:.2f} s, CPU {cpu[0]:.2f} s ({n * n} points, {wall / (n * n) * 1e3:.2f} ms a point)")
    from hapamp_sim.config.scenario import load_scenario
    from hapamp_sim.linear import stability
    from hapamp_sim.linear.stability.grid import overrides_at
    sc = load_scenario(base)
    axes = [stability.parse_grid(g) for g in grid]
    t0 = time.perf_counter()
    for i in range(n):
        for j in range(n):
            sc.with_overrides(overrides_at(axes, i, j)).flat
    t_res = time.perf_counter() - t0
    t0 = time.perf_counter()
    rows = stability.compute_map(sc, axes)
    t_all = time.perf_counter() - t0
    print(f"   in process: {t_all:.2f} s, of which resolving the points ~{t_res:.2f} s "
          f"({sum(r['valid'] for r in rows)} valid, {sum(bool(r['stable']) for r in rows)} stable)")


def bench_run_keys() -> None:
    print("3. the summary's bandwidth keys: what they add to a run (target < 0.1 s)")
    from hapamp_sim import api
    from hapamp_sim.config.scenario import load_scenario
    from hapamp_sim.results import analysis, metrics

    sc = load_scenario(REPO / "scenarios" / "paper" / "sbc_surface1.yaml")
    t0 = time.perf_counter()
    signals, sim_wall = api.simulate_scenario(sc)
    run_wall = time.perf_counter() - t0
    keys = ("amplification.bandwidth_hz", "amplification.force_bandwidth_hz")
    from hapamp_sim.linear.analysis import run_bandwidths
    t0 = time.perf_counter()
    run_bandwidths(sc.data)  # the first call: hapamp_sim.linear's import, build, the bandwidth search
    t_cold = time.perf_counter() - t0
    saved = dict(metrics._REGISTRY)
    without = {k: v for k, v in saved.items() if k not in keys}

    def summarize_best(registry, n=5):
        best = math.inf
        for _ in range(n):
            metrics._REGISTRY.clear()
            metrics._REGISTRY.update(registry)
            t0 = time.perf_counter()
            s = analysis.summarize(signals, sc.data)
            best = min(best, time.perf_counter() - t0)
        return best, s

    try:
        analysis.summarize(signals, sc.data)  # warm every cache
        t_without, _ = summarize_best(without)
        t_with, s = summarize_best(saved)
    finally:
        metrics._REGISTRY.clear()
        metrics._REGISTRY.update(saved)
    warm = []
    for _ in range(5):
        t0 = time.perf_counter()
        run_bandwidths(sc.data)
        warm.append(time.perf_counter() - t0)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan
    print(f"   (load average {load:.1f} on {os.cpu_count()} cores: other work shares the machine)")
    print(f"   simulate {run_wall:.2f} s; summarize best of 5: {t_without:.3f} s without the keys, {t_with:.3f} s "
          f"with them (ratio {(run_wall + t_with) / (run_wall + t_without):.4f} of the run)")
    print(f"   the keys' own computation (run_bandwidths): {t_cold:.3f} s the first call (imports), "
          f"{min(warm):.3f} s best warm; bandwidths {metrics.get(s, keys[0]):.4g} Hz / "
          f"{metrics.get(s, keys[1]):.4g} Hz")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--map-n", type=int, default=100)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--skip-map", action="store_true")
    p.add_argument("--skip-run", action="store_true")
    p.add_argument("--skip-cli", action="store_true")
    a = p.parse_args(argv)
    if not a.skip_cli:
        bench_linear_cli(a.repeat)
    if not a.skip_map:
        bench_map(a.map_n)
    if not a.skip_run:
        bench_run_keys()
    return 0


if __name__ == "__main__":
    sys.exit(main())
