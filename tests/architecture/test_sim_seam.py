"""The simulator seam: pybullet stays inside skilldsl/sim, and ground truth is read only through its scorer.

The checks run on the package's import graph (``import_graph.py``, read from the source); each is also run on a
small made-up package that breaks the rule, to show that it fails when it should.
"""

from __future__ import annotations

import sys
from pathlib import Path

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
