"""docs/architecture.md: its table names every module, package by package (and none over 300 lines), its
import rules say what pyproject.toml's contracts check, and its recipes ("where a change goes") name
the places a change really touches."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "architecture.md"


def _recipe(name: str) -> str:
    """The bullet of "Where a change goes" that starts with ``**name**``."""
    doc = DOC.read_text()
    recipes = doc[doc.index("## Where a change goes"):]
    start = recipes.index(f"- **{name}**")
    end = recipes.find("\n- **", start + 1)
    return " ".join(recipes[start:end if end > 0 else None].split())


def test_the_topic_recipe_names_every_place_a_topic_goes():
    recipe = _recipe("A message topic")
    for needle in ("altl/sessions/events.py", "altl/sessions/loop.py", "altl/files/messages.py", "`TOPICS`",
                   "`SCHEMA_NAMES`", "altl/sessions/wire.py", "docs/sessions.md", "`COMPARED`"):
        assert needle in recipe, needle


def test_the_sessions_page_has_a_row_for_every_topic_with_its_schema():
    from altl.files.messages import SCHEMA_NAMES, TOPICS

    page = (ROOT / "docs" / "sessions.md").read_text()
    table = page[page.index("## Topics"):page.index("\n\n", page.index("| topic |"))]
    rows = dict(re.findall(r"^\| `([^`]+)` \| `([^`]+)` \|", table, flags=re.M))
    assert rows == {topic: SCHEMA_NAMES[topic] for topic in TOPICS}


def test_every_file_a_recipe_names_exists():
    doc = DOC.read_text()
    recipes = doc[doc.index("## Where a change goes"):]
    named = set(re.findall(r"`((?:altl|docs|tests|tasks)/[\w/.-]*)`", recipes))
    assert named
    missing = sorted(p for p in named if not (ROOT / p).exists())
    assert not missing, missing


def test_the_teacher_recipe_says_where_a_built_in_teacher_goes_and_names_teacher_id():
    recipe = _recipe("A teacher")
    for needle in ("`TEACHERS`", "altl/teachers/registry.py", "`BUILT_IN`", "`teacher_id`", "`teacher_id_of`"):
        assert needle in recipe, needle


def _section(start: str, end: str) -> str:
    doc = DOC.read_text()
    return doc[doc.index(start):doc.index(end)]


def _rule(number: int) -> str:
    rules = _section("## The import rules", "## The walk of data")
    start = rules.index(f"\n{number}. ")
    end = rules.find(f"\n{number + 1}. ", start)
    return " ".join(rules[start:end if end > 0 else None].split())


def _contracts() -> list[dict]:
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]["contracts"]


def _forbidding(sources: set[str]) -> dict:
    [contract] = [c for c in _contracts() if c["type"] == "forbidden" and set(c["source_modules"]) == sources]
    return contract


def _listed_after(text: str, words: str) -> list[str]:
    """The names in the list that follows ``words`` (a pattern) in ``text``, up to its full stop."""
    rest = text[re.search(words, text).end():]
    return [n.strip() for n in rest[:rest.index(".")].split(",")]


@pytest.mark.parametrize(("rule", "sources"), [(2, {"altl.learning", "altl.core"}), (3, {"altl.world"})])
def test_the_rules_name_the_modules_their_contract_forbids(rule, sources):
    text = _rule(rule)
    contract = _forbidding(sources)
    assert _listed_after(text, r"imports? none of ") == contract["forbidden_modules"], text


def test_only_the_cli_imports_rich_and_typer_as_rule_4_says():
    # every module of altl but the CLI's is a source of the contract, or the one that starts it
    text = _rule(4)
    package = ROOT / "altl"
    covered = [c for c in _contracts() if c["type"] == "forbidden" and set(c["forbidden_modules"]) == {"rich", "typer"}]
    sources = {s for c in covered for s in c["source_modules"]}
    tops = {f"altl.{p.stem if p.is_file() else p.name}" for p in package.iterdir()
            if (p.suffix == ".py" and p.name != "__init__.py") or (p / "__init__.py").is_file()}
    assert tops - {"altl.cli"} == sources, tops ^ sources
    [program] = [c for c in covered if c["source_modules"] == ["altl.__main__"]]
    assert program.get("allow_indirect_imports") is True and "`altl/__main__.py`" in text


def test_import_altl_loads_what_the_page_says():
    loads = " ".join(_section("`import altl` loads", "## The walk of data").split())
    named = re.findall(r"`(altl[\w.]*)`", loads[:loads.index(" only ")])
    code = "import sys, altl; print(' '.join(sorted(m for m in sys.modules if m.split('.')[0] == 'altl')))"
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60)
    assert sorted(named) == loaded.stdout.split(), (named, loaded.stdout)


def test_the_walk_names_the_module_of_the_strict_loader():
    from altl.files.yamlnodes import StrictLoader

    walk = " ".join(_section("## The walk of data", "## Where a change goes").split())
    first = walk[walk.index("1. "):walk.index("2. ")]
    assert "strict loader" in first
    module = StrictLoader.__module__.removeprefix("altl.").replace(".", "/") + ".py"
    before = first[:first.index("strict loader")]
    assert f"`{module}`" in before[before.rindex(";") if ";" in before else 0:], first


def test_every_module_of_the_sessions_row_is_named_beside_its_idea():
    row = next(line for line in DOC.read_text().splitlines() if line.startswith("| `altl/sessions/` |"))
    _, _, modules, ideas, _ = row.split("|")
    missing = [m for m in re.findall(r"`(\w+\.py)`", modules) if f"`{m}`" not in ideas]
    assert not missing, missing


def _table_modules() -> set[str]:
    """Every module the table of "What lives where" names, as its path in ``altl/`` (``sessions/replay.py``)."""
    named: set[str] = set()
    for row in _section("## What lives where", "## The import rules").splitlines():
        found = re.match(r"^\| `altl/([\w/]*)` \| (.*?) \|", row)
        if not found:
            continue
        package, cell = found.groups()
        for sub, inner in re.findall(r"`(\w+/)` \(([^)]*)\)", cell):  # a sub-package inline: `commands/` (`a.py`, …)
            named |= {package + sub + m for m in re.findall(r"`(\w+\.py)`", inner)}
        named |= {package + m for m in re.findall(r"`(\w+\.py)`", re.sub(r"`\w+/` \([^)]*\)", "", cell))}
    return named


def _modules() -> list[str]:
    package = ROOT / "altl"
    return [p.relative_to(package).as_posix() for p in sorted(package.rglob("*.py")) if p.name != "__init__.py"]


def _unlisted(modules: list[str]) -> list[str]:
    named = _table_modules()
    return [m for m in modules if m not in named]


def test_the_architecture_page_names_every_module_in_its_package():
    assert not _unlisted(_modules())
    stale = sorted(_table_modules() - set(_modules()))  # and names none that is gone
    assert not stale, stale


def test_a_module_named_like_one_of_another_package_is_not_taken_as_listed():
    # replay.py is in sessions/ and cli/commands/, plugin.py in teachers/ and learning/strategies/
    assert "sessions/replay.py" in _table_modules() and "teachers/plugin.py" in _table_modules()
    extra = ["world/replay.py", "files/plugin.py", "cli/commands/plugins.py"]
    assert _unlisted([*_modules(), *extra]) == extra


def test_every_module_keeps_to_one_idea_of_at_most_300_lines():
    # docs/architecture.md: one idea per module, split before it grows past 300 lines
    package = ROOT / "altl"
    long = {str(p.relative_to(package)): n for p in sorted(package.rglob("*.py"))
            if (n := len(p.read_text().splitlines())) > 300}
    assert not long, long


def test_the_strategies_contract_is_in_tests_learning_and_the_recipes_name_the_tests_that_list_names():
    contract = [p.relative_to(ROOT).as_posix() for p in sorted((ROOT / "tests").rglob("test_*.py"))
                if re.search(r"^def test_every_strategy_is_covered_by_the_contract\(", p.read_text(), flags=re.M)]
    assert contract == ["tests/learning/test_strategies.py"]
    assert "tests/learning/test_strategies.py" in _recipe("A query strategy")
    assert "tests/learning/test_recovery.py" in _recipe("A recovery rule")
    assert "tests/test_docs_architecture.py" in _recipe("A module")


@pytest.mark.parametrize(("module", "flagged"), [("altl/core/probe.py", True), ("altl/learning/probe.py", True),
                                                  ("altl/cli/probe.py", False), ("altl/cli/commands/probe.py", False)])
def test_ruff_refuses_print_outside_the_cli_as_rule_4_says(module, flagged):
    # the project's own ruff configuration, on a module that prints, as if it were at ``module``
    ruff = subprocess.run([sys.executable, "-m", "ruff", "check", "--no-cache", "--stdin-filename", module, "-"],
                          input="print('hello')\n", capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert ("T201" in ruff.stdout) is flagged, ruff.stdout + ruff.stderr
    assert ruff.returncode == (1 if flagged else 0), ruff.stdout + ruff.stderr
    assert "`T20`" in _rule(4)


def test_strategies_and_teachers_are_found_the_same_way_in_a_registry_module():
    # the table by name, the lookup, plug-in loading and registration: one ``registry.py`` each
    import altl.learning.strategies as strategies
    from altl.learning.strategies import registry as strategy_registry
    from altl.teachers import registry as teacher_registry

    for registry, names in ((strategy_registry, ("STRATEGIES", "get_strategy", "register_strategy")),
                            (teacher_registry, ("TEACHERS", "make_teacher", "register_teacher"))):
        assert all(hasattr(registry, n) for n in (*names, "BUILT_IN", "ENTRY_POINT_GROUP")), registry.__name__
    for name in ("STRATEGIES", "BUILT_IN", "get_strategy", "register_strategy", "strategy_names"):
        assert getattr(strategies, name) is getattr(strategy_registry, name)  # re-exported, not copied
    recipes = _section("## Where a change goes", "Tests mirror")
    assert "`STRATEGIES` in `altl/learning/strategies/registry.py`" in " ".join(recipes.split())
    assert "`TEACHERS` in `altl/teachers/registry.py`" in " ".join(recipes.split())


def test_the_attribute_recipe_says_a_new_attribute_breaks_the_tasks_on_its_domain_as_it_does(tmp_path):
    import shutil

    from typer.testing import CliRunner

    from altl.cli.app import app

    recipe = _recipe("An attribute or a value")
    for said in ("`phrase:` must name it", "every demonstration step and scene object", "copy the domain",
                 "`blocks.yaml`"):
        assert said in recipe, recipe
    shutil.copytree(ROOT / "tasks" / "domains", tmp_path / "domains")
    shutil.copy(ROOT / "tasks" / "sandwich.yaml", tmp_path)
    domain = tmp_path / "domains" / "blocks.yaml"
    text = domain.read_text().replace("  shape: [circle, triangle, rectangle, square]\n",
                                      "  shape: [circle, triangle, rectangle, square]\n  weight: [light, heavy]\n")
    domain.write_text(text)
    run = CliRunner().invoke(app, ["validate", str(tmp_path / "sandwich.yaml")])
    assert run.exit_code == 2 and "phrase: must name every attribute once; it lacks weight" in run.output
    domain.write_text(text.replace("phrase: [size, color, shape]", "phrase: [size, color, shape, weight]"))
    run = CliRunner().invoke(app, ["validate", str(tmp_path / "sandwich.yaml")])
    assert run.exit_code == 2 and "demonstrations[0][0]: object lacks weight" in run.output
