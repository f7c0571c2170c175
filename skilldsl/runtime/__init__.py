"""Running a compiled tree against a robot on the robot's clock.

    result = skilldsl.runtime.run(compiled.tree, compiled.context(robot), trace="run.jsonl")

Modules: :mod:`~skilldsl.runtime.loop` (the tick loop, halting), :mod:`~skilldsl.runtime.trace` (the JSON-lines
trace), :mod:`~skilldsl.runtime.result` (:class:`RunResult`), :mod:`~skilldsl.runtime.defaults` (tick rate, time
limit and robots, which ``skilldsl run --help`` shows without importing the interpreter).
"""

from skilldsl.lazy import lazy_attributes

__all__ = ["DEFAULT_MAX_TIME", "DEFAULT_TICK_HZ", "NodeOutcome", "RunResult", "run"]

# The loop pulls py_trees and numpy: imported on first use, so that reading the defaults stays cheap.
_HOMES = {"run": "skilldsl.runtime.loop", "RunResult": "skilldsl.runtime.result",
          "NodeOutcome": "skilldsl.runtime.result", "DEFAULT_MAX_TIME": "skilldsl.runtime.defaults",
          "DEFAULT_TICK_HZ": "skilldsl.runtime.defaults"}


__getattr__ = lazy_attributes(__name__, _HOMES)
