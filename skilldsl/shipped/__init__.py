"""The skills and tasks skilldsl ships: package data of the wheel, the repository's folders in a checkout.

``skills/`` and ``tasks/`` here are links to the repository's top-level folders, so a source checkout, an
editable install and an installed wheel find the same files at the same place: :data:`SKILLS` and
:data:`TASKS`. The wheel holds each skill's ``skill.yaml`` and demonstrations (never trained models) and
the task files with their data (see ``[tool.setuptools.package-data]``). :func:`write_project` copies them
into a new folder, which is what ``skilldsl init`` does.
"""

from __future__ import annotations

import shutil
from pathlib import Path

ROOT = Path(__file__).resolve().parent
SKILLS = ROOT / "skills"
TASKS = ROOT / "tasks"

#: What a project gets from the shipped folders (the same patterns as the wheel's package data).
SKILL_FILES = ("skill.yaml", "teaching.yaml", "demos/*.csv")
TASK_FILES = ("*.task", "*.yaml", "*.csv", "examples/*.task", "examples/*.yaml",
              "examples/skills/*/skill.yaml", "examples/skills/*/demos/*.csv", "scenes/*.yaml",
              "examples/scenes/*.yaml")

README = """\
# {name}

A skilldsl project: skill folders with their demonstrations and the tasks that compose them.

    skilldsl check tasks/pour_drink.task          # validate a task
    skilldsl show tasks/pour_drink.task           # its behaviour tree
    skilldsl run tasks/pour_drink.task            # run it on the simulated xArm6 cell (trains missing models)
    skilldsl train skills/pick --encoder gmr      # fit an encoder on skills/pick/demos

- `skills/<name>/skill.yaml` and `skills/<name>/demos/*.csv` (header `t,x,y,z,qx,qy,qz,qw,gripper`): a skill
  learned from demonstration; trained models are cached in `skills/<name>/models/`.
- `tasks/*.task` (and the same tasks in YAML): skills, typed parameters, ArUco markers and a behaviour tree.
- `tasks/examples/`: one small task per language feature.
"""


def shipped_files() -> list[tuple[Path, Path]]:
    """(source, path relative to a project) of every shipped file, sorted."""
    files = [(source, Path("skills") / source.relative_to(SKILLS))
             for pattern in SKILL_FILES for source in SKILLS.glob(f"*/{pattern}")]
    files += [(source, Path("tasks") / source.relative_to(TASKS))
              for pattern in TASK_FILES for source in TASKS.glob(pattern)]
    return sorted(files, key=lambda item: item[1])


def write_project(folder: Path) -> list[Path]:
    """Copy the shipped skills and tasks and a README into ``folder`` (new, or empty); the files written.

    Raises FileExistsError when ``folder`` holds anything already: nothing there is overwritten.
    """
    folder = Path(folder)
    if folder.exists() and (not folder.is_dir() or any(folder.iterdir())):
        raise FileExistsError(folder)
    written = []
    for source, relative in shipped_files():
        target = folder / relative
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source, target)
        written.append(target)
    readme = folder / "README.md"
    readme.write_text(README.format(name=folder.resolve().name), encoding="utf-8")
    return [*written, readme]
