"""Bad surface input (spec section 8, issue 11 item 6): each refused before simulating, naming its key.

The checks (surface_kinds.check_surface) are exercised on hand-built resolved sections; the same through
`load_scenario` on a scenario file where the schema has the keys (tests at the end).
"""
import math

import numpy as np
import pytest

from hapamp_sim.blocks import surface
from hapamp_sim.blocks import surface_checks, surface_input, surface_shapes

TIP = 0.5e-3


def scen(section, duration=2.0, velocity=5e-3, model="analytic", resolution=1e-4):
    return {"surface": section, "replica": {"tip_radius": TIP}, "platform": {"velocity": velocity},
            "duration": duration, "seed": 1, "contact": {"model": model, "hfield_resolution": resolution}}


def refused(d):
    with pytest.raises(surface_input.SurfaceInputError) as e:
        surface_checks.check_surface(d)
    return e.value.key, e.value.message


def csv(tmp_path, text, name="p.csv"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def good_rows(n=300, dx=1e-3, amp=1e-5):
    x = np.arange(n) * dx - 0.01
    return "x_m,z_m\n" + "".join(f"{float(a)!r},{amp * math.sin(a * 500)!r}\n" for a in x)


def test_a_good_profile_passes(tmp_path):
    surface_checks.check_surface(scen({"kind": "profile", "file": csv(tmp_path, good_rows())}))


@pytest.mark.parametrize("text,what", [
    ("x,z\n0,0\n1,1e-6\n", "header"),
    ("x_m,z_m\n0,0\n", "at least 2"),
    ("x_m,z_m\n0,0,1\n1,1e-6,2\n", "fields"),
    ("x_m,z_m\n0,abc\n1,1e-6\n", "not two numbers"),
    ("x_m,z_m\n0,0\n0.001,nan\n0.2,1e-6\n", "not finite"),
    ("x_m,z_m\n0,0\n0.001,inf\n0.2,1e-6\n", "not finite"),
    ("x_m,z_m\n0,0\n0.002,1e-6\n0.001,0\n0.2,1e-6\n", "strictly increasing"),
    ("x_m,z_m\n0,0\n0.1,20\n0.2,0\n", "metres?"),
    ("x_m,z_m\n0,0\n0.1,1e-12\n0.2,0\n", "metres?"),
])
def test_malformed_profile_files(tmp_path, text, what):
    key, msg = refused(scen({"kind": "profile", "file": csv(tmp_path, text)}))
    assert key == "surface.file" and what in msg, msg


def test_missing_unreadable_and_wrong_kind_of_file(tmp_path):
    key, msg = refused(scen({"kind": "profile", "file": str(tmp_path / "none.csv")}))
    assert key == "surface.file" and "cannot be read" in msg
    key, msg = refused(scen({"kind": "profile", "file": csv(tmp_path, "x", "p.txt")}))
    assert key == "surface.file" and ".csv" in msg
    (tmp_path / "bin.csv").write_bytes(b"\xff\xfe\x00\x81x_m")
    key, msg = refused(scen({"kind": "profile", "file": str(tmp_path / "bin.csv")}))
    assert key == "surface.file"


def test_npy_shape_dtype_and_pickle(tmp_path):
    np.save(tmp_path / "a.npy", np.zeros((10, 3)))
    key, msg = refused(scen({"kind": "profile", "file": str(tmp_path / "a.npy")}))
    assert key == "surface.file" and "(N, 2)" in msg
    np.save(tmp_path / "b.npy", np.array([["a", "b"], ["c", "d"]]))
    key, msg = refused(scen({"kind": "profile", "file": str(tmp_path / "b.npy")}))
    assert key == "surface.file" and "numbers" in msg
    np.save(tmp_path / "c.npy", np.array([[{}, 1], [2, 3]], dtype=object), allow_pickle=True)
    key, msg = refused(scen({"kind": "profile", "file": str(tmp_path / "c.npy")}))
    assert key == "surface.file" and "cannot be read" in msg


def test_profile_shorter_than_the_run(tmp_path):
    """The file spans [-0.01, 0.289] m; 0.3 m of travel (60 s at 5 mm/s) does not fit, unless periodic."""
    path = csv(tmp_path, good_rows())
    key, msg = refused(scen({"kind": "profile", "file": path}, duration=60.0))
    assert key == "surface.file" and "periodic" in msg and "0.3" in msg
    surface_checks.check_surface(scen({"kind": "profile", "file": path, "periodic": True}, duration=60.0))
    surface_checks.check_surface(scen({"kind": "profile", "file": path}, duration=40.0))


def test_square_edge_the_tip_cannot_ride():
    """2A - r_e >= R jams (R = 0.5 mm): 2A = 0.6 mm with r_e = 0.05 mm jams. Below that the tip meets the top
    arc first, at a normal of upward component c = (R - (2A - r_e)) / (R + r_e), where its centre climbs
    sqrt(1 - c^2) / c per m travelled: 2A = 0.2 mm gives c = 0.636, a rise of 1.21 > 1 (refused, though
    2A - r_e < R); 2A = 0.14 mm gives c = 0.745, 0.894 (rides)."""
    g = {"kind": "grating", "shape": "square", "amplitude": 3e-4, "wavelength": 1e-2, "edge_radius": 5e-5}
    key, msg = refused(scen(g))
    assert key == "surface.amplitude" and "jams" in msg
    key, msg = refused(scen(dict(g, amplitude=1e-4)))
    assert key == "surface.amplitude" and "jams" in msg
    surface_checks.check_surface(scen(dict(g, amplitude=7e-5)))
    # triangle and sawtooth have no wall facing the tip
    surface_checks.check_surface(scen(dict(g, shape="triangle", edge_radius=0.0)))
    surface_checks.check_surface(scen(dict(g, shape="sawtooth", edge_radius=0.0)))


def test_step_higher_than_the_tip_can_ride():
    base = {"kind": "sinusoid", "amplitude": 1e-4, "wavelength": 1e-2}
    step = {"kind": "step", "position": 5e-3, "width": 1e-4, "height": 6e-4}
    key, msg = refused(scen(dict(base, defects=[step])))
    assert key == "surface.defects[0].height" and "jams" in msg
    # a near-vertical step (w = 10 um) of H: the sphere meets its top at c = (R - H) / R, its centre climbs
    # sqrt(1 - c^2) / c: H = 0.2 R gives 0.75 (rides), H = 0.4 R 1.33 (refused, though below the tip radius)
    surface_checks.check_surface(scen(dict(base, defects=[dict(step, width=1e-5, height=1e-4)])))
    key, msg = refused(scen(dict(base, defects=[dict(step, width=1e-5, height=2e-4)])))
    assert key == "surface.defects[0].height" and "jams" in msg
    surface_checks.check_surface(scen(dict(base, defects=[dict(step, width=1e-3)])))  # pi H / (2 w) = 0.94 <= 1


def test_defect_outside_the_travel():
    base = {"kind": "sinusoid", "amplitude": 1e-4, "wavelength": 1e-2}
    for df in ({"kind": "bump", "position": 0.0095, "width": 2e-3, "height": 1e-5},  # travel 0.01 m
               {"kind": "pit", "position": 5e-4, "width": 2e-3, "height": 1e-5},
               {"kind": "step", "position": 0.0095, "width": 1e-3, "height": 1e-5}):
        key, msg = refused(scen(dict(base, defects=[df])))
        assert key == "surface.defects[0].position" and "travelled" in msg
    key, _ = refused(scen(dict(base, defects=[{"kind": "dent", "position": 5e-3, "width": 1e-3, "height": 1e-5}])))
    assert key == "surface.defects[0].kind"


def test_random_cutoffs():
    r = {"kind": "random", "rms_height": 2e-6, "hurst": 0.8, "short_cutoff": 1e-4, "long_cutoff": 1e-2}
    surface_checks.check_surface(scen(r))
    key, msg = refused(scen(r, model="mujoco", resolution=2e-4))
    assert key == "surface.short_cutoff" and "hfield" in msg
    key, _ = refused(scen(dict(r, long_cutoff=1e-4)))
    assert key == "surface.short_cutoff"
    key, _ = refused(scen(dict(r, long_cutoff=0.5)))
    assert key == "surface.long_cutoff"
    key, msg = refused(scen(dict(r, short_cutoff=1e-8)))  # 0.2 m at 64 samples per 10 nm
    assert key == "surface.short_cutoff" and "limit" in msg


def test_roughness_on_the_mujoco_route():
    s = {"kind": "sinusoid", "amplitude": 1e-4, "wavelength": 1e-2, "roughness": {"rms_height": 1e-6}}
    key, msg = refused(scen(s, model="mujoco", resolution=2e-4))  # default short cutoff 0.1 mm
    assert key == "surface.roughness.short_cutoff" and "hfield" in msg
    # lambda / 8, as the harmonic kinds: 0.1 mm / 8 = 12.5 um
    key, msg = refused(scen(s, model="mujoco", resolution=1e-4))
    assert key == "surface.roughness.short_cutoff" and "1.25e-05" in msg
    surface_checks.check_surface(scen(s, model="mujoco", resolution=1.25e-5))


def test_grating_arcs_that_do_not_fit():
    g = {"kind": "grating", "shape": "triangle", "amplitude": 1e-4, "wavelength": 1e-3, "edge_radius": 5e-3}
    key, msg = refused(scen(g))
    assert key == "surface.edge_radius" and "overlap" in msg


def test_too_many_samples():
    """A scratch (a corner: 1 um spacing) over 2e3 m of travel is more than MAX_TABLE_SAMPLES."""
    s = {"kind": "sinusoid", "amplitude": 1e-4, "wavelength": 1e-2,
         "defects": [{"kind": "scratch", "position": 5e-3, "width": 1e-3, "height": 1e-5}]}
    key, msg = refused(scen(s, duration=400.0, velocity=5.0))
    assert "limit" in msg and key.startswith("surface.defects[0]")


def test_check_wraps_in_the_scenario_error():
    """surface_kinds.check turns a SurfaceInputError into err(key, message) (flat values)."""
    f = {"surface.kind": "grating", "surface.amplitude": 3e-4, "surface.wavelength": 1e-2,
         "surface.edge_radius": 0.0, "replica.tip_radius": TIP, "platform.velocity": 5e-3, "duration": 2.0,
         "seed": 1, "contact.model": "analytic", "contact.hfield_resolution": 1e-4}

    class E(Exception):
        pass

    with pytest.raises(E) as e:
        surface_checks.check(f, lambda key, msg: E(key, msg))
    assert e.value.args[0] == "surface.amplitude"


# --------------------------------------------------------------------------- through load_scenario and the CLI

from conftest import PAPER  # noqa: E402
from hapamp_sim import load_scenario  # noqa: E402
from hapamp_sim.errors import ScenarioError  # noqa: E402

SHORT = ["duration=2.0", "platform.start_time=0.1", "analysis.settle_time=0.0"]


def load_refused(overrides):
    with pytest.raises(ScenarioError) as e:
        load_scenario(PAPER / "sbc_surface1.yaml", overrides=SHORT + overrides)
    return e.value.key, e.value.message


def test_through_load_scenario(tmp_path):
    path = csv(tmp_path, "x_m,z_m\n0,0\n0.001,nan\n0.2,1e-6\n")
    key, msg = load_refused(["surface.kind=profile", f"surface.file={path}"])
    assert key == "surface.file" and "not finite" in msg
    key, msg = load_refused(["surface.kind=grating", "surface.amplitude=3e-4", "surface.wavelength=1e-2"])
    assert key == "surface.amplitude" and "jams" in msg
    key, msg = load_refused(["surface.defects=[{kind: bump, position: 0.02, width: 1e-3, height: 1e-5}]"])
    assert key == "surface.defects[0].position" and "travelled" in msg
    key, msg = load_refused(["surface.kind=random", "surface.rms_height=2e-6", "surface.hurst=0.8",
                             "surface.short_cutoff=1e-4", "surface.long_cutoff=1e-2", "contact.model=mujoco",
                             "contact.hfield_resolution=2e-4"])
    assert key == "surface.short_cutoff" and "hfield" in msg
    key, msg = load_refused(["surface.roughness.rms_height=1e-6", "contact.model=mujoco",
                             "contact.hfield_resolution=2e-4"])
    assert key == "surface.roughness.short_cutoff"
    # and what is fine loads
    sc = load_scenario(PAPER / "sbc_surface1.yaml", overrides=SHORT + [
        "duration=4.5", "surface.roughness.rms_height=5e-6",  # two periods of 10 mm at 5 mm/s after 0.1 s
        "surface.defects=[{kind: bump, position: 0.005, width: 2e-3, height: 2e-5}]"])
    sp = surface.params(sc.data)
    assert sp.kind == surface.TABULATED and sp.period == sc["surface.wavelength"]


def test_cli_exit_2_one_line(tmp_path):
    import subprocess
    import sys
    text = (PAPER / "sbc_surface1.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    (tmp_path / "p.csv").write_text("x_m,z_m\n0,0\n0.002,1e-6\n0.001,0\n")
    # the sinusoid's amplitude and wavelength go too: a profile would ignore them (refused as such)
    bad.write_text(text.replace("kind: sinusoid", "kind: profile\n  file: p.csv")
                   .replace("  amplitude: 0.3e-3\n", "").replace("  wavelength: 10.0e-3\n", ""))
    r = subprocess.run([sys.executable, "-m", "hapamp_sim.cli", "validate", str(bad)], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    lines = [x for x in r.stderr.splitlines() if x.strip()]
    assert len(lines) == 1 and "surface.file" in lines[0] and "strictly increasing" in lines[0], r.stderr


def test_hostile_profile_bytes_give_the_clear_error(tmp_path):
    """Whatever the bytes of a .csv or .npy, reading it either succeeds or raises SurfaceInputError naming
    surface.file (never another exception, which would be a traceback)."""
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    heads = st.sampled_from([b"", b"x_m,z_m\n", b"\x93NUMPY\x01\x00v\x00{'descr': '<f8', 'fortran_order': False, "
                                                 b"'shape': (3, 2), }"])

    @settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(head=heads, body=st.binary(max_size=300), ext=st.sampled_from([".csv", ".npy"]))
    def check(head, body, ext):
        path = tmp_path / ("f" + ext)
        path.write_bytes(head + body)
        try:
            surface_shapes.read_profile(str(path))
        except surface_input.SurfaceInputError as e:
            assert e.key == "surface.file"

    check()


def test_extreme_numbers_give_the_clear_error():
    """Every length, height and ratio of the new kinds at the float extremes (5e-324 ... 1.8e308) either
    passes or raises SurfaceInputError (no ZeroDivisionError, OverflowError: a traceback)."""
    import warnings
    tiny, huge = 5e-324, 1.7976931348623157e308
    vals = [tiny, 1e-300, 1e-12, 1e-3, 0.5, 1.0, 1e6, 1e300, huge]
    r = {"kind": "random", "rms_height": 2e-6, "hurst": 0.8, "short_cutoff": 1e-4, "long_cutoff": 1e-2, "length": 0.2}
    g = {"kind": "grating", "shape": "square", "amplitude": 1e-4, "wavelength": 2e-3, "duty": 0.5, "edge_radius": 0.0}
    s = {"kind": "sinusoid", "amplitude": 1e-4, "wavelength": 1e-2}
    cases = []
    for k in ("rms_height", "hurst", "short_cutoff", "long_cutoff", "length"):
        for v in vals:
            cases.append(scen(dict(r, **{k: v})))
            cases.append(scen(dict(s, roughness={**{x: r[x] for x in r if x != "kind"}, k: v})))
    for k in ("amplitude", "wavelength", "duty", "edge_radius"):
        for v in vals:
            for shape in ("square", "triangle", "sawtooth"):
                cases.append(scen(dict(g, shape=shape, **{k: v})))
    for k in ("position", "width", "height"):
        for v in vals + [-1.0, -huge]:
            for kind in ("bump", "pit", "step", "scratch"):
                cases.append(scen(dict(s, defects=[{"kind": kind, "position": 5e-3, "width": 1e-3, "height": 1e-5,
                                                    k: v}])))
    for dur, v in ((huge, 5e-3), (2.0, huge), (1e300, 1e-300), (tiny, 5e-3), (1e6, 1e-3)):
        for sec in (dict(s, defects=[{"kind": "bump", "position": 1e-3, "width": 1e-3, "height": 1e-5}]), r, g,
                    dict(s, roughness={"rms_height": 1e-6})):
            cases.append(scen(sec, duration=dur, velocity=v))
    passed = 0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        for d in cases:
            try:
                surface_checks.check_surface(d)
                passed += 1
            except surface_input.SurfaceInputError as e:
                assert e.key.startswith("surface.") or e.key.startswith("contact."), e.key
    assert 0 < passed < len(cases)
