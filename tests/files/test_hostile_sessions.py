"""Hostile session files: what is not a regular file, cut-off files, malformed messages, a fuzz sample.

Every case must end in one ``altl: error:`` line (exit 2) or a replay, never a traceback. The files are
made from the committed sessions and written back with the real mcap writer, so only the part under
test is wrong.
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from altl.errors import SessionFileError
from altl.files.sessionfile import read_session, recover

ROOT = Path(__file__).resolve().parents[2]
SANDWICH = ROOT / "sessions" / "paper-sandwich.mcap"


def _fuzz() -> Any:
    spec = importlib.util.spec_from_file_location("fuzz_sessions", ROOT / "benchmarks" / "fuzz_sessions.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["fuzz_sessions"] = module
    spec.loader.exec_module(module)
    return module


fuzz = _fuzz()
RECORDS = fuzz.read_records(SANDWICH)


def altl(*args: str, cwd: Path = ROOT, timeout: float = 30) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "altl", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=timeout, stdin=subprocess.DEVNULL)


def one_error_line(result: subprocess.CompletedProcess[str]) -> str:
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("altl: error: "), result.stderr
    return lines[0]


def with_edit(tmp_path: Path, topic: str, edit: Any) -> Path:
    """The sandwich session with the first message of ``topic`` edited by ``edit(message)`` (which
    changes it in place, or returns the new JSON bytes)."""
    index = next(k for k, record in enumerate(RECORDS) if record[0] == topic)
    message = json.loads(RECORDS[index][5])
    returned = edit(message)
    data = returned if isinstance(returned, bytes) else json.dumps(message).encode()
    path = tmp_path / "edited.mcap"
    fuzz.write_records(fuzz.edited(RECORDS, index, data), path)
    return path


def test_a_fifo_is_refused_at_once_by_replay_and_recover(tmp_path):
    fifo = tmp_path / "pipe.mcap"
    os.mkfifo(fifo)
    for args in (["replay", str(fifo)], ["recover", str(fifo), str(tmp_path / "fixed.mcap")]):
        result = altl(*args, timeout=20)  # blocking on the FIFO would hit the timeout
        assert result.returncode == 2
        assert "is a FIFO, not a session file" in one_error_line(result)
    assert not (tmp_path / "fixed.mcap").exists()


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
def test_an_endless_device_is_refused_without_reading_it(device):
    result = altl("replay", device, timeout=20)
    assert result.returncode == 2
    assert "is a device, not a session file" in one_error_line(result)


def test_a_folder_is_refused_in_words(tmp_path):
    result = altl("replay", str(tmp_path))
    assert result.returncode == 2
    assert "is a folder" in one_error_line(result)


def test_a_file_over_the_size_limit_is_refused(tmp_path, monkeypatch):
    import altl.files.sessionfile as sessionfile

    big = tmp_path / "big.mcap"
    big.write_bytes(SANDWICH.read_bytes())
    monkeypatch.setattr(sessionfile, "MAX_SESSION_BYTES", 1000)
    with pytest.raises(SessionFileError, match="larger than"):
        read_session(big)


def test_a_file_cut_inside_its_first_chunk_is_called_cut_off_for_replay_and_recover(tmp_path):
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(SANDWICH.read_bytes()[:200])
    for args in (["replay", str(cut)], ["recover", str(cut), str(tmp_path / "fixed.mcap")]):
        line = one_error_line(altl(*args))
        assert "cut off in the middle of a record" in line
        assert "RecordLengthLimitExceeded" not in line


MALFORMED = {
    "an answer that is a list": ("/altl/answer", lambda m: b"[1]",
                                 "(/altl/answer) is malformed: expected a JSON object, got list"),
    "an answer without kind": ("/altl/answer", lambda m: m.pop("kind"), "kind: Field required"),
    "an answer that is a word": ("/altl/answer", lambda m: m.update(answer="no"), "answer: Input should be a valid"),
    "a demonstration without steps": ("/altl/demonstration", lambda m: m.pop("steps"), "steps: Field required"),
    "a step with no point": ("/altl/demonstration", lambda m: m["steps"][0].update(commanded=[]),
                             "commanded: expected two finite numbers"),
    "a demonstration of 400 steps": ("/altl/demonstration", lambda m: m.update(steps=m["steps"] * 100),
                                     "it has 400 steps, the task has 4 actions"),
    "a demonstration of no steps": ("/altl/demonstration", lambda m: m.update(steps=[]),
                                    "it has 0 steps, the task has 4 actions"),
    "seed -1": ("/altl/session", lambda m: m.update(seed=-1), "seed: -1 is outside"),
    "seed true": ("/altl/session", lambda m: m.update(seed=True), "seed: expected a whole number, got True"),
    "seed '0'": ("/altl/session", lambda m: m.update(seed="0"), "seed: expected a whole number, got '0'"),
    "trial 0.0": ("/altl/session", lambda m: m.update(trial=0.0), "trial: expected a whole number, got 0.0"),
    "seconds NaN": ("/altl/answer", lambda m: m.update(seconds=float("nan")),
                    "seconds: expected a finite time of at least 0 s, got nan"),
    "seconds -1": ("/altl/answer", lambda m: m.update(seconds=-1.0), "got -1.0"),
    "trial -1": ("/altl/session", lambda m: m.update(trial=-1), "trial: -1 is outside"),
    "options not a mapping": ("/altl/session", lambda m: m.update(options=[1]), "options: Input should be an object"),
    "an unknown option value": ("/altl/session", lambda m: m["options"].update(confidence_threshold="x"),
                                "options.confidence_threshold"),
    "a location floor of 1e-10 cm": ("/altl/session", lambda m: m["options"].update(location_prior_std=[1e-10, 1e-10]),
                                     "options.location_prior_std[0]: must be between 0.01 and 100, got 1e-10"),
    "std: [1]": ("/altl/session", lambda m: m["task"]["actions"][0]["expectations"].update(std=[1]),
                 "expectations.std.1: Field required"),
    "a label that is a list": ("/altl/session", lambda m: m["task"]["actions"][0].update(label=[1]), "label"),
    "demos: 1000000000": ("/altl/session", lambda m: m.update(demos=10**9), "demos: 1000000000 is outside"),
    "an unknown strategy": ("/altl/session", lambda m: m.update(strategy="nope"),
                            "made with the strategy 'nope', which is not installed here"),
    "a scene object of unknown values": ("/altl/session", lambda m: m["scene"][0].update(values={"x": "y"}),
                                         "unknown attribute 'x'"),
    "an answer of no kind altl records": (
        "/altl/answer", lambda m: m.update(kind="bogus"), "message 26 (/altl/answer) is malformed: kind: expected "
        "one of label, feature, location, demo, undo, empty-undo, contradiction, quit, got 'bogus'"),
    "a query of no kind altl asks": ("/altl/query", lambda m: m.update(kind="bogus"),
                                     "(/altl/query) is malformed: kind: expected one of label, feature, location, "
                                     "demo, got 'bogus'"),
    "an escape in teacher_id": ("/altl/session", lambda m: m.update(teacher_id="P1\x1b[31m"),
                                "teacher_id: must not be empty or hold a control character"),
    "an escape in scene_name": ("/altl/session", lambda m: m.update(scene_name="s\x1b[5m"),
                                "scene_name: must not be empty or hold a control character"),
    "a scene id over 2^53 - 1": ("/altl/session", lambda m: m["scene"][0].update(id=2**60),
                                 "scene: object 0: its id must be from 1 to 2^53 - 1"),
    "a scene id used twice": ("/altl/session", lambda m: m["scene"][1].update(id=m["scene"][0]["id"]),
                              "scene: object 1: its id 1 is used twice (by object 0 too)"),
    "a scene id of true": ("/altl/session", lambda m: m["scene"][0].update(id=True),
                           "scene.0.id: Input should be a valid integer, got True"),
    "a scene id of 1.0": ("/altl/session", lambda m: m["scene"][0].update(id=1.0),
                          "scene.0.id: Input should be a valid integer, got 1.0"),
    "a scene id written as text": ("/altl/session", lambda m: m["scene"][0].update(id="1"),
                                   "scene.0.id: Input should be a valid integer, got '1'"),
    "a version that names no release": ("/altl/session", lambda m: m.update(altl_version="not-a-version"),
                                        "altl_version: expected the version of the altl that wrote the file"),
    "an empty version": ("/altl/session", lambda m: m.update(altl_version=""), "altl_version: expected"),
    "a demonstration's object of an unknown value": (
        "/altl/demonstration", lambda m: m["steps"][0]["object"]["values"].update(color="zzz"),
        "/altl/demonstration 1 is malformed: 'zzz' is not a value of color"),
    "JSON nested 100,000 deep": ("/altl/session", lambda m: b"[" * 100_000 + b"]" * 100_000, "not valid JSON"),
    "an option nested 100,000 deep": (
        "/altl/session",
        lambda m: (json.dumps({k: v for k, v in m.items() if k != "options"})[:-1]
                   + ', "options": {"a": ' + "[" * 100_000 + "]" * 100_000 + "}}").encode(),
        "not valid JSON"),
}


@pytest.mark.parametrize("case", list(MALFORMED))
def test_a_malformed_message_is_one_line_naming_the_message_and_field(tmp_path, case):
    topic, edit, expected = MALFORMED[case]
    path = with_edit(tmp_path, topic, edit)
    result = altl("replay", str(path))
    assert result.returncode == 2, result.stderr
    line = one_error_line(result)
    assert expected in line and str(path) in line
    assert len(line) < 1000 and "\x1b" not in line


@pytest.mark.parametrize(("edit", "ending"), [
    (lambda m: m["task"]["domain"]["attributes"].update(color=["red", "red", "blue"]),
     "task.domain.attributes.color.1: 'red' is listed twice"),
    (lambda m: m["task"]["domain"].update(phrase=["size"]),
     "task.domain.phrase: must name every attribute once; it lacks color, shape"),
    (lambda m: m["task"]["domain"]["tiles"].update(by="colour"),
     "task.domain.tiles.by: 'colour' is not an attribute (color, size, shape)"),
])
def test_a_check_of_altl_s_own_ends_with_its_own_words(tmp_path, edit, ending):
    # these checks hold no value of their own to show: no stray ", got None" after them
    result = altl("replay", str(with_edit(tmp_path, "/altl/session", edit)))
    assert result.returncode == 2
    assert one_error_line(result).endswith(f"(/altl/session) is malformed: {ending}")


def test_recover_reads_through_deep_nesting_without_recursion_error(tmp_path):
    path = with_edit(tmp_path, "/altl/answer", lambda m: b"{\"a\":" * 100_000 + b"1" + b"}" * 100_000)
    result = altl("recover", str(path), str(tmp_path / "fixed.mcap"))
    assert result.returncode == 2
    assert "(/altl/answer) is malformed: not valid JSON" in one_error_line(result)


def test_a_recover_that_fails_leaves_no_target_so_a_retry_works(tmp_path, monkeypatch):
    import altl.files.sessionfile as sessionfile

    target = tmp_path / "fixed.mcap"

    def full_disk(stream: Any) -> Any:
        class Full:
            def __init__(self) -> None:
                self.stream = stream

            def write(self, data: bytes) -> int:
                raise OSError(28, "No space left on device")

            def __getattr__(self, name: str) -> Any:
                return getattr(self.stream, name)

        return fuzz.Writer(Full())

    monkeypatch.setattr(sessionfile, "writer_for", full_disk)
    with pytest.raises(SessionFileError, match="No space left on device"):
        recover(SANDWICH, target)
    assert not target.exists()
    monkeypatch.undo()
    assert recover(SANDWICH, target) == len(RECORDS)


def test_a_fuzz_sample_gives_no_crash_no_slow_case_and_short_messages():
    result = fuzz.fuzz(200, seed=2024, report=lambda line: None)
    assert result["failures"] == []
    refused = sum(n for kind, n in result["counts"].items() if kind.endswith("refused"))
    assert refused > 50  # the mutations really hit: most edited files are refused
    assert result["longest_message"] <= fuzz.MAX_MESSAGE


def test_an_unreadable_file_is_one_line_not_a_usage_box(tmp_path, monkeypatch):
    from typer.testing import CliRunner

    from altl.cli.app import app

    locked = tmp_path / "locked.mcap"
    locked.write_bytes(SANDWICH.read_bytes())
    real_open = os.open

    def refuse(path: Any, flags: int, *args: Any) -> int:  # root reads any file: refuse as for a user
        if Path(path) == locked:
            raise PermissionError(13, "Permission denied", str(path))
        return real_open(path, flags, *args)

    monkeypatch.setattr(os, "open", refuse)
    for args in (["replay", str(locked)], ["recover", str(locked), str(tmp_path / "fixed.mcap")]):
        result = CliRunner().invoke(app, args)
        assert result.exit_code == 2
        assert result.output.strip() == f"altl: error: {locked}: cannot read the file (Permission denied)"
    assert not (tmp_path / "fixed.mcap").exists()


def _chunk_ends(data: bytes) -> list[int]:
    """The offset of the last byte of each chunk record (opcode 0x06) of an MCAP file."""
    at, ends = 8, []
    while at + 9 <= len(data) - 8:
        length = int.from_bytes(data[at + 1:at + 9], "little")
        if data[at] == 0x06:
            ends.append(at + 9 + length - 1)
        at += 9 + length
    return ends


def test_one_damaged_chunk_costs_one_message_not_the_rest_of_the_session(tmp_path):
    data = bytearray(SANDWICH.read_bytes())
    whole = read_session(SANDWICH)
    middle = _chunk_ends(bytes(data))[len(_chunk_ends(bytes(data))) // 2]
    data[middle] ^= 0x10  # one flipped bit inside a message's chunk
    damaged = tmp_path / "damaged.mcap"
    damaged.write_bytes(bytes(data))
    record = read_session(damaged)
    assert len(record.messages) == len(whole.messages) - 1 and not record.complete
    assert record.end_note.startswith(f"the file is read to its end, {len(whole.messages) - 1} messages in all, but "
                                      f"it is damaged: 1 damaged stretch passed over (the first: the record at byte")
    assert recover(damaged, tmp_path / "fixed.mcap") == len(whole.messages) - 1
    assert not read_session(tmp_path / "fixed.mcap").complete  # recovered, so still read in part


def test_a_recorded_value_out_of_range_says_got_once(tmp_path):
    path = with_edit(tmp_path, "/altl/session", lambda m: m["task"]["domain"]["tiles"]["small"].update(thickness=0))
    line = one_error_line(altl("replay", str(path)))
    assert "tiles.small.thickness" in line and line.count("got") == 1, line


def test_an_escape_in_teacher_id_never_reaches_the_csv(tmp_path):
    # as `altl teach --teacher-id` refuses one: export writes the field, and a terminal would obey it
    path = with_edit(tmp_path, "/altl/session", lambda m: m.update(teacher_id="P1\x1b[31m"))
    result = altl("export", str(path), "--csv", "-")
    assert result.returncode == 1 and "\x1b" not in result.stdout + result.stderr  # 1: a file left out
    assert "(/altl/session) is malformed: teacher_id: must not" in result.stderr


def test_a_divergence_is_not_quoted_as_a_python_string(tmp_path):
    # the first answer says it answers a demonstration query where the learner asks another kind
    path = with_edit(tmp_path, "/altl/answer", lambda m: m.update(kind="demo"))
    result = altl("replay", str(path))
    assert result.returncode == 1
    line = one_error_line(result)
    assert line.startswith(f"altl: error: {path}: message ") or line.startswith(f"altl: error: {path}: answer 1:"), line
