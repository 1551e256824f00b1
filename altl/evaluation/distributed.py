"""Running trials on a Dask cluster (the optional ``dask`` extra): ``altl evaluate --dask ADDRESS``.

Each trial is a ``TrialSpec`` computed by the runner's ``run_trial`` alone, so a worker needs only altl installed;
the runs come back in spec order and equal the ones computed locally for the same seed. Ctrl-C and
SIGTERM stop the batch as they do with local workers, keeping the runs that finished.
"""

from __future__ import annotations

import contextlib
import uuid
from collections.abc import Callable, Sequence
from functools import partial
from typing import Any

from altl.errors import AltlError, InputError
from altl.evaluation.pool import keep_before, stopped

RUNNING_WAIT_S = 60  # how long a stopped batch waits for the trials Dask workers have begun


def run_on_dask(
    run_trial: Callable[[Any], dict[str, Any]],
    specs: Sequence[Any],
    address: str,
    runs: list[dict[str, Any] | None],
    advance: Callable[[dict[str, Any]], None],
    describe: Callable[[Any], str],
    started: list[bool],
) -> None:
    """Fill ``runs[k]`` with ``run_trial(specs[k])``, submitted to the scheduler at ``address``, calling
    ``advance(run)`` as each one finishes. However the call ends (Ctrl-C too), the trials not yet run
    are released, and the scheduler forgets them. A trial a worker has begun cannot be ended: it is
    waited for (at most ``RUNNING_WAIT_S``) and kept when it finishes, so that no session file is
    written after the batch has said which runs it keeps. ``started[k]`` then says whether
    ``specs[k]`` may have begun.

    Raises:
        TrialsStopped: the workers running a trial died, and the scheduler gave up on it
            (``describe(spec)`` names it).
        AltlError: a trial's own error, of the first trial in spec order that fails; ``runs`` then
            holds the runs before it alone, as one worker would have run them.
    """
    try:
        from dask.distributed import Client, Event, KilledWorker, as_completed
    except ImportError:
        raise AltlError("--dask needs dask.distributed: python -m pip install 'altl[dask]'") from None
    try:
        client = Client(address, timeout="10s")
    except (OSError, TimeoutError, ValueError) as e:
        raise AltlError(f"cannot reach the Dask scheduler at {address!r}: {e}") from None
    futures: list[Any] = []
    index: dict[Any, int] = {}
    done, stop = False, Event(f"altl-stop-{uuid.uuid4().hex}", client=client)
    failed: tuple[int, AltlError] | None = None  # the first trial, in spec order, known to have failed
    try:
        # pure=False: two identical specs are two trials, never one cached result
        futures = client.map(partial(_unless_stopped, run_trial, stop.name), list(specs), pure=False)
        index = {f.key: k for k, f in enumerate(futures)}
        handled: set[int] = set()  # the trials whose end this loop has taken in
        for fut in as_completed(futures):
            k = index[fut.key]
            handled.add(k)
            if failed and k > failed[0]:
                continue  # one worker would not have run it
            if fut.status == "error" and isinstance(fut.exception(), KilledWorker):
                raise stopped(f"the Dask workers running {describe(specs[k])} died, and the scheduler gave up "
                              "on it", runs, 1)
            try:
                run = runs[k] = fut.result()
            except AltlError as e:
                failed = (k, _on_worker(e))
            else:
                advance(run)
            if failed and handled.issuperset(range(failed[0])):  # done is not enough: taken in, a run or an error
                break
        done = not failed
    finally:
        if not done:  # the batch stops: a second signal while it waits ends the wait, nothing more
            with contextlib.suppress(Exception):
                _let_begun_finish(client, stop, futures, index, runs, advance, started)
        # Closing releases the futures, so the scheduler forgets the trials not yet run. It can fail
        # when the batch is being stopped; it must not hide the stop (or a lost trial) behind its error.
        with contextlib.suppress(Exception):
            client.close()
    if failed:
        raise keep_before(*failed, runs)


def _on_worker(error: AltlError) -> AltlError:
    """``error`` as a trial on a worker raised it, saying so when it is about a file the worker read."""
    if not isinstance(error, InputError) or not error.where:  # found in the trial itself
        return error
    return InputError(f"{error.message} (read on a Dask worker, which needs the task files at the same absolute "
                      "paths)", where=error.where, field=error.field)


def _unless_stopped(run_trial: Callable[[Any], dict[str, Any]], stop: str, spec: Any) -> dict[str, Any] | None:
    """On a worker: ``run_trial(spec)``, or ``None`` without running it once the batch has stopped."""
    from dask.distributed import Event

    return None if Event(stop).is_set() else run_trial(spec)


def _states(dask_scheduler: Any) -> dict[Any, str]:
    """On the scheduler: the state of every task it holds."""
    return {key: task.state for key, task in dask_scheduler.tasks.items()}


def _let_begun_finish(client: Any, stop: Any, futures: list[Any], index: dict[Any, int],
                      runs: list[dict[str, Any] | None], advance: Callable[[dict[str, Any]], None],
                      started: list[bool]) -> None:
    """After a stop: no trial begins any more (``stop`` is set first); the ones that had begun are waited
    for and kept, so that none writes its session file after the batch has said which runs it keeps."""
    from dask.distributed import wait

    stop.set()
    states = client.run_on_scheduler(_states)
    begun = [f for f in futures if states.get(f.key) in ("processing", "memory") and runs[index[f.key]] is None]
    for f in begun:
        started[index[f.key]] = True
    with contextlib.suppress(TimeoutError):  # still running then: its file is removed with the unkept ones
        wait(begun, timeout=RUNNING_WAIT_S)
    for f in begun:
        k = index[f.key]
        run = f.result() if f.status == "finished" else None
        if run is not None:
            runs[k] = run
            advance(run)
        elif f.status == "finished":
            started[k] = False  # it saw the stop and did not run: a file of that name is not ours
