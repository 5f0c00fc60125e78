"""The output guard (hapamp_sim/results/outguard.py; issue 31): every command that writes, against every
collision of its output with what it reads or with another command's folder, an empty --out, a link and a
dangling link named as the output; and temporary names that cannot take over a file that is already there.

Every refusal is exit 2 with one line naming the output and what it collides with, before any simulation, and
leaves every file, folder and link under the test's folder as it was (tree() compares bytes and link targets).
"""
from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest

from hapamp_sim import cli
from hapamp_sim.config import plugins as plugin_registry
from hapamp_sim.results import outguard, runfolder

from conftest import REPO
from test_plugins import law_text

SURFACES = REPO / "scenarios" / "surfaces"
THRESHOLDS = REPO / "hapamp_sim" / "data" / "perception_thresholds.csv"

#: The scenario every command reads: a profile surface (surface.file), a threshold table
#: (perception.thresholds) and a plug-in file (plugins), all relative to the scenario file.
SCENARIO = """\
name: guarded
duration: 0.4
timestep: 35.0e-6
seed: 1
plugins: [law.py]
controller: {kind: sbc, position_scale: 3.0, force_scale: 3.0, kp: 1500.0, kd: 1000.0, cf: 1.0}
platform: {velocity: 20.0e-3, start: time, start_time: 0.05}
analysis: {settle_time: 0.0}
contact: {model: analytic}
surface: {kind: profile, file: trace.csv}
perception: {thresholds: thr.csv}
master: {mass: 0.643}
replica: {mass: 0.106}
"""
OVERLAY = "master: {model_viscous_friction: 0.5}\n"


# --------------------------------------------------------------------------- the lab
@pytest.fixture
def lab(tmp_path, monkeypatch):
    """tmp_path/lab: the scenario and everything it reads, an overlay, a sweep, a second plug-in for --plugin, two
    run folders, a batch folder, and folders carrying each kind of marker; the current folder is tmp_path."""
    before = set(plugin_registry._BY_PATH)
    d = tmp_path / "lab"
    d.mkdir()
    (d / "s.yaml").write_text(SCENARIO)
    shutil.copy(SURFACES / "measured_trace.csv", d / "trace.csv")
    shutil.copy(THRESHOLDS, d / "thr.csv")
    (d / "law.py").write_text(law_text())
    (d / "extra.py").write_text(law_text("plugextra"))
    (d / "ov.yaml").write_text(OVERLAY)
    (d / "sweep.yaml").write_text("name: guarded_sweep\nbase: s.yaml\n")
    (d / "README.md").write_text(f"# t\n{cli.README_BEGIN}\n{cli.README_END}\n")
    for name, kind in (("R1", None), ("R2", None), ("LIN", "linear"), ("STAB", "stability"), ("FRF", "frf"),
                       ("PERC", "perceive"), ("CLS", "classify")):
        f = d / name
        (f / "figures").mkdir(parents=True)
        (f / runfolder.MARKER).write_text(runfolder.marker_text(**({"kind": kind} if kind else {})))
        (f / "summary.json").write_text("{}\n")
    (d / "B" / "cases").mkdir(parents=True)
    (d / "B" / runfolder.BATCH_MARKER).write_text(runfolder.marker_text(sweep="x"))
    (d / "STG").mkdir()
    (d / "STG" / runfolder.STAGING_MARKER).write_text(json.dumps(
        {"package": runfolder.PACKAGE, "kind": "staging", "pid": 1, "host": "elsewhere", "started": 0.0}))
    (d / "elsewhere").mkdir()
    (d / "elsewhere" / "target.txt").write_text("not yours to change")
    monkeypatch.chdir(tmp_path)
    yield d
    for path in [p for p in plugin_registry._BY_PATH if p not in before]:
        plugin_registry.unload(path)


