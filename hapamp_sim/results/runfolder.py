"""What a run folder is, so that only a complete one of ours is ever replaced (light: stdlib only).

A run folder (its files: hapamp_sim.results.report) carries its own marker, ``.hapamp-run``
(JSON: package, version, format), written last into the staging folder before
that folder is renamed into place. An existing ``--out`` is replaced only when
it is recognisably such a folder: a real folder (not a link) whose marker
names this package and which holds nothing but what a run writes. Anything
else (a stray file, a subfolder, a folder that merely has a summary.json) is
refused, and nothing is deleted.

Before simulating, :class:`Staging` creates the very temporary folder the
writer will use (``<parent>/.<name>.tmp-<pid>-<token>``, a fresh name made
exclusively: :func:`make_unique`), holding the staging marker
(:data:`STAGING_MARKER`: process id, host, start times): that checks, at once,
that the parent exists or can be made, is writable and that the name is legal.
Temporary names are never taken over: a file or folder that already has one
is left alone, and only what this process made is removed (tracked by the
object that made it).

The one owner of the run folder on disk (report draws and formats its files):

- writing: :func:`publish` fills the staging folder through the caller's function, writes the
  marker last, and renames the folder into place (replacing an old run folder only by the rule of
  :func:`check_target`, checked again just before the rename); :func:`write_atomic` writes one file
  whole or not at all (results.csv, a figure, an overlay);
- complete means summary.json: a folder only ever appears at its final name by the rename of a complete
  staging folder, so one whose summary.json is there is finished (:func:`is_complete`; the batch's resume
  rule, ``hapamp compare``'s check); :func:`read_summary` reads it;
- reading back: :func:`read_run` (signals, scenario, summary), every defect a one-line ScenarioError.
"""
from __future__ import annotations

import json
import os
import secrets
import shutil
import threading
from pathlib import Path
from typing import Callable, Dict, List, Mapping, NamedTuple, Optional, Union

from ..exits import why

MARKER = ".hapamp-run"
#: The batch folder's marker (hapamp_sim.batch.folder: MARKER), named here beside the run folder's so that the
#: output guard (results/outguard.py) knows every marker without importing the batch package.
BATCH_MARKER = ".hapamp-batch"
PACKAGE = "hapamp-sim"
FORMAT = 1
#: Everything a run writes at the top of its folder, and in figures/.
SUMMARY = "summary.json"
RUN_FILES = frozenset({MARKER, "scenario.yaml", SUMMARY, "versions.json", "signals.npz", "signals.mat",
                       "report.md", "surface.npz", "recording.npz"})
FIGURES = "figures"
FIGURE_FILES = frozenset({"position.png", "force.png", "fft.png", "profile.png", "psd.png"})
REQUIRED = (MARKER, "scenario.yaml", SUMMARY, "signals.npz")


class Layout(NamedTuple):
    """What one kind of our output folder holds (the run folder; `hapamp linear`'s and `hapamp stability`'s
    folders, hapamp_sim.linear.outputs): only a complete folder of the same kind is ever replaced."""

    what: str                    #: in messages: "run folder"
    files: frozenset             #: every file it writes at the top
    figures: frozenset           #: every file in its figures/
    required: tuple              #: present when complete
    kind: Optional[str] = None   #: the marker's "kind" (None: the run folder's marker, which has none)
    #: other subfolders it writes: name -> why(path) that folder is not what it writes there (None: it is)
    subfolders: Mapping[str, Callable[[Path], Optional[str]]] = {}


#: The run's copies of its plug-in files (config/plugins.py: FOLDER), named by the run folder's scenario.yaml.
PLUGINS = "plugins"


def _plugin_copies(folder: Path) -> Optional[str]:
    """Why a run folder's plugins/ is not what a run writes there (plain .py files only), or None."""
    odd = sorted(p.name for p in folder.iterdir() if not p.name.endswith(".py") or p.is_symlink() or not p.is_file())
    return f"it holds {', '.join(odd[:3])}, which a run does not write" if odd else None


