"""``skilldsl demos generate``: the simulated teacher's demonstrations, recorded at 50 Hz."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from skilldsl.demos import load_demos


def _generate(*args, cwd):
    return subprocess.run([sys.executable, "-m", "skilldsl.cli", "demos", "generate", *args],
                          capture_output=True, text=True, timeout=120, cwd=cwd)


def test_generate_writes_valid_50_hz_demonstrations_deterministically(tmp_path):
    runs = [_generate("pour", "--count", "1", "--seed", "4", "--out", str(tmp_path / name), *options, cwd=tmp_path)
            for name, options in (("a", ()), ("b", ("--json",)))]
    assert all(r.returncode == 0 for r in runs), runs[0].stderr
    (a,), (b,) = load_demos(tmp_path / "a"), load_demos(tmp_path / "b")
    (record,) = json.loads(runs[1].stdout)
    assert record["path"] == str(tmp_path / "b" / "demo_01.csv") and record["samples"] == len(b.t)
    assert record["duration"] == b.duration and record["attempts"] >= 1
    assert np.array_equal(a.position, b.position) and np.array_equal(a.quaternion, b.quaternion)
    assert np.allclose(np.diff(a.t), 0.02)
    assert 8.0 <= a.duration <= 17.0
    # POUR holds the container closed throughout and ends tilted ~115 deg from pointing down
    assert np.all(a.gripper == 0.0)
    tilt = np.degrees((a.start.rotation.inv() * a.goal.rotation).magnitude())
    assert 105.0 < tilt < 125.0


def test_unknown_skill_is_an_input_error(tmp_path):
    done = _generate("juggle", "--out", str(tmp_path), cwd=tmp_path)
    assert done.returncode == 2 and "juggle" in done.stderr and "Traceback" not in done.stderr


def test_regenerating_replaces_earlier_demonstrations_and_keeps_other_files(tmp_path):
    out = tmp_path / "demos"
    out.mkdir()
    (out / "demo_01.csv").write_text("stale\n")
    (out / "demo_07.csv").write_text("stale, beyond the new count\n")
    (out / "mine.csv").write_text("a user's own file\n")
    done = _generate("pour", "--count", "1", "--seed", "4", "--out", str(out), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in out.iterdir()) == ["demo_01.csv", "mine.csv"]
    assert (out / "mine.csv").read_text() == "a user's own file\n"
    assert (out / "demo_01.csv").read_text().startswith("t,x,y,z")
    assert "mine.csv is not a demonstration this command writes" in done.stderr