def tree(folder: Path) -> dict:
    """Every path under folder: a file's bytes, a link's target (never followed), None for a folder."""
    out = {}
    for root, dirs, files in os.walk(folder):
        for n in dirs + files:
            p = Path(root) / n
            key = str(p.relative_to(folder))
            if p.is_symlink():
                out[key] = ("link", os.readlink(p))
            elif p.is_dir():
                out[key] = None
            else:
                out[key] = p.read_bytes()
    return out


def one_line(err: str) -> str:
    assert "Traceback" not in err, err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    return lines[0]


# --------------------------------------------------------------------------- every command, every collision
FILE, FOLDER = "file", "folder"

#: command -> (kind of output, its file suffix, argv given the lab and the --out)
COMMANDS = {
    "run": (FOLDER, "", lambda d, o: ["run", str(d / "s.yaml"), "--overlay", str(d / "ov.yaml"),
                                      "--plugin", str(d / "extra.py"), "--out", o]),
    "model": (FILE, ".xml", lambda d, o: ["model", str(d / "s.yaml"), "--overlay", str(d / "ov.yaml"),
                                          "--plugin", str(d / "extra.py"), "--out", o]),
    "identify": (FILE, ".yaml", lambda d, o: ["identify", str(d / "s.yaml"), "--overlay", str(d / "ov.yaml"),
                                              "--plugin", str(d / "extra.py"), "--out", o]),
    "linear": (FOLDER, "", lambda d, o: ["linear", str(d / "s.yaml"), "--overlay", str(d / "ov.yaml"),
                                         "--plugin", str(d / "extra.py"), "--out", o]),
    "stability": (FOLDER, "", lambda d, o: ["stability", str(d / "s.yaml"), "--overlay", str(d / "ov.yaml"),
                                            "--plugin", str(d / "extra.py"), "--grid", "controller.kp=1000:2000:2",
                                            "--grid", "controller.kd=500:1000:2", "--out", o]),
    "frf": (FOLDER, "", lambda d, o: ["frf", str(d / "s.yaml"), "--overlay", str(d / "ov.yaml"),
                                      "--plugin", str(d / "extra.py"), "--out", o]),
    "perceive": (FOLDER, "", lambda d, o: ["perceive", str(d / "s.yaml"), "--overlay", str(d / "ov.yaml"),
                                           "--plugin", str(d / "extra.py"), "--out", o]),
    "render": (FILE, ".png", lambda d, o: ["render", str(d / "s.yaml"), "--overlay", str(d / "ov.yaml"),
                                           "--plugin", str(d / "extra.py"), "--out", o]),
    "batch": (FOLDER, "", lambda d, o: ["batch", str(d / "sweep.yaml"), "--overlay", str(d / "ov.yaml"),
                                        "--plugin", str(d / "extra.py"), "--progress", "none", "--out", o]),
    "compare": (FILE, ".png", lambda d, o: ["compare", str(d / "R1"), str(d / "R2"), "--out", o]),
    "classify": (FOLDER, "", lambda d, o: ["classify", str(d / "B"), "--out", o]),
    "record": (FILE, ".npz", lambda d, o: ["record", str(d / "R1"), "--out", o]),
    "export": (FILE, ".wav", lambda d, o: ["export", str(d / "R1"), "--out", o]),
    "keys --update": (FILE, ".md", lambda d, o: ["keys", "--plugin", str(d / "extra.py"), "--update", o]),
}
SCENARIO_COMMANDS = ("run", "model", "identify", "linear", "stability", "frf", "perceive", "render", "batch")

#: collision -> (the --out, relative to the lab, or a function making it; what the message must name besides it)
READS = {
    "the scenario": ("s.yaml", "s.yaml"),
    "an overlay": ("ov.yaml", "ov.yaml"),
    "surface.file": ("trace.csv", "trace.csv"),
    "perception.thresholds": ("thr.csv", "thr.csv"),
    "the scenario's plug-in": ("law.py", "law.py"),
    "a --plugin file": ("extra.py", "extra.py"),
}
MARKED = {  # an output inside each kind of marked folder: what the message names
    "inside a run folder": ("R1/{x}", "R1"),
    "deep inside a run folder": ("R1/figures/sub/{x}", "R1"),
    "inside a linear folder": ("LIN/{x}", "LIN"),
    "inside a stability folder": ("STAB/{x}", "STAB"),
    "inside a frf folder": ("FRF/{x}", "FRF"),
    "inside a perceive folder": ("PERC/{x}", "PERC"),
    "inside a classify folder": ("CLS/{x}", "CLS"),
    "inside a batch folder": ("B/cases/{x}", "B"),
    "inside another process's staging folder": ("STG/{x}", "STG"),
}


