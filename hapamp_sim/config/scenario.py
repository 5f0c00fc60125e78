"""Scenario files: load, validate against `schema.KEYS`, resolve, write back.

A scenario file is nested YAML (``controller: {kind: sbc, kp: 1500}``); dotted
keys (``controller.kp: 1500``) are accepted at the top level too, and are what
``--set KEY=VALUE`` overrides use. Numbers are read as a user means them:
``5e-3``, ``1E4`` and ``.5e-3`` are floats (PyYAML, a YAML 1.1 loader, would read
them as strings).

Resolution fills every default, derives the ``auto`` keys (a value the user
gives always wins), then runs the cross-key checks. Every problem is a
`ScenarioError(file, dotted_key, message)`, which the CLI prints as one line
and exits 2.

Public API::

    sc = load_scenario("scenarios/paper/sbc_surface1.yaml", overrides=["duration=8"])
    sc["controller.kp"], sc.name, sc.data, sc.flat
    sc2 = sc.with_overrides({"surface.wavelength": 5e-3})
    text = sc.to_yaml()          # fully resolved, loads back to an equal Scenario
    Scenario.from_dict({...}, source=None)
"""
from __future__ import annotations

import difflib
import math
import numbers
import re
import stat
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any, Callable, Dict, Iterable, Mapping, Optional, Tuple, Union

import yaml

from ..errors import ScenarioError
from ..blocks import surface
from ..loop.layout import SIGNALS
from .schema import KEY_BY_PATH, KEYS, SECTIONS, Key

__all__ = ["Scenario", "load_scenario", "parse_overrides", "yaml_load", "YamlLoader", "YamlDumper"]

Overrides = Union[Mapping[str, Any], Iterable[str], None]

# ---------------------------------------------------------------------------
# YAML: a SafeLoader whose float resolver accepts what a user means by a number.
# ---------------------------------------------------------------------------

