"""Dump the numbers and texts a refactor must not change, or compare two dumps (issue 24, "Must not change").

    python tools/refactor_check.py dump DIR [--root CHECKOUT]      # in one checkout (its own venv)
    python tools/refactor_check.py compare DIR_A DIR_B [--strict] [--max-lines N]

The sibling of tools/signals_digest.py (the logged signals). The items:

- summary:paper/NAME       hapamp_sim.run's summary of each scenarios/paper/*.yaml, every value but
                           wall_time_s, engine and versions; floats as raw bits (NaN bits included)
- summary.json:paper/NAME  the summary.json that run wrote (figures off), the same keys left out
- linear:paper/NAME@POINT  hapamp_sim.linear.build's A, B, C, D, dt and state/input/output names at the
                           "contact" and "approach" operating points, raw bytes
- yaml:PATH                the resolved YAML (Scenario.to_yaml) of every file under scenarios/ that loads as a
                           scenario (one that does not is kept as its one-line refusal)
- sweep:PATH, sweep:PATH[i]  a sweep's case list and the resolved YAML of its first 20 cases (config.sweep)
- keys                     `hapamp keys` output

Text items are compared line by line: added, removed and changed lines (paired by YAML key path or by a key
table's first cell) are printed apart. Exit 0 when every item is identical, text items differing only by whole
added or removed lines included (print them for a human to judge); --strict: exact equality of every text too.
hapamp_sim is imported from the checkout (--root, default the current directory); the dump refuses another.
A failing item is recorded as an error (the comparison then fails), not a crash.
"""
from __future__ import annotations

import argparse
import contextlib
import difflib
import io
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import traceback
from collections import Counter
from pathlib import Path

import numpy as np

EXCLUDED = ("wall_time_s", "engine", "versions")  # summary keys that may change
POINTS = ("contact", "approach")
MAX_CASES = 20
MANIFEST = "manifest.json"
SUBDIRS = ("summary", "linear", "text")


# --------------------------------------------------------------------------- encoding
def enc(v):
    """A JSON value with floats as raw bits ('f64:hex', 'f32:hex')."""
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, np.float32):
        return "f32:" + struct.pack(">f", float(v)).hex()
    if isinstance(v, (float, np.floating)):
        return "f64:" + struct.pack(">d", float(v)).hex()
    if isinstance(v, (int, np.integer)):
        return int(v)
    if v is None or isinstance(v, str):
        return v
    return f"repr:{type(v).__name__}:{v!r}"


def flat(obj, prefix="", out=None):
    """[(dotted path, encoded leaf)] in order; lists and arrays indexed as path[i]."""
    out = [] if out is None else out
    if isinstance(obj, np.ndarray):
        obj = obj.tolist() if obj.ndim else obj.item()
    if isinstance(obj, dict):
        if not obj:
            out.append((prefix, "{}"))
        for k, v in obj.items():
            flat(v, f"{prefix}.{k}" if prefix else str(k), out)
    elif isinstance(obj, (list, tuple)):
        if not obj:
            out.append((prefix, "[]"))
        for i, v in enumerate(obj):
            flat(v, f"{prefix}[{i}]", out)
    else:
        out.append((prefix, enc(obj)))
    return out


def show(e):
    """An encoded leaf for humans: bits and value."""
    if isinstance(e, str) and e.startswith("f64:"):
        return f"{e} ({struct.unpack('>d', bytes.fromhex(e[4:]))[0]!r})"
    if isinstance(e, str) and e.startswith("f32:"):
        return f"{e} ({struct.unpack('>f', bytes.fromhex(e[4:]))[0]!r})"
    return repr(e)


def summary_pairs(summary):
    return flat({k: v for k, v in summary.items() if k not in EXCLUDED})


