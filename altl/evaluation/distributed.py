"""Running trials on a Dask cluster (the optional ``dask`` extra): ``altl evaluate --dask ADDRESS``.

Each trial is a ``TrialSpec`` computed by the runner's ``run_trial`` alone, so a worker needs only altl installed;
the runs come back in spec order and equal the ones computed locally for the same seed.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from altl.errors import AltlError


def run_on_dask(
    run_trial: Callable[[Any], dict[str, Any]],
    specs: Sequence[Any],
    address: str,
    advance: Callable[[dict[str, Any]], None],
) -> list[dict[str, Any]]:
    """Submit ``run_trial(spec)`` for every spec to the scheduler at ``address``; ``advance(run)``
    as each one finishes."""
    try:
        from dask.distributed import Client, as_completed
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
        runs: list[dict[str, Any] | None] = [None] * len(futures)
        for fut in as_completed(futures):
            run = fut.result()
            runs[index[fut.key]] = run
            advance(run)
        return [r for r in runs if r is not None]
    finally:
        client.close()
