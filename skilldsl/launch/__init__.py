"""The one path from a task file to a robot, for every task (``skilldsl run``, :func:`skilldsl.run_task`,
the campaigns' episodes).

    load the task -> bind the robot file's defaults and the parameter overrides (typed, checked) -> compile
    -> build the robot in the scene -> install the scene's scorer and the disturbances -> run -> score

An :class:`~skilldsl.launch.run.Episode` says what a run is a function of (task, scene, robot, arm, params,
disturbances, seed); :func:`~skilldsl.launch.run.prepare` takes it down the path to a
:class:`~skilldsl.launch.run.Run` ready to tick. What a plugin brings (a scorer that its scenes name) it
registers (:mod:`skilldsl.plugins`); it never brings a runner of its own.

- :mod:`~skilldsl.launch.robots`: the robot kinds (``--robot``), one place to add one;
- :mod:`~skilldsl.launch.binding`: a task's parameters bound to robot-file defaults and overrides;
- :mod:`~skilldsl.launch.scoring`: what a scorer is given and gives back;
- :mod:`~skilldsl.launch.run`: the episode, the prepared run, :func:`~skilldsl.launch.run.run_episode`.
"""