# --------------------------------------------------------------------------- dump
class Dump:
    """Writes items into DIR and keeps the manifest."""

    def __init__(self, out: Path, root: Path):
        self.out, self.root, self.items = out, root, {}

    def clean(self, text: str) -> str:
        return text.replace(str(self.root), "<root>")

    def item(self, name, fn):
        """Run fn() -> (status, kind, file); an exception is recorded as the item's error."""
        t0 = time.perf_counter()
        try:
            status, kind, file = fn()
            rec = {"status": status, "kind": kind, "file": file}
        except Exception as e:  # noqa: BLE001 - recorded, the comparison fails on it
            rec = {"status": "error", "error": self.clean(f"{type(e).__name__}: {e}"),
                   "traceback": self.clean(traceback.format_exc())}
        rec["seconds"] = round(time.perf_counter() - t0, 3)
        self.items[name] = rec
        print(f"{name}: {rec['status']}" + (f" ({rec['error']})" if "error" in rec else ""), flush=True)

    def file(self, sub, name, suffix):
        safe = re.sub(r"[^A-Za-z0-9._@-]+", "_", name).strip("_")
        return f"{sub}/{safe}{suffix}"

    def write_pairs(self, name, pairs):
        rel = self.file("summary", name, ".json")
        (self.out / rel).write_text("[\n" + ",\n".join(json.dumps(list(p)) for p in pairs) + "\n]\n")
        return "ok", "pairs", rel

    def write_text(self, name, text, status="ok"):
        rel = self.file("text", name, ".txt")
        (self.out / rel).write_text(self.clean(text))
        return status, "text", rel

    def write_arrays(self, name, arrays):
        rel = self.file("linear", name, ".npz")
        np.savez(self.out / rel, **arrays)
        return "ok", "arrays", rel


def _runs(d: Dump, hs, paper):
    for path in paper:
        tag = f"paper/{path.stem}"
        box = {}

        def run(path=path, box=box):
            with tempfile.TemporaryDirectory(prefix="refactor_check-") as tmp:
                res = hs.run(hs.load_scenario(str(path)), out=str(Path(tmp) / "run"), figures=False)
                box["json"] = json.loads((Path(tmp) / "run" / "summary.json").read_text())
            return d.write_pairs(f"summary-{tag}", summary_pairs(res.summary))

        def written(tag=tag, box=box):
            if "json" not in box:
                raise RuntimeError("no summary.json: the run failed (see its summary item)")
            return d.write_pairs(f"summary.json-{tag}", summary_pairs(box["json"]))

        d.item(f"summary:{tag}", run)
        d.item(f"summary.json:{tag}", written)


def _linear(d: Dump, hs, paper):
    for path in paper:
        for point in POINTS:
            name = f"linear:paper/{path.stem}@{point}"

            def build(path=path, point=point, name=name):
                import hapamp_sim.linear as lin
                loop = lin.build(hs.load_scenario(str(path)), operating_point=point)
                arrays = {k: np.asarray(getattr(loop, k)) for k in ("A", "B", "C", "D")}
                arrays["dt"] = np.asarray(loop.dt)
                for k in ("state_names", "input_names", "output_names"):
                    arrays[k] = np.asarray([str(s) for s in getattr(loop, k)], dtype=str)
                return d.write_arrays(name, arrays)

            d.item(name, build)


def _fail(e):
    def fn():
        raise e
    return fn


def _yamls(d: Dump, hs, files):
    for path in files:
        rel = path.as_posix()[len("scenarios/"):]
        try:
            sc = hs.load_scenario(str(path))
        except Exception as e:  # noqa: BLE001 - a refusal (or a sweep file): kept as its message
            refusal = e
        else:
            d.item(f"yaml:{rel}", lambda sc=sc, rel=rel: d.write_text(f"yaml-{rel}", sc.to_yaml()))
            continue
        try:
            if _sweep(d, path, rel):
                continue
        except Exception as e:  # noqa: BLE001
            d.item(f"sweep:{rel}", _fail(e))
            continue
        d.item(f"yaml:{rel}", lambda e=refusal, rel=rel: d.write_text(
            f"yaml-{rel}", f"refused: {type(e).__name__}: {e}\n", status="refused"))


