"""``skilldsl check --plan``: the motions the simulated cell refuses, or that collide, are found before any
motion, at the call that sends them.

* Table V's tpgmm PICK from a high start (dev trial 42: the arm 2.8 cm above its home, as the generalisation
  campaign draws it), with the covariance floor of the model before its fix (``reg_covar: 1e-6``): the plan
  warns that the path leaves the arm's reach 1.6 s in, and the cell refuses the same motion at the same call
  before the arm moves;
* rdmp's PLACE on dev scene random5: the plan warns that the carried container hits the box, and in the cell
  the wrist feels it there;
* a shape scaled out of reach (rdmp's ``shape_scale``, as its rotated and scaled transfers were): a warning;
* the shipped tasks plan clean on the study's scenario 1, and an unreached recovery branch is planned too.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: dev trial 42 of Table V's PICK: its scene and its start pose (the arm's home moved by the trial's offset)
HIGH_START = "pose((0.3893, 0.0220, 0.5582), (180 deg, 0 deg, 80 deg))"
SCENE_42 = "random500042"

PICK_FROM_HIGH = """\
task pick_from_high
param grasp_offset: vector = (0, 0.053, -0.0355)
marker drink = 1

skill pick {{
    path: "{skills}/pick"
    encoder: tpgmm
}}

tree {{
    sequence memory {{
        look_from({start})
        skill pick(goal = pose(drink).offset(grasp_offset).rotate(z, 90 deg).rotate(x, 180 deg))
    }}
}}
"""


@pytest.fixture(scope="module")
def skills(tmp_path_factory) -> Path:
    """The shipped PICK, PLACE and POUR folders (settings and demonstrations) with their rdmp models, PICK's
    tpgmm with the covariance floor it had before its fix."""
    folder = tmp_path_factory.mktemp("skills")
    for name in ("pick", "place", "pour"):
        shutil.copytree(ROOT / "skills" / name, folder / name, ignore=shutil.ignore_patterns("models"))
    yaml = folder / "pick" / "skill.yaml"
    yaml.write_text(yaml.read_text().replace("reg_covar: 1.0e-4", "reg_covar: 1.0e-6"))
    from skilldsl.skills.folder import Skill

    Skill.load(folder / "pick").encoder("tpgmm")        # trained once here: planning never trains
    for name in ("pick", "place", "pour"):
        Skill.load(folder / name).encoder("rdmp")
    return folder


def _plan(task_file: Path, scene: str):
    from skilldsl.api import load_task
    from skilldsl.planning import plan_task

    return plan_task(load_task(task_file), scene=scene)


def test_a_pick_from_a_high_start_is_refused_by_the_cell_where_the_plan_said(skills, tmp_path):
    from skilldsl.api import run_task

    task = tmp_path / "pick_from_high.task"
    task.write_text(PICK_FROM_HIGH.format(skills=skills, start=HIGH_START))
    report = _plan(task, SCENE_42)
    (warning,) = report.warnings
    assert (warning.span.line, warning.span.column) == (13, 9)                # the skill call
    assert warning.message.startswith("skill pick with tpgmm: the path leaves the arm's reach 1.")
    planned_at = float(warning.message.split("reach ")[1].split(" s in")[0])
    result = run_task(task, robot="pybullet", scene=SCENE_42, max_time=30)
    pick = result.skills()[0]
    assert pick.status == "FAILURE" and pick.message.startswith("refused: unreachable pose at t=")
    refused_at = float(pick.message.split("t=")[1].split(" s")[0])
    assert abs(refused_at - planned_at) <= 0.1 and pick.end - pick.start < 0.05   # refused before it moved


def test_rdmp_carrying_the_container_into_the_box_is_a_warning_and_the_wrist_feels_it(skills, tmp_path):
    from skilldsl.api import run_task

    text = (ROOT / "tasks" / "pour_drink.task").read_text().replace('"../skills', f'"{skills}')
    text = text.replace("encoder: dmp", "encoder: rdmp").replace("encoder: gmr", "encoder: rdmp")
    task = tmp_path / "pour_drink_rdmp.task"
    task.write_text(text)
    report = _plan(task, "random5")
    (warning,) = report.warnings
    assert warning.message.startswith("skill place with rdmp: container hits drop_box 4.")
    result = run_task(task, robot="pybullet", scene="random5", max_time=40)
    place = result.skills()[1]
    assert place.status == "FAILURE" and place.message.startswith("unexpected contact"), place.message


def test_a_shape_scaled_out_of_reach_is_a_warning(skills, tmp_path):
    text = (ROOT / "tasks" / "pour_drink.task").read_text().replace('"../skills', f'"{skills}')
    text = text.replace("encoder: gmr\n}\n\nskill pour", "encoder: rdmp\n}\n\nskill pour", 1)
    text = text.replace("offset_world(align_above).position, down))",
                        "offset_world(align_above).position, down), shape_scale = [1, 6])", 1)
    task = tmp_path / "tall_place.task"
    task.write_text(text)
    messages = [w.message for w in _plan(task, "scenario1").warnings]
    assert any(m.startswith("skill place with rdmp: the path leaves the") for m in messages), messages


def test_the_shipped_tasks_plan_clean_and_a_recovery_branch_is_planned_too(tmp_path):
    from skilldsl.api import load_task
    from skilldsl.planning import plan_task

    plain = plan_task(load_task(ROOT / "tasks" / "pour_drink.task"), scene="scenario1")
    assert plain.warnings == [] and plain.motions == 3
    robust = plan_task(load_task(ROOT / "tasks" / "pour_drink_robust.task"), scene="scenario1")
    assert robust.warnings == []
    # the dry run takes no recovery (every tag seen, the grasp centred): besides its own motions, the looks from
    # home and the sides and the put-down were planned from where their fallbacks began
    assert robust.motions > plain.motions + 6


def test_check_plan_prints_located_warnings_and_exits_0(skills, tmp_path):
    task = tmp_path / "pick_from_high.task"
    task.write_text(PICK_FROM_HIGH.format(skills=skills, start=HIGH_START))
    done = subprocess.run([sys.executable, "-m", "skilldsl.cli", "check", "--plan", "--scene", SCENE_42, str(task)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert f"{task}:13:9: warning: skill pick with tpgmm: the path leaves the arm's reach" in done.stderr
    assert "planned 2 motions on scene random500042: 1 warning" in done.stdout
    wrong = subprocess.run([sys.executable, "-m", "skilldsl.cli", "check", "--scene", SCENE_42, str(task)],
                           capture_output=True, text=True, timeout=60)
    assert wrong.returncode == 2 and "give --plan too" in wrong.stderr
