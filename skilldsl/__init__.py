"""skilldsl: a declarative task-composition language for robot skills learned from demonstration.

    import skilldsl
    task = skilldsl.load_task("tasks/pour_drink.task")
    result = skilldsl.run_task(task, robot="kinematic", seed=0)
"""

from skilldsl.errors import DemoError, ModelError, SkillError, UserError

__version__ = "0.1.0"
__all__ = ["DemoError", "ModelError", "SkillError", "UserError", "__version__"]