RUN = Layout("run folder", RUN_FILES, FIGURE_FILES, REQUIRED, subfolders={PLUGINS: _plugin_copies})
#: A batch case's record beside its run folder's files (hapamp_sim.batch: DIR/cases/<id>/ is a run folder plus
#: this file); named here, where the run folder is, so that `hapamp report` can redraw a case folder.
CASE_META = "batch_case.json"


class RunFolderError(Exception):
    """An --out that may not be written or replaced (the CLI: exit 2, one line)."""


def marker_text(**extra) -> str:
    """A marker's content: package name, version and format (and `extra`, e.g. a batch's sweep), one JSON line.
    The run folder's .hapamp-run and the batch folder's .hapamp-batch follow this one rule (read_marker)."""
    from ..version import __version__
    return json.dumps({"package": PACKAGE, "version": __version__, "format": FORMAT, **extra}) + "\n"


def read_marker_doc(path: Path) -> Optional[dict]:
    """A marker file's JSON mapping, whoever wrote it: None when absent, a link or a FIFO, huge, not JSON,
    not a mapping. Callers decide whose it is."""
    path = Path(path)
    try:
        if path.is_symlink() or not path.is_file() or path.stat().st_size > 4096:
            return None
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError, UnicodeDecodeError):
        return None
    return doc if isinstance(doc, dict) else None


def read_marker(path: Path) -> Optional[dict]:
    """A marker file's content when it is one of ours (a plain file, JSON, a mapping naming this package);
    None for anything else: absent, a link or a FIFO, empty, foreign, huge."""
    doc = read_marker_doc(path)
    return doc if doc is not None and doc.get("package") == PACKAGE else None


def not_a_run(folder: Path, layout: Layout = RUN) -> Optional[str]:
    """Why `folder` is not a complete hapamp run folder (or `layout`'s folder; a short phrase), or None when it
    is one."""
    folder = Path(folder)
    if folder.is_symlink():
        return "it is a symbolic link"
    if not folder.is_dir():
        return "it is not a folder"
    try:
        names = sorted(p.name for p in folder.iterdir())
    except OSError as e:
        return f"it cannot be listed ({e.strerror or e})"
    if MARKER not in names:
        return f"it has no {MARKER} marker, the file a complete run writes last"
    doc = read_marker(folder / MARKER)
    if doc is None:
        return f"its {MARKER} is not a {PACKAGE} run marker"
    if doc.get("kind") != layout.kind:
        return f"its {MARKER} marks a {doc.get('kind') or 'run'} folder, not a {layout.kind or 'run'} folder"
    foreign = [n for n in names if n not in layout.files and n != FIGURES and n not in layout.subfolders]
    if foreign:
        return f"it holds {', '.join(foreign[:3])}{' ...' if len(foreign) > 3 else ''}, which a run does not write"
    for n in names:
        p = folder / n
        if n == FIGURES:
            if p.is_symlink() or not p.is_dir():
                return f"its {FIGURES} is not a plain folder"
            extra = sorted(q.name for q in p.iterdir() if q.name not in layout.figures or q.is_symlink()
                           or not q.is_file())
            if extra:
                return f"its {FIGURES}/ holds {', '.join(extra[:3])}, which a run does not write"
        elif n in layout.subfolders:
            if p.is_symlink() or not p.is_dir():
                return f"its {n} is not a plain folder"
            sub = layout.subfolders[n](p)
            if sub is not None:
                return f"its {n}/: {sub}"
        elif p.is_symlink() or not p.is_file():
            return f"its {n} is not a plain file"
    missing = [n for n in layout.required if n not in names]
    if missing:
        return f"it is incomplete ({', '.join(missing)} missing)"
    return None


