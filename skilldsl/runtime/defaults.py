"""Defaults of a run, shared by the interpreter and the command line.

A module of its own so that ``skilldsl run --help`` can show them without importing the interpreter
(py_trees, the encoders, the robots).
"""

#: Tick frequency of the tree [Hz of robot time].
DEFAULT_TICK_HZ = 50.0
#: Robot-time limit of a run [s]; the tree is halted when it is reached.
DEFAULT_MAX_TIME = 600.0
#: Tick frequencies accepted [Hz]: a tick period of ms to s (0 would never advance the clock, hours
#: would run past any time limit in one step).
TICK_HZ_RANGE = (0.1, 1000.0)
