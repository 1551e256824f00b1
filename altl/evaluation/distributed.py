"""Running trials on a Dask cluster (the optional ``dask`` extra): ``altl evaluate --dask ADDRESS``.

Each trial is a ``TrialSpec`` computed by the runner's ``run_trial`` alone, so a worker needs only altl installed;
the runs come back in spec order and equal the ones computed locally for the same seed. Ctrl-C and
SIGTERM stop the batch as they do with local workers, keeping the runs that finished.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Sequence
from typing import Any

from altl.errors import AltlError, InputError
from altl.evaluation.pool import stopped


def run_on_dask(
    run_trial: Callable[[Any], dict[str, Any]],
    specs: Sequence[Any],
    address: str,
    runs: list[dict[str, Any] | None],
    advance: Callable[[dict[str, Any]], None],
    describe: Callable[[Any], str],
) -> None:
    """Fill ``runs[k]`` with ``run_trial(specs[k])``, submitted to the scheduler at ``address``, calling
    ``advance(run)`` as each one finishes. However the call ends (Ctrl-C too), the trials not yet run
    are released, and the scheduler forgets them.

    Raises:
        TrialsStopped: the workers running a trial died, and the scheduler gave up on it
            (``describe(spec)`` names it).
    """
    try:
        from dask.distributed import Client, KilledWorker, as_completed
    except ImportError:
        raise AltlError("--dask needs dask.distributed: python -m pip install 'altl[dask]'") from None
    try:
        client = Client(address, timeout="10s")
    except (OSError, TimeoutError, ValueError) as e:
        raise AltlError(f"cannot reach the Dask scheduler at {address!r}: {e}") from None
    try:
        # pure=False: two identical specs are two trials, never one cached result
        futures = client.map(run_trial, list(specs), pure=False)
        index = {f.key: k for k, f in enumerate(futures)}
        for fut in as_completed(futures):
            k = index[fut.key]
            if fut.status == "error" and isinstance(fut.exception(), KilledWorker):
                raise stopped(f"the Dask workers running {describe(specs[k])} died, and the scheduler gave up "
                              "on it", runs, 1)
            try:
                run = runs[k] = fut.result()
            except InputError as e:  # the worker's own files: say where it was read
                raise InputError(f"{e.message} (read on a Dask worker, which needs the task files at the same "
                                 "absolute paths)", where=e.where, field=e.field) from None
            advance(run)
    finally:
        # Closing releases the futures, so the scheduler forgets the trials not yet run. It can fail
        # when the batch is being stopped; it must not hide the stop (or a lost trial) behind its error.
        with contextlib.suppress(Exception):
            client.close()
