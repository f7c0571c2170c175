"""``skilldsl check --plan``: the motions the simulated cell refuses, or that collide, are found before any
motion, at the call that sends them.

* a PICK sent beyond the arm's reach: the cell refuses it ("unreachable pose") before the arm moves, and the
  plan warns of it at the PICK call, at the same time into the motion and at the same TCP;
* rdmp's PLACE on dev scene random5: the plan warns that the carried container hits the box, and in the cell
  the wrist feels it there;
* Table V's releasing PLACE with rdmp, a trial the test campaign refuses as leaving the workspace: the plan
  warns of it at the PLACE, at the same time;
* a shape scaled out of reach (rdmp's ``shape_scale``, as its rotated and scaled transfers were): a warning;
* the shipped tasks plan clean on the study's scenario 1, and an unreached recovery branch is planned too.

(tests/planning/test_nearby_calls.py: the motions from the starts tracking may leave and to the goals
perception may see.)
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: dmp's PICK from the arm's home to a goal near the far edge of the workspace box: the demonstrated path rises
#: first, beyond what the arm can reach there
TOO_FAR = """\
task pick_too_far
marker drink = 1

skill pick {{
    path: "{skills}/pick"
    encoder: dmp
}}

tree {{
    skill pick(goal = pose((0.74, 0.05, 0.30), (180 deg, 0 deg, 90 deg)))
}}
"""


@pytest.fixture(scope="module")
def skills(tmp_path_factory) -> Path:
    """The shipped PICK, PLACE and POUR folders (settings and demonstrations) with their rdmp models and
    PICK's dmp."""
    folder = tmp_path_factory.mktemp("skills")
    for name in ("pick", "place", "pour"):
        shutil.copytree(ROOT / "skills" / name, folder / name, ignore=shutil.ignore_patterns("models"))
    from skilldsl.skills.folder import Skill

    Skill.load(folder / "pick").encoder("dmp")        # trained once here: planning never trains
    for name in ("pick", "place", "pour"):
        Skill.load(folder / name).encoder("rdmp")
    return folder


def _plan(task_file: Path, scene: str):
    from skilldsl.api import load_task
    from skilldsl.planning import plan_task

    return plan_task(load_task(task_file), scene=scene)


def _refusal(message: str) -> tuple[float, list[float]]:
    """(time [s], TCP [m]) of a refusal or a warning: "... at t=0.60 s (TCP [0.4, 0.0, 0.5] m) ..." or
    "... 0.6 s in (TCP [...] m ...)"."""
    found = re.search(r"(?:t=)?([0-9.]+) s(?: in)? \(TCP \[([-0-9., ]+)\] m", message)
    assert found, message
    return float(found.group(1)), [float(v) for v in found.group(2).split(",")]


def test_a_pick_the_cell_refuses_as_out_of_reach_is_warned_of_first_at_the_same_time(skills, tmp_path):
    from skilldsl.api import run_task

    task = tmp_path / "too_far.task"
    task.write_text(TOO_FAR.format(skills=skills))
    (pick,) = run_task(task, robot="pybullet", scene="scenario1", max_time=30).skills()
    assert pick.status == "FAILURE" and pick.message.startswith("refused: unreachable pose at t="), pick.message
    refused_at, refused_tcp = _refusal(pick.message)
    (warning,) = _plan(task, "scenario1").warnings
    assert (warning.span.line, warning.span.column) == (10, 5)
    assert warning.message.startswith("skill pick with dmp: the path leaves the arm's reach")
    planned_at, planned_tcp = _refusal(warning.message)
    assert abs(planned_at - refused_at) < 0.3
    assert max(abs(a - b) for a, b in zip(planned_tcp, refused_tcp, strict=True)) < 0.01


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
    """rdmp's PLACE from the arm's home to above the box: as demonstrated it plans clean, its shape six times as
    high leaves the arm's reach."""
    def place_from_home(shape: str) -> Path:
        text = (ROOT / "tasks" / "pour_drink.task").read_text().replace('"../skills', f'"{skills}')
        text = text.replace("encoder: gmr\n}\n\nskill pour", "encoder: rdmp\n}\n\nskill pour", 1)
        tree = text.index("tree {")
        text = text[:tree] + ("tree {\n    skill place(goal = pose(pose(drop_box).offset(box_centre)"
                              f".offset_world(align_above).position, down){shape})\n}}\n")
        task = tmp_path / f"place{len(shape)}.task"
        task.write_text(text)
        return task

    assert _plan(place_from_home(""), "scenario1").warnings == []
    messages = [w.message for w in _plan(place_from_home(", shape_scale = [1, 6]"), "scenario1").warnings]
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
    task = tmp_path / "too_far.task"
    task.write_text(TOO_FAR.format(skills=skills))
    done = subprocess.run([sys.executable, "-m", "skilldsl.cli", "check", "--plan", "--scene", "scenario1", str(task)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert f"{task}:10:5: warning: skill pick with dmp: the path leaves the arm's reach" in done.stderr
    assert "on scene scenario1: " in done.stdout and "warning" in done.stdout
    wrong = subprocess.run([sys.executable, "-m", "skilldsl.cli", "check", "--scene", "scenario1", str(task)],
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


def test_a_releasing_place_the_campaign_refuses_is_warned_of_at_its_call():
    """Table V's releasing PLACE with rdmp, test trial 8 (one of its seven refusals): the campaign's episode is
    refused as leaving the workspace, and the plan of the same trial (its PICK, then the PLACE) warns of it at
    the PLACE, at the same time into the motion."""
    from skilldsl.evaluation import Settings, Target, campaigns, load_builtin_campaigns
    from skilldsl.evaluation.generalisation import trial_task
    from skilldsl.planning import plan_task

    load_builtin_campaigns()
    target = Target(str(ROOT / "tasks" / "pick_place.task"), skill="place_release",
                    skill_folder=str(ROOT / "skills" / "place_release"))
    spec = campaigns()["generalisation"].build(target, Settings(("rdmp",), trials=9, seed=0, split="test"))[8]
    spec = spec.to_dict()
    outcome = campaigns()["generalisation"].episode(spec)
    assert outcome["reason"].startswith("place_release failure: refused: the trajectory leaves the workspace at t=")
    refused_at = float(outcome["reason"].split("t=")[1].split(" s")[0])
    (warning,) = plan_task(trial_task(spec), scene=spec["scene"]).warnings
    assert warning.message.startswith("skill place_release with rdmp: the path leaves the workspace")
    planned_at = float(warning.message.split("workspace ")[1].split(" s in")[0])
    assert abs(planned_at - refused_at) < 0.3
