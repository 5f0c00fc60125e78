"""The scenario keys of spec section 8 (surfaces beyond sinusoids): schema, resolution, errors, round trip.

- list-valued keys (surface.components, surface.defects): each item checked field by field, errors naming
  `surface.components[1].wavelength`; unknown fields refused with a hint; at most schema.MAX_ITEMS items;
  resolved to tuples of read-only, hashable mappings;
- the sub-section surface.roughness (three-level keys), nested by Scenario.data, written back by to_yaml;
- optional keys without a default resolve to None; surface.seed and surface.roughness.seed default to `seed`;
- each surface kind requires its own keys (the registry's `requires`);
- surface.file relative to the scenario file (for --set and sweeps too), recorded absolute, with its SHA-256;
- --set of whole lists and of one item's field; sweeps over both;
- a fuzz of list-valued and sub-section input: always a ScenarioError or a valid Scenario, never a traceback.
"""
import copy
import hashlib
import math
import pickle
import re
import warnings

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from conftest import MINIMAL, MINIMAL_YAML, PAPER
from hapamp_sim import cli
from hapamp_sim.blocks import surface
from hapamp_sim.config import named_files, schema
from hapamp_sim.config.scenario import Scenario, load_scenario
from hapamp_sim.config.sweep import expand, load_sweep
from hapamp_sim.config.yamlio import FrozenMap
from hapamp_sim.errors import ScenarioError

MS = "[{amplitude: 1e-4, wavelength: 20e-3}, {amplitude: 5e-5, wavelength: 5e-3, phase: 0.5}]"

#: Every key issue 11 adds, with a value other than its default (each one's round trip is tested).
NEW_VALUES = {
    "surface.components": ({"amplitude": 1e-4, "wavelength": 2e-2, "phase": 0.25},
                           {"amplitude": 5e-5, "wavelength": 5e-3, "phase": 0.0}),
    "surface.shape": "sawtooth",
    "surface.duty": 0.3,
    "surface.edge_radius": 1e-4,
    "surface.rms_height": 2e-6,
    "surface.hurst": 0.8,
    "surface.short_cutoff": 1e-4,
    "surface.long_cutoff": 1e-2,
    "surface.length": 0.1,
    "surface.seed": 17,
    "surface.periodic": True,
    "surface.roughness.rms_height": 5e-6,
    "surface.roughness.hurst": 0.6,
    "surface.roughness.short_cutoff": 2e-4,
    "surface.roughness.long_cutoff": 5e-3,
    "surface.roughness.length": 0.3,
    "surface.roughness.seed": 99,
    "surface.defects": ({"kind": "bump", "position": 0.01, "width": 1e-3, "height": 2e-5},
                        {"kind": "scratch", "position": 0.02, "width": 2e-4, "height": 1e-6}),
}
NEW_KEYS = tuple(NEW_VALUES) + ("surface.file", "surface.file_sha256")


@pytest.fixture
def scen(tmp_path):
    p = tmp_path / "scen.yaml"
    p.write_text(MINIMAL_YAML)
    return p


def _ms(**kw):
    d = copy.deepcopy(MINIMAL)
    d["surface"] = {"kind": "multisine", "components": [{"amplitude": 1e-4, "wavelength": 2e-2},
                                                         {"amplitude": 5e-5, "wavelength": 5e-3}]}
    d["platform"] = {"velocity": 10e-3}
    d.update(kw)
    return d


