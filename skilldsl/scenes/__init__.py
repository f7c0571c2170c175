"""Scenes as data, for every robot: the format (:mod:`~skilldsl.scenes.spec`), scene files
(:mod:`~skilldsl.scenes.load`), the study's scenes (:mod:`~skilldsl.scenes.study`), the built-in shapes
(:mod:`~skilldsl.scenes.shapes`) and the kinematic robot's markers (:mod:`~skilldsl.scenes.kinematic`).
Nothing here needs a simulator. See docs/scenes.md."""