def holds_cwd(out: Path) -> bool:
    """Whether `out` is the current folder or one of its parents (replacing it would pull the folder away from
    under the user's shell, "." and ".." being made absolute before any check sees them)."""
    try:
        here = Path.cwd().resolve()
        target = Path(out).resolve()
    except (OSError, RuntimeError):
        return False
    return target == here or target in here.parents


def check_target(out: Path, overwrite: bool, layout: Layout = RUN) -> bool:
    """Whether `out` exists and may be replaced (write_run's rule); FileExistsError naming it when it may not.

    Replaced only with `overwrite`, when it is a complete run folder (not_a_run; or `layout`'s folder) and not
    the current folder or one of its parents."""
    out = Path(out)
    if not (out.exists() or out.is_symlink()):
        return False
    if not overwrite:
        raise FileExistsError(f"{out}: already exists (use overwrite to replace a {layout.what})")
    why = "it is the current folder or holds it" if holds_cwd(out) else not_a_run(out, layout)
    if why is not None:
        raise FileExistsError(f"{out}: exists and is not a complete hapamp {layout.what} ({why}); refusing to "
                              "replace it")
    return True


def classify(out: Path, layout: Layout = RUN) -> str:
    """The state of an --out: "new", "empty" (an empty folder) or "run" (a complete run folder, or `layout`'s
    folder, replaced).

    Raises RunFolderError naming the folder for anything else; nothing is touched.
    """
    out = Path(out)
    if out.name in ("", ".", ".."):
        raise RunFolderError(f"{out}: --out must name a folder, not {str(out)!r}")
    if holds_cwd(out):
        raise RunFolderError(f"{out}: --out is the current folder or one of its parents; nothing was replaced: "
                             "choose another --out")
    try:
        os.lstat(out)
    except FileNotFoundError:
        return "new"
    except OSError as e:  # a name too long, a path through a file ...
        raise RunFolderError(f"{out}: --out cannot be used: {e.strerror or e}") from None
    if out.is_dir() and not out.is_symlink():
        try:
            if not any(out.iterdir()):
                return "empty"
        except OSError as e:
            raise RunFolderError(f"{out}: --out cannot be listed: {e.strerror or e}") from None
    elif not out.is_symlink():
        raise RunFolderError(f"{out}: --out exists and is not a folder; nothing was replaced")
    why = not_a_run(out, layout)
    if why is None:
        return "run"
    what = "exists" if out.is_symlink() else "folder is not empty"
    raise RunFolderError(f"{out}: --out {what} and is not a complete hapamp {layout.what} ({why}); nothing was "
                         "replaced: choose another --out, or empty or remove it yourself")


def _head(name: str) -> str:
    """`name` cut to 200 bytes (not characters: a legal 255-byte name of multi-byte characters stays legal once
    a temporary name's dot, kind, process id and token are added)."""
    return os.fsdecode(os.fsencode(name)[:200])  # a cut inside a character: surrogate escapes, same bytes


def temp_name(name: str, kind: str = "tmp", suffix: str = "") -> str:
    """A fresh temporary name for `name`: ``.<name>.<kind>-<pid>-<8 hex digits><suffix>`` (the name cut to 200
    bytes). The random token makes it unpredictable; :func:`make_unique` creates it exclusively, so a file or
    folder of that name that already exists is never taken over, nor deleted."""
    return f".{_head(name)}.{kind}-{os.getpid()}-{secrets.token_hex(4)}{suffix}"


#: How many fresh names make_unique tries before it gives up (each clash is a 1 in 2^32 event, or someone's
#: folder full of guessed names).
_TRIES = 100


