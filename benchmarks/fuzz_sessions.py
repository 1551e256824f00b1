"""Fuzzing the session-file reader: hostile variants of the committed sessions, fed to read, replay and recover.

A seeded mutator makes each case from one of ``sessions/paper-*.mcap``: a truncation, a few flipped
bytes, or a message whose JSON is edited (a field removed, retyped, made huge, negative or nested
very deep) and written back with the real mcap ``Writer``, so that only the message is wrong and the
file itself is valid. Every case must end in a result or an ``AltlError`` whose one-line message is
at most ``MAX_MESSAGE`` characters, within ``MAX_SECONDS``.

    python benchmarks/fuzz_sessions.py --cases 10000 --seed 0

Not part of altl: it imports altl like any user would. The test suite runs a small sample of it.
"""

from __future__ import annotations

import argparse
import copy
import json
import sys
import tempfile
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

from altl.errors import AltlError
from altl.files.sessionfile import read_session, recover
from altl.sessions.replay import check, replay

SESSIONS = Path(__file__).resolve().parent.parent / "sessions"
MAX_SECONDS, MAX_MESSAGE = 5.0, 1000

Record = tuple[str, str, bytes, str, int, bytes]  # topic, schema name, schema data, encoding, log time, data


def read_records(path: Path) -> list[Record]:
    """Every message of a finished session file with its channel's schema, in file order."""
    with open(path, "rb") as f:
        return [(ch.topic, schema.name if schema else "", schema.data if schema else b"", ch.message_encoding,
                 m.log_time, m.data) for schema, ch, m in make_reader(f).iter_messages()]


def write_records(records: list[Record], target: Path) -> None:
    """``records`` as a finished MCAP file at ``target``, written with mcap's own ``Writer``."""
    with open(target, "wb") as f:
        writer = Writer(f, compression=CompressionType.ZSTD)
        writer.start(profile="", library="fuzz_sessions")
        channels: dict[str, int] = {}
        for topic, schema_name, schema_data, encoding, log_time, data in records:
            if topic not in channels:
                schema_id = writer.register_schema(schema_name, "jsonschema", schema_data)
                channels[topic] = writer.register_channel(topic, encoding, schema_id)
            writer.add_message(channels[topic], log_time, data, log_time)
        writer.finish()


def edited(records: list[Record], index: int, data: bytes) -> list[Record]:
    """``records`` with message ``index``'s data replaced."""
    topic, name, schema, encoding, log_time, _ = records[index]
    return [*records[:index], (topic, name, schema, encoding, log_time, data), *records[index + 1:]]


# -- hostile values ------------------------------------------------------------------------------

def _deep(depth: int) -> str:
    return "[" * depth + "]" * depth


HOSTILE: list[Any] = [None, -1, 0, 10**9, 10**30, -(10**30), 1e308, -1e-300, 1e-300, 1.5, True, "", "x" * 5000,
                      "[/]", [], [1], [[1, 2]], {}, {"a": 1}, "NaN", "\u202e"]


