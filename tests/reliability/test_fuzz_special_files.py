"""The command-line fuzz of test_fuzz.py with one of the inputs replaced by a link to /dev/zero, a FIFO or a
socket: whatever the command, an exit code of 0, 1 or 2 within the example's bounds (no hang, no huge
allocation), never a traceback."""

from __future__ import annotations

import shutil

import pytest
from hostile_helpers import command_folder
from hypothesis import given, settings
from hypothesis import strategies as st
from test_fuzz import EXAMPLES_PER_LOADER, FUZZ, bounded_example, command_lines
from test_special_files import KINDS, make_special

from skilldsl.cli import main

#: the files of the examples folder the commands read
INPUTS = ["sequence.task", "sequence.yaml", "library.task", "scene.yaml", "scenes/default.yaml",
          "skills/reach/skill.yaml", "skills/reach/demos/demo_01.csv", "skills/reach/models/dmp.npz",
          "skills/reach/models/dmp.json"]


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return command_folder(tmp_path_factory.mktemp("special"))


@settings(FUZZ, max_examples=max(1, EXAMPLES_PER_LOADER // 2))
@given(name=st.sampled_from(INPUTS), kind=st.sampled_from(sorted(KINDS)), argv=command_lines())
@bounded_example
def test_fuzz_command_lines_with_a_special_file_among_the_inputs(folder, tmp_path_factory, monkeypatch, capsys,
                                                                 name, kind, argv):
    monkeypatch.chdir(folder)
    path = folder / name
    kept = tmp_path_factory.mktemp("kept") / path.name
    shutil.copy(path, kept)
    make_special(path, kind)
    try:
        try:
            code = main([*argv, "--max-time", "30"] if argv[0] == "run" else argv)
        except SystemExit as exit_:   # argparse's usage errors
            code = exit_.code
    finally:
        if path.is_symlink() or path.exists():
            path.unlink()
        shutil.copy(kept, path)
    err = capsys.readouterr().err
    assert code in (0, 1, 2), (argv, name, kind, err)
    assert "Traceback" not in err
