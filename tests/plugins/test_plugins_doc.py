"""docs/plugins.md shows the example plugin's files as they are: every quoted file equals the one in examples/."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_the_files_quoted_in_the_docs_are_the_examples_files():
    quoted = re.findall(r"`(examples/[^`]+)`:\n\n```\w*\n(.*?)```", (ROOT / "docs" / "plugins.md").read_text(), re.S)
    assert {path for path, _ in quoted} >= {"examples/skilldsl-example-plugin/pyproject.toml",
                                            "examples/skilldsl-example-plugin/skilldsl_example/__init__.py",
                                            "examples/skilldsl-example-plugin/demo/reach.task"}
    for path, text in quoted:
        assert text == (ROOT / path).read_text(), f"docs/plugins.md quotes {path} differently"