def _link(d: Path, name: str, to: str) -> str:
    (d / name).symlink_to(to)
    return str(d / name)


def _hard(d: Path, name: str, to: str) -> str:
    os.link(d / to, d / name)
    return str(d / name)


def cases():
    for cmd, (kind, suffix, _) in COMMANDS.items():
        x = "x" + suffix
        if cmd in SCENARIO_COMMANDS:
            for what, (rel, needle) in READS.items():
                yield cmd, what, rel, needle
            yield cmd, "a link to the scenario", lambda d: _link(d, "l" + suffix, "s.yaml"), "s.yaml"
            yield cmd, "a hard link to the surface file", lambda d: _hard(d, "h" + suffix, "trace.csv"), "trace.csv"
            yield cmd, "the folder holding the scenario", ".", "sweep.yaml" if cmd == "batch" else "s.yaml"
        if cmd == "batch":
            yield cmd, "the sweep file", "sweep.yaml", "sweep.yaml"
        if cmd == "compare":
            yield cmd, "an input run folder", "R2", "R2"
            yield cmd, "inside an input run folder", "R2/cmp.png", "R2"
            yield cmd, "a run figure of an input", "R1/figures/position.png", "R1"
        if cmd == "classify":
            yield cmd, "the input batch folder", "B", "B"
            yield cmd, "inside the input batch folder", "B/cls", "B"
        if cmd == "keys --update":
            yield cmd, "a --plugin file", "extra.py", "extra.py"
        for what, (rel, needle) in MARKED.items():
            yield cmd, what, rel.format(x=x), needle
        yield cmd, "empty", "", "--out" if cmd != "keys --update" else "--update"
        yield cmd, "a link to a new name elsewhere", lambda d: _link(d, "n" + suffix, "elsewhere/new" + suffix), \
            "symbolic link"
        yield cmd, "a link to an existing file elsewhere", lambda d: _link(d, "e" + suffix, "elsewhere/target.txt"), \
            "symbolic link"
        yield cmd, "a dangling link", lambda d: _link(d, "g" + suffix, "nowhere/at/all" + suffix), "dangling"


CASES = list(cases())


@pytest.mark.parametrize("cmd, what, out, needle", CASES, ids=[f"{c}: {w}" for c, w, _, _ in CASES])
def test_every_command_refuses_every_collision(lab, capsys, cmd, what, out, needle):
    _, _, argv = COMMANDS[cmd]
    out = out(lab) if callable(out) else ("" if out == "" else str(lab / out))
    before = tree(lab.parent)
    rc = cli.main(argv(lab, out))
    line = one_line(capsys.readouterr().err)
    assert rc == 2, line
    if needle not in ("symbolic link", "dangling", "--out", "--update"):
        needle = str(lab / needle)  # the path it collides with, as the user gave it or absolute
    assert needle in line and (out in line or out == ""), (out, needle, line)
    assert tree(lab.parent) == before  # nothing written, nothing changed, no temporary name left


def test_report_refuses_a_link_a_dangling_link_and_an_empty_run_dir(lab, capsys):
    before = tree(lab.parent)
    for run_dir, needle in ((_link(lab, "RL", "R1"), "symbolic link"), (_link(lab, "RD", "gone"), "dangling"),
                            ("", "RUN_DIR")):
        before = tree(lab.parent)
        assert cli.main(["report", run_dir]) == 2
        line = one_line(capsys.readouterr().err)
        assert needle in line and run_dir in line, line
        assert tree(lab.parent) == before


