"""Every side-by-side example of docs/language.md: both halves parse, to the same AST."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from lang_helpers import parse

from skilldsl.lang.kinds import node_kinds

DOC = Path(__file__).parents[2] / "docs" / "language.md"
#: what a node snippet starts with: a node kind's keyword ("skill " and "subtree " also start declarations) or a hook
NODE_KEYWORDS = (*(k for k in node_kinds() if k not in ("skill", "subtree")), "skill ", "subtree ", "@")


def pairs():
    blocks = re.findall(r"```(task|yaml)\n(.*?)```", DOC.read_text(), flags=re.S)
    found = []
    for (kind, text), (next_kind, next_text) in zip(blocks, blocks[1:], strict=False):
        if kind == "task" and next_kind == "yaml":
            found.append((text, next_text))
    return found


def _indent(text: str, prefix: str) -> str:
    return "\n".join(prefix + line for line in text.splitlines())


def wrap(task_text: str, yaml_text: str) -> tuple[str, str]:
    """Complete tasks from snippets: a node (or nodes) goes into a sequence, declarations into a task."""
    declaration = re.match(r"(skill \w+ *\{|subtree \w+\([^=)]*:)", task_text)
    is_node = task_text.startswith(NODE_KEYWORDS) and not declaration
    if is_node:
        task_text = f"task t\ntree {{\nsequence memory {{\n{task_text}\n}}\n}}\n"
        if yaml_text.startswith("- "):
            children = _indent(yaml_text, "    ")
        else:
            lines = yaml_text.splitlines()
            children = "    - " + lines[0] + "\n" + _indent("\n".join(lines[1:]), "      ")
        yaml_text = f"task: t\ntree:\n  sequence: memory\n  children:\n{children}\n"
        return task_text, yaml_text
    if not task_text.startswith("task "):
        task_text, yaml_text = "task t\n" + task_text, "task: t\n" + yaml_text
    return task_text, yaml_text


PAIRS = pairs()


def test_the_document_has_examples():
    assert len(PAIRS) >= 15


@pytest.mark.parametrize("task_text, yaml_text", PAIRS, ids=[p[0].splitlines()[0][:30] for p in PAIRS])
def test_documented_pair_gives_the_same_ast(task_text, yaml_text):
    task_text, yaml_text = wrap(task_text, yaml_text)
    assert parse(task_text, "task") == parse(yaml_text, "yaml")
