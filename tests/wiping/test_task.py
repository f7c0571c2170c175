"""tasks/wipe_table (.task and .yaml) validate and compile to the same tree with the wiping plugin."""

from pathlib import Path

import py_trees

import skilldsl
import skilldsl.api  # noqa: F401 - skilldsl.api.compile (the package does not import it)
import skilldsl.wiping  # noqa: F401 - registers wipe_plan, wipe_row, off_track, table_clear
from skilldsl.wiping.wipe_row import WipeRow

TASKS = Path(__file__).resolve().parents[2] / "tasks"


def _shape(node) -> list:
    return [type(node).__name__, node.name, [_shape(c) for c in node.children]]


def test_both_syntaxes_compile_to_the_same_tree():
    trees = [skilldsl.api.compile(skilldsl.load_task(TASKS / f"wipe_table.{ext}")).root for ext in ("task", "yaml")]
    assert _shape(trees[0]) == _shape(trees[1])
    leaves = [n for n in trees[0].iterate() if isinstance(n, WipeRow)]
    assert len(leaves) == 2 and all(leaf.setpoint == 10.0 and leaf.tolerance == 0.02 for leaf in leaves)
    assert isinstance(trees[0], py_trees.decorators.Retry)


def test_force_and_tolerance_come_from_the_parameters():
    task = skilldsl.load_task(TASKS / "wipe_table.task")
    root = skilldsl.api.compile(task, {"force": "15 N", "tolerance": "3 cm"}).root
    leaves = [n for n in root.iterate() if isinstance(n, WipeRow)]
    assert {(leaf.setpoint, round(leaf.tolerance, 6)) for leaf in leaves} == {(15.0, 0.03)}
