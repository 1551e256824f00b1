"""Running trials in worker processes so that they can always be stopped: Ctrl-C, SIGTERM, a lost worker.

Ctrl-C (SIGINT) and SIGTERM stop the batch at once: the queued trials are dropped, the running ones
ended with their workers, and ``TrialsStopped`` carries the runs that had finished. Workers ignore
SIGINT (a terminal sends it to the whole process group: the main process alone decides) and, on
Linux, are sent SIGTERM by the kernel when the main process dies, even by SIGKILL, so none is left
orphaned. A worker that dies stops the batch with one line naming the runs lost.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from multiprocessing import get_context
from typing import Any, TypeVar

from altl.core.stops import STOPPING, Stopped, catching_stops
from altl.errors import AltlError

Run = dict[str, Any]
Spec = TypeVar("Spec")
_PR_SET_PDEATHSIG = 1  # from <sys/prctl.h>


class TrialsStopped(AltlError):
    """The trials stopped before all had run.

    Attributes:
        runs: the runs that finished, in spec order (the runs of unfinished specs are absent).
        exit_code: 130 for Ctrl-C, 143 for SIGTERM (the shell's 128 + signal number), 1 for a lost worker.
    """

    def __init__(self, message: str, runs: list[Run], exit_code: int) -> None:
        self.runs = runs
        self.exit_code = exit_code
        super().__init__(message)


def _script_hint() -> str:
    """Why a worker may die started from a script of the user's: each worker imports the script that
    started it (``spawn``), which then runs its trials again, unless they are run under the guard."""
    started_by = getattr(sys.modules.get("__main__"), "__file__", None)  # a notebook's has none
    if started_by is None or os.path.basename(started_by) in ("altl", "__main__.py"):
        return ""
    return (", or it could not start: a script that runs trials in worker processes runs them under "
            "if __name__ == '__main__':, as each worker imports the script")


def stopped(why: str, runs: Sequence[Run | None], exit_code: int, sep: str = ": ") -> TrialsStopped:
    """``TrialsStopped`` keeping the finished ``runs`` (``None`` marks an unfinished one)."""
    kept = [r for r in runs if r is not None]
    return TrialsStopped(f"{why}{sep}{len(kept)} of {len(runs)} runs finished and are kept", kept, exit_code)


def keep_before(k: int, error: AltlError, runs: list[Run | None]) -> AltlError:
    """``error``, trial ``k``'s, after forgetting the runs after ``k``: with any number of workers a
    failed trial keeps what one worker would have, the runs before it (each of which was waited for)."""
    runs[k + 1:] = [None] * (len(runs) - k - 1)
    return error


@contextlib.contextmanager
def stops_on_signals(runs: Sequence[Run | None]) -> Iterator[None]:
    """Turn Ctrl-C, SIGTERM and SIGHUP inside the block into ``TrialsStopped`` with the finished ``runs``.

    The signals are caught only in the main thread (Python delivers signals there); the previous
    handlers are put back afterwards.
    """
    try:
        with catching_stops((signal.SIGINT, *STOPPING)):
            yield
    except KeyboardInterrupt:
        raise stopped("interrupted (Ctrl-C)", runs, 130) from None
    except Stopped as e:
        raise stopped(e.why, runs, e.exit_code) from None


def _worker_start() -> None:
    """In each worker: leave Ctrl-C to the main process, and die with it (Linux)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    with contextlib.suppress(OSError, AttributeError):  # not Linux: SIGTERM and Ctrl-C still end workers
        import ctypes

        ctypes.CDLL(None).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    if os.getppid() == 1:  # the main process was gone before prctl took effect
        os._exit(1)


def run_in_pool(function: Callable[[Spec], Run], specs: Sequence[Spec], workers: int, runs: list[Run | None],
                advance: Callable[[Run], None], describe: Callable[[Spec], str], started: list[bool]) -> None:
    """Fill ``runs[k]`` with ``function(specs[k])`` in ``workers`` spawned processes, calling
    ``advance(run)`` as each finishes; however the call ends, no worker outlives it, and ``started[k]``
    then says whether ``specs[k]`` may have begun (it was not dropped from the queue unstarted).

    Raises:
        TrialsStopped: a worker process died (``describe(spec)`` names the runs lost).
        AltlError: a trial's own error, of the first trial in spec order that fails; ``runs`` then
            holds the runs before it alone, as one worker would have run them.
    """
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn"), initializer=_worker_start)
    finished, futures = False, dict[Future[Run], int]()
    failed: tuple[int, AltlError] | None = None  # the first trial, in spec order, known to have failed
    try:
        futures = {pool.submit(function, s): k for k, s in enumerate(specs)}
        handled: set[int] = set()  # the trials whose end this loop has taken in
        for future in as_completed(futures):
            k = futures[future]
            handled.add(k)
            if failed and k > failed[0]:
                continue  # one worker would not have run it
            try:
                run = runs[k] = future.result()
            except BrokenProcessPool:
                lost = [describe(specs[k]) for k, r in enumerate(runs) if r is None]
                shown = "; ".join(lost[:3]) + (f" and {len(lost) - 3} more" if len(lost) > 3 else "")
                raise stopped(f"a worker process died (killed?{_script_hint()}), losing the unfinished runs "
                              f"({shown})", runs, 1) from None
            except AltlError as e:
                failed = (k, e)
                for later, j in futures.items():
                    if j > k:
                        later.cancel()
            else:
                advance(run)
            if failed and handled.issuperset(range(failed[0])):  # done is not enough: taken in, a run or an error
                break
        if failed:
            raise keep_before(*failed, runs)
        finished = True
    finally:
        if finished:
            pool.shutdown(wait=True)
        else:
            _end_now(pool)
        for future, k in futures.items():
            started[k] = not future.cancelled()


def _end_now(pool: ProcessPoolExecutor) -> None:
    """Drop the queued trials and end the workers now (``shutdown`` alone waits for running trials)."""
    # The executor has no public way to end running work; its worker processes are ``_processes``.
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        process.join(timeout=5)
        if process.is_alive():
            process.kill()
            process.join(timeout=1)
