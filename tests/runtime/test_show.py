"""`skilldsl show`: ascii and unicode drawings differ, labels say what the task says (issue 12)."""

from __future__ import annotations

import pytest

from skilldsl import api, nodes
from skilldsl.cli.show import render
from skilldsl.lang import registry

TASK = """task t
marker box = 2
import_placeholder
subtree see(m: marker, tries: number = 2) {
    fallback memory {
        condition marker_visible(m)
        retry(tries) { look(m) }
    }
}
tree {
    sequence memory "main" {
        subtree see(m = box, tries = 3)
        parallel all "both" { action beep(times = 2)  wait(1 s) }
        parallel one { wait(1 s)  wait(2 s) }
    }
}
"""


@pytest.fixture
def compiled(tmp_path):
    def beep_twice(robot, times):
        return True

    registry.register_action("beep", {"times": "number"}, factory=nodes.action_from_function(beep_twice),
                             long_running=False)
    path = tmp_path / "t.task"
    path.write_text(TASK.replace("import_placeholder\n", ""))
    yield api.compile(api.load_task(path))
    registry.unregister("beep")


def test_ascii_and_unicode_drawings_differ_and_ascii_is_7_bit(compiled):
    ascii_text, unicode_text = render(compiled.root, "ascii"), render(compiled.root, "unicode")
    assert ascii_text != unicode_text and ascii_text.isascii() and not unicode_text.isascii()
    assert ascii_text.splitlines()[:2] == ["{-} main", "|-- {o} see"]
    assert unicode_text.splitlines()[:2] == ["{→} main", "├── {?} see"]
    assert len(ascii_text.splitlines()) == len(unicode_text.splitlines()) == 11


def test_subtree_bodies_show_their_arguments(compiled):
    text = render(compiled.root, "ascii")
    assert "-?- marker_visible(box)" in text and "-^- retry 3" in text
    assert "(m)" not in text


def test_user_actions_show_their_registered_name_and_parallels_their_policy(compiled):
    text = render(compiled.root, "unicode")
    assert "● beep" in text and "beep_twice" not in text
    assert "⇉ both (all)" in text and "⇉ parallel (one)" in text
    dot = render(compiled.root, "dot")
    assert "SuccessOnAll" in dot and "SuccessOnOne" in dot and "SuccessOnThreshold" not in dot
