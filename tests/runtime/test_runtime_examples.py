"""Every example task (tasks/examples, both syntaxes) runs to SUCCESS on the kinematic robot.

Each runs in its documented scene, tasks/examples/scenes/default.yaml (the drink cup, tag 1, and the box,
tag 2, where the example skill can reach them), which ``skilldsl run`` finds beside the task.
Files without a tree (include-only libraries) have nothing to run; tasks whose nodes need an interpreter
extension that is not installed (the BLS nodes of issue 5) are skipped with the reason.
"""

from pathlib import Path

import pytest

import skilldsl

EXAMPLES = Path(__file__).resolve().parents[2] / "tasks" / "examples"
FILES = sorted(p for p in EXAMPLES.glob("*") if p.suffix in (".task", ".yaml"))


@pytest.mark.parametrize("path", FILES, ids=[p.name for p in FILES])
def test_example_runs_to_success_on_the_kinematic_robot(path):
    task = skilldsl.load_task(path)
    if task.tree is None:
        pytest.skip("a library of declarations: no tree to run")
    try:
        skilldsl.api.compile(task)
    except skilldsl.TaskError as error:
        if "not supported by this interpreter" in str(error):
            pytest.skip(str(error))
        raise
    result = skilldsl.run_task(task, robot="kinematic", max_time=120)
    failed = [(o.node, o.status, o.message) for o in result.outcomes if o.status != "SUCCESS"]
    assert result.status == "SUCCESS", (result.reason, failed, result.node_status)