def _paths(value: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every path into a JSON value (keys and list indices), the value itself first."""
    out = [prefix]
    if isinstance(value, dict):
        for k, v in value.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(value, list):
        for i, v in enumerate(value[:6]):
            out += _paths(v, (*prefix, i))
    return out


def _edit_json(rng: np.random.Generator, message: Any) -> bytes:
    """One hostile edit of a decoded message, as JSON bytes (deep nesting written by hand)."""
    paths = _paths(message)
    path = paths[int(rng.integers(len(paths)))]
    how = int(rng.integers(5))
    if how == 4:  # nested deeper than any parser's stack: the whole message, or one field
        deep = _deep(int(rng.choice([1000, 100_000])))
        if not path or not isinstance(message, dict):
            return deep.encode()
        key = path[0]
        rest = {k: v for k, v in message.items() if k != key}
        return (json.dumps(rest)[:-1] + f', "{key}": {deep}}}').encode() if rest else f'{{"{key}": {deep}}}'.encode()
    message = copy.deepcopy(message)
    if not path:
        return json.dumps(HOSTILE[int(rng.integers(len(HOSTILE)))]).encode()
    parent = message
    for part in path[:-1]:
        parent = parent[part]
    last = path[-1]
    if how == 0 and isinstance(parent, dict):
        del parent[last]
    elif how == 1 and isinstance(parent[last], (int, float)) and not isinstance(parent[last], bool):
        parent[last] = [-1, 10**9, -parent[last], parent[last] * 1e300, 0][int(rng.integers(5))]
    else:
        parent[last] = HOSTILE[int(rng.integers(len(HOSTILE)))]
    return json.dumps(message).encode()


# -- the mutator ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Case:
    """One hostile file: how it was made, and its bytes."""

    kind: str
    data: bytes


def make_case(rng: np.random.Generator, sources: list[tuple[bytes, list[Record]]], scratch: Path) -> Case:
    """A hostile variant of a random source: truncated, bytes flipped, or one message edited."""
    raw, records = sources[int(rng.integers(len(sources)))]
    kind = ["truncate", "flip", "json", "json", "json"][int(rng.integers(5))]
    if kind == "truncate":
        return Case(kind, raw[: int(rng.integers(len(raw)))])
    if kind == "flip":
        data = bytearray(raw)
        for _ in range(int(rng.integers(1, 4))):
            data[int(rng.integers(len(data)))] ^= 1 << int(rng.integers(8))
        return Case(kind, bytes(data))
    index = int(rng.integers(len(records)))
    message = json.loads(records[index][5])
    write_records(edited(records, index, _edit_json(rng, message)), scratch)
    return Case(f"json {records[index][0]}", scratch.read_bytes())


@dataclass(frozen=True)
class Outcome:
    """What a case gave: ``ok`` (replayed and matched), ``refused`` (an AltlError) or ``crash``."""

    result: str
    seconds: float
    message: str


def run_case(path: Path, fixed: Path) -> Outcome:
    """Read, replay and recover the file at ``path`` as the CLI would, timed."""
    start = time.perf_counter()
    message, result = "", "ok"
    try:
        read_session(path)
        check(replay(path))
    except AltlError as e:
        message, result = str(e), "refused"
    except Exception as e:  # noqa: BLE001 - what the fuzzer looks for
        return Outcome("crash", time.perf_counter() - start, f"{type(e).__name__}: {e}"[:300])
    try:
        recover(path, fixed)
    except AltlError as e:
        message = message or str(e)
    except Exception as e:  # noqa: BLE001
        return Outcome("crash", time.perf_counter() - start, f"recover: {type(e).__name__}: {e}"[:300])
    finally:
        fixed.unlink(missing_ok=True)
    return Outcome(result, time.perf_counter() - start, message)


def fuzz(cases: int, seed: int, report: Callable[[str], None] = print) -> dict[str, Any]:
    """Run ``cases`` hostile cases from ``seed``; the counts, the slowest case and every failure."""
    rng = np.random.default_rng(seed)
    sources = [(p.read_bytes(), read_records(p)) for p in sorted(SESSIONS.glob("paper-*.mcap"))]
    counts: Counter[str] = Counter()
    failures: list[str] = []
    slowest, longest = 0.0, 0
    with tempfile.TemporaryDirectory() as tmp:
        scratch, target, fixed = Path(tmp) / "edit.mcap", Path(tmp) / "case.mcap", Path(tmp) / "fixed.mcap"
        for n in range(cases):
            case = make_case(rng, sources, scratch)
            target.write_bytes(case.data)
            outcome = run_case(target, fixed)
            counts[f"{case.kind.split()[0]}: {outcome.result}"] += 1
            slowest, longest = max(slowest, outcome.seconds), max(longest, len(outcome.message))
            bad = (outcome.result == "crash" or outcome.seconds > MAX_SECONDS or len(outcome.message) > MAX_MESSAGE
                   or "\n" in outcome.message)
            if bad:
                failures.append(f"case {n} ({case.kind}): {outcome.result} in {outcome.seconds:.2f} s: "
                                f"{outcome.message[:300]}")
                report(failures[-1])
    return {"cases": cases, "seed": seed, "counts": dict(sorted(counts.items())), "slowest_s": round(slowest, 3),
            "longest_message": longest, "failures": failures}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    result = fuzz(args.cases, args.seed)
    print(json.dumps({k: v for k, v in result.items() if k != "failures"}, indent=1))
    print(f"{len(result['failures'])} failures")
    return 1 if result["failures"] else 0


if __name__ == "__main__":
    sys.exit(main())
