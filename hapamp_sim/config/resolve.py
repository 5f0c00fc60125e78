"""Resolution: a scenario's entries (dotted key -> (value, where)) validated against `schema.KEYS` and resolved
to every key in schema order: item fields written into their lists, each value checked, the keys of another
kind dropped (foreign_keys), the keys the kinds need asked for, every default filled, the ``auto`` keys derived
(a value the user gives always wins), the named files' SHA-256 recorded (named_files), then the cross-key
checks (cross_checks). Every problem is a `ScenarioError(file, dotted_key, message)`.
"""
from __future__ import annotations

from typing import Any, Callable, Dict, Iterable, Mapping, Optional, Tuple

from ..blocks import surface
from ..errors import ScenarioError
from . import plugins
from .cross_checks import cross_checks
from .foreign_keys import drop_foreign_keys, law_missing_keys, law_owners
from .named_files import abs_file, record_hand_file, record_recording_file, record_surface_file, record_thresholds_file
from .schema import KEY_BY_PATH, KEYS
from .yamlio import coerce_checked, keyed, split_indexed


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
    # Tip friction without a Stribeck curve unless a static coefficient is given.
    "contact.friction_static": lambda f: f["contact.friction"],
    # The lateral mode moves the arm's mass where the hinge inertia puts it (J = M_r r^2: at the tip).
    "replica.lateral_mass": lambda f: f["replica.mass"],
    # A random surface and the roughness overlay draw from the scenario's seed unless given their own.
    "surface.seed": lambda f: f["seed"],
    "surface.roughness.seed": lambda f: f["seed"],
    "operator.excitation.seed": lambda f: f["seed"],
    # From the file's bytes, in resolve (its errors name surface.file); None without a file.
    "surface.file_sha256": lambda f: None,
    # From the table's bytes, in resolve (its errors name perception.thresholds); None without a file.
    "perception.thresholds_sha256": lambda f: None,
    # From the recording's bytes, in resolve (its errors name replica.recording); None without one.
    "replica.recording_sha256": lambda f: None,
    "operator.recording_sha256": lambda f: None,
}

AUTO_KEYS = tuple(k.path for k in KEYS if k.default is None and not k.required and k.auto)


# ---------------------------------------------------------------------------
# Resolution
# ---------------------------------------------------------------------------

def _apply_item_fields(items: Dict[str, Tuple[Any, str]], file: Optional[str]) -> Dict[str, Tuple[Any, str]]:
    """Entries such as ``surface.defects[0].height`` (from --set or a sweep) written into their list's item
    (the list as given, else its default), in order, after every whole-list value; the field is then checked
    with the whole list."""
    patches = [(p, vw) for p, vw in items.items() if p not in KEY_BY_PATH]
    if not patches:
        return items
    out = {p: vw for p, vw in items.items() if p in KEY_BY_PATH}
    for path, (value, where) in patches:
        key, index, leaf = split_indexed(path)  # Flat admits no other unknown key
        current, cwhere = out.get(key, (KEY_BY_PATH[key].default, ""))
        if not isinstance(current, (list, tuple)) or not all(isinstance(it, Mapping) for it in current):
            continue  # the whole value is wrong: its own check names it
        if index >= len(current):
            raise ScenarioError(file, path, f"no item {index}: {key} has {len(current)} item"
                                            f"{'' if len(current) == 1 else 's'}" + (f" ({where})" if where else ""))
        rows = [dict(it) for it in current]
        rows[index][leaf] = value
        out[key] = (rows, where or cwhere)
    return out


def resolve(items: Dict[str, Tuple[Any, str]], file: Optional[str],
             inherited: Iterable[str] = ()) -> Tuple[Dict[str, Any], Dict[str, Any]]:
    """Validate user entries and resolve every key (inherited: keys of a base whose surface.kind was
    overridden, not refused as keys of another kind).

    Returns (values, given): values holds every key in schema order; given holds
    the user's entries after type conversion (auto keys given as null are absent).
    """
    items = _apply_item_fields(items, file)
    given: Dict[str, Any] = {}
    nulls: Dict[str, str] = {}  # law keys given as null: absent (another kind's), or refused below (its own)
    for path, (value, where) in items.items():
        key = KEY_BY_PATH[path]
        if value is None and key.law and key.default is None:
            nulls[path] = where
            continue
        if value is None and key.default is None and not key.required:
            continue  # null for an auto key: derive it
        if value is None:
            msg = "no value given" + (" (required)" if key.required else
                                      f" (delete the line to use the default {key.default!r})")
            raise ScenarioError(file, path, msg + (f" ({where})" if where else ""))
        try:
            v = coerce_checked(key, value)
        except ValueError as e:
            raise ScenarioError(file, keyed(path, e), str(e) + (f" ({where})" if where else "")) from None
        given[path] = v
    if "plugins" in given:  # loaded before the keys were read (plugins.preload): absolute, with their SHA-256
        given["plugins"] = plugins.record(given["plugins"], file)
    if "surface.file" in given:  # relative to the scenario file; recorded absolute (idempotent)
        given["surface.file"] = abs_file(given["surface.file"], file)
    if "perception.thresholds" in given:  # the same rule (issue 16)
        given["perception.thresholds"] = abs_file(given["perception.thresholds"], file)
    for key in ("replica.recording", "operator.recording"):  # the same rule (issue 28)
        if key in given:
            given[key] = abs_file(given[key], file)

    missing = [k.path for k in KEYS if k.required and k.path not in given]
    if missing:
        more = f" (also missing: {', '.join(missing[1:])})" if len(missing) > 1 else ""
        raise ScenarioError(file, missing[0], f"required key missing{more}")
    drop_foreign_keys(given, frozenset(inherited), file)
    kind = given["controller.kind"]
    used_effects = [it["kind"] for d in ("channel.master_to_replica", "channel.replica_to_master")
                    for it in given.get(d, ())]
    named = plugins.owning(given.get("plugins", ()), kind, used_effects)
    if named:
        given["plugins"] = named
    for what, missing in (("surface.kind", surface.missing_keys(given["surface.kind"], given)),
                          ("controller.kind", law_missing_keys(kind, given))):  # the keys this kind needs
        if missing and missing[0] in nulls:
            where = nulls[missing[0]]
            raise ScenarioError(file, missing[0], f"no value given (required for {what} {given[what]})"
                                + (f" ({where})" if where else ""))
        if missing:
            more = f" (also missing: {', '.join(missing[1:])})" if len(missing) > 1 else ""
            raise ScenarioError(file, missing[0], f"required key missing for {what} {given[what]}{more}")

    values: Dict[str, Any] = {}
    for k in KEYS:
        if k.law and kind not in law_owners(k.path):
            continue  # another law's key: not part of this scenario
        if k.path in given:
            values[k.path] = given[k.path]
        elif k.default is not None:
            values[k.path] = k.default
        elif not k.auto:
            values[k.path] = None  # an optional key, absent
    for path in AUTO_KEYS:
        if path not in values:
            if path not in _AUTO:
                raise AssertionError(f"schema key {path} has an auto default that config/resolve.py cannot derive")
            v = _AUTO[path](values)
            values[path] = float(v) if KEY_BY_PATH[path].type == "float" else v
    values = {k.path: values[k.path] for k in KEYS if k.path in values}  # schema order

    def err(key, msg):
        return ScenarioError(file, key, msg)

    record_surface_file(values, given, err)
    record_thresholds_file(values, given, err)
    record_recording_file(values, given, err)  # before cross_checks: a replay's rig constants are the recording's
    record_hand_file(values, given, err)

    cross_checks(values, err)
    return values, given