# --------------------------------------------------------------------------- the schema
def test_schema_has_the_section_8_keys():
    for path in NEW_KEYS:
        assert path in schema.KEY_BY_PATH, path
    k = schema.KEY_BY_PATH
    assert [f.path for f in k["surface.components"].items] == ["amplitude", "wavelength", "phase"]
    assert [f.path for f in k["surface.defects"].items] == ["kind", "position", "width", "height"]
    assert k["surface.defects"].items[0].choices == ("bump", "pit", "step", "scratch")
    assert k["surface.components"].max_items == k["surface.defects"].max_items == schema.MAX_ITEMS == 1000
    assert k["surface.duty"].gt == 0.0 and k["surface.duty"].lt == 1.0
    assert k["surface.hurst"].gt == 0.0 and k["surface.hurst"].le == 1.0
    assert k["surface.roughness.rms_height"].default == 0.0
    assert (k["surface.roughness.hurst"].default, k["surface.roughness.short_cutoff"].default,
            k["surface.roughness.long_cutoff"].default, k["surface.roughness.length"].default) == (
        0.8, 1e-4, 1e-2, 0.2)
    assert k["surface.shape"].choices == ("square", "triangle", "sawtooth")
    assert "surface.roughness" in schema.SECTIONS
    assert "multisine" in k["surface.kind"].choices
    # no longer required by every kind (multisine needs neither), still by sinusoid and flat
    assert not k["surface.amplitude"].required and not k["surface.wavelength"].required
    for name in ("sinusoid", "flat"):
        assert set(surface.KINDS[name].requires) == {"surface.amplitude", "surface.wavelength"}
    assert surface.KINDS["multisine"].requires == ("surface.components",)
    table = schema.markdown_table()
    assert "| `surface.components[].wavelength` | float | m |" in table
    assert "| `surface.roughness.seed` | int |" in table and "auto: seed" in table


# --------------------------------------------------------------------------- resolution
def test_defaults_none_and_auto_seeds():
    sc = Scenario.from_dict(_ms(seed=7))
    assert sc["surface.amplitude"] is None and sc["surface.wavelength"] is None
    assert sc["surface.rms_height"] is None and sc["surface.file"] is None and sc["surface.file_sha256"] is None
    assert sc["surface.seed"] == 7 and sc["surface.roughness.seed"] == 7
    assert {"surface.seed", "surface.roughness.seed", "surface.file_sha256"} <= sc.derived_keys
    assert sc["surface.defects"] == () and sc["surface.roughness.rms_height"] == 0.0
    # a derived seed follows the scenario's seed; a given one wins
    assert sc.with_overrides({"seed": 8})["surface.seed"] == 8
    sc2 = sc.with_overrides({"surface.seed": 3})
    assert sc2["surface.seed"] == 3 and sc2["surface.roughness.seed"] == 7
    assert sc2.with_overrides({"seed": 9})["surface.seed"] == 3


def test_data_nests_every_level_and_lists_are_frozen():
    sc = Scenario.from_dict(_ms(**{"surface.roughness": {"rms_height": 1e-6}}))
    d = sc.data
    assert d["surface"]["roughness"]["rms_height"] == 1e-6 and d["surface"]["roughness"]["seed"] == 0
    assert sc["surface.roughness"] == d["surface"]["roughness"]
    comps = d["surface"]["components"]
    assert isinstance(comps, tuple) and all(isinstance(c, FrozenMap) for c in comps)
    assert comps[0] == {"amplitude": 1e-4, "wavelength": 2e-2, "phase": 0.0}  # every field filled
    assert list(comps[1]) == ["amplitude", "wavelength", "phase"]
    with pytest.raises(TypeError):
        comps[0]["amplitude"] = 1.0
    # hashable and picklable: the batch runner hashes and pickles scenarios
    assert hash(sc) == hash(Scenario.from_dict(_ms(**{"surface.roughness": {"rms_height": 1e-6}})))
    assert pickle.loads(pickle.dumps(sc)) == sc and copy.deepcopy(sc) == sc
    assert sc["surface.components[1].wavelength"] == 5e-3


def test_existing_sinusoid_and_flat_scenarios_unchanged():
    """The paper's sinusoid lowers to the same kernel data as ever; flat still requires its keys."""
    sc = load_scenario(PAPER / "sbc_surface1.yaml")
    sf = surface.params(sc.data)
    assert (sf.amplitudes, sf.wavelengths, sf.phases, sf.period) == ((3e-4,), (1e-2,), (0.0,), 1e-2)
    assert sc["surface.components"] == () and sc["surface.defects"] == ()
    d = copy.deepcopy(MINIMAL)
    d["surface"] = {"kind": "flat", "amplitude": 0.0}
    with pytest.raises(ScenarioError, match=r"surface\.wavelength: required key missing for surface.kind flat"):
        Scenario.from_dict(d)
    d["surface"] = {"kind": "sinusoid", "wavelength": 1e-2}
    with pytest.raises(ScenarioError, match=r"surface\.amplitude: required key missing for surface.kind sinusoid"):
        Scenario.from_dict(d)


