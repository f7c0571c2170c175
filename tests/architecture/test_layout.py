"""The package's layout rules, checked on its import graph (tests/architecture/import_graph.py reads it from
the source; nothing is imported). docs/architecture.md draws the same stages; test_sim_seam.py holds the
simulator's rules (pybullet and ground truth)."""

import pytest
from import_graph import cycles, graph, importers_of, module_files, private_imports

MODULES = module_files()
EDGES = graph(MODULES)

#: stages in pipeline order: a stage imports only stages before it (and itself)
STAGES = ["errors", "lazy", "interrupts", "geometry", "files", "hyperparameters", "plugins", "shipped", "demos",
          "estimator", "encoders", "learning", "skills", "lang", "scenes", "robot", "cameras", "perception",
          "nodes", "compiler", "runtime", "sim", "calibration", "replay", "live", "xarm", "launch", "datasets",
          "api", "planning", "teaching", "evaluation", "wiping", "assembly", "lsp", "cli"]


def _stage(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def test_every_package_has_a_place_among_the_stages():
    assert {_stage(m) for m in MODULES} - {""} <= set(STAGES)


def test_no_module_cycles_counting_function_level_imports():
    assert cycles(EDGES) == []


def test_stages_import_only_earlier_stages():
    rank = {stage: i for i, stage in enumerate(STAGES)}
    upward = sorted(f"{a} -> {b}" for a, targets in EDGES.items() for b in targets
                    if _stage(a) and _stage(b) and rank[_stage(b)] > rank[_stage(a)])
    assert upward == []


def test_no_module_imports_another_modules_private_names():
    assert [f"{i.importer}:{i.line} takes {i.target}.{','.join(i.names)}" for i in private_imports(MODULES)] == []


@pytest.mark.parametrize("library", ["py_trees", "pybullet", "torch", "sklearn"])
def test_the_language_runs_nothing(library):
    # the language reads, checks and evaluates; trees, simulation and learning belong to later stages
    assert [m for m in importers_of(library, MODULES) if m.startswith("skilldsl.lang.")] == []


def test_the_graph_sees_function_level_imports():
    # the rules above are only as good as the graph: a function-level import must be an edge
    assert "skilldsl.evaluation.worker" in EDGES["skilldsl.evaluation.ray_backend"]
