"""The paper scenarios with and without tip friction (issue 29): the amplifier's scales and phases, the force bias
and the contact, as a markdown table.

    python tools/friction_table.py [--route analytic|mujoco] [--mu 0.3] [--set KEY=VALUE ...]

Each of scenarios/paper/*.yaml is run (20 s, compiled) with contact.friction = 0 and = mu (plus the --set
overrides on both), and one row per run is printed: force and position scale and phase, the RFOB's force bias, the
mean true normal force over the window, the contact-lost fraction, the amplification bandwidth and the amplified
perception margin (summary.json keys, docs/contract.md).
"""
from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def rows(route: str, mu: float, sets):
    import hapamp_sim as hs
    for path in sorted((ROOT / "scenarios" / "paper").glob("*.yaml")):
        for m in (0.0, mu):
            over = dict(sets)
            over.update({"contact.model": route, "contact.friction": m})
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                res = hs.run(hs.load_scenario(path, overrides=over), figures=False)
            s, sig = res.summary, res.signals
            t = sig.t
            w = (t >= s["window_start"]) & (t < s["window_start"] + s["window_duration_s"])
            yield (path.stem, m, s["force_scale_realized"], s["force_phase_deg"], s["position_scale_realized"],
                   s["position_phase_deg"], s["force_bias"]["replica"], float(sig["f_contact"][w].mean()),
                   s["contact_lost_fraction"], s["amplification"]["bandwidth_hz"],
                   s["perception"]["amplified"]["margin_db"])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--route", default="analytic", choices=("analytic", "mujoco"))
    ap.add_argument("--mu", type=float, default=0.3)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = ap.parse_args(argv)
    import yaml
    sets = {k: yaml.safe_load(v) for k, v in (s.split("=", 1) for s in args.set)}
    print(f"route {args.route}" + "".join(f", {k} = {v}" for k, v in sets.items()))
    print("| scenario | mu | force scale | force phase (deg) | position scale | position phase (deg) | force bias (N) "
          "| mean f_contact (N) | contact lost | bandwidth (Hz) | amplified margin (dB) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows(args.route, args.mu, sets):
        print(f"| {r[0]} | {r[1]:g} | {r[2]:.4f} | {r[3]:.2f} | {r[4]:.4f} | {r[5]:.3f} | {r[6]:.2e} | {r[7]:.4f} "
              f"| {r[8]:.3f} | {r[9]:.2f} | {r[10]:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