def make_unique(folder: Path, name: str, kind: str, suffix: str = "", directory: bool = False) -> Path:
    """Create a new file (an ordinary file's mode, 0666 less the umask; empty) or a folder (0777 less the umask)
    under a fresh temporary name for `name` in `folder` (temp_name), exclusively: O_EXCL / mkdir, retried with
    another name when one exists. Returns its path; the caller owns it, and removes only it. OSError as the
    file system gives it (FileExistsError after _TRIES clashes)."""
    last: Optional[OSError] = None
    for _ in range(_TRIES):
        path = Path(folder) / temp_name(name, kind, suffix)
        try:
            if directory:
                os.mkdir(path, 0o777)
            else:
                os.close(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
            return path
        except FileExistsError as e:  # someone's file of that name: left alone, try another name
            last = e
    raise last if last is not None else FileExistsError(17, "File exists")


def write_atomic(path: Path, data: Union[str, bytes, Callable[[Path], None]]) -> Path:
    """Write `path` whole or not at all: into a new temporary file beside it, then os.replace.

    data: text (UTF-8), bytes, or a function that writes the file at the Path it is given (that name ends
    with path's suffix, for writers that pick a format by it). The temporary file is made by make_unique (an
    ordinary file's mode, 0666 less the umask; never a name that existed) and removed, signals held, on any
    exception; nothing else is ever removed. A link at `path` is replaced by the file, never written through
    (the output guard, results/outguard.py, refuses a link named as an output before this is reached)."""
    from ..interrupts import deferred

    path = Path(path)
    suffix = path.suffix if len(os.fsencode(path.suffix)) <= 16 else ""
    tmp = None
    try:
        with deferred():  # made and named here at once: a signal cannot leave a file nobody removes
            tmp = make_unique(path.parent, path.name, "tmp", suffix)
        if callable(data):
            data(tmp)
        else:
            with open(tmp, "wb") as f:
                f.write(data.encode("utf-8") if isinstance(data, str) else data)
        os.replace(tmp, path)
    except BaseException:
        if tmp is not None:
            with deferred():
                try:
                    os.unlink(tmp)  # ours: make_unique created it
                except OSError:
                    pass
        raise
    return path


# --------------------------------------------------------------------------- staging folders and their marker
#: The marker file inside every staging folder while it is being written (removed just before the folder is
#: renamed into place): JSON, one line, {"package", "version", "format", "kind": "staging", "pid", "host",
#: "started" (Unix time the folder was made), "process_started" (Unix time the writing process started, from
#: /proc; null where unknown), "out" (the folder it will become)}. A leftover clean-up recognises a staging
#: folder by this file, never by its name alone (process ids are reused): read_staging_marker.
STAGING_MARKER = ".hapamp-staging"
STAGING_KIND = "staging"


def process_started(pid: int) -> Optional[float]:
    """The Unix time process `pid` started (Linux: /proc/PID/stat's start time after boot plus /proc/stat's
    btime, to the clock tick), or None where it cannot be told. With the pid and host it tells a living writer
    from a reused process id."""
    try:
        with open(f"/proc/{int(pid)}/stat", "rb") as f:
            stat_fields = f.read().rsplit(b")", 1)[1].split()
        ticks = int(stat_fields[19])  # field 22 of the line; fields 1 and 2 (pid, comm) are before the ")"
        with open("/proc/stat", "rb") as f:
            btime = next(int(line.split()[1]) for line in f if line.startswith(b"btime "))
        return btime + ticks / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError, StopIteration, AttributeError):
        return None


def staging_marker_text(out: Path) -> str:
    """The staging marker's content for a folder that will become `out` (see STAGING_MARKER)."""
    import socket
    import time

    from ..version import __version__
    pid = os.getpid()
    return json.dumps({"package": PACKAGE, "version": __version__, "format": FORMAT, "kind": STAGING_KIND,
                       "pid": pid, "host": socket.gethostname(), "started": time.time(),
                       "process_started": process_started(pid), "out": os.fsdecode(os.fsencode(str(out)))},
                      ensure_ascii=True) + "\n"


