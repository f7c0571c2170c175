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
    [outcome] = json.loads((out / "generalisation.json").read_text())["outcomes"]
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
