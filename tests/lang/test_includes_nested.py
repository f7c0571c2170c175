"""Includes at any depth: each file's paths are relative to the file that declares them (issue 12)."""

from __future__ import annotations

from lang_helpers import make_skill

from skilldsl.lang.loader import load_task


def write(folder, name, text):
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def test_nested_includes_resolve_paths_relative_to_the_declaring_file(tmp_path):
    make_skill(tmp_path / "skills" / "approach")
    make_skill(tmp_path / "lib" / "deeper" / "grip")
    write(tmp_path, "lib/cell.yaml", "skills:\n  approach: {path: ../skills/approach}\n")
    write(tmp_path, "lib/deeper/hand.task", 'skill grip { path: "grip" }\n')
    write(tmp_path, "lib/moves.task", 'include "cell.yaml"\ninclude "deeper/hand.task"\n')
    top = write(tmp_path, "top.task", 'task top\ninclude "lib/moves.task"\n'
                "tree { sequence memory { skill approach(goal = tcp())\n skill grip(goal = tcp()) } }\n")
    task = load_task(top)
    assert task.skill("approach").path == "skills/approach"
    assert task.skill("grip").path == "lib/deeper/grip"
    load_task(tmp_path / "lib" / "moves.task")  # and the library checks on its own