#: A surface section of a kind that owns each key (a key of another kind would be dropped, with a warning).
_OWNER = {"shape": {"kind": "grating", "amplitude": 5e-5, "wavelength": 1e-2, "shape": "triangle"},
          "random": {"kind": "random", "rms_height": 2e-6, "hurst": 0.8, "short_cutoff": 1e-4, "long_cutoff": 1e-2,
                     "length": 0.1},
          "profile": {"kind": "profile", "file": "p.csv", "periodic": True}}
_PROFILE = ("x_m,z_m\n" + "".join(f"{i * 1e-4!r},{1e-6 * math.sin(2 * math.pi * i / 100)!r}\n"
                                  for i in range(101))).encode()


def _owning(path):
    """_ms() with its surface switched to a kind that owns `path`."""
    d = _ms()
    leaf = path.split(".", 1)[1]
    for name, keys in (("shape", ("shape", "duty", "edge_radius")),
                       ("random", ("rms_height", "hurst", "short_cutoff", "long_cutoff", "length", "seed")),
                       ("profile", ("periodic", "file", "file_sha256"))):
        if leaf in keys:
            d["surface"] = dict(_OWNER[name])
    return d


@pytest.mark.parametrize("path", NEW_KEYS)
def test_round_trip_of_every_new_key(path, tmp_path):
    """The resolved scenario.yaml of a scenario giving this key (for a kind that owns it) loads back to an
    equal Scenario."""
    (tmp_path / "p.csv").write_bytes(_PROFILE)
    d = _owning(path)
    if path in ("surface.file", "surface.file_sha256"):
        if path == "surface.file_sha256":
            d["surface"]["file_sha256"] = hashlib.sha256(_PROFILE).hexdigest().upper()  # case-blind
    else:  # nested, as a file writes it
        node = d
        for part in path.split(".")[:-1]:
            node = node.setdefault(part, {})
        node[path.rsplit(".", 1)[1]] = NEW_VALUES[path]
    src = tmp_path / "given.yaml"
    src.write_text("")  # only its directory matters (surface.file is relative to it)
    sc = Scenario.from_dict(d, source=src)
    if path in NEW_VALUES:
        assert sc[path] == NEW_VALUES[path]
    text = sc.to_yaml()
    back = tmp_path / "elsewhere" / "resolved.yaml"
    back.parent.mkdir()
    back.write_text(text)
    again = load_scenario(back)
    assert again == sc and hash(again) == hash(sc)
    assert again[path] == sc[path] and (path == "surface.file_sha256" or sc[path] is not None)


def test_to_yaml_writes_lists_and_the_sub_section():
    sc = Scenario.from_dict(_ms(**{"surface.defects": [NEW_VALUES["surface.defects"][0]]}))
    text = sc.to_yaml()
    assert "  components:\n    - {amplitude: 0.0001, wavelength: 0.02, phase: 0.0}\n" in text
    assert "    - {kind: bump, position: 0.01, width: 0.001, height: 2e-05}\n" in text
    assert "  roughness:\n    rms_height:" in text
    assert re.search(r"\n  rms_height: +null  # m\n", text)  # an optional key: null


