"""Sweep files: many scenarios from one base scenario, for `hapamp batch`.

A sweep file is YAML (numbers read as a user means them, 5e-3 included)::

    name: sbc_scales                     # optional; default: the file name without .yaml
    description: "..."                   # optional free text
    base: ../paper/sbc_surface1.yaml     # scenario to start from, relative to this file (absolute allowed)
    set: {duration: 10}                  # overrides applied to every case (grid and cases)
    grid:                                # cartesian product of dotted keys, in file order
      controller.position_scale: [2, 3]
      surface.wavelength: [10.0e-3, 5.0e-3]
      controller: [{kp: 1500, kd: 1000}, {kp: 1210, kd: 900}]   # a section: paired values, one axis
    cases:                               # extra cases, run besides the grid: base + set + each mapping
      - {controller.kind: position}

Keys in `set`, `grid` and `cases` take the nested or the dotted form, as in a
scenario file. With neither `grid` nor `cases` the sweep is the single case
base + set. A key may not be in both `set` and `grid` (ambiguous); a `cases`
entry overrides `set`.

What is an error of the sweep file (ScenarioError naming the sweep file and the
key, e.g. ``sweeps/x.yaml: grid.controller.kp: expected a list of values``;
`hapamp batch` exits 2 and writes nothing): bad YAML, an unknown sweep key, a
missing or unreadable base, an unknown scenario key, a value that is wrong
on its own (type, range, choice) anywhere in `set`, `grid` or `cases` (and in
the base file, named as such), or more than MAX_CASES (10^6) cases, counted from
the grid's shape without resolving any (``grid: 100000000 cases (a 100 x 100 x
100 x 100 grid), more than the most a sweep may have (1000000 cases); ...``).
What depends on the combination of values (the cross-key checks of
`cross_checks.py`, e.g. a duration too short for the wavelength, or a required
key that no entry gives) is found when each case is resolved: that case is
*invalid after expansion*, recorded as a failed case, and the other cases run.

Each resolved case is identified by `case_id`: the first 12 hex digits of the
SHA-256 of its fully resolved scenario YAML (`Scenario.to_yaml()`), so equal
scenarios share an id wherever they come from; a case that does not resolve
gets an id from its base path and overrides instead. Resolving and identifying a
case costs about 0.3 ms (benchmarks/bench_dryrun.py): the YAML's layout (sections,
padding, comments) is made once per set of keys and a string's text once
(config/resolved_yaml.py), so the id costs the formatting of the values and one
SHA-256; the rest is the case's resolution with its cross-key checks, which run
for every case (they are what makes a case invalid).

This module loads no physics (no MuJoCo): `hapamp batch --dry-run` and the
sweep checks stay light.
"""
from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Iterator, List, Mapping, Optional, Tuple, Union

import yaml

from ..errors import ScenarioError
from .foreign_keys import inherited_keys
from .plugins import before_keys, pin as pin_plugins
from .scenario import Scenario, with_plugins
from .yamlio import (PLUGINS_NOT_AN_OVERRIDE, coerce_checked, describe_value, did_you_mean, item_field, keyed, read_file,
                     read_mapping_node, split_indexed, yaml_problem)
from .schema import KEY_BY_PATH, SECTIONS

__all__ = ["Sweep", "Case", "load_sweep", "expand", "iter_cases", "case_id", "SWEEP_KEYS", "ID_LENGTH", "MAX_CASES"]

#: The keys a sweep file may have.
SWEEP_KEYS = ("name", "description", "base", "plugins", "set", "grid", "cases", "figures")
#: The values of a sweep's `figures` key and of `hapamp batch --figures` (hapamp_sim.batch.case: which cases
#: draw their run figures); the batch's default is hapamp_sim.batch.case.DEFAULT_FIGURES.
FIGURES_CHOICES = ("none", "failed", "all")
#: Hex digits of a case id.
ID_LENGTH = 12
#: The most cases a sweep may have (grid and cases together): load_sweep refuses more from the grid's shape alone,
#: before any case is resolved (a case takes about 0.3 ms to resolve and identify, a run seconds).
MAX_CASES = 1_000_000

Overrides = Dict[str, Any]  # dotted scenario key -> value as given


