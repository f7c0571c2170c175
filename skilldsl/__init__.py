"""skilldsl: a declarative task-composition language for robot skills learned from demonstration.

    import skilldsl
    task = skilldsl.load_task("tasks/pour_drink.task")
    result = skilldsl.run_task(task, robot="kinematic", seed=0)
"""

from skilldsl.errors import DemoError, ModelError, SkillError, UserError
from skilldsl.lazy import lazy_attributes

__version__ = "0.1.0"

__all__ = ["DemoError", "ModelError", "RunResult", "SkillError", "TaskError", "UserError", "__version__",
           "load_task", "run_task"]

# The entry points below pull the interpreter (py_trees, the encoders, scipy): they are imported on first
# use so that `import skilldsl.cli` and `skilldsl check` start in the time of numpy, yaml and lark.
_LAZY = {"load_task": "skilldsl.api", "run_task": "skilldsl.api", "TaskError": "skilldsl.lang.errors",
         "RunResult": "skilldsl.runtime.result"}


__getattr__ = lazy_attributes(__name__, _LAZY)


def __dir__():
    return sorted(set(globals()) | set(__all__))