# --------------------------------------------------------------------------- errors
@pytest.mark.parametrize("surface_yaml, key, what", [
    ("{kind: multisine}", r"surface\.components", "required key missing for surface.kind multisine"),
    ("{kind: multisine, components: []}", r"surface\.components", "at least one component"),
    ("{kind: multisine, components: {amplitude: 1}}", r"surface\.components", "got a mapping"),
    ("{kind: multisine, components: 3}", r"surface\.components", "expected a list of mappings"),
    ("{kind: multisine, components: [{amplitude: 1e-4, wavelength: 1e-2}, {amplitude: 1e-4, wavelength: 0}]}",
     r"surface\.components\[1\]\.wavelength", "must be > 0, got 0"),
    ("{kind: multisine, components: [{amplitude: 1e-4, wavelenght: 1e-2}]}",
     r"surface\.components\[0\]\.wavelenght", r"unknown field \(did you mean 'wavelength'\?\)"),
    ("{kind: multisine, components: [{amplitude: 1e-4}]}", r"surface\.components\[0\]\.wavelength",
     "required field missing"),
    ("{kind: multisine, components: [{amplitude: 1e-4, wavelength: 1e-2, phase: null}]}",
     r"surface\.components\[0\]\.phase", "no value given"),
    ("{kind: multisine, components: [{amplitude: '1e-4', wavelength: 1e-2}]}",
     r"surface\.components\[0\]\.amplitude", r"remove the quotes"),
    ("{kind: multisine, components: [[1e-4, 1e-2]]}", r"surface\.components\[0\]", "expected a mapping"),
    ("{kind: sinusoid, amplitude: 1e-4, wavelength: 1e-2, defects: [{kind: dent, position: 0, width: 1e-3, "
     "height: 1e-5}]}", r"surface\.defects\[0\]\.kind", "must be one of bump | pit | step | scratch"),
    ("{kind: sinusoid, amplitude: 1e-4, wavelength: 1e-2, defects: [{kind: pit, position: 0, width: 1e-3, "
     "height: -1e-5}]}", r"surface\.defects\[0\]\.height", "must be > 0"),
    ("{kind: sinusoid, amplitude: 1e-4, wavelength: 1e-2, roughness: {hurst: 1.5}}",
     r"surface\.roughness\.hurst", "must be <= 1"),
    ("{kind: sinusoid, amplitude: 1e-4, wavelength: 1e-2, roughness: {rms: 1e-6}}",
     r"surface\.roughness\.rms", "unknown key"),
    ("{kind: sinusoid, amplitude: 1e-4, wavelength: 1e-2, roughness: 3}", r"surface\.roughness",
     "is a section"),
    ("{kind: sinusoid, amplitude: 1e-4, wavelength: 1e-2, duty: 1.0}", r"surface\.duty", "must be < 1"),
    ("{kind: sinusoid, amplitude: 1e-4, wavelength: 1e-2, shape: sine}", r"surface\.shape", "must be one of"),
    ("{kind: sinusoid, amplitude: 1e-4, wavelength: 1e-2, file: 3}", r"surface\.file", "expected a path"),
    ("{kind: profile, file: nope.csv}", r"surface\.file",
     r"nope\.csv: no such file"),
    ("{kind: sinusoid, amplitude: 1e-4, wavelength: 1e-2, file_sha256: abc}", r"surface\.file_sha256",
     "given without surface.file"),
    ("{kind: multisine, components: [{amplitude: 1e-4, wavelength: 1e-4}]}", r"surface\.components\[0\]"
     r"\.wavelength", "cannot follow the troughs"),
    ("{kind: multisine, components: [{amplitude: 1e-4, wavelength: 2e-3}, {amplitude: 1e-4, wavelength: 1e-3}]}",
     r"surface\.components", "may not follow the troughs"),
])
def test_errors_name_the_exact_key(tmp_path, surface_yaml, key, what):
    text = MINIMAL_YAML.replace("surface: {kind: sinusoid, amplitude: 0.3e-3, wavelength: 10e-3}",
                                "surface: " + surface_yaml).replace("duration: 10", "duration: 200")
    p = tmp_path / "s.yaml"
    p.write_text(text)
    with pytest.raises(ScenarioError, match=f"^{p}: {key}: .*{what}"):
        load_scenario(p)


def test_multisine_crest_beyond_the_arm_names_the_components():
    d = _ms(platform={"velocity": 1.0})
    d["surface"]["components"] = [{"amplitude": 0.03, "wavelength": 2.0}, {"amplitude": 0.03, "wavelength": 1.5}]
    with pytest.raises(ScenarioError, match=r"surface\.components: the sum of the components' amplitudes, 0\.06 m, "
                                            r"is more than the arm can reach"):
        Scenario.from_dict(d)


