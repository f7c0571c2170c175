"""Outputs never overwrite inputs, are checked before any work (or motion) starts, and are written
atomically; traces are strict JSON."""

from __future__ import annotations

import json
import os

import pytest
from hostile_helpers import cli, example_copy, snapshot

from skilldsl.errors import UserError
from skilldsl.files.outputs import AtomicFile, check_output, write_atomic

RUN = ("run", "sequence.task", "--robot", "kinematic", "--scene", "scene.yaml")


@pytest.fixture
def examples(tmp_path, monkeypatch):
    folder = example_copy(tmp_path)
    monkeypatch.chdir(folder)
    return folder


@pytest.mark.parametrize("argv", [
    ("run", "sequence.task", "--robot", "kinematic", "--scene", "scene.yaml", "--trace", "sequence.task"),
    ("run", "sequence.task", "--robot", "kinematic", "--scene", "scene.yaml", "--trace", "scene.yaml"),
    ("run", "sequence.task", "--robot", "kinematic", "--scene", "scene.yaml", "--trace",
     "skills/reach/demos/demo_01.csv"),
    ("run", "library_user.task", "--robot", "kinematic", "--trace", "library.task"),
    ("fmt", "sequence.task", "--to", "yaml", "-o", "sequence.task"),
    ("fmt", "sequence.task", "-o", "./sub/../sequence.task"),
    ("show", "sequence.task", "--format", "dot", "-o", "sequence.task"),
    ("reproduce", "skills/reach", "--plot", "skills/reach/demos/demo_01.csv"),
    ("reproduce", "skills/reach", "--plot", "skills/reach/skill.yaml"),
])
def test_an_output_that_is_an_input_is_refused_and_nothing_is_written(examples, capsys, argv):
    (examples / "sub").mkdir()
    (examples / "library_user.task").write_text('task user\ninclude "library.task"\ntree { wait(1 s) }\n')
    before = snapshot(examples)
    outcome = cli(capsys, *argv)
    assert outcome.code == 2
    assert "output is one of the inputs" in outcome.err
    assert snapshot(examples) == before


def test_an_output_linked_to_an_input_is_refused(examples, capsys):
    (examples / "link.dot").symlink_to(examples / "sequence.task")
    before = (examples / "sequence.task").read_bytes()
    assert cli(capsys, "show", "sequence.task", "--format", "dot", "-o", "link.dot").code == 2
    assert (examples / "sequence.task").read_bytes() == before


@pytest.mark.parametrize("trace", ["/dev/full", "sequence.task/t.jsonl", "."],
                         ids=["device", "folder-is-a-file", "directory"])
def test_an_unwritable_trace_fails_before_the_robot_moves(examples, capsys, trace):
    outcome = cli(capsys, *RUN, "--trace", trace)
    assert outcome.code == 2
    assert "on the kinematic robot" not in outcome.out  # refused before the run started
    assert "reach" not in outcome.out


def test_a_fifo_output_is_refused_without_blocking(examples, capsys):
    os.mkfifo(examples / "pipe.jsonl")
    outcome = cli(capsys, *RUN, "--trace", "pipe.jsonl")
    assert outcome.code == 2 and "not a regular file" in outcome.err


def test_dev_null_is_an_accepted_trace(examples, capsys):
    assert cli(capsys, *RUN, "--trace", os.devnull).code == 0
    assert os.path.exists(os.devnull) and not os.path.isfile(os.devnull)


def test_an_output_symlink_is_replaced_not_written_through(examples, capsys):
    victim = examples.parent / "victim.txt"
    victim.write_text("precious")
    (examples / "out.task").symlink_to(victim)
    assert cli(capsys, "fmt", "sequence.yaml", "--to", "task", "-o", "out.task").code == 0
    assert victim.read_text() == "precious"
    assert not (examples / "out.task").is_symlink()
    assert "\ntask sequence_example\n" in (examples / "out.task").read_text()  # after the file's header comment


def test_atomic_file_leaves_the_old_content_when_writing_fails(tmp_path):
    target = tmp_path / "model.npz"
    target.write_bytes(b"old")
    with pytest.raises(RuntimeError), AtomicFile(target) as handle:
        handle.write(b"half")
        raise RuntimeError("disk gone")
    assert target.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["model.npz"]  # no temporary file left behind
    write_atomic(target, b"new")
    assert target.read_bytes() == b"new" and os.listdir(tmp_path) == ["model.npz"]


def test_check_output_refuses_a_directory_and_a_missing_folder(tmp_path):
    with pytest.raises(UserError, match="is a directory"):
        check_output(tmp_path)
    with pytest.raises(UserError, match="does not exist"):
        check_output(tmp_path / "nope" / "x.png")
    assert check_output(tmp_path / "made" / "x.jsonl", make_parents=True).parent.is_dir()


def test_reproduce_plot_into_a_missing_folder_is_refused_before_reproducing(examples, capsys):
    outcome = cli(capsys, "reproduce", "skills/reach", "--plot", "nope/plot.png")
    assert outcome.code == 2 and "does not exist" in outcome.err
    assert outcome.out == ""  # refused before the table was computed


def _strict(text: str):
    def refuse(constant):
        raise ValueError(f"not strict JSON: {constant}")
    return json.loads(text, parse_constant=refuse)


def test_trace_of_non_finite_values_is_strict_json(examples, capsys):
    task = (examples / "sequence.task").read_text().replace(
        "gripper open", "set bb.v = (1e308 * 10, -1e308 * 10, 0)\n        set bb.s = 1e308 * 10\n        gripper open")
    (examples / "inf.task").write_text(task)
    assert cli(capsys, "run", "inf.task", "--robot", "kinematic", "--scene", "scene.yaml",
               "--trace", "t.jsonl").code == 0
    events = [_strict(line) for line in (examples / "t.jsonl").read_text().splitlines()]
    values = {e["key"]: e["value"] for e in events if e["event"] == "blackboard"}
    assert values["/v"] == ["inf", "-inf", 0.0]
    assert values["/s"] == "inf"


@pytest.mark.parametrize("write", ["bls_data", "eval_json"])
def test_bls_data_and_eval_reports_are_written_atomically_never_through_a_link(tmp_path, write):
    import numpy as np

    from skilldsl.evaluation.report import write_json
    from skilldsl.nodes.bls import load_policy_data, save_policy_data

    elsewhere = tmp_path / "elsewhere.txt"
    elsewhere.write_text("not yours")
    path = tmp_path / "out" / ("data.csv" if write == "bls_data" else "report.json")
    path.parent.mkdir()
    path.symlink_to(elsewhere)
    if write == "bls_data":
        save_policy_data(path, np.array([[1.0, 2.0]]), np.array([[0.5]]), ["dx"])
        X, Y = load_policy_data(path, ["dx"])
        assert X.tolist() == [[1.0, 2.0]] and Y.tolist() == [[0.5]]
    else:
        write_json(path, {"a": 1})
        assert json.loads(path.read_text()) == {"a": 1}
    assert not path.is_symlink() and elsewhere.read_text() == "not yours"
    assert sorted(p.name for p in path.parent.iterdir()) == [path.name]  # no temporary left
