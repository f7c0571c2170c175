"""The wheel runs on its own: built from a copy of the sources, installed into a fresh venv, `skilldsl init`
writes a project whose tasks check and compile.

The venv has no pip and no packages of its own; its dependencies (numpy, lark, ...) come from this
interpreter's site-packages through a .pth file, which adds that folder to sys.path without running its
own .pth files, so the editable install of the checkout is not visible there: only the wheel's skilldsl is.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import venv
from pathlib import Path

import pytest
from build_options import isolation_options

ROOT = Path(__file__).resolve().parents[2]
NOT_SOURCES = shutil.ignore_patterns(".git", ".venv*", "build", "dist", "*.egg-info", "__pycache__", "models",
                                     ".pytest_cache", ".ruff_cache", ".hypothesis", "out", "eval", "docs")


def run(argv, cwd, env=None, timeout=300) -> subprocess.CompletedProcess:
    result = subprocess.run([str(a) for a in argv], cwd=cwd, env=env, capture_output=True, text=True,
                            timeout=timeout)
    assert result.returncode == 0, f"{argv}: {result.stdout}\n{result.stderr}"
    return result


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """bin/ of a fresh venv with the wheel built from this checkout installed."""
    tmp = tmp_path_factory.mktemp("wheel")
    sources = tmp / "src"
    shutil.copytree(ROOT, sources, ignore=NOT_SOURCES, symlinks=True)
    run([sys.executable, "-m", "pip", "wheel", "--no-deps", *isolation_options(ROOT), "-q", "-w", tmp / "dist",
         sources], cwd=tmp)
    (wheel,) = (tmp / "dist").glob("skilldsl-*.whl")
    env_dir = tmp / "venv"
    venv.EnvBuilder(with_pip=False).create(env_dir)
    bin_dir = env_dir / ("Scripts" if os.name == "nt" else "bin")
    site = Path(run([bin_dir / "python", "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                    cwd=tmp).stdout.strip())
    (site / "dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    run([sys.executable, "-m", "pip", "--python", bin_dir / "python", "install", "--no-deps", "-q", wheel], cwd=tmp)
    return bin_dir


def test_the_installed_package_is_the_wheels(installed, tmp_path):
    where = run([installed / "python", "-c", "import skilldsl, skilldsl.shipped as s; print(skilldsl.__file__); "
                 "print(s.TASKS)"], cwd=tmp_path).stdout.split()
    assert all(Path(p).is_relative_to(installed.parent) for p in where), where
    assert not any(Path(where[1], "..", "skills").resolve().glob("*/models/*")), "trained models were shipped"
    tables = run([installed / "python", "-c", "from skilldsl.lang import syntax; print(syntax.parser().source_path)"],
                 cwd=tmp_path).stdout.strip()
    assert tables == "<deserialized>", "the parser tables were not shipped: the parser was built at run time"


def test_init_then_check_and_show_from_the_wheel(installed, tmp_path):
    env = {**os.environ, "PATH": f"{installed}{os.pathsep}{os.environ['PATH']}"}
    run(["skilldsl", "init", "demo"], cwd=tmp_path, env=env)
    project = tmp_path / "demo"
    assert (project / "skills" / "pick" / "skill.yaml").is_file()
    assert len(list((project / "skills" / "pick" / "demos").glob("*.csv"))) == 9
    checked = run(["skilldsl", "check", "tasks/pour_drink.task", "tasks/wipe_table.task", "tasks/peg_ring.task"],
                  cwd=project, env=env)
    assert checked.stdout.split("\n")[:3] == [f"tasks/{t}: ok" for t in ("pour_drink.task", "wipe_table.task",
                                                                          "peg_ring.task")]
    scenes = [f"tasks/scenes/{name}.yaml" for name in ("scenario1", "wipe_table", "peg_ring")]
    checked = run(["skilldsl", "check", *scenes], cwd=project, env=env)     # the experiments' cells are shipped
    assert checked.stdout.split("\n")[:3] == [f"{scene}: ok (scene file)" for scene in scenes]
    tree = run(["skilldsl", "show", "tasks/pour_drink.task", "--format", "ascii"], cwd=project, env=env).stdout
    assert "POUR_DRINK" in tree and "pick" in tree and "pour" in tree


def test_the_wheel_carries_the_license(installed, tmp_path):
    code = ("from importlib.metadata import distribution as d; m = d('skilldsl'); "
            "print(m.metadata['License-Expression']); print(m.read_text('licenses/LICENSE').splitlines()[0])")
    assert run([installed / "python", "-c", code], cwd=tmp_path).stdout.splitlines() == ["MIT", "MIT License"]