def _sweep(d: Dump, path, rel) -> bool:
    """Dump a sweep's listing and first cases; False when the file is not a sweep."""
    import itertools

    from hapamp_sim.config import sweep as swp
    try:
        sw = swp.load_sweep(str(path))
    except Exception:  # noqa: BLE001 - not a sweep (or a broken one): the scenario's refusal is kept
        if "sweeps" not in path.parts:
            return False
        raise
    cases = []

    def listing():
        cases.extend(itertools.islice(swp.iter_cases(sw), MAX_CASES))
        keys = sw.swept_keys
        head = [f"name: {sw.name}", f"base: {Path(os.path.relpath(sw.base)).as_posix()}",
                f"n_cases: {sw.n_cases}", f"swept_keys: {keys}", f"set: {json.dumps(sw.set, default=repr)}"]
        rows = [f"case[{c.index}] {c.origin} {'valid' if c.valid else 'invalid'} {c.label(keys)}" for c in cases]
        return d.write_text(f"sweep-{rel}", "\n".join(head + rows) + "\n")

    d.item(f"sweep:{rel}", listing)
    for c in cases:
        def case(c=c):
            head = f"# {c.origin} swept: {json.dumps(c.swept, sort_keys=True, default=repr)}\n"
            body = c.scenario.to_yaml() if c.valid else f"# invalid: {c.error}\n"
            return d.write_text(f"sweep-{rel}-{c.index}", head + body, status="ok" if c.valid else "invalid")
        d.item(f"sweep:{rel}[{c.index}]", case)
    return True


def _keys(d: Dump):
    def keys():
        from hapamp_sim import cli
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            try:
                rc = cli.main(["keys"])
            except SystemExit as e:
                rc = e.code
        if rc:
            raise RuntimeError(f"hapamp keys exited {rc}")
        return d.write_text("keys", buf.getvalue())
    d.item("keys", keys)


def dump(out: Path, root: Path) -> int:
    out, root = out.absolute(), root.resolve()
    if out.exists() and any(out.iterdir()) and not (out / MANIFEST).exists():
        sys.exit(f"{out}: not empty and not a refactor_check dump; refusing to write there")
    os.chdir(root)
    sys.path.insert(0, str(root))
    import hapamp_sim as hs
    pkg = Path(hs.__file__).resolve().parent
    if (root / "hapamp_sim").is_dir() and pkg != root / "hapamp_sim":
        sys.exit(f"hapamp_sim imported from {pkg}, not from the checkout {root}: set PYTHONPATH={root}")
    print(f"hapamp_sim {getattr(hs, '__version__', '?')} from {pkg}", flush=True)
    for sub in SUBDIRS:
        shutil.rmtree(out / sub, ignore_errors=True)
        (out / sub).mkdir(parents=True)
    (out / MANIFEST).unlink(missing_ok=True)
    t0 = time.perf_counter()
    d = Dump(out, root)
    paper = sorted(Path("scenarios/paper").glob("*.yaml"))
    files = sorted(p for p in Path("scenarios").rglob("*") if p.suffix in (".yaml", ".yml") and p.is_file())
    _runs(d, hs, paper)
    _linear(d, hs, paper)
    _yamls(d, hs, files)
    _keys(d)
    try:
        rev = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, cwd=root).stdout.strip()
    except OSError:
        rev = ""
    meta = {"root": str(root), "package": str(pkg), "version": getattr(hs, "__version__", None), "git_head": rev,
            "python": sys.version.split()[0], "numpy": np.__version__, "seconds": round(time.perf_counter() - t0, 1),
            "created": time.strftime("%Y-%m-%d %H:%M:%S")}
    (out / MANIFEST).write_text(json.dumps({"meta": meta, "items": d.items}, indent=1) + "\n")
    bad = [k for k, v in d.items.items() if v["status"] == "error"]
    print(f"{len(d.items)} items ({len(bad)} errors) in {meta['seconds']} s -> {out}")
    return 1 if bad else 0


# --------------------------------------------------------------------------- compare
def cmp_pairs(a: Path, b: Path):
    """(verdict, lines) of two flattened summaries."""
    x, y = dict(map(tuple, json.loads(a.read_text()))), dict(map(tuple, json.loads(b.read_text())))
    diff = [k for k in x if k in y and x[k] != y[k]]
    gone, new = [k for k in x if k not in y], [k for k in y if k not in x]
    if not (diff or gone or new):
        return True, []
    lines = []
    if diff:
        k = diff[0]
        lines.append(f"first differing key {k}: {show(x[k])} != {show(y[k])} ({len(diff)} keys differ)")
    if gone:
        lines.append(f"keys only in A ({len(gone)}): {', '.join(gone[:10])}")
    if new:
        lines.append(f"keys only in B ({len(new)}): {', '.join(new[:10])}")
    return False, lines


