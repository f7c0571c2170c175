"""fmt keeps comments in both directions (issue 12): each comment stays above the declaration or node it was
written above (a comment at the end of a line goes above that line), .task -> YAML -> .task and back."""

from __future__ import annotations

from pathlib import Path

import pytest
from lang_helpers import parse

from skilldsl.lang.comments import attach, scan
from skilldsl.lang.format import to_task, to_yaml

TASKS = sorted(p for p in (Path(__file__).parents[2] / "tasks").rglob("*")
               if p.suffix in (".task", ".yaml") and not {"skills", "scenes"} & set(p.parts))

SOURCE = """# header
task t  # on the name line

include "lib.task"  # about the include
# above the param
param n: number = 2

tree {
    # above the root
    sequence memory {
        gripper open   # about the gripper
        @skip_if(bb.x) # about the hooks
        wait(1 s)
        invert {
            # inside invert
            condition bb.a == "#not a comment"
        }
    }
    # after the last node
}
# the end
"""

FORMATTED = """# header
# on the name line
task t
# about the include
include "lib.task"

# above the param
param n: number = 2

tree {
    # above the root
    sequence memory {
        # about the gripper
        gripper open
        # about the hooks
        @skip_if(bb.x)
        wait(1 s)
        invert {
            # inside invert
            condition bb.a == "#not a comment"
        }
    }
}
# after the last node
# the end
"""


def fmt(text: str, source: str, target: str) -> str:
    task = parse(text, source)
    comments = attach(task, text, source)
    return to_yaml(task, comments) if target == "yaml" else to_task(task, comments)


def comments_of(text: str, syntax: str) -> list[str]:
    return [c for _, c in scan(text, syntax)]


def test_each_comment_stays_above_what_it_was_written_above():
    assert fmt(SOURCE, "task", "task") == FORMATTED
    yaml_text = fmt(SOURCE, "task", "yaml")
    assert "  children:\n  # about the gripper\n  - gripper: open\n" in yaml_text
    assert "  - invert:\n      # inside invert\n      condition:" in yaml_text
    assert fmt(yaml_text, "yaml", "task") == FORMATTED


@pytest.mark.parametrize("path", TASKS, ids=lambda p: p.name)
def test_every_shipped_task_keeps_its_comments_there_and_back(path):
    text, syntax = path.read_text(), "yaml" if path.suffix == ".yaml" else "task"
    other = "task" if syntax == "yaml" else "yaml"
    converted = fmt(text, syntax, other)
    back = fmt(converted, other, syntax)
    assert parse(back, syntax) == parse(text, syntax)
    assert comments_of(converted, other) == comments_of(back, syntax) == comments_of(text, syntax)
    assert fmt(back, syntax, syntax) == back  # formatting is stable


def test_without_comments_the_output_is_unchanged():
    task = parse("task t\ntree {\n    wait(1 s)\n}\n")
    assert to_task(task, attach(task, "task t\ntree { wait(1 s) }\n")) == to_task(task)
    assert to_yaml(task, attach(task, "")) == to_yaml(task)