def test_every_writing_command_is_in_the_table():
    """A command added later that writes (an --out or --update option) gets its row in COMMANDS (and its _guard
    call in cli.py); `report` writes into its RUN_DIR (test_report_refuses_...)."""
    sub = next(a for a in cli._parser()._actions if getattr(a, "choices", None) and "run" in a.choices)
    writers = {name for name, p in sub.choices.items()
               if any(o in ("--out", "--update") for a in p._actions for o in a.option_strings)}
    assert writers == {c.split()[0] for c in COMMANDS}
    assert set(sub.choices) - writers == {"validate", "view", "report"}


# --------------------------------------------------------------------------- what the guard lets through
def test_a_new_output_beside_the_inputs_is_allowed(lab):
    reads = [("scenario", lab / "s.yaml"), ("run folder", lab / "R1")]
    for kind in ("file", "folder"):
        assert outguard.check_output(str(lab / "new"), reads, kind=kind) == lab / "new"
    assert outguard.check_output("rel", reads) == Path.cwd() / "rel"


def test_links_above_the_output_are_followed(lab):
    (lab / "via").symlink_to(lab / "elsewhere", target_is_directory=True)
    assert outguard.check_output(str(lab / "via" / "m.xml"), [("scenario", lab / "s.yaml")]) == lab / "via" / "m.xml"
    (lab / "into_run").symlink_to(lab / "R1", target_is_directory=True)  # ... and seen through for markers
    with pytest.raises(outguard.OutputRefused, match="R1, a hapamp run folder"):
        outguard.check_output(str(lab / "into_run" / "m.xml"))


def test_report_redraws_a_batch_case_and_keys_updates_its_own_file(lab):
    case = lab / "B" / "cases" / "0123456789ab"
    case.mkdir()
    assert outguard.check_output(str(case), kind="redraw", option="RUN_DIR") == case
    assert outguard.check_output(str(lab / "README.md"), [("plug-in", lab / "extra.py")], option="--update")


def test_this_process_s_own_staging_folder_takes_its_writes(lab):
    """stability --check runs its batch inside its own staging folder: allowed while this process holds it."""
    st = runfolder.Staging(lab / "stab")
    try:
        assert runfolder.own_staging(st.path)
        assert outguard.check_output(str(st.path / "checks"), kind="folder") == st.path / "checks"
    finally:
        st.release()
    assert not (lab / "stab").exists() and not list(lab.glob(".stab.*"))


def test_a_batch_inside_this_process_s_staging_folder_runs_and_elsewhere_is_refused(lab, capsys):
    """run_batch's own guard: the stability --check path (its batch in the stability folder's staging folder)."""
    from hapamp_sim.batch import run_batch
    st = runfolder.Staging(lab / "stab")
    try:
        res = run_batch(str(lab / "sweep.yaml"), st.path / "checks", dry_run=True)
        assert res.counts["cases"] == 1
    finally:
        st.release()
    with pytest.raises(outguard.OutputRefused, match="staging folder"):
        run_batch(str(lab / "sweep.yaml"), lab / "STG" / "checks", dry_run=True)
    capsys.readouterr()


def test_the_lab_s_commands_write_where_nothing_collides(lab, capsys):
    """The same scenario, overlay and plug-ins as the collisions: a fresh output is written (no false refusal)."""
    assert cli.main(["model", str(lab / "s.yaml"), "--overlay", str(lab / "ov.yaml"), "--plugin", str(lab / "extra.py"),
                     "--out", str(lab / "elsewhere" / "m.xml")]) == 0, capsys.readouterr().err
    assert (lab / "elsewhere" / "m.xml").read_text().lstrip().startswith("<mujoco")
    assert cli.main(["keys", "--plugin", str(lab / "extra.py"), "--update", str(lab / "README.md")]) == 0
    assert "controller.kp" in (lab / "README.md").read_text()
    capsys.readouterr()


