"""Fuzzing the scenario and sweep loaders (hypothesis): mutated YAML text, random key paths and
values, structural mutations. Every input either loads (exit 0; a sweep dry run says 1, with nothing
on stderr, only when it lists a case that is invalid after expansion) or gives exit 2 with exactly one stderr line and no traceback;
none may hang (each input runs under a generous alarm, a guard against hangs, not a timing).

Run in-process through `hapamp_sim.cli.main`. CI runs a fixed, derandomised set of examples;
HAPAMP_FUZZ_EXAMPLES=N HAPAMP_FUZZ_RANDOM=1 searches further (random seeds).
"""
from __future__ import annotations

import os
import re
import signal
from contextlib import contextmanager
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import PAPER, REPO
from hapamp_sim import cli
from hapamp_sim.config.schema import KEYS, SECTIONS

N = int(os.environ.get("HAPAMP_FUZZ_EXAMPLES", "500"))
SETTINGS = settings(max_examples=N, deadline=None, database=None,
                    derandomize=not os.environ.get("HAPAMP_FUZZ_RANDOM"),
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow,
                                           HealthCheck.data_too_large])
HANG_S = 30  # no input may take this long (the loaders answer in well under a second)

SCENARIOS = [p.read_text() for p in sorted(PAPER.glob("*.yaml"))]


def _two_cases_per_name(text: str) -> str:
    """A generated sweep (tools/make_classify_sweeps.py: 64 to 256 cases, one block per case that differs
    from its class's others in values only) cut to the first two cases of each name, comments, header and
    layout kept: every construct of the file is still there (each class's surface mapping, a name shared
    by cases), and a dry run no longer spends ~0.5 s of pure-Python YAML scanning on 3000 near-identical
    lines per example (that was most of this test's time). The loader's size limits have their own tests
    (test_hostile_input.py)."""
    head, sep, body = text.partition("\ncases:\n")
    if not sep:
        return text
    seen: dict = {}
    kept = []
    for block in re.split(r"(?m)^(?=- )", body):
        name = block.split("\n", 1)[0]
        seen[name] = seen.get(name, 0) + 1
        if seen[name] <= 2:
            kept.append(block)
    return head + sep + "".join(kept)


SWEEPS = [_two_cases_per_name(p.read_text().replace("base: ../paper/", f"base: {PAPER}/"))
          for p in sorted((REPO / "scenarios" / "sweeps").glob("*.yaml"))]
KEY_PATHS = [k.path for k in KEYS] + list(SECTIONS)


@contextmanager
def hang_guard():
    def fail(signum, frame):
        raise AssertionError(f"an input took more than {HANG_S} s")
    old = signal.signal(signal.SIGALRM, fail)
    signal.setitimer(signal.ITIMER_REAL, HANG_S)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def check(capsys, argv, ok=(0,)):
    """Run the CLI in-process: an exception here is a traceback a user would see."""
    capsys.readouterr()
    with hang_guard():
        rc = cli.main(argv)
    cap = capsys.readouterr()
    err = cap.err.splitlines()
    if rc == 2:
        assert len(err) == 1 and err[0].startswith("error: "), err
    elif rc == 1 and 1 in ok:  # a dry run's invalid case: listed on stdout, not an error of the run
        assert not err and any(ln.split()[1:2] == ["invalid"] for ln in cap.out.splitlines()), (err, cap.out)
    else:
        assert rc in ok, (rc, err)
    return rc


# --------------------------------------------------------------------------- strategies
TOKENS = ["024", "0x10", "1:30", "1:30.5", "08", "0o7", "yes", "no", "on", "~", "null", ".inf", "-.inf", ".nan",
          "1e308", "1e-308", "1e400", "-1", "0", "1" + "0" * 400, "9" * 5000, "2024-01-01", "!!binary aGk=",
          "!!int abc", "!!float ''", "!!timestamp x", "!!bool x", "!!set [1]", "!!omap x", '"\\UFFFFFFFF"', '"\\x"',
          "!!python/object:os.system", "&a 1", "*a", "*undefined", "<<: {a: 1}", "[", "]", "{", "}", "'", '"',
          "\x00", "\x07", "\t", "\ufeff", "\u2028", "é", "- ", ": ", "? ", "|", ">", "#", "%YAML 1.1", "---", "..."]
scalars = st.one_of(
    st.integers(), st.integers(min_value=-10**400, max_value=10**400),
    st.floats(allow_nan=True, allow_infinity=True), st.booleans(), st.none(), st.text(max_size=20),
    st.sampled_from([0.0, -1.0, 1e308, 1e-308, 5e-324, 35e-6, 1e-12, 1e5, 1e30]))
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                         st.dictionaries(st.text(max_size=8), inner, max_size=4)),
                      max_leaves=12)
