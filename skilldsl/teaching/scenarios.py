"""The shipped skills' teaching: PICK, PLACE, PLACE_RELEASE and POUR, each demonstrated from the teaching file
in its skill folder (``skills/<skill>/teaching.yaml``, docs/teaching.md) by :mod:`skilldsl.teaching.demonstrator`.

The skills' start and goal poses, which the task files express relative to the ArUco tags (and the teaching
files relative to the objects, where the teacher knows them to be):

* PICK: from around the home pose (the observation pose) to :data:`GRASP_IN_CONTAINER`, the TCP on the
  container's axis 5.5 cm above its bottom, pointing down, fingers closing across the container's y axis
  (away from the tag tab on its -x side); the gripper closes at the end.
* PLACE (PLACE_TO_ALIGN in POUR_DRINK): holding the container from the grasp, lift, carry and lower it to
  :func:`align_pose`: the TCP :data:`ALIGN_ABOVE_BOX` from the box's bottom centre along the base axes
  (the TCP 22 cm above the table, the container upright with its bottom 10 cm above the rim, 5 cm off the
  centre towards +y), pointing down with its x axis along the base x axis, without letting go.
* PLACE_RELEASE (the study's PLACE, Table V): holding the container from the grasp, lift, carry and lower it
  to :func:`release_pose` on the table beside the box and let go: the TCP :data:`RELEASE_BESIDE_BOX_M` from
  the box's bottom centre along the base y axis, on the side of the box towards the table's centre line,
  at the height that puts the container's bottom :data:`RELEASE_DROP_M` above the table, pointing down.
* POUR: from the aligned pose, tilt the container about the base x axis by about :data:`POUR_TILT_DEG`
  (rim towards -y, over the box centre: the xArm's comfortable pouring direction, whatever the box's yaw),
  and hold it there.

The numbers here are the ones the teaching files write; tests check the two agree.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from skilldsl.geometry import Pose
from skilldsl.teaching import TEACHING_FILE
from skilldsl.teaching.demonstrator import Demonstration, DemonstrationFailed
from skilldsl.teaching.demonstrator import demonstrate as demonstrate_teaching
from skilldsl.teaching.demonstrator import teaching_scene as scene_of_teaching
from skilldsl.teaching.file import Teaching, load_teaching

__all__ = ["Demonstration", "DemonstrationFailed", "demonstrate", "shipped_teaching", "teaching_scene"]

#: TCP pointing down (z along -z of the base), x along the base x axis.
DOWN = np.array([1.0, 0.0, 0.0, 0.0])
#: TCP at the grasp, in the container frame (bottom centre, z up) [m].
GRASP_IN_CONTAINER = Pose([0.0, 0.0, 0.055], DOWN)
#: TCP holding the container aligned for pouring: offset [m] from the box's bottom centre, base axes.
ALIGN_ABOVE_BOX = np.array([0.0, 0.05, 0.22])
#: Tilt [deg] of the pour about the base x axis; the teacher varies it by +-POUR_TILT_SPREAD.
POUR_TILT_DEG = 115.0
POUR_TILT_SPREAD_DEG = 6.0
#: Where PLACE_RELEASE puts the container: beside the box [m] along the base y axis, and its bottom this high
#: [m] above the table when the gripper opens (it drops the rest)
RELEASE_BESIDE_BOX_M = 0.20
RELEASE_DROP_M = 0.005
SKILLS = ("pick", "place", "pour", "place_release")
#: demonstrations per skill in the comparative study (PLACE_RELEASE is its PLACE: 5)
STUDY_COUNTS = {"pick": 9, "place": 5, "pour": 6, "place_release": 5}


def align_pose(box: Pose) -> Pose:
    """TCP holding the container aligned for pouring into the box standing at ``box`` (base frame)."""
    return Pose(box.position + ALIGN_ABOVE_BOX, DOWN)


def release_pose(box: Pose) -> Pose:
    """TCP releasing the container on the table beside the box standing at ``box`` (base frame): on the box's
    side towards y = 0, so that the spot stays on the reachable table wherever the box is."""
    side = -1.0 if box.position[1] > 0 else 1.0
    height = GRASP_IN_CONTAINER.position[2] + RELEASE_DROP_M
    return Pose(box.position + [0.0, side * RELEASE_BESIDE_BOX_M, height], DOWN)


def pour_pose(box: Pose, tilt_deg: float = POUR_TILT_DEG) -> Pose:
    """TCP at the end of the pour: the aligned pose tilted ``tilt_deg`` about the base x axis."""
    return align_pose(box).rotated([1.0, 0.0, 0.0], np.radians(tilt_deg), frame="world")


def shipped_teaching(skill: str) -> Teaching:
    """The teaching file of shipped skill ``skill`` (ValueError for a skill without one)."""
    from skilldsl.shipped import SKILLS as SHIPPED_SKILLS

    path = Path(SHIPPED_SKILLS) / skill / TEACHING_FILE
    if skill not in SKILLS or not path.is_file():
        raise ValueError(f"no teaching file for skill {skill!r} (shipped: {', '.join(SKILLS)})")
    return load_teaching(path)


def teaching_scene(skill: str, seed: int, index: int, attempt: int = 0, particles: int | None = None):
    """The random POUR_DRINK scene of demonstration ``index`` (attempt ``attempt``) of shipped ``skill``."""
    return scene_of_teaching(shipped_teaching(skill), seed, index, attempt, particles)


def demonstrate(skill: str, seed: int = 0, index: int = 0, max_attempts: int | None = None,
                particles: int | None = None, arm=None) -> Demonstration:
    """Demonstration ``index`` of shipped ``skill`` (pick, place, pour or place_release) by the teacher of
    ``seed``, from the skill's teaching file (see :func:`skilldsl.teaching.demonstrator.demonstrate`)."""
    teaching = shipped_teaching(skill)
    if max_attempts is not None:
        import dataclasses

        teaching = dataclasses.replace(teaching, attempts=max_attempts)
    return demonstrate_teaching(teaching, seed, index, particles, arm)
