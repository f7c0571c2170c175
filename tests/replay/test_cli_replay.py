"""The command line of recording and replay: run --record, view, show --status, and their errors."""

import pytest
from conftest import SCENE

from skilldsl.cli import main


@pytest.fixture()
def scene_file(tmp_path):
    import yaml

    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(SCENE))
    return path


def test_run_record_then_view(fixture_task, scene_file, tmp_path, capsys):
    folder = tmp_path / "rec"
    code = main(["run", str(fixture_task), "--robot", "kinematic", "--scene", str(scene_file), "--record", str(folder)])
    assert code == 0
    assert f"recording: {folder}" in capsys.readouterr().out
    assert main(["view", str(folder)]) == 0
    assert (folder / "replay.html").is_file()
    assert main(["view", str(folder / "trace.jsonl"), "-o", str(tmp_path / "page.html")]) == 0
    assert "<html" in (tmp_path / "page.html").read_text()


def test_record_and_trace_together_are_refused(fixture_task, scene_file, tmp_path, capsys):
    code = main(["run", str(fixture_task), "--robot", "kinematic", "--scene", str(scene_file), "--record",
                 str(tmp_path / "rec"), "--trace", str(tmp_path / "t.jsonl")])
    assert code == 2 and "drop --trace" in capsys.readouterr().err
    assert not (tmp_path / "rec").exists() and not (tmp_path / "t.jsonl").exists()


def test_view_errors_name_the_file(tmp_path, capsys):
    assert main(["view", str(tmp_path / "missing")]) == 2
    assert "no such recording folder or trace file" in capsys.readouterr().err
    assert main(["view", str(tmp_path)]) == 2
    assert "holds no recording" in capsys.readouterr().err
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"event": "start", "t": 0}\n{"event": oops}\n')
    assert main(["view", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:2:11: error: not a JSON trace event" in err and "Traceback" not in err
    assert not (tmp_path / "bad.html").exists()


def test_show_status_prints_each_node_final_status_and_message(fixture_task, kinematic_recording, capsys):
    assert main(["show", str(fixture_task), "--status", str(kinematic_recording)]) == 0
    assert capsys.readouterr().out.splitlines() == [
        "main [SUCCESS]",
        "├── set phase [SUCCESS] -- phase = 1",
        "├── look [SUCCESS] -- 1 marker(s) seen",
        "├── wait 0.6 s [SUCCESS] -- until t=0.60 s",
        "├── try [SUCCESS]",
        "│   ├── timeout 0.3 s [FAILURE] -- timed out after 0.3 s",
        "│   │   └── wait 1 s [INVALID] -- until t=1.60 s",
        "│   └── set phase [SUCCESS] -- phase = 2",
        "├── gripper close [SUCCESS] -- done",
        "├── wait 0.4 s [SUCCESS] -- until t=1.80 s",
        "└── set phase [SUCCESS] -- phase = 3",
    ]


def test_show_status_refuses_a_trace_of_another_task(kinematic_recording, tmp_path, capsys):
    other = tmp_path / "other.task"
    other.write_text("task other\ntree {\n    sequence memory \"other\" {\n        wait(1 s)\n    }\n}\n")
    assert main(["show", str(other), "--status", str(kinematic_recording / "trace.jsonl")]) == 2
    assert "recorded from another task" in capsys.readouterr().err
