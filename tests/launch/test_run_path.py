"""The one run path's steps, each checked where it is cheap: the experiments' scenes are what their plugins
write, an episode is bound and its scene resolved before any robot exists, and the robot kinds are one table a
new kind joins."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

from skilldsl import api
from skilldsl.cli import main
from skilldsl.errors import UserError
from skilldsl.launch.robots import ROBOT_KINDS, RobotKind, register_robot_kind
from skilldsl.launch.run import Episode, prepare
from skilldsl.scenes.file import load_scene_file

TASKS = Path(__file__).resolve().parents[2] / "tasks"


def _close(a, b, where="") -> list[str]:
    """Where the plain data ``a`` and ``b`` differ (numbers within 1e-9)."""
    if isinstance(a, dict) and isinstance(b, dict):
        keys = set(a) | set(b)
        return [d for k in sorted(keys, key=str) for d in _close(a.get(k), b.get(k), f"{where}.{k}")]
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)) and len(a) == len(b):
        return [d for i, (x, y) in enumerate(zip(a, b, strict=True)) for d in _close(x, y, f"{where}[{i}]")]
    if isinstance(a, float | int) and isinstance(b, float | int) and not isinstance(a, bool):
        return [] if math.isclose(a, b, abs_tol=1e-9) else [f"{where}: {a} != {b}"]
    return [] if a == b else [f"{where}: {a!r} != {b!r}"]


def test_the_shipped_experiment_scenes_are_the_ones_their_plugins_write():
    from skilldsl.assembly.scene import peg_ring_scene
    from skilldsl.wiping.plan import WipePlan
    from skilldsl.wiping.scene import wiping_scene

    written = {"wipe_table": wiping_scene(WipePlan((0.32, -0.08), (0.52, -0.08), 3, 0.08)),
               "peg_ring": peg_ring_scene()}
    for name, scene in written.items():
        shipped = load_scene_file(TASKS / "scenes" / f"{name}.yaml")
        assert _close(_bound(shipped).to_dict(), _bound(scene).to_dict()) == [], name


def _bound(scene):
    """``scene`` with its scorer's options completed with their defaults."""
    from skilldsl.scenes.components import bind_options, scorer_declaration

    options = bind_options(scorer_declaration(scene.scorer.kind), scene.scorer.options)
    return dataclasses.replace(scene, scorer=dataclasses.replace(scene.scorer, options=options))


@pytest.mark.parametrize("task, scene, scorer", [("wipe_table.task", "wipe_table", "parts_in_zone"),
                                                 ("wipe_table.yaml", "wipe_table", "parts_in_zone"),
                                                 ("peg_ring.task", "peg_ring", "peg_in_ring"),
                                                 ("pour_drink.task", "scenario1", None)])
def test_a_task_runs_in_its_default_scene_with_its_scorer_before_any_robot_exists(task, scene, scorer):
    run = prepare(Episode(TASKS / task))
    assert run.scene.name == scene and (run.scorer.kind if run.scorer else None) == scorer
    assert run._robot is None                      # nothing built yet: the run is bound and checked first
    assert prepare(Episode(TASKS / task, robot="kinematic")).scorer is None      # a dry run is not scored


def test_the_robot_file_gives_its_defaults_and_an_override_wins():
    wipe = TASKS / "wipe_table.task"
    assert prepare(Episode(wipe, arm="panda")).compiled.params["reach_time"] > 1.0
    assert prepare(Episode(wipe, arm="panda", params=["reach_time=0.9"])).compiled.params["reach_time"] == 0.9
    assert prepare(Episode(wipe, robot="kinematic")).compiled.params["reach_time"] == 1.0    # no robot file
    with pytest.raises(UserError, match="rows"):
        prepare(Episode(wipe, params={"rows": "many"}))


def test_a_scene_s_scorer_can_be_replaced_and_a_bad_one_fails_before_the_robot():
    run = prepare(Episode(TASKS / "pour_drink.task", scorer="pick_place_pour"))
    assert run.scorer.kind == "pick_place_pour"
    with pytest.raises(UserError, match="unknown scorer 'nothing'"):
        prepare(Episode(TASKS / "pour_drink.task", scorer="nothing"))
    with pytest.raises(UserError, match="not an option of scorer 'pick_place_pour'"):
        prepare(Episode(TASKS / "pour_drink.task", scorer={"kind": "pick_place_pour", "cup": "x"}))


@pytest.fixture
def scripted_kind():
    """A robot kind of a test's own: the kinematic robot under another name."""
    kinematic = ROBOT_KINDS["kinematic"]
    kind = register_robot_kind(dataclasses.replace(kinematic, name="scripted", description="a test's robot"))
    yield kind
    del ROBOT_KINDS["scripted"]


def test_a_new_robot_kind_is_one_registration_for_the_api_and_the_command_line(scripted_kind, capsys):
    assert isinstance(scripted_kind, RobotKind)
    result = api.run_task(TASKS / "examples" / "sequence.task", robot="scripted", max_time=1.0)
    assert result.ticks > 1
    assert main(["run", str(TASKS / "examples" / "sequence.task"), "--robot", "scripted", "--max-time", "1"]) == 1
    assert "on the scripted robot in scene examples" in capsys.readouterr().out
    assert main(["run", str(TASKS / "examples" / "sequence.task"), "--robot", "nothing"]) == 2