def first_index(u: np.ndarray, v: np.ndarray):
    """Index of the first element whose bytes differ (same dtype and shape)."""
    ub = np.ascontiguousarray(u).view(np.uint8).reshape(u.shape + (-1,))
    vb = np.ascontiguousarray(v).view(np.uint8).reshape(v.shape + (-1,))
    i = np.argwhere((ub != vb).any(axis=-1))[0]
    return tuple(int(j) for j in i), int(np.count_nonzero((ub != vb).any(axis=-1)))


def cmp_arrays(a: Path, b: Path):
    with np.load(a, allow_pickle=False) as x, np.load(b, allow_pickle=False) as y:
        lines = [f"array {k} only in {'A' if k in x.files else 'B'}" for k in sorted(set(x.files) ^ set(y.files))]
        for k in x.files:
            if k not in y.files:
                continue
            u, v = x[k], y[k]
            if u.dtype != v.dtype or u.shape != v.shape:
                lines.append(f"{k}: {u.dtype}{u.shape} != {v.dtype}{v.shape}")
            elif u.tobytes() != v.tobytes():
                idx, n = first_index(u, v)
                lines.append(f"{k}: first differing index {idx}: {u[idx].item()!r} != {v[idx].item()!r} "
                             f"({n} elements differ)")
    return not lines, lines


YAML_KEY = re.compile(r"^(\s*)(- )?([^\s#:'\"][^:]*?|'[^']*'|\"[^\"]*\"):(\s|$)")
LIST_ITEM = re.compile(r"^(\s*)- ")


def _join(names):
    return "".join(n if n.startswith("[") or i == 0 else "." + n for i, n in enumerate(names))


def line_keys(lines):
    """A pairing key per line: a YAML key path, a key table's first cell, else the line itself."""
    keys, stack, counts = [], [], Counter()
    for line in lines:
        cell = re.match(r"^\|\s*([^|]*?)\s*\|", line)
        if cell and not set(cell.group(1)) <= set("-: ") and cell.group(1) != "key":
            keys.append("row:" + cell.group(1))
            continue
        m, li = YAML_KEY.match(line), LIST_ITEM.match(line)
        if not line.strip() or line.lstrip().startswith("#") or not (m or li):
            keys.append("line:" + line)
            continue
        indent = len((m or li).group(1))
        # a list's items may sit at its key's indent (PyYAML's default): pop that key only for a key line
        while stack and (stack[-1][0] > indent or stack[-1][0] == indent and (not li or stack[-1][1][0] == "[")):
            stack.pop()
        if li:
            parent = _join([n for _, n in stack])
            counts[parent] += 1
            stack.append((indent, f"[{counts[parent] - 1}]"))
            indent += 2
        if m:
            stack.append((indent, m.group(3)))
        keys.append("key:" + _join([n for _, n in stack]))
    return keys