def test_bad_list_input_exits_2_with_one_line(tmp_path, capsys):
    p = tmp_path / "s.yaml"
    p.write_text(MINIMAL_YAML)
    assert cli.main(["validate", str(p), "--set", "surface.kind=multisine",
                     "--set", "surface.components=[{amplitude: 1e-4, wavelength: -1}]"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "Traceback" not in err
    assert f"{p}: surface.components[0].wavelength: must be > 0, got -1.0 (from --set)" in err


def test_list_length_limit():
    item = {"amplitude": 1e-9, "wavelength": 5e-3}
    d = _ms()
    d["surface"]["components"] = [item] * schema.MAX_ITEMS
    assert len(Scenario.from_dict(d)["surface.components"]) == schema.MAX_ITEMS
    d["surface"]["components"] = [item] * (schema.MAX_ITEMS + 1)
    with pytest.raises(ScenarioError, match=r"surface\.components: 1001 items is too many \(at most 1000\)"):
        Scenario.from_dict(d)


# --------------------------------------------------------------------------- surface.file
def test_file_relative_to_the_scenario_file(tmp_path, monkeypatch):
    d = tmp_path / "scenarios"
    d.mkdir()
    (d / "trace.csv").write_bytes(_PROFILE)
    scen = d / "s.yaml"  # the profile kind: surface.file is its key (another kind's would be dropped)
    scen.write_text(MINIMAL_YAML.replace("surface: {kind: sinusoid, amplitude: 0.3e-3, wavelength: 10e-3}",
                                         "surface: {kind: profile, file: trace.csv, periodic: true}"))
    monkeypatch.chdir(tmp_path)  # not the scenario's directory
    sc = load_scenario("scenarios/s.yaml")
    want = str((d / "trace.csv").resolve())
    assert sc["surface.file"] == want
    assert sc["surface.file_sha256"] == hashlib.sha256((d / "trace.csv").read_bytes()).hexdigest()
    # --set: relative to the scenario file too
    (d / "sub").mkdir()
    other = _PROFILE.replace(b"e-06", b"e-07")
    (d / "sub" / "other.csv").write_bytes(other)
    sc2 = load_scenario(scen, overrides=["surface.file=sub/other.csv"])
    assert sc2["surface.file"] == str((d / "sub" / "other.csv").resolve())
    assert sc2["surface.file_sha256"] == hashlib.sha256(other).hexdigest()
    assert sc.with_overrides(["surface.file=sub/other.csv"]) == sc2
    # a scenario with no file: relative to the current directory
    assert Scenario.from_dict({**MINIMAL, "surface": {"kind": "profile", "file": "scenarios/trace.csv",
                                                      "periodic": True}}
                              )["surface.file"] == want
    # the recorded SHA-256 is checked: a changed file is refused, naming the key
    text = sc.to_yaml()
    (d / "trace.csv").write_bytes(_PROFILE.replace(b"e-06", b"e-08"))
    rec = tmp_path / "rec.yaml"
    rec.write_text(text)
    with pytest.raises(ScenarioError, match=r"surface\.file_sha256: the scenario records .* the file is not the "
                                            r"one recorded"):
        load_scenario(rec)
    assert load_scenario(rec, overrides=["surface.file_sha256=null"])["surface.file_sha256"] == hashlib.sha256(
        (d / "trace.csv").read_bytes()).hexdigest()


def test_file_errors(tmp_path, monkeypatch):
    (tmp_path / "dir.csv").mkdir()
    big = tmp_path / "big.csv"
    big.write_bytes(b"0" * 2048)
    base = {**MINIMAL, "surface": {"kind": "profile"}}  # surface.file is the profile kind's key
    with pytest.raises(ScenarioError, match=r"surface\.file: .*dir\.csv: is a directory"):
        Scenario.from_dict({**base, "surface.file": str(tmp_path / "dir.csv")})
    monkeypatch.setattr(named_files, "MAX_SURFACE_FILE_BYTES", 1024)
    with pytest.raises(ScenarioError, match=r"surface\.file: .*big\.csv: 2048 bytes is too large"):
        Scenario.from_dict({**base, "surface.file": str(big)})
    with pytest.raises(ScenarioError, match=r"surface\.file: .*: not a regular file"):
        Scenario.from_dict({**base, "surface.file": "/dev/zero"})
    with pytest.raises(ScenarioError, match=r"surface\.file: must not be empty"):
        Scenario.from_dict({**base, "surface.file": " "})
    with pytest.raises(ScenarioError, match=r"surface\.file: not a usable path \(a control character") as e:
        Scenario.from_dict({**base, "surface.file": "a\nb.csv"})  # found by the fuzz: a two-line message
    assert "\n" not in str(e.value)


# --------------------------------------------------------------------------- --set and sweeps of lists
def test_set_whole_lists_and_item_fields(scen):
    sc = load_scenario(scen, overrides=["surface.kind=multisine", "surface.components=" + MS,
                                        "platform.velocity=10e-3"])
    assert sc["surface.components"][1] == {"amplitude": 5e-5, "wavelength": 5e-3, "phase": 0.5}
    sc2 = load_scenario(scen, overrides=["surface.kind=multisine", "surface.components=" + MS,
                                         "platform.velocity=10e-3", "surface.components[1].phase=1.5"])
    assert sc2["surface.components"][1]["phase"] == 1.5 and sc2["surface.components"][0] == sc["surface.components"][0]
    assert sc.with_overrides(["surface.components[0].amplitude=2e-4"])["surface.components[0].amplitude"] == 2e-4
    with pytest.raises(ScenarioError, match=r"surface\.defects\[0\]\.height: no item 0: surface\.defects has 0 items"):
        sc.with_overrides(["surface.defects[0].height=1e-6"])
    with pytest.raises(ScenarioError, match=r"surface\.components\[1\]\.phse: unknown field \(did you mean 'phase'"):
        sc.with_overrides(["surface.components[1].phse=1"])
    with pytest.raises(ScenarioError, match=r"surface\.components\[1\]\.amplitude: expected a number"):
        sc.with_overrides(["surface.components[1].amplitude=big"])
    sc3 = sc.with_overrides({"surface.roughness": {"rms_height": 1e-6}})
    assert sc3["surface.roughness.rms_height"] == 1e-6 and sc3["surface.components"] == sc["surface.components"]


def test_sweep_over_whole_lists_and_item_fields(tmp_path):
    d = tmp_path / "sc"
    d.mkdir()
    base = d / "base.yaml"
    base.write_text(MINIMAL_YAML.replace("surface: {kind: sinusoid, amplitude: 0.3e-3, wavelength: 10e-3}",
                                         "surface: {kind: multisine, components: " + MS + "}")
                    .replace("duration: 10", "duration: 20"))
    (d / "p.csv").write_bytes(_PROFILE)
    (d / "profile.yaml").write_text(MINIMAL_YAML.replace("surface: {kind: sinusoid, amplitude: 0.3e-3, wavelength: 10e-3}",
                                                         "surface: {kind: profile, periodic: true}"))
    sw = tmp_path / "sweeps" / "sw.yaml"
    sw.parent.mkdir()
    # a set surface.file: relative to the base's folder (the profile kind's key)
    sw.write_text("base: ../sc/profile.yaml\nset: {surface.file: p.csv}\ngrid:\n  seed: [1, 2]\n")
    cases = expand(load_sweep(sw))
    assert [c.error for c in cases] == [None] * 2
    assert all(c.scenario["surface.file"] == str((d / "p.csv").resolve()) for c in cases)  # the base's folder
    sw.write_text("base: ../sc/base.yaml\ngrid:\n"
                  "  surface.components: [[{amplitude: 1e-4, wavelength: 2e-2}], " + MS + "]\n"
                  "  surface.components[0].amplitude: [1e-4, 2e-4]\n")
    cases = expand(load_sweep(sw))
    assert [c.error for c in cases] == [None] * 4
    assert [len(c.scenario["surface.components"]) for c in cases] == [1, 1, 2, 2]
    assert [c.scenario["surface.components"][0]["amplitude"] for c in cases] == [1e-4, 2e-4] * 2
    assert len({c.id for c in cases}) == 4
    assert "surface.components[0].amplitude=0.0002" in cases[1].label()
    sw.write_text("base: ../sc/base.yaml\ngrid:\n  surface.components: [[{amplitude: 1e-4, wavelength: 0}]]\n")
    with pytest.raises(ScenarioError, match=r"sw\.yaml: grid\.surface\.components\[0\]\[0\]\.wavelength: must be > 0"):
        load_sweep(sw)
    sw.write_text("base: ../sc/base.yaml\nset:\n  surface.defects[0].hieght: 1\n")
    with pytest.raises(ScenarioError, match=r"set\.surface\.defects\[0\]\.hieght: unknown field \(did you mean"):
        load_sweep(sw)


# --------------------------------------------------------------------------- fuzz
_FIELD = st.sampled_from(["amplitude", "wavelength", "phase", "kind", "position", "width", "height",
                          "wavelenght", "x", ""])
_SCALAR = st.one_of(st.none(), st.booleans(), st.integers(-10, 10),
                    st.floats(allow_nan=True, allow_infinity=True, width=64),
                    st.sampled_from([1e-4, 5e-3, 2e-2, 0.0, -1e-3, "bump", "pit", "step", "1e-3", "", "x"]))
_GOOD_COMPONENT = st.fixed_dictionaries({"amplitude": st.floats(0.0, 1e-4), "wavelength": st.floats(5e-3, 2e-2)},
                                        optional={"phase": st.floats(-10.0, 10.0)})
_GOOD_DEFECT = st.fixed_dictionaries({"kind": st.sampled_from(["bump", "pit", "step", "scratch"]),
                                     "position": st.floats(-0.01, 0.05), "width": st.floats(1e-4, 1e-2),
                                     "height": st.floats(1e-7, 1e-4)})
_ITEM = st.one_of(st.dictionaries(_FIELD, _SCALAR, max_size=5), _SCALAR, st.lists(_SCALAR, max_size=2))


def _list_of(good):
    """Mostly well-formed lists (so valid scenarios come out), some with a bad item, some not lists."""
    well = st.lists(good, max_size=3)
    return st.one_of(well, well, well, well, st.lists(st.one_of(good, _ITEM), max_size=4), _SCALAR,
                     st.dictionaries(_FIELD, _SCALAR, max_size=2))


_GOOD_ROUGH = st.fixed_dictionaries({}, optional={"rms_height": st.floats(0.0, 1e-5), "hurst": st.floats(0.1, 1.0),
                                                  "seed": st.integers(0, 2**63 - 1)})
_ROUGH = st.one_of(
    _GOOD_ROUGH, _GOOD_ROUGH, _GOOD_ROUGH, _SCALAR, st.dictionaries(st.sampled_from(["rms_height", "hurst", "short_cutoff", "long_cutoff", "length", "seed",
                                              "rms", "roughness"]), _SCALAR, max_size=4))


@settings(max_examples=500, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kind=st.sampled_from(["multisine", "sinusoid", "flat"]), components=_list_of(_GOOD_COMPONENT),
       defects=_list_of(_GOOD_DEFECT), roughness=_ROUGH,
       indexed=st.one_of(st.none(), st.tuples(st.sampled_from(["surface.components", "surface.defects"]),
                                              st.integers(0, 3), _FIELD, _SCALAR)))
def test_fuzz_list_and_sub_section_input(kind, components, defects, roughness, indexed):
    """Any list-valued or sub-section input (and item-field override) is a one-line ScenarioError or a valid,
    hashable Scenario whose resolved YAML loads back equal."""
    d = copy.deepcopy(MINIMAL)
    d["duration"] = 30.0
    d["surface"] = {"kind": kind, "amplitude": 1e-4, "wavelength": 1e-2, "components": components,
                    "defects": defects, "roughness": roughness}
    try:
        sc = Scenario.from_dict(d)
        if indexed is not None:
            key, i, field, value = indexed
            sc = sc.with_overrides({f"{key}[{i}].{field}": value} if field else {key: value})
    except ScenarioError as e:
        assert "\n" not in str(e)
        event("refused")
        return
    event("valid")
    hash(sc)
    assert load_scenario_text(sc.to_yaml()) == sc


def load_scenario_text(text):
    import tempfile
    from pathlib import Path
    with tempfile.TemporaryDirectory() as t:
        p = Path(t) / "s.yaml"
        p.write_text(text)
        return load_scenario(p)


_TEXT = st.one_of(st.text(max_size=60),
                  st.lists(st.sampled_from(["[", "]", "{", "}", ", ", ": ", "amplitude", "wavelength", "phase",
                                            "kind", "bump", "1e-4", "5e-3", "-1", "null", "&a", "*a", "!!int",
                                            "'x'", "\n", "- "]), max_size=20).map("".join))


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(key=st.sampled_from(["surface.components", "surface.defects", "surface.roughness", "surface.roughness.hurst",
                            "surface.components[0].amplitude", "surface.defects[0].kind", "surface.file"]),
       text=_TEXT)
def test_fuzz_set_text_of_lists(key, text):
    """`--set KEY=TEXT` for the list-valued and sub-section keys: a one-line ScenarioError or a Scenario."""
    base = {**MINIMAL, "surface": {"kind": "multisine", "components": [{"amplitude": 1e-4, "wavelength": 5e-3}],
                                   "defects": [{"kind": "bump", "position": 0.01, "width": 1e-3, "height": 1e-5}]}}
    sc = Scenario.from_dict(base)
    try:
        sc2 = sc.with_overrides([f"{key}={text}"])
    except ScenarioError as e:
        assert "\n" not in str(e)
        return
    hash(sc2)


# --------------------------------------------------------------------------- keys of another kind (issue 24)
def test_a_surface_key_of_another_kind_is_dropped_with_a_warning_naming_its_kind(tmp_path):
    """surface.duty on a sinusoid: one line naming the key and the kind that owns it; the value is dropped
    (the key resolves as if not given: the resolved YAML has its default, not the value written)."""
    from hapamp_sim.config.scenario import KeyOfAnotherKind
    d = copy.deepcopy(MINIMAL)
    d["surface"] = dict(d["surface"], duty=0.3, rms_height=2e-6)
    with pytest.warns(KeyOfAnotherKind) as got:
        sc = Scenario.from_dict(d)
    lines = [str(w.message) for w in got if issubclass(w.category, KeyOfAnotherKind)]
    assert any(m.startswith("surface.duty: is a key of surface.kind grating, not of sinusoid") for m in lines), lines
    assert any("surface.rms_height: is a key of surface.kind random, not of sinusoid" in m
               and "use surface.roughness.rms_height" in m for m in lines), lines
    assert all("\n" not in m for m in lines)
    assert sc["surface.duty"] == schema.KEY_BY_PATH["surface.duty"].default and sc["surface.rms_height"] is None
    text = sc.to_yaml()
    assert "0.3" not in re.findall(r"^  duty:.*$", text, re.M)[0] and "2e-06" not in text
    with warnings.catch_warnings():  # the resolved scenario loads back without a word
        warnings.simplefilter("error", KeyOfAnotherKind)
        (tmp_path / "r.yaml").write_text(text)
        assert load_scenario(tmp_path / "r.yaml") == sc


def test_defaults_and_inherited_surface_keys_are_not_warned_about(tmp_path):
    """A value equal to the schema default (a resolved scenario.yaml records them all) and the keys of a base
    whose surface.kind an override switches go without a word, and are dropped all the same."""
    from hapamp_sim.config.scenario import KeyOfAnotherKind
    d = copy.deepcopy(MINIMAL)
    d["surface"] = dict(d["surface"], duty=schema.KEY_BY_PATH["surface.duty"].default)
    with warnings.catch_warnings():
        warnings.simplefilter("error", KeyOfAnotherKind)
        Scenario.from_dict(d)
        grating = copy.deepcopy(MINIMAL)
        grating["surface"] = {"kind": "grating", "amplitude": 5e-5, "wavelength": 1e-2, "shape": "triangle",
                              "duty": 0.3}
        base = Scenario.from_dict(grating)
        assert base["surface.duty"] == 0.3
        switched = base.with_overrides(["surface.kind=sinusoid"])  # duty inherited from the grating base
    assert switched["surface.duty"] == schema.KEY_BY_PATH["surface.duty"].default
    assert re.findall(r"^  duty:.*$", switched.to_yaml(), re.M) == re.findall(
        r"^  duty:.*$", Scenario.from_dict(MINIMAL).to_yaml(), re.M)
