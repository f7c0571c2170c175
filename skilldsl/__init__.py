"""skilldsl: a declarative task-composition language for robot skills learned from demonstration.

    import skilldsl
    task = skilldsl.load_task("tasks/pour_drink.task")
    result = skilldsl.run_task(task, robot="kinematic", seed=0)
"""

from skilldsl.errors import DemoError, ModelError, SkillError, UserError

__version__ = "0.1.0"

__all__ = ["DemoError", "ModelError", "RunResult", "SkillError", "TaskError", "UserError", "__version__",
           "load_task", "run_task"]

# The entry points below pull the interpreter (py_trees, the encoders, scipy): they are imported on first
# use so that `import skilldsl.cli` and `skilldsl check` start in the time of numpy, yaml and lark.
_LAZY = {"load_task": "skilldsl.api", "run_task": "skilldsl.api", "TaskError": "skilldsl.lang.errors",
         "RunResult": "skilldsl.runtime.result"}


def __getattr__(name: str):
    if name not in _LAZY:
        raise AttributeError(f"module 'skilldsl' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(_LAZY[name]), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
