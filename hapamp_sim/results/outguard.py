"""The output guard: what a command may write to (light: stdlib only).

Every command that writes calls :func:`check_output` with its output path (``--out``; ``keys --update``'s
file; ``report``'s RUN_DIR) and what it reads, before any work. It refuses (OutputRefused, a UsageError: exit
2, one line naming both paths) and nothing is written:

- an empty name (``--out ""``: not "no --out");
- a folder output that is the current folder or one of its parents;
- a name that cannot be looked up (too long, a path through a file): the file system's reason;
- the link policy: a symbolic link named as the output, live or dangling, is refused (naming where it
  points). No command writes through a link or replaces one; links in the folders above the output are
  followed as usual;
- an output that is, resolves to (links, hard links), holds, or lies inside anything the command reads
  (`reads`: the scenario, its overlays, ``surface.file``, ``perception.thresholds``, its plug-in files, a sweep
  file and its base, an input run or batch folder); :func:`scenario_reads` lists a loaded scenario's;
- an output inside a folder that carries a hapamp marker (MARKERS: ``.hapamp-run`` of the run, linear,
  stability, frf, perceive and classify folders, ``.hapamp-batch`` of a batch folder, the staging marker of a
  folder being written), other than a staging folder this process holds (``stability --check``'s batch);
- a file output that is an existing folder.

What an existing output may be replaced by is each writer's own rule after this check (a complete folder of
the same kind: runfolder.classify; a batch folder of the same sweep: batch.folder.prepare_out).
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Iterable, List, Optional, Sequence, Tuple

from ..exits import UsageError
from . import runfolder

#: The marker files that make a folder a hapamp folder no other command writes into: what a folder of each
#: kind carries (the run folder's marker, whose "kind" names linear, stability, frf, perceive and classify
#: folders too; the batch folder's; a staging folder's while it is written).
MARKERS = (runfolder.MARKER, runfolder.BATCH_MARKER, runfolder.STAGING_MARKER)

#: How check_output treats the output: a file written whole (model, identify, render, compare, keys --update),
#: a folder written whole (run, batch, linear, stability, frf, perceive, classify), or an existing run folder
#: whose figures and report are rewritten in place (report).
KINDS = ("file", "folder", "redraw")


class OutputRefused(UsageError):
    """An output path this command may not write (exit 2, one line naming it and what it collides with)."""


Reads = Sequence[Tuple[str, object]]


def scenario_reads(scenario, overlays: Iterable = ()) -> List[Tuple[str, str]]:
    """What a loaded scenario was read from: (what, path) for its file, each overlay, surface.file,
    perception.thresholds, replica.recording, operator.recording and each plug-in file (the resolved `plugins`, --plugin included)."""
    reads: List[Tuple[str, str]] = []
    if getattr(scenario, "source", None):
        reads.append(("scenario", str(scenario.source)))
    for o in overlays or ():
        reads.append(("overlay", str(o)))
    flat = scenario.flat
    for key in ("surface.file", "perception.thresholds", "replica.recording", "operator.recording"):
        if isinstance(flat.get(key), str) and flat[key]:
            reads.append((key, flat[key]))
    for it in flat.get("plugins") or ():
        try:
            reads.append(("plug-in", str(it["file"])))
        except (KeyError, TypeError):
            pass
    return reads


def _within(child: str, parent: str) -> bool:
    """Whether the absolute, resolved path `child` is `parent` or lies under it."""
    try:
        return os.path.commonpath([child, parent]) == parent
    except ValueError:  # different drives
        return False


def _marked(folder: str) -> Optional[Tuple[str, str]]:
    """(marker file name, what folder it marks) when `folder` carries one of MARKERS, else None."""
    for name in MARKERS:
        path = os.path.join(folder, name)
        if not os.path.lexists(path):
            continue
        if name == runfolder.BATCH_MARKER:
            return name, "batch folder"
        if name == runfolder.STAGING_MARKER:
            return name, "staging folder (a hapamp command writing there, or its leftover)"
        doc = runfolder.read_marker_doc(Path(path)) or {}
        kind = doc.get("kind")
        return name, f"{kind if isinstance(kind, str) and kind else 'run'} folder"
    return None


def _say(path) -> str:
    return os.fsdecode(os.fsencode(str(path)))[:400]


def check_output(out, reads: Reads = (), kind: str = "file", option: str = "--out") -> Path:
    """Refuse an output `out` (the name as given) that this command may not write (see the module docstring);
    return it as an absolute path. reads: (what, path) of everything the command reads (files or folders;
    absent ones are skipped). kind: one of KINDS. option: how the output was named, for messages."""
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    if out is None or str(out) == "":
        raise OutputRefused(f"{option}: empty; give a {'folder' if kind != 'file' else 'file'} name "
                            f"(an empty {option} is not the default)")
    given = str(out)
    absolute = os.path.abspath(given)
    if kind == "folder" and runfolder.holds_cwd(Path(absolute)):
        raise OutputRefused(f"{_say(given)}: {option} is the current folder or one of its parents; nothing was "
                            f"replaced: choose another {option}")
    try:
        st = os.lstat(absolute)
    except FileNotFoundError:
        st = None
    except OSError as e:  # a name too long, a path through a file, a loop of links ...
        raise OutputRefused(f"{_say(given)}: {option} cannot be used: {e.strerror or e}") from None
    parent, name = os.path.split(absolute)
    try:
        target = os.path.join(os.path.realpath(parent), name) if name else os.path.realpath(absolute)
        through = os.path.realpath(absolute)
    except (OSError, ValueError, RuntimeError) as e:
        raise OutputRefused(f"{_say(given)}: {option} cannot be used: {getattr(e, 'strerror', None) or e}") \
            from None

    # 1. what the command reads
    for what, path in reads:
        if path is None or str(path) == "":
            continue
        try:
            real = os.path.realpath(os.path.abspath(str(path)))
        except (OSError, ValueError, RuntimeError):
            continue
        if kind == "redraw" and real == target:
            continue  # report reads the folder it redraws: that is the command
        same = real in (target, through)
        if not same and st is not None and os.path.exists(real):
            try:
                same = os.path.samefile(real, through)  # a hard link
            except OSError:
                same = False
        if same:
            how = "is" if os.path.abspath(str(path)) == absolute else "resolves to"
            raise OutputRefused(f"{_say(given)}: {option} {how} {_say(path)}, the {what} this command reads; "
                                f"nothing was written: choose another {option}")
        if kind != "redraw" and _within(real, target):
            raise OutputRefused(f"{_say(given)}: {option} holds {_say(path)}, the {what} this command reads; "
                                f"nothing was written: choose another {option}")
        if _within(target, real) and os.path.isdir(real):
            raise OutputRefused(f"{_say(given)}: {option} lies inside {_say(path)}, the {what} this command "
                                f"reads; nothing was written: choose another {option}")

    # 2. the link policy: never written through, never replaced
    if st is not None and os.path.islink(absolute):
        try:
            to = os.readlink(absolute)
        except OSError:
            to = "?"
        state = "a dangling symbolic link" if not os.path.exists(absolute) else "a symbolic link"
        raise OutputRefused(f"{_say(given)}: {option} is {state} (to {_say(to)}); hapamp never writes through a "
                            f"link nor replaces one: name the {'file' if kind == 'file' else 'folder'} itself, or remove the link")

    # 3. a file output that is a folder
    if kind == "file" and st is not None and os.path.isdir(absolute):
        raise OutputRefused(f"{_say(given)}: {option} is a folder; give a file name")

    # 4. inside another command's folder
    if kind != "redraw":
        folder = os.path.dirname(target)
        while True:
            mark = _marked(folder)
            if mark is not None and not runfolder.own_staging(Path(folder)):
                marker, what = mark
                raise OutputRefused(f"{_say(given)}: {option} lies inside {_say(folder)}, a hapamp {what} (its "
                                    f"{marker}); writing there would change what that folder holds: choose an "
                                    f"{option} outside it")
            up = os.path.dirname(folder)
            if up == folder:
                break
            folder = up
    return Path(absolute)
