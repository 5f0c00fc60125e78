"""The linear model against the simulation on the paper scenarios: `python -m hapamp_sim.linear.agreement`.

Prints a Markdown table (docs/linear-model.md): for each case the simulation's realised position scale, force
scale and force phase at the surface frequency (the run summary's, compiled path) beside the linear model's,
and their differences. Takes about 30 s (six 20 s runs, one on the mujoco route, compiled). Run from the checkout
(it reads scenarios/paper/).
"""
from __future__ import annotations

import sys

CASES = (
    ("sbc_surface1", ()),
    ("sbc_surface2", ()),
    ("force_surface1", ()),
    ("position_surface1", ()),
    ("sbc_surface2", ("platform.velocity=10e-3",)),
    ("sbc_surface1", ("contact.model=mujoco",)),
)


def rows(cases=CASES):
    """(label, sim position, lin position, sim force, lin force, sim phase, lin phase) per case."""
    from .. import api
    from ..config.scenario import load_scenario
    from ..results import analysis
    from . import analyse, build
    out = []
    for name, sets in cases:
        sc = load_scenario(f"scenarios/paper/{name}.yaml", overrides=list(sets))
        sig, _ = api.simulate_scenario(sc)
        s = analysis.summarize(sig, sc.data)
        a = analyse(build(sc), sc)["at_surface_frequency"]
        out.append((" ".join((name,) + sets), s["position_scale_realized"], a["position_scale"],
                    s["force_scale_realized"], a["force_scale"], s["force_phase_deg"], a["force_phase_deg"]))
    return out


def main(argv=None) -> int:
    print("| case | position scale sim / linear (diff) | force scale sim / linear (diff) | "
          "force phase sim / linear (deg) |")
    print("| --- | --- | --- | --- |")
    for label, ps, pl, fs, fl, hs, hl in rows():
        print(f"| {label} | {ps:.5f} / {pl:.5f} ({100 * (pl / ps - 1):+.4f} %) | {fs:.4f} / {fl:.4f} "
              f"({100 * (fl / fs - 1):+.3f} %) | {hs:.2f} / {hl:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
