"""A teacher's staged motion: stages that end at rest, pauses that switch the gripper, the final dwell."""

from __future__ import annotations

import numpy as np
import pytest

from skilldsl.geometry import Pose
from skilldsl.teaching import teacher
from skilldsl.teaching.path import Pause, staged_motion

DOWN = [1.0, 0.0, 0.0, 0.0]
A, B, C = Pose([0.3, 0.0, 0.3], DOWN), Pose([0.4, 0.1, 0.1], DOWN), Pose([0.4, 0.1, 0.2], DOWN)


def test_a_pause_holds_still_and_switches_the_gripper_between_stages():
    plan = staged_motion([[A, B], Pause(1.0, closing=True), [B, C]], [0.5, 0.5], moving_s=4.0, dwell_s=0.5,
                         gripper=1.0, closing=None)
    assert plan.duration == pytest.approx(5.5)                          # 4 s moving + 1 s pause + 0.5 s dwell
    pause = (plan.t >= 2.0) & (plan.t <= 3.0)
    assert np.allclose(plan.position[pause], B.position)                 # still at the first stage's end
    assert plan.gripper[plan.t < 2.0].min() == 1.0 and plan.gripper[plan.t >= 2.6].max() == 0.0
    assert np.allclose(plan.position[-1], C.position) and plan.gripper[-1] == 0.0   # closed while lifting
    # the recorder leaves a switch while the arm moves on to the trajectory's gripper channel ...
    assert teacher._switch_time(plan) is None
    # ... and commands the gripper itself for a switch in the final dwell, where the arm rests
    last = staged_motion([[A, B]], [1.0], moving_s=4.0, dwell_s=1.0, gripper=1.0, closing=True)
    first_away = last.t[np.argmax(last.gripper < 1.0 - 1e-3)]
    assert teacher._switch_time(last) == first_away and first_away > 4.0


def test_a_teaching_file_may_pause_in_its_path_but_not_start_with_a_pause(tmp_path):
    from skilldsl.errors import UserError
    from skilldsl.teaching.file import PauseStage, load_teaching

    text = """scene: random
demonstration:
  duration: 6 s
  path:
    - {through: [start, "start.offset_world(0, 0, -5 cm)"]}
    - {pause: 1 s, gripper: close}
    - {through: [tcp(), "start"]}
"""
    path = tmp_path / "teaching.yaml"
    path.write_text(text)
    assert isinstance(load_teaching(path).stages[1], PauseStage)
    path.write_text(text.replace("    - {through: [start, \"start.offset_world(0, 0, -5 cm)\"]}\n", ""))
    with pytest.raises(UserError, match="starts with a stage, not a pause"):
        load_teaching(path)