_FLOAT_TAG = "tag:yaml.org,2002:float"
# PyYAML's YAML 1.1 float pattern demands a dot and a signed exponent, so 5e-3,
# 1E4 and 3e6 come back as strings. This one makes the dot and the exponent
# sign optional; a plain integer still needs neither and stays an int.
_FLOAT_RE = re.compile(
    r"""^(?:[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+
        |[-+]?[0-9][0-9_]*\.[0-9_]*
        |[-+]?\.[0-9][0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+\.[0-9_]*
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
    re.X,
)


_INT_TAG = "tag:yaml.org,2002:int"
# Every plain scalar that YAML 1.1 or 1.2 reads as an integer, plus digits with a leading zero
# (08, which 1.1 leaves a string): all resolve to int, and `YamlLoader.construct_yaml_int`
# rejects the forms whose meaning differs between the two (octal 024, 0x10, 0b1, 0o7, 1:30).
_INT_RE = re.compile(
    r"""^(?:[-+]?0b[01_]+|[-+]?0x[0-9a-fA-F_]+|[-+]?0o[0-7_]+
        |[-+]?[0-9][0-9_]*
        |[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+)$""",
    re.X,
)


def _with_float_resolver(resolvers: Dict[str, list]) -> Dict[str, list]:
    """Copy of a resolver table with the float and int patterns replaced in place (order matters)."""
    out = {}
    swap = {_FLOAT_TAG: _FLOAT_RE, _INT_TAG: _INT_RE}
    for first, entries in resolvers.items():
        out[first] = [(tag, swap.get(tag, rx)) for tag, rx in entries]
    for first in "-+0123456789.":
        entries = out.setdefault(first, [])
        if not any(tag == _FLOAT_TAG for tag, _ in entries):
            entries.insert(0, (_FLOAT_TAG, _FLOAT_RE))
        if first != "." and not any(tag == _INT_TAG for tag, _ in entries):
            entries.append((_INT_TAG, _INT_RE))
    return out


#: Loader limits (scenario, sweep files and --set values): a file is at most MAX_FILE_BYTES,
#: nested at most MAX_DEPTH collections deep, with at most MAX_NODES YAML nodes and aliases
#: (a scenario has ~200; a 10,000-case list ~50,000; 1 MiB of text holds at most ~350,000, so the
#: node bound is a backstop for aliases); an integer has at most MAX_INT_DIGITS.
MAX_FILE_BYTES = 1 << 20
MAX_DEPTH = 32
MAX_NODES = 1_000_000
MAX_INT_DIGITS = 400


class ScalarError(yaml.constructor.ConstructorError):
    """A scalar the loader refuses: a number that YAML 1.1 and 1.2 read differently (024, 0x10, 1:30),
    one too large to read, or an explicit tag that does not fit its text (``!!int abc``)."""


class YamlLoader(yaml.SafeLoader):
    """SafeLoader that reads 5e-3, 1E4, 3e6, .5e-3 as floats, refuses YAML 1.1-only integers
    (024, 0x10, 1:30) with a hint, and enforces the loader limits above."""

    _depth = 0
    _nodes = 0

    def compose_node(self, parent, index):
        # PyYAML composes recursively: bound the depth before Python's recursion limit does,
        # and the node count so a huge list fails in about a second, not after minutes.
        self._nodes += 1
        if self._nodes > MAX_NODES:
            raise yaml.composer.ComposerError(None, None, f"more than {MAX_NODES} YAML values (the loader's "
                                              "limit)", self.peek_event().start_mark)
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise yaml.composer.ComposerError(None, None, f"nested deeper than {MAX_DEPTH} levels (the "
                                                  "loader's limit)", self.peek_event().start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def scan_flow_scalar_non_spaces(self, double, start_mark):
        try:
            return super().scan_flow_scalar_non_spaces(double, start_mark)
        except (ValueError, OverflowError):  # PyYAML calls chr() on "\UFFFFFFFF" unchecked
            raise yaml.scanner.ScannerError("while scanning a double-quoted scalar", start_mark,
                                            "an escape sequence beyond Unicode (at most \\U0010FFFF)",
                                            self.get_mark()) from None

    def construct_object(self, node, deep=False):
        try:
            return super().construct_object(node, deep=deep)
        except yaml.YAMLError:
            raise
        except (ValueError, TypeError, KeyError, IndexError, AttributeError, OverflowError):
            # PyYAML's own constructors raise these for `!!int abc`, `!!timestamp x`, `!!bool x`.
            tag = str(node.tag).replace("tag:yaml.org,2002:", "!!")
            text = node.value if isinstance(node.value, str) else "..."
            raise ScalarError(None, None, f"{tag} {text[:40]!r}: not a valid {tag} value", node.start_mark) from None

    def construct_yaml_int(self, node):
        text = self.construct_scalar(node)
        body = text.replace("_", "").lstrip("+-")
        sign = -1 if text.startswith("-") else 1

        def refuse(problem):
            raise ScalarError(None, None, problem, node.start_mark)

        if len(body) > MAX_INT_DIGITS:
            refuse(f"an integer of {len(body)} digits is too large (at most {MAX_INT_DIGITS} digits)")
        if body[:2] in ("0x", "0b", "0o"):
            try:
                value = sign * int(body[2:], {"x": 16, "b": 2, "o": 8}[body[1]])
            except ValueError:
                refuse(f"{text}: not a number")
            refuse(f"{text}: hexadecimal, binary and octal integers are not accepted (YAML 1.1 and 1.2 "
                   f"differ); write {value}")
        if ":" in body:
            value = 0
            for part in body.split(":"):
                value = value * 60 + int(part)
            refuse(f"{text}: YAML 1.1 reads this as a base-60 number ({sign * value}); write {sign * value}, "
                   "or quote it if it is text")
        if len(body) > 1 and body[0] == "0":
            refuse(f"{text}: a leading zero is read as octal (or text) by YAML 1.1; write {sign * int(body)}, or quote it "
                   "if it is text")
        return sign * int(body)

    def construct_yaml_float(self, node):
        text = self.construct_scalar(node)
        if ":" in text:
            raise ScalarError(
                None, None, f"{text}: YAML 1.1 reads this as a base-60 number; write it in decimal, or quote it "
                "if it is text", node.start_mark)
        return super().construct_yaml_float(node)


YamlLoader.add_constructor(_INT_TAG, YamlLoader.construct_yaml_int)
YamlLoader.add_constructor(_FLOAT_TAG, YamlLoader.construct_yaml_float)
YamlLoader.yaml_implicit_resolvers = _with_float_resolver(yaml.SafeLoader.yaml_implicit_resolvers)


class YamlDumper(yaml.SafeDumper):
    """SafeDumper with the same resolver, so a string like '1e3' is quoted on output."""


YamlDumper.yaml_implicit_resolvers = _with_float_resolver(yaml.SafeDumper.yaml_implicit_resolvers)


def yaml_load(text: str) -> Any:
    """Parse one YAML document with `YamlLoader` (numbers as a user means them)."""
    return yaml.load(text, Loader=YamlLoader)


def _yaml_problem(err: yaml.YAMLError, prefix: bool = True) -> str:
    """One-line description of a PyYAML error, with the line number where known."""
    mark = getattr(err, "problem_mark", None) or getattr(err, "context_mark", None)
    problem = getattr(err, "problem", None) or str(err)
    context = getattr(err, "context", None)
    text = f"{context}, {problem}" if context else problem
    text = " ".join(str(text).split())
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    if not prefix:
        return text + where
    return f"invalid YAML{where}: {text}"


# ---------------------------------------------------------------------------
# Flattening: nested / dotted input -> {dotted_key: (value, where)}
# ---------------------------------------------------------------------------

_CANDIDATES = tuple(KEY_BY_PATH) + SECTIONS


def _hint(path: str) -> str:
    """ ' (did you mean ...?)' for an unknown dotted key, or ''."""
    leaf = path.rsplit(".", 1)[-1]
    # The right name in the wrong section (controller.dob_cutoff -> observer.dob_cutoff).
    close = [k for k in KEY_BY_PATH if k.rsplit(".", 1)[-1] == leaf and k != path][:2]
    if not close:  # else a misspelling: the one closest key (or section, for a bare name)
        pool = _CANDIDATES if "." not in path else tuple(KEY_BY_PATH)
        close = difflib.get_close_matches(path, pool, n=1, cutoff=0.6)
    if not close:
        return ""
    return " (did you mean " + " or ".join(f"'{c}'" for c in close) + "?)"


def _describe(value: Any) -> str:
    """How a wrong value reads in an error message."""
    if value is None:
        return "no value (null)"
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, (list, tuple)):
        return "a list"
    return f"{value!r} ({type(value).__name__})"


class _Flat:
    """Accumulates dotted key -> (value, where), rejecting unknown and repeated keys."""

    def __init__(self, file: Optional[str], allow_repeat: bool = False):
        self.file = file
        self.allow_repeat = allow_repeat  # --set may repeat a key: the last one wins
        self.items: Dict[str, Tuple[Any, str]] = {}

    def err(self, key, message, where=""):
        return ScenarioError(self.file, key, message + (f" ({where})" if where else ""))

    def put(self, path: str, value: Any, where: str) -> None:
        if path in self.items and not self.allow_repeat:
            first = self.items[path][1]
            raise self.err(path, f"given twice ({first} and {where})" if first and where else "given twice")
        self.items[path] = (value, where)

    def place(self, path: str, value: Any, where: str, is_mapping: bool, children: Callable[[], Iterable]):
        """Route one entry: a leaf key, a section (recurse into children()), or unknown."""
        if path in KEY_BY_PATH:
            # A mapping where a value belongs is kept as {} so the type check reports it.
            self.put(path, ({} if value is None else value) if is_mapping else value, where)
        elif path in SECTIONS:
            if value is None and not is_mapping:
                return  # an empty section (every line commented out) means "all defaults"
            if not is_mapping:
                raise self.err(path, f"is a section and needs a mapping of keys, got {_describe(value)}", where)
            for sub, subvalue, subwhere, sub_is_map, sub_children in children():
                self.place(f"{path}.{sub}", subvalue, subwhere, sub_is_map, sub_children)
        else:
            raise self.err(path, "unknown key" + _hint(path), where)


def _flatten_obj(flat: _Flat, obj: Mapping, where: str = "") -> None:
    """Flatten a Python mapping (nested sections and/or dotted keys)."""

    def entries(m):
        for k, v in m.items():
            if not isinstance(k, str):
                raise flat.err(None, f"keys must be strings, got {_describe(k)}", where)
            is_map = isinstance(v, Mapping)
            yield k, v, where, is_map, (lambda v=v: entries(v))

    for k, v, w, is_map, ch in entries(obj):
        flat.place(k, v, w, is_map, ch)


def _flatten_yaml(flat: _Flat, loader: YamlLoader, node: yaml.Node) -> None:
    """Flatten a composed YAML node tree, keeping line numbers for the messages."""

    def entries(mnode, prefix=""):
        loader.flatten_mapping(mnode)  # resolve '<<' merge keys
        seen: Dict[str, str] = {}
        for knode, vnode in mnode.value:
            line = f"line {knode.start_mark.line + 1}"
            key = loader.construct_object(knode, deep=True)
            if not isinstance(key, str):
                raise flat.err(None, f"keys must be names, got {_describe(key)}", line)
            if key in seen:  # PyYAML would silently keep the last one (a whole section, even)
                raise flat.err(prefix + key, f"given twice ({seen[key]} and {line})")
            seen[key] = line
            if isinstance(vnode, yaml.MappingNode):
                yield key, None, line, True, (lambda n=vnode, k=key: entries(n, f"{prefix}{k}."))
            else:
                path = prefix + key
                if path not in KEY_BY_PATH and path not in SECTIONS:  # before building a value nobody reads
                    raise flat.err(path, "unknown key" + _hint(path), line)
                try:
                    value = loader.construct_object(vnode, deep=True)
                except ScalarError as e:  # 024, 0x10, a huge integer: name the key
                    raise flat.err(path, str(e.problem), line) from None
                yield key, value, line, False, (lambda: iter(()))

    for k, v, w, is_map, ch in entries(node):
        flat.place(k, v, w, is_map, ch)


def _read_text(path: Path, what: str) -> str:
    """The text of a scenario or sweep file: a regular file of at most MAX_FILE_BYTES of UTF-8."""
    file = str(path)
    try:
        st = path.stat()
        if stat.S_ISDIR(st.st_mode):
            raise ScenarioError(file, None, f"is a directory, not a {what}")
        if not stat.S_ISREG(st.st_mode):  # /dev/zero, a FIFO: never read (it could block or never end)
            raise ScenarioError(file, None, f"not a regular file (a device, pipe or socket); a {what} must be a "
                                            "file")
        if st.st_size > MAX_FILE_BYTES:
            raise ScenarioError(file, None, f"{st.st_size} bytes is too large for a {what} (at most "
                                            f"{MAX_FILE_BYTES} bytes, 1 MiB)")
        with open(path, "rb") as fh:
            data = fh.read(MAX_FILE_BYTES + 1)  # bounded: a file may grow, or report size 0 (/proc)
        if len(data) > MAX_FILE_BYTES:
            raise ScenarioError(file, None, f"too large for a {what} (at most {MAX_FILE_BYTES} bytes, 1 MiB)")
        text = data.decode("utf-8")
    except FileNotFoundError:
        raise ScenarioError(file, None, "no such file") from None
    except IsADirectoryError:
        raise ScenarioError(file, None, f"is a directory, not a {what}") from None
    except UnicodeDecodeError as e:
        raise ScenarioError(file, None, f"not a text (UTF-8) file: {e.reason} at byte {e.start}") from None
    except OSError as e:
        raise ScenarioError(file, None, f"cannot read: {e.strerror or e}") from None
    return text.replace("\r\n", "\n").replace("\r", "\n")  # universal newlines, as read_text gave


def _reader_problem(err: yaml.reader.ReaderError, text: str) -> str:
    """One line for a character YAML does not allow (NUL, other control characters), with its line."""
    pos = getattr(err, "position", None)
    char = getattr(err, "character", None)
    code = ord(char) if isinstance(char, str) else char
    what = f"U+{code:04X}" if isinstance(code, int) else "a character"
    where = ""
    if isinstance(pos, int) and 0 <= pos <= len(text):
        line = text.count("\n", 0, pos) + 1
        col = pos - (text.rfind("\n", 0, pos) + 1) + 1
        where = f" at line {line}, column {col}"
    return f"invalid YAML{where}: control character {what} is not allowed (YAML forbids it)"


def read_mapping_node(path: Path, what: str, expected: str):
    """Read a YAML file whose top level must be a mapping; every failure is a ScenarioError naming it.

    what: the kind of file, for messages ("scenario file"); expected: what the mapping holds.
    Returns (text, loader, node); the caller constructs from them and disposes the loader.
    """
    file = str(path)
    text = _read_text(path, what)
    try:
        loader = YamlLoader(text)  # the reader checks for control characters here
    except yaml.reader.ReaderError as e:
        raise ScenarioError(file, None, _reader_problem(e, text)) from None
    try:
        node = loader.get_single_node()
        if node is None:
            raise ScenarioError(file, None, f"file is empty (expected {expected})")
        if not isinstance(node, yaml.MappingNode):
            got = _describe(loader.construct_object(node, deep=True))
            raise ScenarioError(file, None, f"expected {expected} at the top level, got {got}")
    except yaml.YAMLError as e:
        loader.dispose()
        raise ScenarioError(file, None, _yaml_problem(e)) from None
    except ScenarioError:
        loader.dispose()
        raise
    return text, loader, node


def _read_file(path: Path) -> Dict[str, Tuple[Any, str]]:
    """Read and flatten one scenario file; every failure is a ScenarioError naming it."""
    _, loader, node = read_mapping_node(path, "scenario file", "a mapping of scenario keys")
    flat = _Flat(str(path))
    try:
        _flatten_yaml(flat, loader, node)
    except yaml.YAMLError as e:
        raise ScenarioError(str(path), None, _yaml_problem(e)) from None
    finally:
        loader.dispose()
    return flat.items


def parse_overrides(overrides: Overrides, file: Optional[str] = None) -> Dict[str, Tuple[Any, str]]:
    """Overrides as {dotted_key: (value, where)}.

    overrides: a mapping {dotted_key: value} (values used as given; a section name
    may map to a nested mapping), or an iterable of "KEY=VALUE" strings as from
    ``--set``, each VALUE parsed as YAML with `YamlLoader`. Later strings win.
    """
    if overrides is None:
        return {}
    if isinstance(overrides, Mapping):
        flat = _Flat(file, allow_repeat=True)
        _flatten_obj(flat, overrides, "from overrides")
        return flat.items
    if isinstance(overrides, (str, bytes)):
        raise TypeError("overrides must be a mapping or a list of 'KEY=VALUE' strings, not one string")
    flat = _Flat(file, allow_repeat=True)
    for item in overrides:
        if not isinstance(item, str) or "=" not in item:
            raise ScenarioError(file, None, f"--set expects KEY=VALUE, got {item!r}")
        key, text = item.split("=", 1)
        key = key.strip()
        if len(item) > MAX_FILE_BYTES:
            raise ScenarioError(file, key[:80] or None, f"--set value of {len(text)} characters is too large (at "
                                                        f"most {MAX_FILE_BYTES})")
        if not key:
            raise ScenarioError(file, None, f"--set expects KEY=VALUE, got {item!r} (no key)")
        try:
            value = yaml_load(text)
        except ScalarError as e:  # 024, 0x10, a huge integer
            raise ScenarioError(file, key, f"--set value: {e.problem}") from None
        except yaml.reader.ReaderError as e:
            raise ScenarioError(file, key, f"--set value: {_reader_problem(e, text)}") from None
        except yaml.YAMLError as e:
            raise ScenarioError(file, key, f"--set value {text!r} is not valid YAML ({_yaml_problem(e, False)})"
                                ) from None
        _flatten_obj(flat, {key: value}, "from --set")
    return flat.items


# ---------------------------------------------------------------------------
# Per-key checks
# ---------------------------------------------------------------------------

def _coerce(key: Key, value: Any) -> Any:
    """The value converted to the key's type, or ValueError(message)."""
    t = key.type
    if t == "str":
        if not isinstance(value, str):
            raise ValueError(f"expected a string, got {_describe(value)} (quote it)")
        if key.path == "name" and not value.strip():
            raise ValueError("must not be empty")
        return value
    if t == "bool":
        if isinstance(value, bool) or type(value).__name__ == "bool_":
            return bool(value)
        raise ValueError(f"expected true or false, got {_describe(value)}")
    if t == "choice":
        if not isinstance(value, str) or value not in key.choices:
            lower = str(value).lower()
            close = [c for c in key.choices if c.lower() == lower] or \
                difflib.get_close_matches(lower, key.choices, n=1, cutoff=0.6)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise ValueError(f"must be one of {' | '.join(key.choices)}, got {_describe(value)}{hint}")
        return value
    if t in ("float", "int"):
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            extra = ""
            if isinstance(value, str):
                try:
                    float(value)
                    extra = " (remove the quotes)"
                except ValueError:
                    pass
            what = "an integer" if t == "int" else "a number"
            raise ValueError(f"expected {what}, got {_describe(value)}{extra}")
        if isinstance(value, numbers.Integral):
            v = int(value)
            if t == "int":
                if abs(v) > _INT_MAX:  # the kernel and numpy keep integers in 64 bits
                    raise ValueError(f"integer too large: at most {_INT_MAX} (2^63 - 1), got {_digits(v)}")
                return v
            try:
                return float(v)
            except OverflowError:
                raise ValueError(f"number too large: at most about 1.8e308, got {_digits(v)}") from None
        v = float(value)
        if not math.isfinite(v):
            raise ValueError(f"must be a finite number, got {v!r}")
        if t == "int":
            if not v.is_integer():
                raise ValueError(f"expected an integer, got {v!r}")
            if abs(v) > _INT_MAX:
                raise ValueError(f"integer too large: at most {_INT_MAX} (2^63 - 1), got {v!r}")
            return int(v)
        return v
    raise AssertionError(f"schema type {t!r} of {key.path} is not handled")


_INT_MAX = 2**63 - 1


def _digits(v: int) -> str:
    """A huge integer as its size, not its 400 digits."""
    return f"an integer of {len(str(abs(v)))} digits" if abs(v) >= 10**20 else repr(v)


def _check_bounds(key: Key, v: Any) -> None:
    """ValueError if a number is outside the key's gt/ge/le bounds."""
    if key.gt is not None and not v > key.gt:
        raise ValueError(f"must be > {key.gt:g}, got {v!r}")
    if key.ge is not None and not v >= key.ge:
        raise ValueError(f"must be >= {key.ge:g}, got {v!r}")
    if key.le is not None and not v <= key.le:
        raise ValueError(f"must be <= {key.le:g}, got {v!r}")


# ---------------------------------------------------------------------------
# auto keys: derived when the user gives none (the user's value always wins)
# ---------------------------------------------------------------------------

# Each takes the flat dict of values resolved so far (non-auto keys all set).
_AUTO: Dict[str, Callable[[Dict[str, Any]], Any]] = {
    "master.mass": lambda f: f["master.nominal_mass"],
    "replica.mass": lambda f: f["replica.nominal_mass"],
    "master.force_constant": lambda f: f["master.nominal_force_constant"],
    "replica.force_constant": lambda f: f["replica.nominal_force_constant"],
    # Arm gravity as a tip-equivalent force at theta = 0: M_nr g l_c / r (N), of the nominal arm:
    # the controller knows the nominal model, never the true mass (a sweep of replica.mass must
    # not hand the observer the truth). The model friction keys default to 0 (schema.py).
    "replica.model_gravity_force": lambda f: (f["replica.nominal_mass"] * f["physics.gravity"]
                                              * f["replica.com_distance"] / f["replica.arm_radius"]),
    # MuJoCo contact must be stiff at the step's time scale (default 0.02 s sinks the tip ~0.1 mm).
    "contact.solref_timeconst": lambda f: 2.0 * f["timestep"],
}

AUTO_KEYS = tuple(k.path for k in KEYS if k.default is None and not k.required)


# ---------------------------------------------------------------------------
# Cross-key checks
# ---------------------------------------------------------------------------

# Limits that keep every accepted scenario runnable (checked before any simulation):
#: MuJoCo's mjMINVAL: the compiler refuses a moving body whose mass or any inertia is below it.
MJ_MINVAL = 1e-15
#: MuJoCo's mjMAXVAL: it resets a state whose position, velocity or acceleration passes it.
MJ_MAXVAL = 1e10
#: Physics steps (duration / timestep) one run may take.
MAX_PHYSICS_STEPS = 10**9
#: The run-time estimate, compiled engine on one core: seconds per control period (the controller,
#: sensors and log) and per physics step, from two runs: timestep = 1e-7 s, 2e8 steps (5.7e5 periods)
#: in 119 s, and timestep = control_period, 3.12e7 steps and periods in 104 s. (The reference engine
#: ran 4.7e4-7.6e4 steps/s on a 0.2 s run, about 5-50 times slower.)
SECONDS_PER_PERIOD = 2.7e-6
SECONDS_PER_STEP = 5.9e-7
#: MuJoCo-route hfields above this many samples are named in the note: contact on a 10^6-sample one
#: made a 0.2 s run take 34 s (review measurement), far above the per-step estimate.
HFIELD_NOTE_COLUMNS = 10**5
#: Bytes of the per-run arrays (log rows, sample times, two noise streams) a run may allocate.
MEMORY_BUDGET = 2 << 30
LOG_ROWS = len(SIGNALS) + 1  # the logged signals and the time row
#: Samples of the MuJoCo-route hfield along the travel; the platform travel velocity * duration.
MAX_HFIELD_COLUMNS = 10**6
MAX_TRAVEL = 100.0  # m
#: Largest encoder count: floats hold every integer up to 2**53 exactly.
COUNT_MAX = float(2**53)


def _hms(seconds: float) -> str:
    """A duration for a message: 3.2 s, 12 min, 5.1 h, 40 days."""
    if not math.isfinite(seconds):
        return "forever"
    if seconds < 120:
        return f"{seconds:.2g} s" if seconds < 10 else f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    if seconds < 172800:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 86400:.3g} days"


def run_cost(f: Mapping[str, Any]) -> Tuple[float, float]:
    """(physics steps, estimated seconds on one core, compiled engine) of a resolved scenario's flat values."""
    steps = f["duration"] / f["timestep"]
    return steps, f["duration"] / f["control_period"] * SECONDS_PER_PERIOD + steps * SECONDS_PER_STEP


def _rate_text() -> str:
    return (f"{SECONDS_PER_PERIOD * 1e6:.2g} us a control period + {SECONDS_PER_STEP * 1e6:.2g} us a physics "
            "step, compiled engine")


def _hfield_columns(f: Mapping[str, Any]) -> float:
    return surface.hfield_columns(f)


#: `hapamp run` notes on stderr a run estimated to take longer than this (s).
LONG_RUN_S = 30.0


def long_run_note(f: Mapping[str, Any]) -> Optional[str]:
    """One line for stderr when a run is estimated to take more than LONG_RUN_S, else None."""
    steps, cost = run_cost(f)
    cols = _hfield_columns(f)
    big = cols > HFIELD_NOTE_COLUMNS
    if cost <= LONG_RUN_S and not big:
        return None
    note = f"note: {steps:.3g} physics steps (duration / timestep); about {_hms(cost)} at {_rate_text()}"
    if big:
        note += (f"; the hfield has {cols:.3g} samples (contact.hfield_resolution), which can make each step "
                 f"far slower (10^6 samples: 34 s for 0.2 s)")
    return note


def _size_checks(f: Dict[str, Any], err: Callable[[str, str], ScenarioError]) -> None:
    """Step counts, array sizes and MuJoCo's body limits: what would crash or never end after the build."""
    dt, h, dur = f["control_period"], f["timestep"], f["duration"]
    per_period = dt / h
    if per_period > MAX_PHYSICS_STEPS:
        raise err("timestep", f"{h!r} s gives {per_period:.3g} physics steps per control period "
                              f"(control_period / timestep); the limit for a whole run is {MAX_PHYSICS_STEPS:.0e}")
    periods = dur / dt
    steps, cost = run_cost(f)
    if steps > MAX_PHYSICS_STEPS:
        key = "duration" if periods > MAX_PHYSICS_STEPS else "timestep"
        raise err(key, f"the run would take {steps:.3g} physics steps (duration / timestep = {dur!r} / {h!r}), "
                       f"about {_hms(cost)} at {_rate_text()}; the limit is "
                       f"{MAX_PHYSICS_STEPS:.0e} (shorten duration or lengthen timestep)")
    n_steps = round(periods)
    dec = f["log.decimation"]
    if dec > max(n_steps, 1):
        raise err("log.decimation", f"{dec:.6g} control periods per logged sample is more than the run has "
                                    f"({n_steps}: duration / control_period)")
    n_log = -(-n_steps // dec)
    nbytes = 8 * (2 * n_steps + LOG_ROWS * n_log)
    if nbytes > MEMORY_BUDGET:
        key = "duration" if 16 * n_steps > MEMORY_BUDGET // 2 else "log.decimation"
        raise err(key, f"the run's arrays would take {nbytes / 2**30:.3g} GiB ({n_steps} control periods, "
                       f"{n_log} logged samples of {LOG_ROWS} rows) and the memory budget is "
                       f"{MEMORY_BUDGET / 2**30:g} GiB; shorten duration or raise log.decimation")
    fs = 1.0 / (dt * dec)
    if f["analysis.min_peak_frequency"] >= 0.5 * fs:
        raise err("analysis.min_peak_frequency",
                  f"{f['analysis.min_peak_frequency']!r} Hz is not below the log's Nyquist frequency "
                  f"1 / (2 control_period log.decimation) = {0.5 * fs:.6g} Hz")
    if f["platform.start"] == "contact" and f["platform.contact_hold_time"] > dur:
        # (unused with platform.start: time; simulate.prepare bounds its step count)
        raise err("platform.contact_hold_time", f"{f['platform.contact_hold_time']!r} s is longer than the run "
                                                f"(duration = {dur!r} s): the platform could never start")
    travel = f["platform.velocity"] * dur
    if not travel <= MAX_TRAVEL:
        raise err("platform.velocity", f"the platform would travel {travel:.3g} m (platform.velocity * duration); the model's "
                       f"surface is built along the travel, at most {MAX_TRAVEL:g} m")
    # Encoder counts floor((x + n) / resolution): the loop stops before |x| passes travel_limit, and
    # |n| < 10 rms (P = 1.5e-23 a sample). Up to 2**53 the float count is exact and the compiled
    # path's int64 (2**63) cannot overflow, so both paths count alike; past it they do not.
    for side in ("master", "replica"):
        lim, res, rms = (f[f"{side}.travel_limit"], f[f"{side}.encoder_resolution"],
                         f[f"{side}.position_noise"])
        if rms > lim:
            raise err(f"{side}.position_noise", f"{rms!r} is more than the travel limit "
                                                f"({side}.travel_limit = {lim!r}): the counts would be noise")
        counts = (lim + 10.0 * rms) / res
        if not counts <= COUNT_MAX:
            raise err(f"{side}.encoder_resolution",
                      f"{res!r} gives up to {counts:.3g} counts over travel_limit + 10 position_noise = "
                      f"{lim + 10.0 * rms:.6g}; counts are exact only up to 2^53 = {COUNT_MAX:.3g} (at least "
                      f"{(lim + 10.0 * rms) / COUNT_MAX:.3g})")
    if not 0.5 * f["surface.width"] > 0.0:  # MuJoCo refuses an hfield or box half-size that rounds to 0
        raise err("surface.width", f"{f['surface.width']!r} m: half of it rounds to 0, a size MuJoCo refuses")
    surface.check_extent(f, err, MAX_HFIELD_COLUMNS)  # the hfield over the travel and its margins
    # MuJoCo refuses a moving body whose mass or principal inertia is below mjMINVAL, and a
    # diagonal inertia that breaks A + B >= C. model.py builds the arm as mass m with
    # J = m r^2 about the hinge, I_com = J - m l_c^2 about x and z and 0.01 J about y (the arm's
    # axis): I_com + I_com >= 0.01 J holds while l_c <= r sqrt(0.995).
    for key in ("master.mass", "replica.mass", "platform.mass"):
        if f[key] < MJ_MINVAL:
            raise err(key, f"{f[key]!r} kg is below MuJoCo's minimum body mass (mjMINVAL = {MJ_MINVAL:g} kg)")
    m, r, lc = f["replica.mass"], f["replica.arm_radius"], f["replica.com_distance"]
    inertia = m * r * r
    i_com = inertia - m * lc * lc
    if 0.01 * inertia < MJ_MINVAL:
        raise err("replica.arm_radius", f"the arm's inertia 0.01 replica.mass arm_radius^2 = {0.01 * inertia:.3g} "
                                        f"kg m^2 is below MuJoCo's minimum (mjMINVAL = {MJ_MINVAL:g})")
    if lc < r and (i_com < MJ_MINVAL or i_com + i_com < 0.01 * inertia):
        raise err("replica.com_distance",
                  f"{lc!r} m leaves the arm an inertia about its centre of mass (J - mass com_distance^2 = "
                  f"{i_com:.3g} kg m^2) that MuJoCo refuses (A + B >= C with 0.01 J about the arm's axis); "
                  f"com_distance must be at most arm_radius * sqrt(0.995) = {r * math.sqrt(0.995):.6g} m")
    if not math.isfinite(f["replica.model_gravity_force"]):
        raise err("replica.model_gravity_force", "replica.mass * physics.gravity * replica.com_distance / "
                                                 "replica.arm_radius is not a finite number; give it, or smaller "
                                                 "values")


def _cross_checks(f: Dict[str, Any], err: Callable[[str, str], ScenarioError]) -> None:
    """Raise err(key, message) for the first combination of values that cannot run."""
    dt = f["control_period"]
    h = f["timestep"]
    ratio = dt / h
    if ratio > MAX_PHYSICS_STEPS:  # round() below would overflow for 1e-308
        _size_checks(f, err)
    n = round(ratio)
    if n < 1 or abs(ratio - n) > 1e-9 * ratio:
        raise err("control_period", f"must be an integer multiple of timestep: control_period = {dt!r} s, "
                                    f"timestep = {h!r} s, ratio {ratio:.12g}")
    _size_checks(f, err)

    surface.check_profile(f, err)  # the tip follows the profile; enough surface periods

    nyquist = math.pi / dt
    for key in ("observer.dob_cutoff", "observer.rfob_cutoff", "observer.velocity_cutoff"):
        if f[key] >= nyquist:
            raise err(key, f"{f[key]!r} rad/s must be below the Nyquist rate pi / control_period = "
                           f"{nyquist:.6g} rad/s")

    surface.check_sampling(f, err)  # hfield sampling, the arm's reach, finite sine arguments
    # The platform's position servo is applied explicitly each physics step, like the analytic contact
    # below: resolve its oscillator (sqrt(k / m) h < 1) and damping (c h / m < 1).
    mp, h = f["platform.mass"], f["timestep"]
    wh = math.sqrt(f["platform.servo_stiffness"] / mp) * h
    if not wh < 1.0:
        raise err("platform.servo_stiffness", f"the platform servo is not resolved by the timestep: "
                  f"sqrt(platform.servo_stiffness / platform.mass) * timestep = {wh:.4g} >= 1; lower it below "
                  f"{mp / (h * h):.4g} N/m")
    ch = f["platform.servo_damping"] * h / mp
    if not ch < 1.0:
        raise err("platform.servo_damping", f"the platform servo damping is not resolved by the timestep: "
                  f"platform.servo_damping * timestep / platform.mass = {ch:.4g} >= 1; lower it below "
                  f"{mp / h:.4g} N s/m")

    if f["replica.tip_radius"] >= f["replica.arm_radius"]:
        raise err("replica.tip_radius", f"{f['replica.tip_radius']!r} m must be smaller than "
                                        f"replica.arm_radius = {f['replica.arm_radius']!r} m")

    if f["replica.com_distance"] >= f["replica.arm_radius"]:
        # The arm's mass is replica.mass with J = mass r^2 about the hinge; its inertia about the
        # centre of mass, J - mass l_c^2, must stay positive.
        raise err("replica.com_distance", f"{f['replica.com_distance']!r} m must be smaller than "
                                          f"replica.arm_radius = {f['replica.arm_radius']!r} m (the arm's "
                                          f"inertia about its centre of mass would not be positive)")

    if f["contact.model"] == "analytic":
        # The analytic contact force is applied explicitly once per physics step, so the
        # contact oscillator sqrt(k/m) must be resolved by it (conservatively w*h < 1).
        m = f["replica.mass"]
        kc = f["contact.stiffness"]
        wh = math.sqrt(kc / m) * h
        if wh >= 1.0:
            raise err("contact.stiffness",
                      f"the explicit analytic contact is not resolved by the timestep: "
                      f"sqrt(contact.stiffness / replica.mass) * timestep = {wh:.4g} >= 1; lower "
                      f"contact.stiffness below {m / (h * h):.4g} N/m or timestep below "
                      f"{math.sqrt(m / kc):.4g} s")
        # Same for the explicit damping term: c h / m < 1 keeps it from overshooting in one step.
        ch = f["contact.damping"] * h / m
        if ch >= 1.0:
            raise err("contact.damping",
                      f"the explicit analytic contact damping is not resolved by the timestep: "
                      f"contact.damping * timestep / replica.mass = {ch:.4g} >= 1; lower contact.damping "
                      f"below {m / h:.4g} N s/m")


# ---------------------------------------------------------------------------
# Resolution
# ---------------------------------------------------------------------------

def _resolve(items: Dict[str, Tuple[Any, str]], file: Optional[str]) -> Tuple[Dict[str, Any], Dict[str, Any]]:
    """Validate user entries and resolve every key.

    Returns (values, given): values holds every key in schema order; given holds
    the user's entries after type conversion (auto keys given as null are absent).
    """
    given: Dict[str, Any] = {}
    for path, (value, where) in items.items():
        key = KEY_BY_PATH[path]
        if value is None and key.default is None and not key.required:
            continue  # null for an auto key: derive it
        if value is None:
            msg = "no value given" + (" (required)" if key.required else
                                      f" (delete the line to use the default {key.default!r})")
            raise ScenarioError(file, path, msg + (f" ({where})" if where else ""))
        try:
            v = _coerce(key, value)
            if key.type in ("float", "int"):
                _check_bounds(key, v)
        except ValueError as e:
            raise ScenarioError(file, path, str(e) + (f" ({where})" if where else "")) from None
        given[path] = v

    missing = [k.path for k in KEYS if k.required and k.path not in given]
    if missing:
        more = f" (also missing: {', '.join(missing[1:])})" if len(missing) > 1 else ""
        raise ScenarioError(file, missing[0], f"required key missing{more}")
    missing = surface.missing_keys(given["surface.kind"], given)  # the keys this kind needs
    if missing:
        more = f" (also missing: {', '.join(missing[1:])})" if len(missing) > 1 else ""
        raise ScenarioError(file, missing[0], f"required key missing for surface.kind {given['surface.kind']}{more}")

    values: Dict[str, Any] = {}
    for k in KEYS:
        if k.path in given:
            values[k.path] = given[k.path]
        elif k.default is not None:
            values[k.path] = k.default
    for path in AUTO_KEYS:
        if path not in values:
            if path not in _AUTO:
                raise AssertionError(f"schema key {path} has an auto default that scenario.py cannot derive")
            values[path] = float(_AUTO[path](values))
    values = {k.path: values[k.path] for k in KEYS}  # schema order

    _cross_checks(values, lambda key, msg: ScenarioError(file, key, msg))
    return values, given


def _nest(flat: Mapping[str, Any]) -> Dict[str, Any]:
    """{dotted: v} -> nested dict, top-level keys first, then sections in schema order."""
    out: Dict[str, Any] = {}
    for path, v in flat.items():
        if "." not in path:
            out[path] = v
    for path, v in flat.items():
        if "." in path:
            section, leaf = path.split(".", 1)
            out.setdefault(section, {})[leaf] = v
    return out


# ---------------------------------------------------------------------------
# Scenario
# ---------------------------------------------------------------------------

@dataclass(frozen=True, eq=False, repr=False)
class Scenario:
    """A validated, fully resolved scenario (immutable).

    Build it with `load_scenario` or `Scenario.from_dict`, not directly.
    Equality and hash are by the resolved values only (not by `source`).
    """

    _values: Mapping[str, Any]
    _given: Mapping[str, Any]
    source: Optional[str] = None
    _derived: frozenset = field(default=frozenset())

    @classmethod
    def _build(cls, items: Dict[str, Tuple[Any, str]], source: Optional[str]) -> "Scenario":
        values, given = _resolve(items, source)
        derived = frozenset(p for p in AUTO_KEYS if p not in given)
        return cls(MappingProxyType(values), MappingProxyType(given), source, derived)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], source: Optional[Union[str, Path]] = None) -> "Scenario":
        """Validate a mapping (nested sections and/or dotted keys) into a Scenario."""
        src = str(source) if source is not None else None
        if not isinstance(d, Mapping):
            raise ScenarioError(src, None, f"expected a mapping of scenario keys, got {_describe(d)}")
        flat = _Flat(src)
        _flatten_obj(flat, d)
        return cls._build(flat.items, src)

    # --- reading ---------------------------------------------------------------
    @property
    def name(self) -> str:
        """The scenario's `name` key."""
        return self._values["name"]

    @property
    def data(self) -> Dict[str, Any]:
        """The fully resolved nested dict (a fresh copy each time)."""
        return _nest(self._values)

    @property
    def flat(self) -> Dict[str, Any]:
        """Every key as {dotted_key: value}, in schema order (a fresh copy)."""
        return dict(self._values)

    @property
    def derived_keys(self) -> frozenset:
        """The `auto` keys whose values were derived here, not given by the user."""
        return self._derived

    def __getitem__(self, key: str) -> Any:
        """Dotted lookup: sc["controller.kp"]; a section name gives a copy of that section."""
        if key in self._values:
            return self._values[key]
        if key in SECTIONS:
            return _nest({p: v for p, v in self._values.items() if p.startswith(key + ".")})[key]
        raise KeyError(f"{key!r} is not a scenario key{_hint(key)}")

    def get(self, key: str, default: Any = None) -> Any:
        try:
            return self[key]
        except KeyError:
            return default

    def __contains__(self, key: object) -> bool:
        return key in self._values or key in SECTIONS

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Scenario):
            return NotImplemented
        return dict(self._values) == dict(other._values)

    def __hash__(self) -> int:
        return hash(tuple(self._values.items()))

    def __reduce__(self):
        # MappingProxyType does not pickle; rebuild from plain dicts (multiprocessing, deepcopy).
        return (_unpickle, (dict(self._values), dict(self._given), self.source, self._derived))

    def __repr__(self) -> str:
        src = f", source={self.source!r}" if self.source else ""
        return f"Scenario(name={self.name!r}{src})"

    # --- deriving ----------------------------------------------------------------
    def with_overrides(self, overrides: Overrides) -> "Scenario":
        """A new Scenario with overrides applied and everything re-validated.

        Auto keys that were derived here are derived again (so changing
        `timestep` moves `contact.solref_timeconst`); a null override resets
        an auto key to derived.
        """
        items = {p: (v, "") for p, v in self._given.items()}
        items.update(parse_overrides(overrides, self.source))
        return Scenario._build(items, self.source)

    def to_yaml(self) -> str:
        """The fully resolved scenario as YAML: every key written, floats exact.

        load_scenario() of this text gives an equal Scenario. Comments give units
        and mark derived (auto) values.
        """
        lines = ["# hapamp-sim scenario, fully resolved: every default and derived (auto) value is written out.",
                 "# Units are SI (see scenarios/README.md)."]
        top = [p for p in self._values if "." not in p]
        sections: Dict[str, list] = {}
        for p in self._values:
            if "." in p:
                sections.setdefault(p.split(".", 1)[0], []).append(p)
        width = max(len(p.rsplit(".", 1)[-1]) for p in self._values) + 2

        def line(indent: str, path: str) -> str:
            key = KEY_BY_PATH[path]
            leaf = path.rsplit(".", 1)[-1]
            text = f"{indent}{(leaf + ':').ljust(width)} {_scalar(self._values[path])}"
            notes = [key.unit] if key.unit else []
            if path in self._derived:
                notes.append(f"auto: {key.auto}")
            return f"{text}  # {'; '.join(notes)}" if notes else text

        lines += [line("", p) for p in top]
        for section, paths in sections.items():
            lines.append(f"{section}:")
            lines += [line("  ", p) for p in paths]
        return "\n".join(lines) + "\n"