@dataclass(frozen=True)
class Case:
    """One expanded case.

    index: position in expansion order (grid first, then cases).
    origin: "grid" or "cases[i]".
    swept: the overrides that make this case (grid choice or cases entry), dotted, without `set`.
    overrides: what is applied to the base: set, then swept (dotted).
    scenario: the resolved Scenario, or None when the case is invalid after expansion.
    error: why it is invalid (one line), else None.
    id: `case_id(scenario)`, or a hash of base and overrides for an invalid case.
    """

    index: int
    origin: str
    swept: Overrides
    overrides: Overrides
    scenario: Optional[Scenario]
    error: Optional[str]
    id: str

    @property
    def valid(self) -> bool:
        return self.scenario is not None

    def label(self, keys=None) -> str:
        """'key=value key=value' of the swept keys (or of `keys`), for progress lines."""
        keys = list(self.swept) if keys is None else keys
        parts = []
        for k in keys:
            v = self.scenario.get(k) if self.scenario is not None else self.swept.get(k)  # None: not its law's key
            parts.append(f"{k}={_short(v)}")
        return " ".join(parts) if parts else "(base)"


@dataclass(frozen=True)
class Sweep:
    """A parsed, checked sweep file (see the module docstring)."""

    file: str
    name: str
    description: str
    base: Path
    set: Overrides
    grid: Tuple[Tuple[str, Tuple[Overrides, ...]], ...]  # axes: (label as written, choices)
    cases: Tuple[Overrides, ...]
    text: str
    _base_items: Mapping[str, Tuple[Any, str]] = field(default_factory=dict, repr=False, compare=False)
    figures: Optional[str] = None  # the file's `figures` (none | failed | all), None when it has none
    # {absolute path: SHA-256} of each surface.file and perception.thresholds as the first case naming it
    # resolved: a later case that finds other bytes is invalid after expansion (_resolve), so one batch never
    # mixes two contents of one file (a lazily expanded sweep resolves its cases as the workers take them).
    _pinned: Dict[str, str] = field(default_factory=dict, repr=False, compare=False)

    @property
    def swept_keys(self) -> List[str]:
        """Dotted scenario keys that vary: every grid key, then keys first given in cases."""
        keys: List[str] = []
        for _, choices in self.grid:
            for ch in choices:
                keys += [k for k in ch if k not in keys]
        for c in self.cases:
            keys += [k for k in c if k not in keys]
        return keys

    @property
    def n_cases(self) -> int:
        """The number of cases, from the grid's shape and the cases list (nothing resolved)."""
        return _count(self.grid, self.cases)


def _count(grid, cases) -> int:
    """Cases of a sweep with these grid axes ((label, choices), ...) and cases entries: the product of the axes'
    lengths (1 with no axis, 0 with cases and no grid), plus the cases."""
    n_grid = 1
    for _, choices in grid:
        n_grid *= len(choices)
    if not grid and cases:
        n_grid = 0
    return n_grid + len(cases)