def cmp_text(a: Path, b: Path, strict: bool, max_lines: int):
    """(verdict, lines): added, removed and changed lines apart; only changed ones fail unless strict."""
    x, y = a.read_text().splitlines(), b.read_text().splitlines()
    if x == y:
        return True, []
    kx, ky = line_keys(x), line_keys(y)
    removed, added = [], []
    for n, (tag, i1, i2, j1, j2) in enumerate(difflib.SequenceMatcher(None, x, y, autojunk=False).get_opcodes()):
        if tag == "replace":  # lines without a key replaced by others: changed, paired in order
            ur, ua = ([i for i in range(lo, hi) if k[i].startswith("line:")] for k, lo, hi in ((kx, i1, i2),
                                                                                                (ky, j1, j2)))
            for m, (i, j) in enumerate(zip(ur, ua)):
                kx[i] = ky[j] = f"replaced:{n}.{m}"
        if tag != "equal":
            removed += [(kx[i], x[i]) for i in range(i1, i2)]
            added += [(ky[j], y[j]) for j in range(j1, j2)]
    both = {k for k, _ in removed} & {k for k, _ in added}
    changed = [(k, o) for k, o in removed if k in both]
    pairs = []
    for key in dict.fromkeys(k for k, _ in changed):  # each changed key's old then new lines
        pairs += [f"- {o}" for k, o in removed if k == key] + [f"+ {n}" for k, n in added if k == key]
    groups = (("changed", pairs),
              ("removed", [f"- {o}" for k, o in removed if k not in both]),
              ("added", [f"+ {n}" for k, n in added if k not in both]))
    lines = [f"{len(changed)} changed, {sum(k not in both for k, _ in removed)} removed, "
             f"{sum(k not in both for k, _ in added)} added line(s)"]
    for title, ls in groups:
        if ls:
            lines.append(f"{title}:")
            lines += ["    " + s for s in ls[:max_lines]] + ([f"    ... {len(ls) - max_lines} more"]
                                                            if len(ls) > max_lines else [])
    return (False if strict or changed else None), lines


def compare(a: Path, b: Path, strict: bool = False, max_lines: int = 40) -> int:
    for p in (a, b):
        if not (p / MANIFEST).is_file():
            sys.exit(f"{p}: no {MANIFEST}: not a complete refactor_check dump")
    ma, mb = (json.loads((p / MANIFEST).read_text()) for p in (a, b))
    for tag, m in (("A", ma), ("B", mb)):
        meta = m["meta"]
        print(f"{tag}: {meta.get('root')} {meta.get('git_head', '')[:12]} ({meta.get('created')})")
    ia, ib = ma["items"], mb["items"]
    names = list(ia) + [k for k in ib if k not in ia]
    count = Counter()
    for name in names:
        x, y = ia.get(name), ib.get(name)
        try:
            if x is None or y is None:
                ok, lines = False, [f"only in {'A' if y is None else 'B'}"]
            elif "error" in x or "error" in y:
                ok, lines = False, [f"error in {s}: {r['error']}" for s, r in (("A", x), ("B", y)) if "error" in r]
            elif x["status"] != y["status"] or x["kind"] != y["kind"]:
                ok, lines = False, [f"status {x['status']}/{x['kind']} != {y['status']}/{y['kind']}"]
            elif x["kind"] == "pairs":
                ok, lines = cmp_pairs(a / x["file"], b / y["file"])
            elif x["kind"] == "arrays":
                ok, lines = cmp_arrays(a / x["file"], b / y["file"])
            else:
                ok, lines = cmp_text(a / x["file"], b / y["file"], strict, max_lines)
        except Exception as e:  # noqa: BLE001 - an unreadable item is a difference, not a crash
            ok, lines = False, [f"cannot compare: {type(e).__name__}: {e}"]
        verdict = {True: "identical", False: "DIFFERENT", None: "lines added/removed (review)"}[ok]
        count[verdict] += 1
        print(f"{name}: {verdict}" + (f": {lines[0]}" if lines else ""))
        for line in lines[1:]:
            print(f"  {line}")
    print(", ".join(f"{n} {v}" for v, n in count.items()) + f" of {len(names)} items"
          + (" (--strict)" if strict else ""))
    return 1 if count["DIFFERENT"] else 0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    pd = sub.add_parser("dump", help="dump the items of one checkout")
    pd.add_argument("dir", type=Path)
    pd.add_argument("--root", type=Path, default=Path.cwd(), help="the checkout (default: the current directory)")
    pc = sub.add_parser("compare", help="compare two dumps (exit 0 when identical)")
    pc.add_argument("dir_a", type=Path)
    pc.add_argument("dir_b", type=Path)
    pc.add_argument("--strict", action="store_true", help="text items must be equal too (no added/removed lines)")
    pc.add_argument("--max-lines", type=int, default=40, help="lines printed per group of a text item")
    args = p.parse_args(argv)
    if args.cmd == "dump":
        return dump(args.dir, args.root)
    return compare(args.dir_a, args.dir_b, args.strict, args.max_lines)


if __name__ == "__main__":
    sys.exit(main())
