"""An output file written whole or not at all: the earlier file stays until the new one is complete."""

from __future__ import annotations

import os
import resource
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from altl.errors import OutputError
from altl.files.replacing import replacing

ROOT = Path(__file__).resolve().parents[2]


def test_a_write_that_fails_leaves_the_earlier_file_whole_and_nothing_beside_it(tmp_path):
    path = tmp_path / "runs.csv"
    path.write_text("earlier\n")
    with pytest.raises(OutputError, match=f"^{path}: cannot write: No space left on device$"), \
            replacing(path) as part:
        part.write_text("half of the new")
        raise OSError(28, "No space left on device")
    assert path.read_text() == "earlier\n" and os.listdir(tmp_path) == ["runs.csv"]


def test_a_complete_write_replaces_the_file_keeping_its_mode_and_a_new_one_gets_the_umask(tmp_path):
    old, new = tmp_path / "old.json", tmp_path / "new.json"
    old.write_text("{}")
    old.chmod(0o640)
    for path in (old, new):
        with replacing(path) as part:
            assert part.parent == tmp_path and part != path and part.suffix == path.suffix  # the format's suffix
            part.write_text('{"runs": []}')
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(old.stat().st_mode) == 0o640 and stat.S_IMODE(new.stat().st_mode) == 0o666 & ~umask
    assert old.read_text() == new.read_text() == '{"runs": []}'
    assert sorted(os.listdir(tmp_path)) == ["new.json", "old.json"]


def test_a_link_is_kept_and_the_file_it_points_to_is_replaced(tmp_path):
    (tmp_path / "real.csv").write_text("earlier\n")
    (tmp_path / "link.csv").symlink_to("real.csv")
    with replacing(tmp_path / "link.csv") as part:
        part.write_text("new\n")
    assert (tmp_path / "link.csv").is_symlink() and (tmp_path / "real.csv").read_text() == "new\n"


def test_what_is_not_a_regular_file_is_written_in_place(tmp_path):
    with replacing("/dev/null") as part:
        assert part == Path("/dev/null")
        part.write_text("gone")
    os.mkfifo(tmp_path / "fifo")
    with replacing(tmp_path / "fifo") as part:
        assert part == tmp_path / "fifo"


def test_evaluate_cut_off_by_a_file_size_limit_leaves_the_earlier_outputs_whole(tmp_path):
    # A limit of 20 KiB: the JSON of 30 runs is larger, the earlier one of 1 run is not
    names = ("r.json", "r.csv", "f.png", "f.csv")
    outputs = ["--json", "r.json", "--csv", "r.csv", "--plot", "f.png"]
    first = subprocess.run([sys.executable, "-m", "altl", "evaluate", "coffee", "--trials", "2", *outputs],
                           cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert first.returncode == 0, first.stderr
    earlier = {name: (tmp_path / name).read_bytes() for name in names}

    def limited() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (20 << 10, 20 << 10))

    cut = subprocess.run([sys.executable, "-m", "altl", "evaluate", "coffee", "--trials", "30", *outputs],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300, preexec_fn=limited)
    assert cut.returncode == 1
    assert cut.stderr.endswith("altl: error: r.json: cannot write: File too large\n"), cut.stderr
    assert {name: (tmp_path / name).read_bytes() for name in names} == earlier
    assert sorted(os.listdir(tmp_path)) == sorted(names)


def test_a_stop_while_writing_leaves_the_file_and_the_program_says_which(tmp_path, monkeypatch, capsys):
    import importlib

    cli = importlib.import_module("altl.cli.app")  # the module (the package's own 'app' is the Typer app)

    path = tmp_path / "runs.json"
    path.write_text("earlier")

    def stopped_while_writing() -> None:
        with replacing(path) as part:
            part.write_text("half")
            raise KeyboardInterrupt

    monkeypatch.setattr(cli, "app", stopped_while_writing)
    with pytest.raises(SystemExit) as ended:
        cli.main()
    assert ended.value.code == 130
    assert f"interrupted while writing {path}: it is left as it was" in " ".join(capsys.readouterr().err.split())
    assert path.read_text() == "earlier" and os.listdir(tmp_path) == ["runs.json"]
