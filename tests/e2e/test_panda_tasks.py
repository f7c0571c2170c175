"""The shipped tasks on the Franka Panda, unchanged, with the skill models taught on the xArm6 (issue 13):
POUR_DRINK scored from ground truth on a study scenario, POUR_DRINK_ROBUST, table wiping and the peg-in-ring
through ``skilldsl run ... --arm panda``. One short episode each (about 2 minutes in all on one core)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TASKS = ROOT / "tasks"


def _run(*arguments: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "skilldsl.cli", "run", *arguments, "--arm", "panda"],
                          capture_output=True, text=True, timeout=300, cwd=ROOT)


def test_pour_drink_on_the_panda_is_scored_a_success_from_ground_truth():
    from skilldsl.api import load_task
    from skilldsl.evaluation.episode import run_scored
    from skilldsl.sim.scene import study_scenarios

    result = run_scored(load_task(TASKS / "pour_drink.task"), study_scenarios()[1].to_dict(), seed=1, arm="panda")
    assert result["tree_status"] == "SUCCESS", result["tree_reason"]
    assert result["skill_success"] == {"pick": True, "place": True, "pour": True}, result["first_failure"]
    pour = next(r for r in result["runs"] if r["kind"] == "pour")
    assert pour["details"]["fraction_in_box"] >= 0.8
    assert result["collisions"] == 0


def test_pour_drink_robust_runs_on_the_panda():
    done = _run(str(TASKS / "pour_drink_robust.task"), "--robot", "pybullet",
                "--scene", str(TASKS / "scenes" / "scenario3.yaml"))
    assert done.returncode == 0, done.stdout + done.stderr
    assert "task pour_drink_robust: SUCCESS" in done.stdout


def test_wipe_table_runs_in_its_cell_on_the_panda():
    from skilldsl.wiping.episode import EpisodeSpec, run_episode

    result = run_episode(EpisodeSpec("panda", rows=1, parts=4, seed=2, arm="panda"), TASKS / "wipe_table.task")
    assert result.success, result.reason
    assert result.parts_in_zone == 4 and result.force_rms_error < 2.0


def test_peg_ring_runs_in_its_cell_on_the_panda():
    done = _run(str(TASKS / "peg_ring.task"))
    assert done.returncode == 0, done.stdout + done.stderr
    assert "scored by peg_in_ring: SUCCESS" in done.stdout