def read_staging_marker(folder: Path) -> Optional[dict]:
    """A staging folder's marker (STAGING_MARKER) when it is one of ours: a plain file, JSON naming this package,
    kind "staging", an integer pid and a host; None for anything else."""
    doc = read_marker(Path(folder) / STAGING_MARKER)
    if doc is None or doc.get("kind") != STAGING_KIND or not isinstance(doc.get("host"), str) \
            or not isinstance(doc.get("pid"), int) or isinstance(doc.get("pid"), bool):
        return None
    return doc


#: Two start times of one process (the marker's and /proc's now) agree within this (s): each is /proc/stat's
#: btime (whole seconds, which the kernel recomputes from the wall clock) plus the start in clock ticks.
START_TOLERANCE_S = 2.0


def writer_gone(doc: Mapping) -> bool:
    """Whether the process that wrote a staging marker (read_staging_marker's doc) is gone: it names this host,
    and its pid is either not running or runs a process that started at another time than the marker records
    (the pid was reused). False wherever that cannot be told: another host (its processes are not ours to
    see), no recorded start time with the pid alive, /proc unreadable."""
    import socket

    if doc.get("host") != socket.gethostname():
        return False
    pid = doc["pid"]
    if pid <= 0:
        return False
    now = process_started(pid)
    if now is None:
        if _pid_alive(pid):  # running, but its start cannot be read: keep
            return False
        return os.path.isdir("/proc/self")  # no such process (and /proc is there to say so)
    recorded = doc.get("process_started")
    if not isinstance(recorded, (int, float)) or isinstance(recorded, bool):
        return False
    return abs(float(recorded) - now) > START_TOLERANCE_S


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True
    return True


def remove_leftovers(folder: Path) -> List[Path]:
    """Remove the staging folders in `folder` whose writing process is gone (a SIGKILLed run, a crashed
    machine's batch worker on this host): each a real folder (not a link) named as a temporary name
    (``.<name>.tmp-...``, temp_name: a first sieve only) that holds our staging marker (read_staging_marker)
    and whose writer is gone (writer_gone: host, pid and the process's start time, so a reused pid is told
    apart). Nothing else is touched: a folder without the marker, of another host, of a living process.
    Called by every writer before it makes its own staging folder beside them (Staging); returns what it
    removed. Never raises for what it cannot read or remove (left as it is)."""
    from ..interrupts import deferred

    removed: List[Path] = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for e in entries:
        try:
            if not (e.name.startswith(".") and ".tmp-" in e.name) or not e.is_dir(follow_symlinks=False):
                continue
            doc = read_staging_marker(Path(e.path))
            if doc is None or not writer_gone(doc):
                continue
            with deferred():  # whole: a folder half removed (its marker gone first) could not be told later
                shutil.rmtree(e.path, ignore_errors=True)
            if not os.path.lexists(e.path):
                removed.append(Path(e.path))
        except OSError:
            continue
    return removed


_ACTIVE: Dict[str, "Staging"] = {}  # absolute --out -> the staging folder this process holds for it
_ACTIVE_LOCK = threading.Lock()


def staging_path(out: Path) -> Optional[Path]:
    """The staging folder this process holds now for `out` (a Staging not yet released or published), or
    None."""
    with _ACTIVE_LOCK:
        st = _ACTIVE.get(str(Path(out).absolute()))
    return st.path if st is not None else None


def own_staging(folder: Path) -> bool:
    """Whether `folder` (after links) is a staging folder this process made and still holds (the output guard
    lets this process's own writes into it, e.g. `hapamp stability --check`'s batch)."""
    try:
        real = os.path.realpath(folder)
    except (OSError, ValueError):
        return False
    with _ACTIVE_LOCK:
        held = list(_ACTIVE.values())
    return any(st.path is not None and os.path.realpath(st.path) == real and st.ours() for st in held)


