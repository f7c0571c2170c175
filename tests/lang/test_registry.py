"""User-registered conditions and actions are known to validation (names, arities, types, reactivity)."""

from __future__ import annotations

import pytest

from skilldsl.lang import registry
from skilldsl.lang.loader import load_task


@pytest.fixture
def registered():
    registry.register_condition("cup_full", ("marker",), function=lambda robot, marker: True)
    registry.register_action("push", {"distance": "number", "speed": "number"}, required=["distance"],
                             long_running=False)
    yield
    registry.unregister("cup_full")
    registry.unregister("push")


TASK = "task t\nmarker cup = 1\ntree {{\n  sequence reactive {{\n{body}\n  }}\n}}\n"


def test_registered_names_validate(registered, tmp_path):
    path = tmp_path / "t.task"
    path.write_text(TASK.format(body="    condition cup_full(cup)\n    action push(distance = 0.1)\n"
                                     "    action push(distance = 1 cm, speed = 2)\n    wait(1)"))
    task = load_task(path)
    assert task.tree.children[1].action == "push"


@pytest.mark.parametrize("body, message", [
    ("    condition cup_full()", "cup_full() takes 1 argument, not 0"),
    ("    condition cup_full(3)", "argument of cup_full() must be a marker, not a number"),
    ("    condition cup_ful(cup)", "unknown function or predicate 'cup_ful'"),
    ("    action push(speed = 1)", "action 'push' needs argument distance"),
    ("    action push(distance = cup)", "argument 'distance' must be a number, not a marker"),
    ("    action push(distance = 1, force = 2)", "unknown argument 'force' of action 'push'"),
])
def test_registered_signatures_are_enforced(registered, check, body, message):
    found = [d.message for d in check(TASK.format(body=body))]
    assert any(message in m for m in found), found


def test_unknown_without_registration(check):
    found = check(TASK.format(body="    condition cup_full(cup)"))
    assert [d.message for d in found] == ["unknown function or predicate 'cup_full'"]


def test_registration_rejects_bad_signatures():
    with pytest.raises(ValueError, match="unknown type"):
        registry.register_condition("c", ("colour",))
    with pytest.raises(ValueError, match="built-in"):
        registry.register_condition("holding")
    with pytest.raises(ValueError, match="not parameters"):
        registry.register_action("a", {"x": "number"}, required=["y"])
