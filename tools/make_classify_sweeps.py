"""Write the classification sweeps (issue 17) in scenarios/sweeps/ from the surface library.

    python tools/make_classify_sweeps.py            # rewrites classify_surfaces.yaml, classify_noise.yaml and
                                                    # classify_force_noise.yaml
    python tools/make_classify_sweeps.py --check    # exit 1 if the committed files differ from what it writes

Each case is base + set + {name: CLASS, seed: S, operator.force, operator.stiffness, surface: CLASS's section}.
A class's surface section is the library file's (scenarios/surfaces/CLASS.yaml), or a library file's section
with the roughness and/or bump of fabricated_surface1.yaml added (the derived classes below), so that pairs
differ only in roughness or only in the defect. `seed` drives the encoder noise and the roughness profile
(surface.roughness.seed follows it); the operator's pressing force and hand stiffness are drawn once per
(class, seed) from a fixed generator (uniform, +-10 % and +-15 % about 2.4 N and 300 N/m), so the same
(class, seed) gets the same hand in every case of the noise sweep (a paired comparison).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import yaml

REPO = Path(__file__).resolve().parents[1]
LIB = REPO / "scenarios" / "surfaces"
OUT = REPO / "scenarios" / "sweeps"

SEEDS = tuple(range(1, 9))
OPERATOR_SEED = 17


def _section(name):
    return yaml.safe_load((LIB / f"{name}.yaml").read_text())["surface"]


def classes():
    """name -> surface section (a mapping), in a fixed order."""
    fab = _section("fabricated_surface1")
    rough, bump = fab["roughness"], fab["defects"]
    s1, s2 = _section("surface1"), _section("surface2")
    return {
        "surface1": s1,
        "surface1_rough": {**s1, "roughness": rough},
        "surface1_bump": _section("surface1_bump"),
        "fabricated_surface1": fab,
        "surface2": s2,
        "surface2_rough": {**s2, "roughness": rough},
        "fabricated_surface2": {**s2, "roughness": rough, "defects": bump},
        "multisine_0p5_2hz": _section("multisine_0p5_2hz"),
    }


def _hands(names):
    rng = np.random.default_rng(OPERATOR_SEED)
    out = {}
    for n in names:
        for s in SEEDS:
            f, k = rng.uniform(-1.0, 1.0, 2)
            out[n, s] = (round(float(2.4 * (1.0 + 0.10 * f)), 4), round(float(300.0 * (1.0 + 0.15 * k)), 2))
    return out


def _case(name, section, seed, hand, extra=None):
    c = {"name": name, "seed": seed, "operator.force": hand[0], "operator.stiffness": hand[1]}
    c.update(extra or {})
    c["surface"] = section
    return c


class _Dumper(yaml.SafeDumper):
    """No anchors/aliases: every case spells its surface section out."""

    def ignore_aliases(self, data):
        return True


def _dump(header, doc):
    body = yaml.dump(doc, Dumper=_Dumper, sort_keys=False, default_flow_style=None, width=200)
    return header + body


NOISE_CLASSES = ("surface1", "surface1_rough", "surface1_bump", "fabricated_surface1")
NOISE_LEVELS = (0.0, 1.0e-5, 1.0e-4, 1.0e-3)  # master.position_noise, m rms per control period
SCALES = (1.0, 3.0)


def surfaces_sweep():
    cl = classes()
    hands = _hands(cl)
    cases = [_case(n, sec, s, hands[n, s]) for n, sec in cl.items() for s in SEEDS]
    header = ("# Issue 17: 8 surface classes x 8 seeds under the paper's SBC (s_x = beta = 3), for `hapamp classify`.\n"
              "# Written by tools/make_classify_sweeps.py (do not edit by hand). Per case: the seed (encoder noise,\n"
              "# roughness profile) and the operator's pressing force and hand stiffness vary. 10 s a case: the steady\n"
              "# window (2 s after contact, ~2.5 s to 10 s) holds 3.7 periods of surface 1 (0.5 Hz), 7.5 of surface 2.\n"
              "#   hapamp batch scenarios/sweeps/classify_surfaces.yaml --out runs/classify\n"
              "#   hapamp classify runs/classify --out runs/classify-result\n")
    doc = {"name": "classify_surfaces", "description": "8 surface classes x 8 seeds (roughness, encoder noise, hand)",
           "base": "../surfaces/surface1.yaml",
           "set": {"duration": 10.0, "master.position_noise": 1.0e-6},
           "cases": cases}
    return _dump(header, doc)


def _scaled_cases(key, levels, seeds):
    """NOISE_CLASSES x seeds at every value of `key` and both SCALES (s_x = beta), level-major (a partial
    batch holds both scales of its first levels); the same (class, seed) has the same hand throughout."""
    cl = classes()
    hands = _hands(cl)
    return [_case(n, cl[n], s, hands[n, s], {"controller.position_scale": sx, "controller.force_scale": sx, key: lev})
            for lev in levels for sx in SCALES for n in NOISE_CLASSES for s in seeds]


def noise_sweep():
    cases = _scaled_cases("master.position_noise", NOISE_LEVELS, SEEDS)
    header = ("# Issue 17: s_x = beta = 1 against 3 with noise after the amplification (the master's encoder noise),\n"
              "# 4 classes that differ only in roughness or the bump x 8 seeds x 4 noise levels x 2 scales.\n"
              "# Written by tools/make_classify_sweeps.py (do not edit by hand). The same (class, seed) has the same\n"
              "# hand in every case. 8 s a case: the steady window (~2.5 s to 8 s) holds 2.7 periods of surface 1.\n"
              "#   hapamp batch scenarios/sweeps/classify_noise.yaml --out runs/classify-noise\n"
              "#   hapamp classify runs/classify-noise --by master.position_noise --by controller.position_scale "
              "--out runs/classify-noise-result\n")
    doc = {"name": "classify_noise", "description": "s_x 1 vs 3 across master encoder noise levels, 4 classes x 8 seeds",
           "base": "../surfaces/surface1.yaml", "set": {"duration": 8.0}, "cases": cases}
    return _dump(header, doc)


FORCE_NOISE_SEEDS = SEEDS[:6]  # 6 seeds (the machine was shared): the 4 grouped folds need at least 4
FORCE_NOISE_LEVELS = (0.03, 0.1, 0.3, 1.0)  # operator.excitation.rms (N) of kind noise; 0 is classify_noise's level 0
FORCE_NOISE_BAND = (0.5, 50.0)  # Hz: the texture band of the features (surface 1 at 0.5 Hz to ~27 Hz)


def force_noise_sweep():
    cases = _scaled_cases("operator.excitation.rms", FORCE_NOISE_LEVELS, FORCE_NOISE_SEEDS)
    header = ("# Issue 17: s_x = beta = 1 against 3 with the hand's force noise (operator.excitation.kind noise: band-\n"
              "# limited Gaussian noise added to F_op, after the amplification), 4 classes x 6 seeds x 4 levels x 2\n"
              "# scales, no encoder noise. Written by tools/make_classify_sweeps.py (do not edit by hand). The same\n"
              "# (class, seed) has the same hand (and the same noise samples) in every case. 6 s a case, 1 s settle:\n"
              "# the steady window (~1.5 s to 6 s) holds 2.25 periods of surface 1.\n"
              "#   hapamp batch scenarios/sweeps/classify_force_noise.yaml --out runs/classify-force --figures none\n"
              "#   hapamp classify runs/classify-force --by operator.excitation.rms --by controller.position_scale "
              "--out runs/classify-force-result\n")
    doc = {"name": "classify_force_noise",
           "description": "s_x 1 vs 3 across hand force noise levels, 4 classes x 6 seeds",
           "base": "../surfaces/surface1.yaml",
           "set": {"duration": 6.0, "analysis.settle_time": 1.0, "master.position_noise": 0.0,
                   "operator.excitation.kind": "noise",
                   "operator.excitation.f_min": FORCE_NOISE_BAND[0], "operator.excitation.f_max": FORCE_NOISE_BAND[1],
                   "operator.excitation.start": 0.0},
           "cases": cases}
    return _dump(header, doc)


FILES = {"classify_surfaces.yaml": surfaces_sweep, "classify_noise.yaml": noise_sweep,
         "classify_force_noise.yaml": force_noise_sweep}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare with the committed files, write nothing")
    a = ap.parse_args(argv)
    bad = 0
    for name, make in FILES.items():
        text = make()
        path = OUT / name
        if a.check:
            if not path.is_file() or path.read_text() != text:
                print(f"{path}: differs from what {Path(__file__).name} writes", file=sys.stderr)
                bad = 1
        else:
            path.write_text(text)
            print(f"wrote {path}")
    return bad


if __name__ == "__main__":
    sys.exit(main())