class Staging:
    """The staging folder of `out`, created now (parents too, as the writer would), so that an --out that
    cannot be written is found before any simulation; `release()` removes what it made and is still there.

    The folder gets a fresh name beside `out` (temp_name: ``.<name>.tmp-<pid>-<token>``, made exclusively by
    make_unique: an existing file or folder of any name is never taken over) and holds the staging marker
    (STAGING_MARKER). While it is held, :func:`publish` for the same `out` in this process fills this very folder
    and renames it into place. Only what this object made is ever removed: the folder (checked to be still the
    one it made: same device and inode) and the parents it created, when empty; and, before it makes its own,
    the staging folders beside it whose writer is gone (remove_leftovers: by their marker). OSError: RunFolderError naming
    `out` (raw=True: the OSError itself, for publish's callers)."""

    def __init__(self, out: Path, raw: bool = False):
        out = Path(out).absolute()
        self.out = out
        self.path: Optional[Path] = None
        self._id = None
        self.made: List[Path] = []  # the parents created here, deepest last
        missing = []
        p = out.parent
        while not (p.exists() or p.is_symlink()) and p != p.parent:
            missing.append(p)
            p = p.parent
        try:
            if p.exists() and not p.is_dir():
                raise NotADirectoryError(20, "Not a directory")
            for q in reversed(missing):
                q.mkdir()
                self.made.append(q)
            remove_leftovers(out.parent)  # staging folders of writers that are gone (a SIGKILLed run)
            name_max = os.pathconf(out.parent, "PC_NAME_MAX") if hasattr(os, "pathconf") else 255
            if len(os.fsencode(out.name)) > name_max:
                raise OSError(36, f"File name too long ({len(os.fsencode(out.name))} bytes, at most {name_max})")
            self.path = make_unique(out.parent, out.name, "tmp", directory=True)
            st = os.lstat(self.path)
            self._id = (st.st_dev, st.st_ino)
            (self.path / STAGING_MARKER).write_text(staging_marker_text(out), encoding="utf-8")
            with _ACTIVE_LOCK:
                _ACTIVE[str(out)] = self
        except OSError as e:
            self.release()
            if raw:
                raise
            raise RunFolderError(f"{out}: cannot write a run folder there: {e.strerror or e}") from None
        except BaseException:  # Ctrl-C / SIGTERM meanwhile: leave nothing
            self.release()
            raise

    def ours(self) -> bool:
        """Whether self.path is still the folder made here (not a link, the same device and inode)."""
        if self.path is None or self._id is None:
            return False
        try:
            st = os.lstat(self.path)
        except OSError:
            return False
        return (st.st_dev, st.st_ino) == self._id and not os.path.islink(self.path)

    def _forget(self) -> None:
        with _ACTIVE_LOCK:
            if _ACTIVE.get(str(self.out)) is self:
                del _ACTIVE[str(self.out)]

    def placed(self) -> None:
        """The folder was renamed into place (publish): it is `out` now, nothing of it to remove."""
        self._forget()
        self.path = self._id = None

    def remove_folder(self) -> None:
        """Remove the staging folder (signals held), if it is still the one made here; the parents stay."""
        from ..interrupts import deferred

        with deferred():
            try:
                if self.ours():
                    shutil.rmtree(self.path, ignore_errors=True)
            except OSError:  # a path that cannot even be looked at was never made
                pass
            self._forget()
            self.path = self._id = None

    def release(self) -> None:
        """Remove the staging folder if still there, and the parents made here if they are empty (signals
        held meanwhile: a second Ctrl-C does not cut the cleanup short)."""
        from ..interrupts import deferred

        with deferred():
            self.remove_folder()
            for q in reversed(self.made):
                try:
                    q.rmdir()
                except OSError:
                    break
            self.made = []


def _held(out: Path) -> Optional[Staging]:
    """The Staging this process holds for `out`, when its folder is still the one it made."""
    with _ACTIVE_LOCK:
        st = _ACTIVE.get(str(out))
    return st if st is not None and st.ours() else None


