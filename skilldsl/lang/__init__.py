"""The task language: AST, the YAML and grammar front ends, expressions, validation and formatting.

    from skilldsl.lang import load_task
    task = load_task("tasks/pour_drink.task")     # raises TaskError with every diagnostic
"""
