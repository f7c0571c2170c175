"""``skilldsl demos check`` finds what makes a demonstration set teach something else than meant, at its line;
``demos plot`` draws the set."""

from __future__ import annotations

import json

import numpy as np
import pytest
from analytic_demos import make_demos

from skilldsl.cli import main
from skilldsl.demos import Trajectory, save_demo
from skilldsl.demos.checks import Demo, check_demos


def _demo(trajectory: Trajectory, name: str = "demo.csv") -> Demo:
    return Demo(trajectory, name, list(range(2, len(trajectory) + 2)))      # sample i on line i + 2


def _checks(findings) -> list[tuple[str, str, int | None]]:
    return [(f.check, f.severity, f.line) for f in findings]


def test_a_clean_set_has_no_findings():
    assert check_demos([_demo(d, f"d{i}.csv") for i, d in enumerate(make_demos(5))]) == []


def test_gaps_jumps_and_sign_flips_are_found_at_their_sample():
    demo = make_demos(1)[0]
    t = demo.t.copy()
    t[40:] += 0.5                                                      # the recorder stalled after sample 39
    position = demo.position.copy()
    position[100:] += [0.05, 0.0, 0.0]                                 # 5 cm in one 10 ms step
    quaternion = demo.quaternion.copy()
    quaternion[150:] *= -1.0
    found = _checks(check_demos([_demo(Trajectory(t, position, quaternion, demo.gripper))]))
    assert ("gap", "warning", 42) in found and ("jump", "error", 102) in found
    assert ("sign flip", "warning", 152) in found


def test_millimetres_and_a_gripper_that_never_moves_are_found():
    demo = make_demos(1)[0]
    mm = Trajectory(demo.t, demo.position * 1000.0, demo.quaternion, np.ones(len(demo)))
    found = _checks(check_demos([_demo(mm)]))
    farthest = int(np.argmax(np.linalg.norm(mm.position, axis=1)))
    assert ("millimetres", "error", farthest + 2) in found and ("gripper", "warning", None) in found


def test_demonstrations_that_end_differently_are_found():
    demos = make_demos(5)
    opened = Trajectory(demos[2].t, demos[2].position, demos[2].quaternion, np.ones(len(demos[2])))
    found = check_demos([_demo(d, f"demo_{i}.csv") for i, d in enumerate([*demos[:2], opened, *demos[3:]])])
    ends = [f for f in found if f.check == "ends"]
    assert len(ends) == 1 and ends[0].severity == "error" and "ends open in demo_2.csv" in ends[0].message
    far = demos[4]
    moved = Trajectory(far.t, far.position + np.outer(far.phase(), [0.3, 0.0, 0.0]), far.quaternion, far.gripper)
    found = check_demos([_demo(d, f"demo_{i}.csv") for i, d in enumerate([*demos[:4], moved])])
    assert [(f.check, f.severity, f.path) for f in found] == [("ends", "warning", "demo_4.csv")]
    assert 29.0 < float(found[0].message.split("moves ")[1].split(" cm")[0]) < 33.0


def test_the_command_reports_findings_with_their_lines_and_exit_codes(tmp_path, capsys):
    skill = tmp_path / "skill"
    demos = make_demos(3)
    for i, demo in enumerate(demos):
        save_demo(demo, skill / "demos" / f"demo_{i + 1:02d}.csv")
    assert main(["demos", "check", str(skill)]) == 0
    assert "3 demonstrations: 0 errors, 0 warnings" in capsys.readouterr().out
    flipped = Trajectory(demos[0].t, demos[0].position, -demos[0].quaternion * (demos[0].t[:, None] > 1.0)
                         + demos[0].quaternion * (demos[0].t[:, None] <= 1.0), demos[0].gripper)
    save_demo(flipped, skill / "demos" / "demo_01.csv")
    assert main(["demos", "check", str(skill)]) == 0 and main(["demos", "check", str(skill), "--strict"]) == 1
    out = capsys.readouterr().out
    assert f"{skill / 'demos' / 'demo_01.csv'}:103: warning: the quaternion changes sign here" in out
    (skill / "demos" / "demo_02.csv").write_text("t,x,y,z,qx,qy,qz,qw,gripper\n0,0,0,0,0,0,0,1,1\n")
    assert main(["demos", "check", str(skill), "--format", "json"]) == 2
    records = json.loads(capsys.readouterr().out)
    bad = [r for r in records if r["check"] == "format"]
    assert [(r["severity"], r["path"]) for r in bad] == [("error", str(skill / "demos" / "demo_02.csv"))]
    assert "at least 10" in bad[0]["message"]


def test_plot_writes_a_png_and_never_over_a_demonstration(tmp_path, capsys):
    skill = tmp_path / "skill"
    for i, demo in enumerate(make_demos(3)):
        save_demo(demo, skill / "demos" / f"demo_{i + 1:02d}.csv")
    out = tmp_path / "demos.png"
    assert main(["demos", "plot", str(skill), "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    before = (skill / "demos" / "demo_01.csv").read_bytes()
    assert main(["demos", "plot", str(skill), "-o", str(skill / "demos" / "demo_01.csv")]) == 2
    assert (skill / "demos" / "demo_01.csv").read_bytes() == before


@pytest.mark.parametrize("args", [["demos", "check", "no_such_skill"], ["demos", "plot", "no_such", "-o", "x.png"]])
def test_a_missing_skill_is_an_input_error(tmp_path, monkeypatch, capsys, args):
    monkeypatch.chdir(tmp_path)
    assert main(args) == 2 and "skill folder not found" in capsys.readouterr().err