def publish(out: Path, fill: Callable[[Path], None], overwrite: bool = False, layout: Layout = RUN) -> Path:
    """Write the run folder `out` whole or not at all; return its (absolute) path.

    fill(tmp) writes the run's files into the staging folder: the one this process holds for `out` (a
    :class:`Staging` made before simulating, the CLI's), else a new one made here (Staging: a fresh name beside
    `out`, its staging marker inside); the staging marker is removed and the folder's own marker written last,
    then the folder is renamed into place. An existing `out` is replaced only by check_target's rule (the caller
    checks it first, before its expensive work; it is checked again here just before the rename): it is renamed
    to a fresh name of ours (``.<name>.old-<pid>-<token>``, an empty folder made by make_unique and replaced by
    the rename), checked once more (written to meanwhile, it is put back and nothing deleted: FileExistsError),
    and deleted after the new folder is in. On any exception (KeyboardInterrupt included) the staging folder is
    removed, signals held, and the exception re-raised. `layout`: another kind of our folders (its marker says
    so). OSError (a folder that cannot be made) as the file system gives it."""
    from ..interrupts import deferred

    out = Path(out).absolute()
    extra = () if layout is RUN else (layout,)  # (a run's check_target is called as it always was)
    staging = _held(out)
    own = staging is None
    if own:
        with deferred():  # made and registered at once
            staging = Staging(out, raw=True)
    tmp = staging.path
    try:
        fill(tmp)
        (tmp / MARKER).write_text(marker_text(**({"kind": layout.kind} if layout.kind else {})))  # complete
        try:
            (tmp / STAGING_MARKER).unlink()  # not part of the folder
        except FileNotFoundError:
            pass

        with deferred():  # a signal waits until the old folder is either back or replaced
            if check_target(out, overwrite, *extra):
                old = make_unique(out.parent, out.name, "old", directory=True)  # empty: the rename replaces it
                try:
                    os.rename(out, old)
                except BaseException:
                    _rmdir_quiet(old)
                    raise
                why = not_a_run(old, layout)
                if why is not None:  # written to between the check and the rename: put it back, delete nothing
                    os.rename(old, out)
                    raise FileExistsError(f"{out}: changed while the run was written ({why}); refusing to "
                                          "replace it")
                try:
                    os.rename(tmp, out)
                except BaseException:
                    os.rename(old, out)
                    raise
                staging.placed()
                shutil.rmtree(old, ignore_errors=True)  # the old run folder, renamed to our own fresh name
            else:
                os.rename(tmp, out)
                staging.placed()
    except BaseException:
        with deferred():  # a second Ctrl-C does not cut the cleanup short
            staging.remove_folder()
        raise
    finally:
        if own:
            staging.release()
    return out


def _rmdir_quiet(path: Path) -> None:
    try:
        os.rmdir(path)
    except OSError:
        pass


def is_complete(folder: Path) -> bool:
    """Whether `folder` holds a finished run: its summary.json is there (see the module docstring)."""
    return (Path(folder) / SUMMARY).is_file()


def read_summary(folder: Path) -> dict:
    """The summary.json of a complete run folder, as a dict; a one-line ScenarioError naming the file and what
    is wrong when it cannot be read, is not JSON or is not a mapping."""
    from ..errors import ScenarioError

    path = Path(folder) / SUMMARY
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:  # (UnicodeDecodeError and JSONDecodeError are ValueErrors)
        raise ScenarioError(path, None, f"unreadable: {why(exc)}") from None
    if not isinstance(doc, dict):
        raise ScenarioError(path, None, f"is a {type(doc).__name__}, not a mapping")
    return doc


def load_yaml_text(text: str) -> dict:
    """Parse scenario YAML text to a dict, reading 5e-3-style numbers as floats (config.yamlio.yaml_load)."""
    from ..config.yamlio import yaml_load

    data = yaml_load(text)
    if not isinstance(data, dict):
        raise ValueError("scenario YAML must be a mapping at the top level")
    return data


