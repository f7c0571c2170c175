"""`skilldsl completion bash|zsh`: the generated script completes in a real bash."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from skilldsl.cli import main
from skilldsl.encoders import available_encoders

COMPLETE = """
source "$1"
shift
COMP_WORDS=("$@"); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); COMPREPLY=()
_skilldsl
printf '%s\\n' "${COMPREPLY[@]}"
"""


@pytest.fixture
def script(tmp_path, capsys) -> Path:
    assert main(["completion", "bash"]) == 0
    path = tmp_path / "skilldsl.bash"
    path.write_text(capsys.readouterr().out)
    return path


@pytest.fixture
def project(tmp_path) -> Path:
    root = tmp_path / "project"
    for name in ("tasks/pour.task", "tasks/pour.yaml", "tasks/init.csv", "skills/pick/skill.yaml",
                 "skills/place/skill.yaml"):
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text("")
    return root


def complete(script: Path, cwd: Path, *words: str) -> list[str]:
    bash = shutil.which("bash")
    if bash is None:
        pytest.skip("bash is not installed")
    result = subprocess.run([bash, "-c", COMPLETE, "complete", str(script), "skilldsl", *words], cwd=cwd,
                            capture_output=True, text=True, timeout=30)
    assert result.returncode == 0, result.stderr
    return sorted(line for line in result.stdout.splitlines() if line)


def test_subcommands_options_and_choices(script, project):
    assert complete(script, project, "ch") == ["check"]
    assert complete(script, project, "-v", "r") == ["reproduce", "run"]
    assert complete(script, project, "run", "--robot", "") == ["kinematic", "pybullet", "xarm"]
    assert complete(script, project, "show", "x.task", "--format", "") == ["ascii", "dot", "png", "unicode"]
    assert "--max-time" in complete(script, project, "run", "--m")
    assert complete(script, project, "completion", "") == ["bash", "zsh"]


def test_encoder_names_task_files_and_skill_folders(script, project):
    assert complete(script, project, "train", "skills/pick", "--encoder", "") == sorted([*available_encoders(), "all"])
    assert complete(script, project, "check", "tasks/") == ["tasks/pour.task", "tasks/pour.yaml"]
    assert complete(script, project, "train", "skills/p") == ["skills/pick", "skills/place"]


def test_zsh_script_loads_the_bash_completion_through_bashcompinit(capsys):
    assert main(["completion", "bash"]) == 0
    bash = capsys.readouterr().out
    assert main(["completion", "zsh"]) == 0
    zsh = capsys.readouterr().out
    assert "bashcompinit" in zsh.split(bash)[0] and zsh.endswith(bash)
    if shutil.which("zsh"):
        result = subprocess.run(["zsh", "-c", f"{zsh}\ncomplete -p skilldsl"], capture_output=True, text=True,
                                timeout=30)
        assert "_skilldsl" in result.stdout, result.stderr
