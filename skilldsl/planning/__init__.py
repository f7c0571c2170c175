"""Planning before running: every motion of a task checked on a scene before the robot moves
(``skilldsl check --plan``; :func:`plan_task`)."""

from skilldsl.planning.plan import PlanReport, plan_task

__all__ = ["PlanReport", "plan_task"]
