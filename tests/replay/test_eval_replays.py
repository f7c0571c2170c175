"""``skilldsl eval --record-failures / --record-all``: failed episodes keep their recording and replay page,
and the campaign report links to it."""

import json
import re
from pathlib import Path

from skilldsl.cli import main
from skilldsl.replay.episodes import keep_replays, replay_section

ROOT = Path(__file__).resolve().parents[2]
PROBE = f"""task probe
skill reach {{
    path: "{ROOT / 'tasks' / 'examples' / 'skills' / 'reach'}"
    encoder: dmp
}}
tree {{
    sequence memory "probe" {{
        skill reach(goal = pose((0.38, 0.0, 0.42), (180 deg, 0, 90 deg)), duration = 4 s)
    }}
}}
"""


def test_a_failed_episode_is_linked_from_the_report(tmp_path, capsys):
    task = tmp_path / "probe.task"
    task.write_text(PROBE)
    out = tmp_path / "out"
    # a 4 s reach under a 2 s limit: the episode fails at the time limit
    code = main(["eval", str(task), "--encoders", "dmp", "--trials", "1", "--max-time", "2", "--out", str(out),
                 "--no-progress", "--record-failures"])
    assert code == 0, capsys.readouterr().err
    report = (out / "generalisation.md").read_text()
    [link] = re.findall(r"\| 0 \| failure \| [^|]*time limit[^|]* \| \[replay.html\]\(([^)]+)\) \|", report)
    page = out / link
    assert page.is_file() and "<video" in page.read_text()
    [outcome] = json.loads((out / "generalisation.outcomes.json").read_text())["outcomes"]
    assert Path(outcome["replay"]) == page.resolve()
    assert json.loads((page.parent / "recording.json").read_text())["video"]["frames"] == 11  # 2 s at 5 fps


def outcome(index, success, folder, status="ok"):
    folder.mkdir(parents=True)
    return {"index": index, "status": status, "success": success, "reason": "" if success else "dropped it",
            "error": None, "spec": {"options": {"record": str(folder)}}}


def test_only_failures_are_kept_unless_all_are_asked_for(tmp_path):
    outcomes = [outcome(0, True, tmp_path / "a" / "0"), outcome(1, False, tmp_path / "a" / "1")]
    kept = keep_replays(outcomes, only_failures=True)
    assert [o["index"] for o in kept] == [1]
    assert not (tmp_path / "a" / "0").exists() and (tmp_path / "a" / "1").exists()
    # a folder without a recording (the episode never reached the tree) is listed without a link
    assert "| 1 | failure | dropped it | not recorded |" in replay_section(kept, tmp_path / "r.md", True)
    everything = [outcome(0, True, tmp_path / "b" / "0"), outcome(1, False, tmp_path / "b" / "1", "error")]
    assert [o["index"] for o in keep_replays(everything, only_failures=False)] == [0, 1]
    assert "No episode failed." in replay_section([], tmp_path / "r.md", True)


def test_an_episode_of_many_runs_keeps_the_failed_ones(tmp_path):
    folder = tmp_path / "0000"
    runs = [{"label": f"trial {k}", "success": k != 1, "reason": "" if k != 1 else "not inserted",
             "folder": str(folder / f"trial_{k}")} for k in range(3)]
    runs.append({"label": "spiral trial 0", "success": False, "reason": "scripted", "folder": None})
    for run in runs[:3]:
        Path(run["folder"]).mkdir(parents=True)
    learning_run = {"index": 0, "status": "ok", "recordings": runs, "spec": {"options": {"record": str(folder)}}}
    kept = keep_replays([learning_run], only_failures=True)
    assert [run["label"] for run in kept] == ["trial 1", "spiral trial 0"]
    assert sorted(p.name for p in folder.iterdir()) == ["trial_1"]
    section = replay_section(kept, tmp_path / "r.md", True)
    assert "| 0 (trial 1) | failure | not inserted | not recorded |" in section   # no manifest: no page
    assert "| 0 (spiral trial 0) | failure | scripted | not recorded |" in section
    # a learning run whose trials all succeeded leaves no folder behind
    (tmp_path / "b" / "t").mkdir(parents=True)
    done = {"index": 1, "status": "ok", "spec": {"options": {"record": str(tmp_path / "b")}},
            "recordings": [{"label": "t", "success": True, "reason": "", "folder": str(tmp_path / "b" / "t")}]}
    assert keep_replays([done], only_failures=True) == [] and not (tmp_path / "b").exists()
