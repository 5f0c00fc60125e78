"""The chatter onset predicted by the linear loop against where the simulation finds it (issue 12).

    python benchmarks/chatter_onset.py [--out DIR] [--workers N]

Two parameters, each raised from the paper's SBC scenario (sbc_surface1) until the contact chatters:

- the observer cutoff, observer.dob_cutoff and observer.rfob_cutoff together (rad/s);
- the current-amplifier lag, master and replica amplifier_time_constant together (s).

Linear: the lowest value where hapamp_sim.linear.analyse calls the loop unstable (bisection on a log scale to
0.1 %). Simulation: a sweep through the batch runner (hapamp_sim.batch) over values around it; the onset is the
first value whose run does not hold (diverged, or the contact chatters and the platform never starts:
hapamp_sim.linear.stability.outcome), bracketed by the last one that holds. Prints both and their ratio
(issue 12's target: within a factor of 1.5). Not a test: it simulates ~20 runs (a few minutes on 2 cores).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
BASE = REPO / "scenarios" / "paper" / "sbc_surface1.yaml"
DURATION = 7.0  # the scenario's shortest legal run (settle window + 2 surface periods): the chatter shows first

CASES = {
    "observer cutoff (rad/s)": (("observer.dob_cutoff", "observer.rfob_cutoff"), (100.0, 3000.0),
                                (0.8, 0.9, 1.0, 1.1, 1.2, 1.35, 1.5, 1.75)),
    "amplifier lag (s)": (("master.amplifier_time_constant", "replica.amplifier_time_constant"), (1e-6, 1e-3),
                          (0.5, 0.7, 0.85, 1.0, 1.2, 1.5, 2.0, 3.0)),
}


def linear_onset(sc, keys, lo, hi) -> float:
    """Lowest value of keys (together) where analyse() says unstable: log bisection between a stable lo and
    an unstable hi, to 0.1 %."""
    import hapamp_sim.linear as lin

    def stable(v):
        p = sc.with_overrides({k: v for k in keys})
        return lin.analyse(lin.build(p), p)["stable"]

    assert stable(lo) and not stable(hi), (keys, lo, hi)
    while hi / lo > 1.001:
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return hi


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", help="batch folders here (default: a temporary folder)")
    p.add_argument("--workers", type=int, default=None)
    args = p.parse_args(argv)
    from hapamp_sim.batch import run_batch
    from hapamp_sim.config.scenario import load_scenario
    from hapamp_sim.linear.stability import outcome

    sc = load_scenario(BASE)
    root = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="chatter_onset-"))
    root.mkdir(parents=True, exist_ok=True)
    report = {}
    for name, (keys, (lo, hi), factors) in CASES.items():
        t0 = time.perf_counter()
        v_lin = linear_onset(sc, keys, lo, hi)
        t_lin = time.perf_counter() - t0
        values = [float(f"{v_lin * f:.4g}") for f in factors]
        sweep = {"name": "chatter_onset_" + keys[0].split(".")[0], "base": str(BASE), "set": {"duration": DURATION},
                 "cases": [{k: v for k in keys} for v in values]}
        path = root / f"{sweep['name']}.yaml"
        path.write_text(json.dumps(sweep, indent=1) + "\n")
        res = run_batch(str(path), root / sweep["name"], workers=args.workers, progress="none", replace=True)
        by_value = {}
        for r in res.rows:
            by_value[float(r[keys[0]])] = outcome(r)
        held = [v for v in values if by_value.get(v) == "held"]
        lost = [v for v in values if by_value.get(v) in ("diverged", "contact lost")]
        first_lost = min(lost) if lost else math.nan
        last_held = max([v for v in held if not lost or v < first_lost], default=math.nan)
        v_sim = first_lost
        ratio = v_sim / v_lin if math.isfinite(v_sim) else math.nan
        report[name] = {"keys": keys, "linear_onset": v_lin, "linear_seconds": t_lin,
                        "simulated": {str(v): by_value.get(v) for v in values},
                        "simulation_last_held": last_held, "simulation_first_not_held": first_lost,
                        "ratio_sim_over_linear": ratio,
                        "within_1.5": bool(math.isfinite(ratio) and 1 / 1.5 <= ratio <= 1.5
                                           and (not math.isfinite(last_held) or last_held / v_lin <= 1.5))}
        print(f"{name}: linear onset {v_lin:.4g} ({t_lin:.2f} s); simulation holds up to {last_held:.4g}, "
              f"does not hold from {first_lost:.4g}; ratio sim/linear {ratio:.3g}", flush=True)
        print("   " + ", ".join(f"{v:.4g}: {by_value.get(v)}" for v in values), flush=True)
    (root / "chatter_onset.json").write_text(json.dumps(report, indent=2) + "\n")
    print(f"wrote {root / 'chatter_onset.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
