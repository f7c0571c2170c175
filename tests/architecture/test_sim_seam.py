"""The simulator seam: pybullet stays inside skilldsl/sim, and ground truth is read only through its scorer.

The checks run on the package's import graph (``import_graph.py``, read from the source); each is also run on a
small made-up package that breaks the rule, to show that it fails when it should.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

import import_graph as imports  # noqa: E402

MODULES = imports.module_files()


def test_pybullet_is_imported_only_inside_the_simulator():
    assert [m for m in imports.importers_of("pybullet", MODULES) if not m.startswith("skilldsl.sim")] == []


def test_ground_truth_is_read_only_through_the_scorer_module():
    assert imports.truth_readers(MODULES) == []


def test_control_code_cannot_import_the_scorer_module():
    assert imports.truth_importers(MODULES) == []
    assert any(imports.is_control(m) for m in MODULES)     # the rule covers real modules


def _package(root: Path, files: dict[str, str]) -> dict[str, Path]:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return imports.module_files(root / "skilldsl")


def test_the_checks_catch_a_package_that_breaks_the_rules(tmp_path):
    modules = _package(tmp_path, {
        "skilldsl/__init__.py": "",
        "skilldsl/sim/__init__.py": "import pybullet\n",
        "skilldsl/sim/scoring.py": "",
        "skilldsl/helpers.py": "def peek():\n    from skilldsl.sim import scoring\n",
        "skilldsl/nodes/__init__.py": "",
        "skilldsl/nodes/leaf.py": "from skilldsl.helpers import peek\n",
        "skilldsl/nodes/clean.py": "import numpy\n",
        "skilldsl/evaluation/__init__.py": "",
        "skilldsl/evaluation/mover.py": "def move(robot):\n    return robot.world.client\n",
        "skilldsl/evaluation/pusher.py": "import pybullet as p\n",
        "skilldsl/evaluation/tags.py": "from skilldsl.sim.markers import marker_pose_ground_truth\n",
    })
    assert imports.truth_importers(modules) == ["skilldsl.nodes.leaf"]      # through a function-level import
    assert imports.truth_readers(modules) == ["skilldsl.evaluation.mover", "skilldsl.evaluation.pusher",
                                              "skilldsl.evaluation.tags"]


def test_every_cell_is_a_cell():
    from skilldsl.assembly.cell import PegRingCell
    from skilldsl.evaluation.cell import PourCell
    from skilldsl.sim.cell import Cell
    from skilldsl.wiping.cell import WipingCell
    from skilldsl.wiping.plan import WipePlan

    cells = [PourCell(None, 3), PegRingCell((0.4, 0.0), seed=3), WipingCell(WipePlan((0.3, 0.0), (0.5, 0.0)), seed=3)]
    assert all(isinstance(cell, Cell) and cell.seed == 3 for cell in cells)
    assert not isinstance(object(), Cell)


def test_the_peg_ring_cell_refuses_pushes():
    from skilldsl.assembly.cell import PegRingCell
    from skilldsl.errors import UserError
    from skilldsl.wiping.disturbance import Disturbance

    cell = PegRingCell((0.4, 0.0))
    cell.disturb(None, [])
    with pytest.raises(UserError, match="injects no disturbances"):
        cell.disturb(None, [Disturbance(1.0, 1.0, (0.0, 30.0, 0.0))])
