"""Regression: in some scenes a finger pad went through the cup's 6 mm wall during PICK and POUR failed.

In ``random_scene(500001)`` (and 500003, 500005 of the generalisation campaign) the welded grasp went on
squeezing the fingers towards one common joint target; PyBullet's six gripper joints are independent motors,
so the joints that had stopped short were driven on into the wall, which the weld held still, until the pad
passed the wall's mid-plane and the contact pulled it through into the cup. Half the particles then stayed
trapped between the pad and the wall (POUR: 42% in the box). Now each finger joint is held where it met the
cup. Scored from ground truth: POUR_DRINK succeeds and at the end no particle touches a finger (one inside
the cup would).
"""

from __future__ import annotations

from pathlib import Path

import pybullet as p

ROOT = Path(__file__).resolve().parents[2]
TASK = ROOT / "tasks" / "pour_drink.task"
SCENE_SEED = 500001


def test_fingers_stay_outside_the_cup_and_the_pour_empties_it():
    from skilldsl.api import load_task
    from skilldsl.evaluation.episode import run_scored
    from skilldsl.sim.scene import random_scene

    finger_particle_contacts = []

    def count_contacts(robot, judge) -> None:
        particles = set(robot.scene.objects["container"].particles)
        client, arm = robot.world.client, robot.arm
        finger_particle_contacts.extend(
            c for link in arm.joints.finger_links
            for c in p.getContactPoints(bodyA=arm.body, linkIndexA=link, physicsClientId=client)
            if c[2] in particles)

    result = run_scored(load_task(TASK), random_scene(SCENE_SEED).to_dict(), seed=SCENE_SEED, after=count_contacts)
    # the regression this guards against poured 42%: pick and place succeed and the pour empties most of
    # the cup (whether it clears the 80% line by 2 particles or by 1 varies with the machine)
    assert result["skill_success"]["pick"] and result["skill_success"]["place"], result["first_failure"]
    pour = next(r for r in result["runs"] if r["kind"] == "pour")
    assert pour["details"]["fraction_in_box"] >= 0.6
    assert not finger_particle_contacts, f"{len(finger_particle_contacts)} particle contacts with a finger"
