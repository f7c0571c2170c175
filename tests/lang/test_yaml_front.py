"""The YAML front end reads what ``yaml.safe_load`` reads, with positions."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from skilldsl.lang.errors import Reporter
from skilldsl.lang.raw import RawList, RawMap, RawScalar
from skilldsl.lang.yaml_front import parse_yaml_text

TASKS = Path(__file__).parents[2] / "tasks"


def plain(raw):
    if isinstance(raw, RawMap):
        return {e.key: plain(e.value) for e in raw.entries}
    if isinstance(raw, RawList):
        return [plain(i) for i in raw.items]
    assert isinstance(raw, RawScalar)
    return raw.value


@pytest.mark.parametrize("path", sorted(TASKS.rglob("*.yaml")), ids=lambda p: p.name)
def test_same_values_as_safe_load(path):
    text = path.read_text()
    assert plain(parse_yaml_text(text, str(path), Reporter())) == yaml.safe_load(text)


def test_positions_of_keys_and_values():
    text = "task: t\ntree:\n  wait: '2 s'\n  extra: [1, 2.5, true, null]\n"
    doc = parse_yaml_text(text, "x.yaml", Reporter())
    tree = doc.entries[1].value
    wait = tree.entries[0]
    assert (wait.key_span.line, wait.key_span.column) == (3, 3)
    assert (wait.value.span.line, wait.value.span.column) == (3, 10)  # after the opening quote
    assert [i.value for i in tree.entries[1].value.items] == [1, 2.5, True, None]


def test_duplicate_keys_are_kept_for_the_builder_to_report():
    doc = parse_yaml_text("a: 1\na: 2\n", "x.yaml", Reporter())
    assert [e.key for e in doc.entries] == ["a", "a"]
