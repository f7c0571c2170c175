"""skilldsl: a declarative task-composition language for robot skills learned from demonstration.

    import skilldsl
    task = skilldsl.load_task("tasks/pour_drink.task")
    result = skilldsl.run_task(task, robot="kinematic", seed=0)
"""

from skilldsl.errors import DemoError, ModelError, SkillError, UserError

__version__ = "0.1.0"

from skilldsl.api import load_task, run_task  # noqa: E402  (after __version__: api imports the package)
from skilldsl.lang.errors import TaskError  # noqa: E402
from skilldsl.runtime import RunResult  # noqa: E402

__all__ = ["DemoError", "ModelError", "RunResult", "SkillError", "TaskError", "UserError", "__version__",
           "load_task", "run_task"]
