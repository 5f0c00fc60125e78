"""A list of jobs shared between this process and one forked child: a run's figures drawn on two cores.

The child is a fork of this process, so it starts with everything this process has (the signals, the
analysis, matplotlib already imported): nothing is sent to it and nothing comes back but its exit status and
the files it wrote. It does its share of the jobs and leaves with ``os._exit`` (no cleanup of state it shares
with the parent, no flush of inherited buffers). Whatever the child did not finish (it raised, was killed, the
status says so) the parent does itself afterwards, so the outcome and any error are what one process would
give: the parent's own. A failure or interruption in the parent kills the child and waits for it before the
exception goes on, so no child outlives its job (nor writes into a staging folder being removed).

Only where it is safe and pays: Linux (fork is the default start method there and cheap; macOS's system
libraries are not fork-safe), at least two CPUs this process may run on, and a caller that owns its process
(the `hapamp` command; a notebook's kernel has threads of its own, so api.run defaults to one process).
"""
from __future__ import annotations

import os
import signal
import sys
import warnings
from typing import Callable, List, Sequence, Tuple


def cpus() -> int:
    """CPUs this process may run on (its affinity mask; os.cpu_count where there is none)."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def available() -> bool:
    """True where a child may share the work: Linux, os.fork, and at least two CPUs for this process."""
    return sys.platform.startswith("linux") and hasattr(os, "fork") and cpus() >= 2


def default_processes() -> int:
    """What the `hapamp` command uses: 2 where available(), else 1."""
    return 2 if available() else 1


def split(costs: Sequence[float]) -> Tuple[List[int], List[int]]:
    """Indices of the jobs for (this process, the child): longest first onto the less loaded of the two
    (LPT), ties to this process; each list in the jobs' own order."""
    load = [0.0, 0.0]
    share: Tuple[List[int], List[int]] = ([], [])
    for i in sorted(range(len(costs)), key=lambda i: -float(costs[i])):
        k = 0 if load[0] <= load[1] else 1
        share[k].append(i)
        load[k] += float(costs[i])
    return sorted(share[0]), sorted(share[1])


def _die_with(parent: int) -> None:
    """In the child: SIGKILL when the parent dies, even by SIGKILL (Linux prctl PR_SET_PDEATHSIG), so no
    child outlives a killed command; leave now if the parent is gone already."""
    try:
        import ctypes
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)
    except Exception:  # noqa: BLE001 - without it the child still ends with its share
        pass
    if os.getppid() != parent:
        os._exit(1)


def _end(pid: int, kill: bool) -> int:
    """Reap the child (killed first if `kill`); its exit status (0 ok; anything else: redo its share)."""
    if kill:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    try:
        _, status = os.waitpid(pid, 0)
    except ChildProcessError:  # reaped already
        return 1
    return os.waitstatus_to_exitcode(status)


def run(jobs: Sequence, do: Callable, costs: Sequence[float], done: Callable, processes: int = 1) -> None:
    """do(job) for every job, on `processes` (1 or 2) processes; returns when every job is done.

    costs: each job's relative cost, to split them; done(job): True when the child's work on job is complete
    (e.g. its file is there), checked for the child's share after it exited 0. With processes 1, fewer than
    two jobs or not available(): all here, in order."""
    jobs = list(jobs)
    if processes < 2 or len(jobs) < 2 or not available():
        for job in jobs:
            do(job)
        return
    mine, theirs = split(costs)
    parent = os.getpid()
    with warnings.catch_warnings():
        # Python >= 3.12 warns on fork() in a process with threads (BLAS keeps idle ones): the child runs only
        # `do` (figure code, one BLAS thread: analysis.single_threaded_blas) and leaves with os._exit
        warnings.simplefilter("ignore", DeprecationWarning)
        pid = os.fork()
    if pid == 0:  # the child: its share, then out, whatever happens (never back into the parent's code)
        code = 1
        try:
            _die_with(parent)
            for i in theirs:
                do(jobs[i])
            code = 0
        except BaseException:  # noqa: BLE001 - the parent redoes the share and raises its own error
            pass
        finally:
            os._exit(code)
    try:
        for i in mine:
            do(jobs[i])
    except BaseException:
        _end(pid, kill=True)
        raise
    try:
        status = _end(pid, kill=False)
    except BaseException:  # e.g. Ctrl-C while waiting
        _end(pid, kill=True)
        raise
    for i in theirs:
        if status != 0 or not done(jobs[i]):
            do(jobs[i])
