"""examples/skilldsl-example-plugin, installed with pip into a folder of its own, is found through its entry point
and used from a task file by `skilldsl check` and `skilldsl run --robot kinematic`.

The plugin is built from a copy (pip writes build files beside the sources) and installed with ``--target`` into
a temporary folder; the commands run in fresh interpreters that have that folder on ``PYTHONPATH``, the way
the installed package would be on ``sys.path``. Nothing is fetched: the build uses this environment's setuptools.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from build_options import isolation_options

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "skilldsl-example-plugin"


def skilldsl(*argv, cwd: Path, site: Path | None = None) -> subprocess.CompletedProcess:
    env = {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}
    if site is not None:
        env["PYTHONPATH"] = str(site)
    return subprocess.run([sys.executable, "-m", "skilldsl.cli", *map(str, argv)], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """A folder with skilldsl-example-plugin installed by pip (its package and its dist-info)."""
    tmp = tmp_path_factory.mktemp("plugin")
    sources = tmp / "src"
    shutil.copytree(EXAMPLE, sources, ignore=shutil.ignore_patterns("demo", "build", "*.egg-info", "__pycache__"))
    target = tmp / "site"
    built = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", *isolation_options(EXAMPLE), "-q",
                            "--target", str(target), str(sources)], capture_output=True, text=True, timeout=300)
    assert built.returncode == 0, built.stdout + built.stderr
    return target


@pytest.fixture
def demo(tmp_path) -> Path:
    """A copy of the example's task folder (running trains the skill's model into it)."""
    return Path(shutil.copytree(EXAMPLE / "demo", tmp_path / "demo"))


def test_the_plugin_is_installed_as_an_entry_point(site):
    (dist_info,) = site.glob("skilldsl_example_plugin-*.dist-info")
    assert "skilldsl_example = skilldsl_example:register" in (dist_info / "entry_points.txt").read_text()
    code = "import json; from skilldsl import plugins; print(json.dumps(sorted(plugins.installed())))"
    listed = subprocess.run([sys.executable, "-c", code], env={**os.environ, "PYTHONPATH": str(site)},
                            capture_output=True, text=True, timeout=120)
    assert "skilldsl_example" in json.loads(listed.stdout), listed.stderr


def test_check_and_run_a_task_that_imports_it(site, demo):
    checked = skilldsl("check", "reach.task", cwd=demo, site=site)
    assert (checked.returncode, checked.stdout.strip()) == (0, "reach.task: ok"), checked.stderr
    ran = skilldsl("run", "reach.task", "--robot", "kinematic", "--json", cwd=demo, site=site)
    assert ran.returncode == 0, ran.stderr
    result = json.loads(ran.stdout)
    outcomes = {outcome["node"].rsplit("/", 1)[-1]: outcome for outcome in result["outcomes"]}
    assert result["status"] == "SUCCESS"
    assert outcomes["beep"]["status"] == "SUCCESS" and outcomes["beep"]["message"] == "beep beep"
    assert outcomes["reach"]["status"] == "SUCCESS"
    # the skill was trained with the plugin's encoder, into the task's own skill folder
    assert list((demo / "skills" / "reach" / "models").glob("straight_line*"))


def test_without_the_plugin_the_task_is_refused_at_its_import(demo):
    checked = skilldsl("check", "reach.task", cwd=demo)
    assert checked.returncode == 2 and "Traceback" not in checked.stderr
    assert "reach.task:4:1: error: module 'skilldsl_example' not found" in checked.stderr
    assert "unknown encoder 'straight_line'" in checked.stderr


def test_a_broken_entry_point_is_named_and_the_other_plugins_still_work(site, demo, tmp_path):
    broken = tmp_path / "broken_site" / "broken_plugin-0.1.dist-info"
    broken.mkdir(parents=True)
    (broken / "METADATA").write_text("Metadata-Version: 2.1\nName: broken-plugin\nVersion: 0.1\n")
    (broken / "entry_points.txt").write_text("[skilldsl.plugins]\n"
                                             "broken_plugin = no_such_module_for_skilldsl:register\n")
    both = Path(f"{site}{os.pathsep}{broken.parent}")
    checked = skilldsl("check", "reach.task", cwd=demo, site=both)
    assert checked.returncode == 0 and "reach.task: ok" in checked.stdout, checked.stderr
    assert ("warning: plugin 'broken_plugin' (entry point broken_plugin = no_such_module_for_skilldsl:register of "
            "broken-plugin) failed to load: ModuleNotFoundError: No module named 'no_such_module_for_skilldsl'; "
            "skipped") in checked.stderr
    (demo / "broken.task").write_text("task t\nimport broken_plugin\ntree { wait(1) }\n")
    refused = skilldsl("check", "broken.task", cwd=demo, site=both)
    assert refused.returncode == 2 and "Traceback" not in refused.stderr
    assert "broken.task:2:1: error: plugin 'broken_plugin'" in refused.stderr
