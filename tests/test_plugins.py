"""Plug-ins: a separate package installed from ``tests/plugins`` adds a strategy and a teacher by
entry points, and ``altl evaluate`` lists and runs them through the real CLI, reproducibly by seed."""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import pytest

PLUGIN = Path(__file__).resolve().parent / "plugins" / "altl_example_strategy"


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The example plug-in installed (built with hatchling, offline) into a folder of its own."""
    target = tmp_path_factory.mktemp("site")
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation",
                    "--no-index", "--target", str(target), str(PLUGIN)], check=True, capture_output=True,
                   timeout=300)
    assert (target / "altl_example_strategy").is_dir()
    return target


def _altl(site: Path | None, *args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, COLUMNS="120")
    if site is not None:
        env["PYTHONPATH"] = os.pathsep.join(p for p in (str(site), env.get("PYTHONPATH")) if p)
    return subprocess.run([sys.executable, "-m", "altl", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=300)


def _rows(path: Path) -> list[dict[str, str]]:
    """The rows of a table, without what differs between two runs of the same seed (time, folder)."""
    with open(path, newline="") as f:
        return [{k: v for k, v in row.items() if k not in ("seconds", "session_file")} for row in csv.DictReader(f)]


def test_an_installed_strategy_runs_through_evaluate_reproducibly(site, tmp_path):
    for name in ("a", "b"):
        result = _altl(site, "evaluate", "sandwich", "--strategy", "example", "--trials", "4", "--seed", "9",
                       "--csv", f"{name}.csv", "--record", f"rec-{name}", cwd=tmp_path)
        assert result.returncode == 0, result.stderr
    runs = _rows(tmp_path / "a.csv")
    assert runs == _rows(tmp_path / "b.csv") and len(runs) == 4
    assert {r["strategy"] for r in runs} == {"example"} and all(r["converged"] == "true" for r in runs)
    recorded = sorted((tmp_path / "rec-a").glob("*.mcap"))
    assert len(recorded) == 4 and all("-example-" in p.name for p in recorded)
    replayed = _altl(site, "replay", str(recorded[0]), cwd=tmp_path)  # recorded like a built-in one
    assert replayed.returncode == 0, replayed.stderr


def test_the_strategy_asks_differently_from_the_paper(site, tmp_path):
    result = _altl(site, "evaluate", "sandwich", "--strategy", "example,paper", "--trials", "6",
                   "--queries-csv", "q.csv", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    kinds: dict[str, list[str]] = {"example": [], "paper": []}
    for row in _rows(tmp_path / "q.csv"):
        if row["kind"] in ("label", "feature"):
            kinds[row["strategy"]].append(row["kind"])
    assert kinds["example"] != kinds["paper"]
    assert kinds["example"].count("label") > kinds["paper"].count("label")  # labels before features


def test_an_installed_teacher_is_chosen_with_teacher(site, tmp_path):
    result = _altl(site, "evaluate", "sandwich", "--teacher", "example-hesitant", "--trials", "3", "--csv",
                   "t.csv", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert {r["teacher"] for r in _rows(tmp_path / "t.csv")} == {"example-hesitant"}
    assert "summary (means over runs; teacher example-hesitant)" in " ".join(result.stdout.split())


def test_unknown_names_list_the_plug_ins(site, tmp_path):
    result = _altl(site, "evaluate", "sandwich", "--strategy", "nosuch", cwd=tmp_path)
    assert result.returncode == 2 and "example" in result.stderr and "paper" in result.stderr
    result = _altl(site, "evaluate", "sandwich", "--teacher", "nosuch", cwd=tmp_path)
    assert result.returncode == 2 and "example-hesitant" in result.stderr and "oracle" in result.stderr


def test_without_the_plug_in_its_strategy_is_unknown(tmp_path):
    result = _altl(None, "evaluate", "sandwich", "--strategy", "example", cwd=tmp_path)
    assert result.returncode == 2 and "unknown strategy 'example'" in result.stderr


def test_the_help_lists_the_installed_plug_ins(site, tmp_path):
    result = _altl(site, "evaluate", "--help", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    said = " ".join(result.stdout.replace("│", " ").split())
    assert ", or one an installed plug-in adds: example" in said, said  # after the built-in ones, whichever
    assert ", or one an installed plug-in adds: example-hesitant" in said, said