def test_an_unusable_name_is_one_line(lab, capsys):
    for out in (str(lab / ("x" * 300)), str(lab / "s.yaml" / "under-a-file")):
        assert cli.main(["batch", str(lab / "sweep.yaml"), "--progress", "none", "--out", out]) == 2
        one_line(capsys.readouterr().err)


# --------------------------------------------------------------------------- temporary names (part 2)
@pytest.fixture
def clash(monkeypatch):
    """secrets.token_hex gives "aaaaaaaa" first, then fresh tokens: a user's file with that name is the clash."""
    import itertools
    tokens = itertools.chain(["aaaaaaaa"], (f"{i:08x}" for i in itertools.count(1)))
    monkeypatch.setattr(runfolder.secrets, "token_hex", lambda n=4: next(tokens))


def test_write_atomic_never_takes_over_or_deletes_an_existing_temporary_name(tmp_path, clash):
    pid = os.getpid()
    p = tmp_path / "fig.png"
    theirs = {f".fig.png.tmp-{pid}-aaaaaaaa.png": b"theirs (the first name tried)",
              f".fig.png.tmp-{pid}-0.png": b"theirs (the name earlier versions used)",
              f".fig.png.tmp-{pid}": b"theirs"}
    for n, b in theirs.items():
        (tmp_path / n).write_bytes(b)
    runfolder.write_atomic(p, b"new")
    assert p.read_bytes() == b"new"
    assert {n: (tmp_path / n).read_bytes() for n in theirs} == theirs
    assert sorted(q.name for q in tmp_path.iterdir()) == sorted([*theirs, "fig.png"])

    def fails(tmp):
        tmp.write_bytes(b"half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        runfolder.write_atomic(p, fails)
    assert p.read_bytes() == b"new" and {n: (tmp_path / n).read_bytes() for n in theirs} == theirs
    assert sorted(q.name for q in tmp_path.iterdir()) == sorted([*theirs, "fig.png"])


def test_write_atomic_gives_up_cleanly_when_every_name_is_taken(tmp_path, monkeypatch):
    monkeypatch.setattr(runfolder.secrets, "token_hex", lambda n=4: "aaaaaaaa")
    taken = tmp_path / f".r.csv.tmp-{os.getpid()}-aaaaaaaa.csv"
    taken.write_text("theirs")
    with pytest.raises(FileExistsError):
        runfolder.write_atomic(tmp_path / "r.csv", "new")
    assert taken.read_text() == "theirs" and sorted(q.name for q in tmp_path.iterdir()) == [taken.name]


def test_write_atomic_replaces_a_link_never_writes_through_it(tmp_path):
    (tmp_path / "target").write_text("theirs")
    (tmp_path / "out.csv").symlink_to(tmp_path / "target")
    runfolder.write_atomic(tmp_path / "out.csv", "new")
    assert not (tmp_path / "out.csv").is_symlink() and (tmp_path / "out.csv").read_text() == "new"
    assert (tmp_path / "target").read_text() == "theirs"


def test_staging_never_takes_over_an_existing_folder_and_holds_its_marker(tmp_path, clash):
    pid = os.getpid()
    for n in (f".run.tmp-{pid}", f".run.tmp-{pid}-aaaaaaaa"):  # the old fixed name, and the first name tried
        (tmp_path / n).mkdir()
        (tmp_path / n / "thesis.tex").write_text("theirs")
    st = runfolder.Staging(tmp_path / "run")
    assert st.path.name == f".run.tmp-{pid}-00000001" and runfolder.staging_path(tmp_path / "run") == st.path
    doc = runfolder.read_staging_marker(st.path)
    import socket
    import time
    assert doc["pid"] == pid and doc["host"] == socket.gethostname() and doc["package"] == "hapamp-sim"
    assert doc["kind"] == "staging" and abs(doc["started"] - time.time()) < 60
    assert doc["out"] == str(tmp_path / "run")
    if doc["process_started"] is not None:
        assert doc["process_started"] <= doc["started"] + 1
    st.release()
    assert sorted(p.name for p in tmp_path.iterdir()) == [f".run.tmp-{pid}", f".run.tmp-{pid}-aaaaaaaa"]
    assert all((tmp_path / n / "thesis.tex").read_text() == "theirs" for n in
               (f".run.tmp-{pid}", f".run.tmp-{pid}-aaaaaaaa"))


def test_staging_removes_only_the_folder_it_made(tmp_path):
    st = runfolder.Staging(tmp_path / "run")
    made = st.path
    os.rename(made, tmp_path / "moved")  # someone moves ours away and puts theirs under its name
    made.mkdir()
    (made / "theirs.txt").write_text("theirs")
    st.release()
    assert (made / "theirs.txt").read_text() == "theirs" and (tmp_path / "moved").is_dir()


def test_publish_fills_the_held_staging_folder_and_replaces_without_deleting_others(tmp_path, clash):
    pid = os.getpid()
    out = tmp_path / "run"
    layout = runfolder.RUN

    def fill(tmp):
        for n in runfolder.REQUIRED:
            if n != runfolder.MARKER:
                (tmp / n).write_text("x")
    st = runfolder.Staging(out)
    held, seen = st.path, []
    runfolder.publish(out, lambda tmp: (seen.append(tmp), fill(tmp)), layout=layout)
    st.release()
    assert seen == [held] and held.name == f".run.tmp-{pid}-aaaaaaaa"  # the very folder made before "simulating"
    assert runfolder.not_a_run(out) is None  # the staging marker is not left in the folder
    assert not (out / runfolder.STAGING_MARKER).exists()
    for n in (f".run.old-{pid}", f".run.old-{pid}-00000002"):  # the old fixed name; a name this replace may try
        (tmp_path / n).mkdir()
        (tmp_path / n / "keep.txt").write_text("theirs")
    runfolder.publish(out, fill, overwrite=True)
    assert runfolder.not_a_run(out) is None
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["run", f".run.old-{pid}", f".run.old-{pid}-00000002"])
    assert all((tmp_path / n / "keep.txt").read_text() == "theirs"
               for n in (f".run.old-{pid}", f".run.old-{pid}-00000002"))


