"""``skilldsl check --plan``: the motions the simulated cell refuses, or that collide, are found before any
motion, at the call that sends them.

* Table V's tpgmm PICK from high starts (dev trials 10 and 12: the arm 2-3 cm above its home, as the
  generalisation campaign draws it), with the covariance floor of the model before its fix (``reg_covar:
  1e-6``): the campaign's own episode is refused ("unreachable pose") before the arm moves, and the plan warns
  of it at the PICK call, at the same time into the motion (trial 12 only from a start where tracking may
  leave the arm: the model's path moves 6 cm for 1.5 mm and 0.5 deg of start);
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
PICK_FROM = """\
task pick_from_start
param grasp_offset: vector = (0, 0.053, -0.0355)
marker drink = 1

skill pick {{
    path: "{skills}/pick"
    encoder: tpgmm
}}

tree {{
    sequence memory {{
        look_from(pose(({x:.4f}, {y:.4f}, {z:.4f}), (180 deg, 0 deg, {yaw:.2f} deg)))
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


def _table_v_trial(skills: Path, trial: int) -> dict:
    """The spec of dev trial ``trial`` of Table V's PICK with tpgmm, the skill read from ``skills``."""
    from skilldsl.evaluation import Settings, Target, campaigns, load_builtin_campaigns

    load_builtin_campaigns()
    target = Target(str(ROOT / "tasks" / "pour_drink.task"), skill="pick", skill_folder=str(skills / "pick"))
    specs = campaigns()["generalisation"].build(target, Settings(("tpgmm",), trials=trial + 1, seed=0, split="dev"))
    return specs[trial].to_dict()


def _start_of(spec: dict):
    """The trial's start pose: the arm's home moved by its offset and turned by its yaw (as the campaign does)."""
    import numpy as np

    from skilldsl.sim.description import load_robot
    from skilldsl.sim.kinematics import ArmKinematics

    description = load_robot()
    kinematics = ArmKinematics(description=description)
    home = kinematics.fk(description.home_q)
    kinematics.close()
    options = spec["options"]
    return home.translated(options["start_offset"], frame="world").rotated(
        [0, 0, 1], np.radians(options["start_yaw_deg"]), frame="world")


def test_table_v_picks_from_high_starts_that_the_cell_refuses_are_warned_of_first(skills, tmp_path):
    import numpy as np

    from skilldsl.evaluation import campaigns

    for trial in (10, 12):       # refused in the dev campaign with this model (and 4, 14)
        spec = _table_v_trial(skills, trial)
        outcome = campaigns()["generalisation"].episode(spec)
        assert outcome["reason"].startswith("pick failure: refused: unreachable pose at t="), outcome["reason"]
        refused_at = float(outcome["reason"].split("t=")[1].split(" s")[0])
        start = _start_of(spec)
        yaw = np.degrees(start.rotation.as_euler("xyz")[2])
        task = tmp_path / f"pick_{trial}.task"
        task.write_text(PICK_FROM.format(skills=skills, x=start.position[0], y=start.position[1],
                                         z=start.position[2], yaw=yaw))
        report = _plan(task, spec["scene"]["name"])
        picks = [w for w in report.warnings if w.message.startswith("skill pick with tpgmm: ")]
        assert len(picks) == 1 and (picks[0].span.line, picks[0].span.column) == (13, 9), report.warnings
        assert "the path leaves the arm's reach" in picks[0].message
        planned_at = float(picks[0].message.split("reach ")[1].split(" s in")[0])
        assert abs(planned_at - refused_at) < 0.3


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
    from skilldsl.api import compile as compile_task
    from skilldsl.api import load_task
    from skilldsl.planning import plan_task

    for name in ("pour_drink.task", "pour_drink_robust.task"):     # planning never trains: train them here
        for binding in compile_task(load_task(ROOT / "tasks" / name)).skills.values():
            binding.encoder()
    plain = plan_task(load_task(ROOT / "tasks" / "pour_drink.task"), scene="scenario1")
    assert plain.warnings == [] and plain.motions == 3
    robust = plan_task(load_task(ROOT / "tasks" / "pour_drink_robust.task"), scene="scenario1")
    assert robust.warnings == []
    # the dry run takes no recovery (every tag seen, the grasp centred): besides its own motions, the looks from
    # home and the sides and the put-down were planned from where their fallbacks began
    assert robust.motions > plain.motions + 6


def test_check_plan_prints_located_warnings_and_exits_0(skills, tmp_path):
    spec = _table_v_trial(skills, 12)
    start = _start_of(spec)
    task = tmp_path / "pick_12.task"
    task.write_text(PICK_FROM.format(skills=skills, x=start.position[0], y=start.position[1], z=start.position[2],
                                     yaw=float(__import__("numpy").degrees(start.rotation.as_euler("xyz")[2]))))
    scene = spec["scene"]["name"]
    done = subprocess.run([sys.executable, "-m", "skilldsl.cli", "check", "--plan", "--scene", scene, str(task)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert f"{task}:13:9: warning: skill pick with tpgmm: the path leaves the arm's reach" in done.stderr
    assert f"on scene {scene}: " in done.stdout and "warning" in done.stdout
    wrong = subprocess.run([sys.executable, "-m", "skilldsl.cli", "check", "--scene", scene, str(task)],
                           capture_output=True, text=True, timeout=60)
    assert wrong.returncode == 2 and "give --plan too" in wrong.stderr


def test_a_call_whose_goal_the_scene_cannot_give_is_a_warning_and_the_rest_is_planned(tmp_path):
    from skilldsl.skills.folder import Skill

    shutil.copytree(ROOT / "tasks" / "examples", tmp_path / "examples", ignore=shutil.ignore_patterns("models"))
    Skill.load(tmp_path / "examples" / "skills" / "reach").encoder("dmp")
    text = (tmp_path / "examples" / "sequence.task").read_text()
    task = tmp_path / "examples" / "unseen.task"
    text = text.replace("marker box = 2", "marker box = 2\nmarker glass = 9").replace("pose(box)", "pose(glass)")
    task.write_text(text)
    report = _plan(task, None)                 # the examples' own scene: a cup (tag 1) and the box (tag 2)
    (warning,) = report.warnings
    assert warning.message == "skill reach with dmp: cannot start: marker 'glass' not visible"
    assert report.motions == 1                 # home, planned from where its sequence began
