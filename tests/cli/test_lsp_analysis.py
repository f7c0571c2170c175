"""The language server's analyses without the protocol, for both syntaxes."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from skilldsl.lang.comments import scan
from skilldsl.lang.kinds import node_kinds
from skilldsl.lang.loader import check_file
from skilldsl.lsp.analysis import analyse
from skilldsl.lsp.completion import complete
from skilldsl.lsp.formatting import formatted
from skilldsl.lsp.navigation import definition
from skilldsl.lsp.symbols import lookup

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def examples(tmp_path) -> Path:
    shutil.copytree(ROOT / "tasks" / "examples", tmp_path / "examples",
                    ignore=shutil.ignore_patterns("models", "__pycache__"))
    return tmp_path / "examples"


def locate(text: str, needle: str, offset: int = 0) -> tuple[int, int]:
    """1-based (line, column) of ``needle`` + ``offset`` characters."""
    index = text.index(needle) + offset
    return text.count("\n", 0, index) + 1, index - (text.rfind("\n", 0, index) + 1) + 1


def test_every_node_kind_is_documented():
    assert all(lookup(kind, None).doc for kind in node_kinds())


def test_yaml_diagnostics_are_checks(examples):
    path = examples / "subtrees.yaml"
    text = path.read_text().replace("m: box", "m: bx")
    analysis = analyse(path, text)
    path.write_text(text)
    assert [(d.message, d.span) for d in analysis.diagnostics] == [(d.message, d.span) for d in check_file(path)]
    (diagnostic,) = analysis.diagnostics
    assert (diagnostic.span.line, diagnostic.span.column) == locate(text, "bx")


def test_yaml_completion_and_definition(examples):
    path = examples / "subtrees.yaml"
    text = path.read_text()
    analysis = analyse(path, text)
    assert analysis.diagnostics == []
    after_subtree = locate(text, "- subtree: visit\n    m: box", len("- subtree: "))
    assert {s.name for s in complete(analysis, *after_subtree)} == {"see", "visit"}
    after_skill = locate(text, "- skill: reach", len("- skill: "))
    assert {s.name for s in complete(analysis, *after_skill)} == {"reach"}
    target = definition(analysis, *locate(text, "- subtree: see", len("- subtree: s")))
    library = examples / "library.task"
    assert target.path == library and (target.span.line, target.span.column) == locate(library.read_text(), "see(")
    include = definition(analysis, *locate(text, "- library.task", 4))
    assert include.path == library and include.span is None


def test_method_completion_after_an_expression(examples):
    path = examples / "subtrees.task"
    text = path.read_text()
    analysis = analyse(path, text)
    line, column = locate(text, "pose(m).offset_world", len("pose(m)."))
    assert {"offset", "offset_world", "rotate", "rotate_world"} <= {s.name for s in complete(analysis, line, column)}


def test_formatting_keeps_the_comments(examples):
    path = examples / "sequence.task"
    source = path.read_text()
    text, reason = formatted(analyse(path, source))
    assert reason == "" and analyse(path, text).task == analyse(path, source).task
    assert [c for _, c in scan(text)] == [c for _, c in scan(source)] != []


def test_lsp_without_pygls_is_an_input_error_naming_the_extra():
    hide = ("import sys\nfrom importlib.abc import MetaPathFinder\n"
            "class Hide(MetaPathFinder):\n"
            "    def find_spec(self, name, path=None, target=None):\n"
            "        if name.partition('.')[0] in ('pygls', 'lsprotocol'):\n"
            "            raise ModuleNotFoundError(name, name=name.partition('.')[0])\n"
            "sys.meta_path.insert(0, Hide())\n"
            "from skilldsl.cli import main\nsys.exit(main(['lsp']))\n")
    result = subprocess.run([sys.executable, "-c", hide], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and "pip install 'skilldsl[lsp]'" in result.stderr
    assert "Traceback" not in result.stderr