def test_a_run_through_the_cli_leaves_every_temporary_name_of_others(lab, capsys, monkeypatch):
    """`hapamp run` (a stand-in api, no simulation): a user's folders named like the old staging and .old- names
    survive a new run folder and its replacement."""
    import sys
    import types

    import yaml

    from hapamp_sim.results import analysis, report
    from test_report import scenario, synthetic_run

    def run(scenario_, out=None, overwrite=False, engine="auto", figures=True, figure_processes=1):
        held = runfolder.staging_path(Path(out))
        assert held is not None and runfolder.read_staging_marker(held)["pid"] == os.getpid()
        s = scenario()
        sig = synthetic_run(s)
        path = report.write_run(Path(out), yaml.safe_dump(s), sig, analysis.summarize(sig, s), overwrite=overwrite,
                                figures=False)
        return types.SimpleNamespace(out_dir=path, summary={})

    mod = types.ModuleType("hapamp_sim.api")
    mod.run = run
    monkeypatch.setitem(sys.modules, "hapamp_sim.api", mod)
    pid = os.getpid()
    theirs = [f".o.tmp-{pid}", f".o.old-{pid}"]
    for n in theirs:
        (lab.parent / n).mkdir()
        (lab.parent / n / "keep").write_text("theirs")
    scen = lab.parent / "m.yaml"
    scen.write_text("name: m\n" + SCENARIO.split("\n", 1)[1].replace("law.py", "lab/law.py")
                    .replace("trace.csv", "lab/trace.csv").replace("thr.csv", "lab/thr.csv"))
    for _ in range(2):  # new, then replaced
        assert cli.main(["run", str(scen), "--out", "o"]) == 0, capsys.readouterr().err
        assert runfolder.not_a_run(lab.parent / "o") is None
    assert sorted(p.name for p in lab.parent.iterdir() if p.name.startswith(".")) == sorted(theirs)
    assert all((lab.parent / n / "keep").read_text() == "theirs" for n in theirs)
