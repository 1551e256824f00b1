"""No dead code: every top-level name of altl/ and every method of its classes is used somewhere (in
altl/, the tests, the benchmarks or the docs) besides where it is defined. A method a library calls
(it overrides one of a base class), a function a decorator registers (typer, pydantic call it) and dunders are
used by what calls them."""

from __future__ import annotations

import ast
import importlib
import re
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _word_counts() -> Counter[str]:
    files = [*ROOT.glob("altl/**/*.py"), *ROOT.glob("tests/**/*.py"), *ROOT.glob("benchmarks/**/*.py"),
             *ROOT.glob("docs/*.md"), ROOT / "README.md", ROOT / "pyproject.toml"]
    words: Counter[str] = Counter()
    for path in files:
        words.update(re.findall(r"[A-Za-z_]\w*", path.read_text()))
    return words


def _defined(tree: ast.Module) -> list[tuple[str, ast.AST, str | None]]:
    """(name, node, class name) of each top-level definition and each method of a top-level class."""
    found: list[tuple[str, ast.AST, str | None]] = []
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            found.append((node.name, node, None))
        elif isinstance(node, ast.Assign):
            found += [(t.id, node, None) for t in node.targets if isinstance(t, ast.Name)]
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            found.append((node.target.id, node, None))
        if isinstance(node, ast.ClassDef):
            found += [(sub.name, sub, node.name) for sub in node.body if isinstance(sub, ast.FunctionDef)]
    return found


PLAIN_DECORATORS = {"dataclass", "property", "classmethod", "staticmethod", "cached_property"}  # no caller of their own


def _decorator_name(node: ast.expr) -> str:
    node = node.func if isinstance(node, ast.Call) else node
    return node.attr if isinstance(node, ast.Attribute) else getattr(node, "id", "")


def _called_by_something_else(module: str, name: str, node: ast.AST, owner: str | None) -> bool:
    decorators = {_decorator_name(d) for d in getattr(node, "decorator_list", [])}
    if name.startswith("__") or decorators - PLAIN_DECORATORS:
        return True
    if owner is None:
        return False
    cls = getattr(importlib.import_module(module), owner)
    return any(hasattr(base, name) for base in cls.__mro__[1:])  # an override: its base's callers call it


def test_every_name_altl_defines_is_used_elsewhere():
    words = _word_counts()
    unused = []
    for path in sorted(ROOT.glob("altl/**/*.py")):
        module = ".".join(path.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")
        for name, node, owner in _defined(ast.parse(path.read_text())):
            if words[name] <= 1 and not _called_by_something_else(module, name, node, owner):
                unused.append(f"{path.relative_to(ROOT)}: {owner + '.' if owner else ''}{name}")
    assert unused == []
