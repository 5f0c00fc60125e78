"""The keys of another kind: a law key (controller.*) that controller.kind's law does not own, or a surface key of
another surface.kind, given in a scenario or a sweep, is warned about in one line (`KeyOfAnotherKind`) and
dropped; a base's keys that a case or an override switches the kind of are inherited, not warned about.
"""
from __future__ import annotations

from typing import Any, Dict, Optional, Tuple

from ..blocks import declare, surface_kinds
from .schema import KEY_BY_PATH, KEYS


class KeyOfAnotherKind(UserWarning):
    """A scenario or sweep gives a key that belongs to another law or surface kind (dropped, one line)."""


def law_owners(path: str) -> tuple:
    """The registered laws that own a `controller.` key (blocks/declare.py)."""
    return declare.owners(path.split(".", 1)[1])


def law_missing_keys(kind: str, given) -> Tuple[str, ...]:
    """The keys without a default the law `kind` owns that `given` lacks."""
    return tuple(k.path for k in KEYS if k.law and k.default is None and kind in law_owners(k.path)
                 and k.path not in given)


def inherited_keys(items, overrides) -> frozenset:
    """Keys of a base whose surface.kind or controller.kind the overrides switch: its keys of the old kind
    are not the user's mistake there (not warned about)."""
    return frozenset(items) - frozenset(overrides) if {"surface.kind", "controller.kind"} & set(overrides) \
        else frozenset()


def drop_foreign_keys(given: Dict[str, Any], inherited: frozenset, file: Optional[str]) -> None:
    """Warn (one line each) about the keys `given` holds for another law or another surface kind and drop them
    (a scenario holds its own law's keys only; a surface key of another kind resolves as if not given: to its
    default); a value equal to the schema default and an inherited key (from a base whose kind a case or
    override switched) go without a word, and are dropped all the same (so a resolved scenario.yaml loads back
    equal, without a warning)."""
    import warnings
    where = f"{file}: " if file else ""
    foreign = []  # (key, which kind it is of, the owners, the chosen kind, a hint)
    kind = given["controller.kind"]
    for k in KEYS:
        if k.law and k.path in given and kind not in law_owners(k.path):
            foreign.append((k.path, "controller.kind", law_owners(k.path), kind, ""))
    skind = given["surface.kind"]
    for path, owners, hint in surface_kinds.foreign_keys(skind, given):
        foreign.append((path, "surface.kind", owners, skind, hint))
    for path, what, owners, chosen, hint in foreign:
        v = given.pop(path)
        if path in inherited or v == KEY_BY_PATH[path].default:
            continue
        warnings.warn(f"{where}{path}: is a key of {what} {' or '.join(owners)}, not of {chosen}, which ignores it "
                      f"(dropped from the resolved scenario; delete it{hint})", KeyOfAnotherKind, stacklevel=2)