key_paths = st.one_of(st.sampled_from(KEY_PATHS), st.text(min_size=1, max_size=20),
                      st.builds(lambda k, s: f"{k}.{s}", st.sampled_from(KEY_PATHS), st.text(max_size=6)))


def dump(value) -> str:
    """A value as one line of YAML flow text (what a user could type after `--set KEY=`)."""
    try:
        return yaml.safe_dump(value, default_flow_style=True, width=10**6).strip().removesuffix("\n...")
    except (yaml.YAMLError, ValueError, OverflowError):  # 10^400 and friends: their decimal text
        return str(value)


@st.composite
def mutated(draw, texts):
    """A text with a few random edits: characters and tokens in, characters and lines out, lines moved."""
    text = draw(st.sampled_from(texts))
    for _ in range(draw(st.integers(1, 6))):
        lines = text.split("\n")
        op = draw(st.integers(0, 7))
        i = draw(st.integers(0, max(0, len(text) - 1)))
        j = draw(st.integers(0, max(0, len(lines) - 1)))
        if op == 0:
            text = text[:i] + draw(st.sampled_from(TOKENS)) + text[i:]
        elif op == 1:
            text = text[:i] + draw(st.text(max_size=3)) + text[i + draw(st.integers(0, 3)):]
        elif op == 2:
            text = text[:i]
        elif op == 3:
            del lines[j]
            text = "\n".join(lines)
        elif op == 4:
            lines.insert(j, lines[draw(st.integers(0, len(lines) - 1))])
            text = "\n".join(lines)
        elif op == 5:
            indent = draw(st.sampled_from(["", "  ", "    "]))
            lines.insert(j, f"{indent}{draw(key_paths)}: {dump(draw(values))}")
            text = "\n".join(lines)
        elif op == 6:  # a structural change: nest it all under a key, or into a list, or an anchor/alias pair
            kind = draw(st.integers(0, 2))
            if kind == 0:
                text = f"{draw(key_paths)}:\n" + "\n".join("  " + ln for ln in lines)
            elif kind == 1:
                text = "\n".join(("- " + ln) if k == 0 else ("  " + ln) for k, ln in enumerate(lines))
            else:
                text = text.replace(": ", ": &x ", 1) + f"\n{draw(key_paths)}: *x\n"
        else:
            depth = draw(st.integers(1, 100))
            text += f"\n{draw(key_paths)}: " + "[" * depth + "]" * depth
    return text


# --------------------------------------------------------------------------- the fuzz tests
@SETTINGS
@given(text=mutated(SCENARIOS))
def test_fuzz_scenario_text(tmp_path_factory, capsys, text):
    p = tmp_path_factory.mktemp("fz") / "s.yaml"
    p.write_text(text, encoding="utf-8")
    check(capsys, ["validate", str(p)])


@SETTINGS
@given(sets=st.lists(st.tuples(key_paths, st.one_of(values.map(dump), st.sampled_from(TOKENS))),
                     min_size=1, max_size=4))
def test_fuzz_set_overrides(capsys, sets):
    argv = ["validate", str(PAPER / "sbc_surface1.yaml")]
    for k, v in sets:
        argv.append(f"--set={k}={v}")  # one argument: a key such as '-' is not taken for an option
    check(capsys, argv)


@SETTINGS
@given(text=mutated(SWEEPS))
def test_fuzz_sweep_text(tmp_path_factory, capsys, text):
    p = tmp_path_factory.mktemp("fz") / "sweep.yaml"
    p.write_text(text, encoding="utf-8")
    check(capsys, ["batch", str(p), "--dry-run"], ok=(0, 1))


small_lists = st.lists(values, min_size=1, max_size=3)


@SETTINGS
@given(set_=st.dictionaries(key_paths, values, max_size=3),
       grid=st.dictionaries(key_paths, st.one_of(small_lists, values), max_size=2),
       cases=st.one_of(st.none(), st.lists(st.dictionaries(key_paths, values, max_size=2), max_size=3), values))
def test_fuzz_sweep_structure(tmp_path_factory, capsys, set_, grid, cases):
    doc = {"base": str(PAPER / "sbc_surface1.yaml"), "set": set_, "grid": grid}
    if cases is not None:
        doc["cases"] = cases
    p = tmp_path_factory.mktemp("fz") / "sweep.yaml"
    try:
        p.write_text(yaml.safe_dump(doc, width=10**6))
    except (yaml.YAMLError, ValueError, OverflowError, UnicodeEncodeError):
        return  # not representable as YAML
    check(capsys, ["batch", str(p), "--dry-run"], ok=(0, 1))