def read_run(run_dir) -> tuple:
    """(signals, scenario dict, summary dict) of a run folder; ScenarioError naming the folder and the file
    for anything malformed (truncated or foreign signals.npz, a summary that is not a mapping ...).
    Imports numpy (Signals) when called."""
    from collections.abc import Mapping

    from ..errors import ScenarioError
    from .signals import Signals

    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise ScenarioError(run_dir, None, "not a run folder (it does not exist or is not a directory)")
    for fname in ("signals.npz", "scenario.yaml", SUMMARY):
        if not (run_dir / fname).is_file():
            raise ScenarioError(run_dir, None, f"incomplete run folder: {fname} is missing")
    try:
        signals = Signals.from_npz(run_dir / "signals.npz")
        if not isinstance(signals.meta, Mapping):
            raise ValueError(f"__meta__ 'meta' is a {type(signals.meta).__name__}, not a mapping")
        if len(signals.t) < 2:
            raise ValueError(f"{len(signals.t)} sample(s)")
    except Exception as exc:  # noqa: BLE001 - truncated zip, bad JSON header, wrong types: all the file's fault
        raise ScenarioError(run_dir, None, f"signals.npz is unreadable: {why(exc)}") from None
    try:
        scenario = load_yaml_text((run_dir / "scenario.yaml").read_text(encoding="utf-8"))
    except Exception as exc:  # noqa: BLE001 - YAML, encoding, not a mapping
        raise ScenarioError(run_dir, None, f"scenario.yaml is unreadable: {why(exc)}") from None
    try:
        summary = json.loads((run_dir / SUMMARY).read_text(encoding="utf-8"))
    except Exception as exc:  # noqa: BLE001
        raise ScenarioError(run_dir, None, f"summary.json is unreadable: {why(exc)}") from None
    if not isinstance(summary, dict):
        raise ScenarioError(run_dir, None, f"summary.json is a {type(summary).__name__}, not a mapping")
    from .readback import check_scenario, check_summary  # by type, before any figure or report reads them

    return signals, check_scenario(run_dir, scenario), check_summary(run_dir, summary)


def replace_figures(run_dir: Path, fill: Callable[[Path], None]) -> None:
    """Replace a complete run folder's figures/ and report.md (`hapamp report`, results.report.redraw) with
    what fill(tmp) writes into tmp/figures/ and tmp/report.md, tmp a new folder inside run_dir (make_unique:
    ``.report.tmp-<pid>-<token>``, with the staging marker); nothing else in run_dir is touched. The new
    figures/ is renamed into place (an old one renamed aside first, onto an empty folder of our own fresh name,
    and deleted after), report.md replaced through a temporary file (write_atomic); on any exception
    (KeyboardInterrupt included) the old figures and report stay and the temporary folders go. Only the folders
    made here are removed."""
    from ..interrupts import deferred

    run_dir = Path(run_dir)
    final = run_dir / FIGURES
    tmp = old = None
    try:
        with deferred():
            remove_leftovers(run_dir)  # an interrupted `hapamp report`'s, if its process is gone
            tmp = make_unique(run_dir, "report", "tmp", directory=True)
            (tmp / STAGING_MARKER).write_text(staging_marker_text(run_dir), encoding="utf-8")
        fill(tmp)
        text = (tmp / "report.md").read_text()
        with deferred():  # the swap is not cut short by a signal
            if final.exists():
                old = make_unique(run_dir, FIGURES, "old", directory=True)
                os.rename(final, old)  # onto the empty folder just made
            try:
                os.rename(tmp / FIGURES, final)
            except BaseException:
                if old is not None and old.exists() and not final.exists():
                    os.rename(old, final)
                    old = None
                raise
            write_atomic(run_dir / "report.md", text)
    finally:
        with deferred():
            for p in (tmp, old):
                if p is not None:
                    shutil.rmtree(p, ignore_errors=True)
