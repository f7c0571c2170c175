"""Resolving anything that names a scene
(:func:`load_scene`: a spec, a dict, ``empty``, ``scenario1``..``scenario4``, ``random<seed>``, a file)."""

from __future__ import annotations

from pathlib import Path

from skilldsl.errors import UserError
from skilldsl.files.inputs import exists
from skilldsl.scenes.file import load_scene_file
from skilldsl.scenes.spec import SceneSpec


def load_scene(scene, robot: str | None = None) -> SceneSpec:
    """A :class:`SceneSpec` from a spec, a dict, ``"empty"``, ``"scenario1"``..``"scenario4"``,
    ``"random<seed>"`` (e.g. ``"random12"``), or the path of a scene file (YAML or JSON)."""
    from skilldsl.scenes.study import random_scene, study_scenarios

    if scene is None:
        return SceneSpec()
    if isinstance(scene, SceneSpec):
        return scene
    if isinstance(scene, dict):
        return SceneSpec.from_dict(scene)
    text = str(scene)
    if text == "empty":
        return SceneSpec()
    if text.startswith("scenario") and text[8:].isdigit() and 1 <= int(text[8:]) <= 4:
        return study_scenarios()[int(text[8:]) - 1]
    if text.startswith("random") and text[6:].isdigit():
        return random_scene(int(text[6:]))
    if not Path(text).exists():
        raise UserError("scene file not found (nor is it a scene name: scenario1..4, random<seed>, empty)", text)
    return load_scene_file(text, robot)


#: Default cells by task-name prefix, for ``skilldsl run`` without ``--scene`` (see :func:`default_scene`).
_DEFAULT_SCENES: dict[str, object] = {"pour": lambda: load_scene("scenario1")}


def register_default_scene(name_prefix: str, factory) -> None:
    """Make ``factory()`` (returning a :class:`SceneSpec`) the default cell of tasks named ``name_prefix...``."""
    _DEFAULT_SCENES[name_prefix] = factory


def default_scene(task) -> SceneSpec:
    """The cell a task is written for: the scene file beside it (``scenes/<task file stem>.yaml``, else
    ``scenes/default.yaml`` in its folder), else by its name (``pour_drink*``: the study's scenario 1), else empty.

    The longest registered prefix of ``task.name`` (or of ``task`` itself when it is a string) wins.
    """
    beside = _scene_beside(getattr(task, "path", None))
    if beside is not None:
        return load_scene_file(beside)
    name = str(getattr(task, "name", task) or "")
    matches = [prefix for prefix in _DEFAULT_SCENES if name.startswith(prefix)]
    if not matches:
        return SceneSpec()
    return _DEFAULT_SCENES[max(matches, key=len)]()


def _scene_beside(task_path) -> Path | None:
    if not task_path:
        return None
    path = Path(task_path)
    for candidate in (path.parent / "scenes" / f"{path.stem}.yaml", path.parent / "scenes" / "default.yaml"):
        if exists(candidate):   # a scene file there is meant, and is read (and refused) like any other
            return candidate
    return None