def _short(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, (list, tuple)):  # a list key's value: [{amplitude: 0.0001, wavelength: 0.02, ...}]
        return "[" + ", ".join(_short(x) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{" + ", ".join(f"{k}: {_short(x)}" for k, x in v.items()) + "}"
    return str(v)


# --------------------------------------------------------------------------- parsing
def _read_sweep_yaml(path: Path) -> Tuple[str, Dict[str, Any]]:
    file = str(path)
    text, loader, node = read_mapping_node(path, "sweep file", "a mapping (base, set, grid, cases)")
    try:
        _check_no_repeats(file, loader, node, "")
        data = loader.construct_document(node)
    except yaml.YAMLError as e:
        raise ScenarioError(file, None, yaml_problem(e)) from None
    finally:
        loader.dispose()
    return text, data


def _check_no_repeats(file: str, loader, node, prefix: str, done: Optional[set] = None) -> None:
    """PyYAML keeps the last of repeated keys silently; refuse them anywhere in the file.

    done: ids of the nodes already checked; an alias is the same node object, so each node is
    walked once (a billion-laughs bomb of nested aliases is linear, not exponential).
    """
    done = set() if done is None else done
    if id(node) in done:
        return
    done.add(id(node))
    if isinstance(node, yaml.MappingNode):
        loader.flatten_mapping(node)
        seen: Dict[Any, int] = {}
        for knode, vnode in node.value:
            key = loader.construct_object(knode, deep=True) if isinstance(knode, yaml.ScalarNode) else None
            line = knode.start_mark.line + 1
            if key is not None:
                if key in seen:
                    raise ScenarioError(file, f"{prefix}{key}", f"given twice (lines {seen[key]} and {line})")
                seen[key] = line
            _check_no_repeats(file, loader, vnode, f"{prefix}{key}.", done)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _check_no_repeats(file, loader, item, f"{prefix.rstrip('.')}[{i}].", done)


def _check_value(file: str, label: str, path: str, value: Any) -> None:
    """ScenarioError(file, label, ...) if value is wrong for key `path` on its own (type, range, choice);
    path may name one field of one item of a list key (surface.defects[0].height)."""
    if path == "plugins" and label != path:  # in set, grid or cases (the base's own is its file's)
        raise ScenarioError(file, label, PLUGINS_NOT_AN_OVERRIDE)
    key = KEY_BY_PATH[path] if path in KEY_BY_PATH else item_field(path)
    if key is None:  # an item field that the list key's items do not have
        import difflib
        fields = [f.path for f in KEY_BY_PATH[split_indexed(path)[0]].items]
        close = difflib.get_close_matches(split_indexed(path)[2], fields, n=1, cutoff=0.6)
        raise ScenarioError(file, label, "unknown field" + (f" (did you mean '{close[0]}'?)" if close else
                                                            f" (the fields are {', '.join(fields)})"))
    if value is None:
        if key.default is None and not key.required:
            return  # null for an auto key: derived
        raise ScenarioError(file, label, "no value (null)" + ("" if key.required else
                                                               f"; leave it out for the default {key.default!r}"))
    try:
        coerce_checked(key, value)
    except ValueError as e:
        raise ScenarioError(file, keyed(label, e), str(e)) from None


def _flatten(file: str, label: str, obj: Any, out: Optional[Overrides] = None, prefix: str = "") -> Overrides:
    """A mapping of overrides (nested sections and/or dotted keys) -> {dotted: value}, each value checked.

    label names the place in the sweep file for messages ("set", "cases[2]"), keys are appended to it.
    """
    out = {} if out is None else out
    if obj is None:
        return out
    if not isinstance(obj, Mapping):
        raise ScenarioError(file, label, f"expected a mapping of scenario keys, got {describe_value(obj)}")
    for k, v in obj.items():
        if not isinstance(k, str):
            raise ScenarioError(file, label, f"keys must be names, got {describe_value(k)}")
        path = f"{prefix}{k}"
        where = f"{label}.{path}"
        if path in KEY_BY_PATH or split_indexed(path) is not None:
            if path in out:
                raise ScenarioError(file, where, "given twice (nested and dotted)")
            _check_value(file, where, path, v)
            out[path] = v
        elif path in SECTIONS:
            if v is None:
                continue
            if not isinstance(v, Mapping):
                raise ScenarioError(file, where, f"is a section and needs a mapping of keys, got {describe_value(v)}")
            _flatten(file, label, v, out, f"{path}.")
        else:
            raise ScenarioError(file, where, "unknown scenario key" + did_you_mean(path))
    return out


def _grid_axes(file: str, grid: Any, set_keys: Mapping[str, Any]) -> List[Tuple[str, Tuple[Overrides, ...]]]:
    """The grid's axes: (label, choices), each choice {dotted: value}."""
    if grid is None:
        return []
    if not isinstance(grid, Mapping):
        raise ScenarioError(file, "grid",
                            f"expected a mapping of dotted keys to lists of values, got {describe_value(grid)}")
    axes: List[Tuple[str, Tuple[Overrides, ...]]] = []
    owner: Dict[str, str] = {}

    def add(path: str, value: Any):
        where = f"grid.{path}"
        if path in KEY_BY_PATH or split_indexed(path) is not None:
            if not isinstance(value, list):
                raise ScenarioError(file, where, f"expected a list of values, got {describe_value(value)}")
            if not value:
                raise ScenarioError(file, where, "expected a non-empty list of values")
            choices = []
            for i, item in enumerate(value):
                _check_value(file, f"{where}[{i}]", path, item)
                choices.append({path: item})
            keys = [path]
        elif path in SECTIONS:
            if isinstance(value, Mapping):  # nested form: each child is an axis of its own
                for k, v in value.items():
                    if not isinstance(k, str):
                        raise ScenarioError(file, where, f"keys must be names, got {describe_value(k)}")
                    add(f"{path}.{k}", v)
                return
            if not isinstance(value, list) or not value:
                raise ScenarioError(file, where, "a section in grid needs a mapping of keys to lists, or a non-empty "
                                                 f"list of mappings (paired values), got {describe_value(value)}")
            choices = []
            for i, item in enumerate(value):
                if not isinstance(item, Mapping) or not item:
                    raise ScenarioError(file, f"{where}[{i}]", f"expected a mapping of {path} keys, got "
                                                               f"{describe_value(item)}")
                choices.append(_flatten(file, f"{where}[{i}]", item, prefix=f"{path}."))
            keys = []
            for ch in choices:
                keys += [k for k in ch if k not in keys]
            for i, ch in enumerate(choices):
                missing = [k for k in keys if k not in ch]
                if missing:
                    raise ScenarioError(file, f"{where}[{i}]", f"paired values must give the same keys in every entry; "
                                                               f"missing {', '.join(missing)}")
        else:
            raise ScenarioError(file, where, "unknown scenario key" + did_you_mean(path))
        for k in keys:
            if k in owner:
                raise ScenarioError(file, where, f"{k} is already swept by grid.{owner[k]}")
            if k in set_keys:
                raise ScenarioError(file, where, f"{k} is also given in set; a key is either fixed (set) or "
                                                 "swept (grid), not both")
            owner[k] = path
        axes.append((path, tuple(choices)))

    for k, v in grid.items():
        if not isinstance(k, str):
            raise ScenarioError(file, "grid", f"keys must be names, got {describe_value(k)}")
        add(k, v)
    return axes


def load_sweep(path: Union[str, Path], overlays=(), plugins=()) -> Sweep:
    """Read and check a sweep file; raises ScenarioError(file, key, message) for any problem of the file.

    overlays: overlay files (model keys only, `--overlay`), applied to the base after its file,
    before the sweep's set, grid and cases. plugins: plug-in files (`--plugin`, relative to the current
    directory) added to the base's after the sweep's own `plugins` (relative to the sweep file)."""
    path = Path(path)
    file = str(path)
    text, data = _read_sweep_yaml(path)
    for k in data:
        if k not in SWEEP_KEYS:
            hint = ""
            if isinstance(k, str):
                import difflib
                close = difflib.get_close_matches(k, SWEEP_KEYS, n=1, cutoff=0.6)
                if close:
                    hint = f" (did you mean '{close[0]}'?)"
                elif k in KEY_BY_PATH or k in SECTIONS:
                    hint = " (scenario keys go under set, grid or cases)"
            raise ScenarioError(file, str(k), f"unknown sweep key{hint}; a sweep has {', '.join(SWEEP_KEYS)}")

    base = data.get("base")
    if base is None:
        raise ScenarioError(file, "base", "required: the scenario file to start from (relative to this file)")
    if not isinstance(base, str) or not base.strip():
        raise ScenarioError(file, "base", f"expected a path to a scenario file, got {describe_value(base)}")
    try:  # a name too long (ENAMETOOLONG) or ~unknown_user raise here, not just a missing file
        base_path = Path(base).expanduser()
        if not base_path.is_absolute():
            base_path = path.parent / base_path
        base_path = Path(_abspath(base_path))
        exists, is_file = base_path.exists(), base_path.is_file()
    except (OSError, RuntimeError) as e:
        raise ScenarioError(file, "base", f"{base[:80]}: cannot be looked up: "
                                          f"{getattr(e, 'strerror', None) or e}") from None
    if not exists:
        raise ScenarioError(file, "base", f"{base}: no such file (looked for {base_path})")
    if not is_file:
        raise ScenarioError(file, "base", f"{base}: not a file ({base_path})")

    name = data.get("name", path.name[:-5] if path.name.endswith(".yaml") else path.stem)
    if not isinstance(name, str) or not name.strip():
        raise ScenarioError(file, "name", f"expected a non-empty string, got {describe_value(name)}")
    description = data.get("description", "")
    if description is None:
        description = ""
    if not isinstance(description, str):
        raise ScenarioError(file, "description", f"expected a string, got {describe_value(description)}")

    # The base file: its own keys must be right on their own (named as the base file's errors).
    own = data.get("plugins") or []
    if not isinstance(own, list) or not all(isinstance(p, str) and p.strip() for p in own):
        raise ScenarioError(file, "plugins", f"expected a list of plug-in files, got {describe_value(own)}")
    from .named_files import abs_file
    extra = [abs_file(p, file) for p in own] + list(plugins or ())
    base_items = read_file(base_path, before_keys(str(base_path), extra))
    with_plugins(base_items, extra, file)
    pin_plugins(base_items, str(base_path))
    for k, (v, where) in base_items.items():
        _check_value(str(base_path), k, k, v)
    for overlay in overlays or ():
        from .scenario import read_overlay
        ov_items = read_overlay(overlay)
        for k, (v, where) in ov_items.items():
            _check_value(str(overlay), k, k, v)
        base_items.update(ov_items)

    set_ov = _flatten(file, "set", data.get("set"))
    axes = _grid_axes(file, data.get("grid"), set_ov)
    cases_raw = data.get("cases")
    cases: List[Overrides] = []
    if cases_raw is not None:
        if not isinstance(cases_raw, list):
            raise ScenarioError(file, "cases",
                                f"expected a list of mappings of overrides, got {describe_value(cases_raw)}")
        for i, c in enumerate(cases_raw):
            if c is None:
                c = {}
            if not isinstance(c, Mapping):
                raise ScenarioError(file, f"cases[{i}]", f"expected a mapping of overrides, got {describe_value(c)}")
            cases.append(_flatten(file, f"cases[{i}]", c))

    figures = data.get("figures")
    if figures is not None and figures not in FIGURES_CHOICES:
        raise ScenarioError(file, "figures", f"expected one of {', '.join(FIGURES_CHOICES)}, "
                            f"got {describe_value(figures)}")
    n = _count(axes, cases)
    if n > MAX_CASES:  # from the shape alone: no case is resolved
        parts = [f"a {' x '.join(str(len(choices)) for _, choices in axes)} grid"] if axes else []
        parts += [f"{len(cases)} entr{'y' if len(cases) == 1 else 'ies'} in cases"] if cases else []
        raise ScenarioError(file, "grid" if axes else "cases", f"{n} cases ({' and '.join(parts)}), more than the "
                            f"most a sweep may have ({MAX_CASES} cases); split it into smaller sweeps")
    return Sweep(file=file, name=name, description=description, base=base_path, set=set_ov,
                 grid=tuple(axes), cases=tuple(cases), text=text, _base_items=dict(base_items), figures=figures)


def _abspath(p: Path) -> str:
    import os
    return os.path.normpath(os.path.abspath(str(p)))


# --------------------------------------------------------------------------- expansion
def case_id(scenario: Scenario) -> str:
    """First 12 hex digits of the SHA-256 of the fully resolved scenario YAML."""
    return hashlib.sha256(scenario.to_yaml().encode("utf-8")).hexdigest()[:ID_LENGTH]


def _invalid_id(base: Path, overrides: Mapping[str, Any]) -> str:
    blob = json.dumps({"base": str(base), "overrides": sorted((k, repr(v)) for k, v in overrides.items())})
    return hashlib.sha256(blob.encode("utf-8")).hexdigest()[:ID_LENGTH]


def _resolve(sweep: Sweep, overrides: Overrides) -> Scenario:
    items = dict(sweep._base_items) if sweep._base_items else read_file(sweep.base, before_keys(str(sweep.base)))
    inherited = inherited_keys(items, overrides)
    for k, v in overrides.items():
        items[k] = (v, "")
    sc = Scenario._build(items, str(sweep.base), inherited)
    for key in PINNED_FILES:
        path, digest = sc.get(key), sc.get(f"{key}_sha256")
        if path is None or digest is None:
            continue
        first = sweep._pinned.setdefault(path, digest)
        if digest != first:
            raise ScenarioError(str(sweep.base), key, f"{path}: changed since this batch first read it (SHA-256 "
                                                      f"{first} then, {digest} now): the cases of one batch all run "
                                                      f"on the content it expanded; restore the file, or run the "
                                                      f"batch again (its cases then all read the new content)")
    return sc


#: The scenario keys naming a file whose content the resolved scenario records (KEY_sha256) and a sweep pins.
PINNED_FILES = ("surface.file", "perception.thresholds", "replica.recording", "operator.recording")


def iter_cases(sweep: Sweep) -> Iterator[Case]:
    """The cases of `expand`, one at a time: each is resolved only when asked for.

    The grid is walked with itertools.product, so a 10^6-case grid costs nothing until its
    cases are taken; `Sweep.n_cases` gives the count from the grid's shape.
    """
    def swept() -> Iterator[Tuple[str, Overrides]]:
        if sweep.grid:
            for combo in itertools.product(*(choices for _, choices in sweep.grid)):
                sw: Overrides = {}
                for ch in combo:
                    sw.update(ch)
                yield "grid", sw
        elif not sweep.cases:
            yield "grid", {}  # neither grid nor cases: the base (with set) alone
        for i, c in enumerate(sweep.cases):
            yield f"cases[{i}]", dict(c)

    for index, (origin, sw) in enumerate(swept()):
        ov = dict(sweep.set)
        ov.update(sw)
        try:
            sc = _resolve(sweep, ov)
        except ScenarioError as e:
            yield Case(index, origin, sw, ov, None, f"invalid after expansion: {e}", _invalid_id(sweep.base, ov))
            continue
        yield Case(index, origin, sw, ov, sc, None, case_id(sc))


def expand(sweep: Sweep) -> List[Case]:
    """Every case of the sweep, grid (cartesian product, file order, last key fastest) then cases.

    Cases that resolve to the same scenario keep their own entries (same id); `hapamp batch`
    runs each id once. `iter_cases` gives the same cases lazily.
    """
    return list(iter_cases(sweep))