def _unpickle(values, given, source, derived) -> Scenario:
    return Scenario(MappingProxyType(values), MappingProxyType(given), source, frozenset(derived))


def _scalar(value: Any) -> str:
    """One scalar as a single YAML line that YamlLoader reads back to the same value."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        text = repr(value)  # shortest repr round-trips exactly; YamlLoader reads 1e-07 as a float
        if yaml_load(text) != value:  # pragma: no cover - guards the resolver
            raise AssertionError(f"float {value!r} does not round-trip through YAML")
        return text
    text = yaml.dump(value, Dumper=YamlDumper, width=float("inf"), allow_unicode=True)
    text = text[:-len("\n...\n")] if text.endswith("\n...\n") else text.rstrip("\n")
    if "\n" in text:  # multi-line plain or single-quoted strings: force one escaped line
        text = yaml.dump(value, Dumper=YamlDumper, width=float("inf"), allow_unicode=True,
                         default_style='"').rstrip("\n")
    return text


#: Keys an overlay file (`--overlay`, as written by `hapamp identify`) may hold: the f_error model only.
OVERLAY_KEYS = tuple(k.path for k in KEYS if k.path.rsplit(".", 1)[-1].startswith("model_"))


def read_overlay(path: Union[str, Path]) -> Dict[str, Tuple[Any, str]]:
    """Read an overlay file: a scenario fragment holding `OVERLAY_KEYS` only (ScenarioError naming it)."""
    path = Path(path)
    items = _read_file(path)
    for key, (_, where) in items.items():
        if key not in OVERLAY_KEYS:
            raise ScenarioError(str(path), key, "an overlay holds model keys only ("
                                + ", ".join(OVERLAY_KEYS) + ")" + (f" ({where})" if where else ""))
        value = items[key][0]
        if value is None and KEY_BY_PATH[key].default is None:
            continue  # null: the derived (nominal) value
        try:  # each value checked here, so the message names the overlay file
            if value is None:
                raise ValueError("no value given")
            _check_bounds(KEY_BY_PATH[key], _coerce(KEY_BY_PATH[key], value))
        except ValueError as e:
            raise ScenarioError(str(path), key, str(e) + (f" ({where})" if where else "")) from None
    return {k: (v, f"{where} of overlay {path}" if where else f"overlay {path}") for k, (v, where) in items.items()}


def load_scenario(path: Union[str, Path], overrides: Overrides = None, overlays: Iterable = ()) -> Scenario:
    """Load, validate and resolve a scenario file.

    path: the YAML file. overlays: overlay files (model keys only), applied after the file in order.
    overrides: {dotted_key: value}, or ["KEY=VALUE", ...] as from ``--set`` (values parsed as YAML;
    the last repeat wins), applied last.
    Raises ScenarioError(file, dotted_key, message) for any bad input.
    """
    path = Path(path)
    items = _read_file(path)
    for overlay in overlays or ():
        items.update(read_overlay(overlay))
    items.update(parse_overrides(overrides, str(path)))
    return Scenario._build(items, str(path))
