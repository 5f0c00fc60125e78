"""The mujoco route's geometric error on tabulated surfaces against the hfield spacing dx.

    python tools/route_locus_error.py

For each case and dx: e_geom = max |L_hfield - L| over the steady window of a short run (3.2 to 5.6 s; platform
started at 0.5 s, window from 1.5 s), where L is the table's tip-centre locus (the true profile dilated by the tip
disc) and L_hfield the dilation of the built hfield's piecewise-linear profile (tests/test_mujoco_route.py
`locus_error`, the agreement test's geometric term), in um; and the hfield's sample count. No simulation:
this is the geometry the sphere rides on each route (docs/contact-routes.md).
"""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

CASES = {
    "square 2A 100 um, edge_radius 25 um, 4 mm (scenarios/surfaces/square_grating.yaml)":
        {"surface.kind": "grating", "surface.shape": "square", "surface.amplitude": 50e-6,
         "surface.wavelength": 4e-3, "surface.edge_radius": 25e-6},
    "square 2A 50 um, edge_radius 20 um, 1 mm at 1 mm/s (the agreement test's)":
        {"surface.kind": "grating", "surface.shape": "square", "surface.amplitude": 25e-6,
         "surface.wavelength": 1e-3, "surface.edge_radius": 20e-6, "platform.velocity": 1e-3},
    "triangle A 0.1 mm, edge_radius 0.5 mm, 4 mm":
        {"surface.kind": "grating", "surface.shape": "triangle", "surface.amplitude": 0.1e-3,
         "surface.wavelength": 4e-3, "surface.edge_radius": 0.5e-3},
    "surface 1 + bump 20 um, 2 mm wide, at 8 mm":
        {"surface.defects": [{"kind": "bump", "position": 8e-3, "width": 2e-3, "height": 20e-6}]},
    "surface 1 + scratch 5 um deep, 0.2 mm wide, at 8 mm":
        {"surface.defects": [{"kind": "scratch", "position": 8e-3, "width": 0.2e-3, "height": 5e-6}]},
    "measured_trace.csv":
        {"surface.kind": "profile", "surface.file": str(ROOT / "scenarios" / "surfaces" / "measured_trace.csv")},
}
DXS = (100e-6, 50e-6, 20e-6, 10e-6, 5e-6, 2.5e-6)


def main():
    from conftest import make_scenario
    from test_mujoco_route import locus_error

    from hapamp_sim.blocks import model as model_mod
    from hapamp_sim.blocks import surface as surf
    print("| case | " + " | ".join(f"dx {dx * 1e6:g} um" for dx in DXS) + " |")
    print("|---" * (len(DXS) + 1) + "|")
    for label, over in CASES.items():
        cells = []
        for dx in DXS:
            o = {k.replace(".", "__"): v for k, v in over.items()}
            dur = {"grating": 3.6, "profile": 3.2}.get(over.get("surface.kind"), 5.6)
            sc = make_scenario(**o, duration=dur, contact__model="mujoco", contact__hfield_resolution=dx,
                               platform__start="time", platform__start_time=0.5, analysis__settle_time=1.0)
            sp = surf.params(sc.data)
            _, m, info = model_mod.build(sc)
            v = sc["platform.velocity"]
            e, _, _ = locus_error(sp, m, info, -v * (dur - 0.5), -v * 1.0)
            cells.append(f"{e * 1e6:.3f} ({int(m.hfield_ncol[0])})")
        print(f"| {label} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
