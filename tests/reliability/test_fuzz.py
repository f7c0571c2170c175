"""Property-based fuzz of the loaders: demonstrations, model archives, task files in both syntaxes, scene
files and command lines. Whatever the input: a result or the loader's user error (exit code 0, 1 or 2 from
the CLI), never another exception, and nothing written but the output the command line names.

Every example is also bounded (:func:`hostile_helpers.bounded`): it must end within
:data:`EXAMPLE_SECONDS` (a SIGALRM stops a hang and fails the test) and peak below :data:`EXAMPLE_MEGABYTES`
of memory allocated by Python and numpy (tracemalloc, which numpy reports its arrays to).

Small example counts keep the whole file within a couple of minutes; the inputs are mutations of valid files,
so most examples get past the first check and into the deeper ones.
"""

from __future__ import annotations

import functools
import io
import json
import os
import re
import zipfile
from pathlib import Path

import numpy as np
import pytest
from hostile_helpers import EXAMPLES, SCENE_YAML, Overtime, bounded, command_folder, snapshot
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from skilldsl.cli import main
from skilldsl.demos import load_demo
from skilldsl.encoders import load_encoder
from skilldsl.errors import DemoError, ModelError, UserError
from skilldsl.lang.loader import check_file
from skilldsl.robot.kinematic import KinematicRobot

#: examples per loader; SKILLDSL_FUZZ_EXAMPLES=1000 (and SKILLDSL_FUZZ_RANDOM=1 for new ones each run) for a
#: longer campaign than the suite's
EXAMPLES_PER_LOADER = int(os.environ.get("SKILLDSL_FUZZ_EXAMPLES", "40"))
FUZZ = settings(max_examples=EXAMPLES_PER_LOADER, deadline=None,
                derandomize=not os.environ.get("SKILLDSL_FUZZ_RANDOM"),
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

#: bounds of one example: wall time [s] (generous: the suite runs on 2 shared cores) and peak memory [MB]
EXAMPLE_SECONDS = float(os.environ.get("SKILLDSL_FUZZ_SECONDS", "60"))
EXAMPLE_MEGABYTES = float(os.environ.get("SKILLDSL_FUZZ_MEGABYTES", "256"))


def bounded_example(test):
    """``test`` run within the bounds of one example (see the module docstring)."""
    @functools.wraps(test)
    def within_bounds(*args, **kwargs):
        try:
            with bounded(EXAMPLE_SECONDS, EXAMPLE_MEGABYTES):
                return test(*args, **kwargs)
        except Overtime as overtime:   # a failure of the example (hypothesis reports it), not an interruption
            raise AssertionError(f"{overtime}: {kwargs}") from None

    return within_bounds


#: pieces a careless or hostile edit puts into a file
TOKENS = ["", "0", "-1", "1e999", "nan", "inf", "9" * 400, "9" * 5000, "0.0", "1e-300", "\ufeff", "\0", "é", "{",
          "}", "(", ")", ",", ":", "&a", "*a", "!!python/object:os.system", "- ", "\n", "  ", '"', "'", "#", "=",
          "sequence memory {", "subtree s()", "include \"/etc/passwd\"", "import os", "wait(", "pose(box)",
          "t,x,y,z,qx,qy,qz,qw,gripper", "[", "]", "\t", "\r\n", "|", ">"]


def mutations(text: str):
    """Strategy: ``text`` with a few spans replaced by tokens or by other spans of itself."""
    edit = st.tuples(st.integers(0, len(text)), st.integers(0, 40),
                     st.one_of(st.sampled_from(TOKENS), st.text(max_size=8)))

    def apply(edits):
        out = text
        for position, length, insert in edits:
            position = min(position, len(out))
            out = out[:position] + insert + out[position + length:]
        return out

    return st.one_of(st.lists(edit, min_size=1, max_size=4).map(apply), token_swaps(text))


def token_swaps(text: str):
    """Strategy: ``text`` with a few of its words or numbers replaced by tokens (a number becomes text, a name
    a huge number...), which keeps the file's structure and reaches the checks behind the parser."""
    words = list(re.finditer(r"[A-Za-z_][A-Za-z0-9_.]*|-?[0-9][0-9.eE+-]*", text))
    if not words:
        return st.just(text)
    swap = st.tuples(st.integers(0, len(words) - 1), st.sampled_from(TOKENS))

    def apply(swaps):
        replaced = dict(swaps)
        out, last = [], 0
        for index, match in enumerate(words):
            if index in replaced:
                out += [text[last:match.start()], replaced[index]]
                last = match.end()
        return "".join([*out, text[last:]])

    return st.lists(swap, min_size=1, max_size=3).map(apply)


DEMO = (EXAMPLES / "skills" / "reach" / "demos" / "demo_01.csv").read_text()
DEMO_HEAD = "\n".join(DEMO.splitlines()[:30]) + "\n"


@FUZZ
@given(mutations(DEMO_HEAD))
@bounded_example
def test_fuzz_demonstrations(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("demo") / "d.csv"
    path.write_bytes(text.encode("utf-8", errors="surrogatepass"))
    try:
        trajectory = load_demo(path)
    except DemoError as error:
        assert str(error).startswith(str(path))
        return
    assert np.all(np.isfinite(trajectory.position)) and np.all(np.diff(trajectory.t) > 0)


MODEL = (EXAMPLES / "skills" / "reach" / "models" / "dmp.npz").read_bytes()
with zipfile.ZipFile(io.BytesIO(MODEL)) as _archive:
    MEMBERS = {name: _archive.read(name) for name in _archive.namelist()}
JSON_VALUES = st.recursive(st.one_of(st.none(), st.booleans(), st.integers(-10**30, 10**30),
                                     st.floats(allow_nan=False), st.text(max_size=5)),
                           lambda inner: st.one_of(st.lists(inner, max_size=3),
                                                   st.dictionaries(st.text(max_size=5), inner, max_size=3)),
                           max_leaves=6)
ARRAYS = st.one_of(
    st.builds(np.array, st.lists(st.floats(), max_size=8)),
    st.builds(lambda shape: np.ones(shape), st.lists(st.integers(0, 5), max_size=3).map(tuple)),
    st.builds(np.array, st.lists(st.text(max_size=3), max_size=3)),
    st.builds(np.array, st.lists(st.booleans(), max_size=3)),
    st.just(np.array(1.0)),
)


def _npy(array) -> bytes:
    buffer = io.BytesIO()
    np.save(buffer, array, allow_pickle=False)
    return buffer.getvalue()


@FUZZ
@given(meta_key=st.sampled_from(["encoder", "params", "format_version", "n_basis", "alpha_z", "dt"]),
       meta_value=JSON_VALUES, member=st.sampled_from(sorted(MEMBERS)), array=ARRAYS,
       cut=st.one_of(st.none(), st.integers(0, len(MODEL))))
@bounded_example
def test_fuzz_model_archives(tmp_path_factory, meta_key, meta_value, member, array, cut):
    members = dict(MEMBERS)
    meta = json.loads(members["meta.json"])
    target = meta["params"] if meta_key in ("n_basis", "alpha_z", "dt") else meta
    target[meta_key] = meta_value
    members["meta.json"] = json.dumps(meta).encode()
    if member != "meta.json":
        members[member] = _npy(array)
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for name, data in members.items():
            archive.writestr(name, data)
    data = buffer.getvalue() if cut is None else MODEL[:cut]
    path = tmp_path_factory.mktemp("model") / "dmp.npz"
    path.write_bytes(data)
    try:
        encoder = load_encoder(path, expected="dmp")
    except ModelError as error:
        assert str(error).startswith(str(path))
        return
    assert encoder.name == "dmp"


TASKS = [p for p in sorted(EXAMPLES.glob("*")) if p.suffix in (".task", ".yaml")]


@FUZZ
@given(data=st.data(), source=st.sampled_from(TASKS))
@bounded_example
def test_fuzz_task_files_in_both_syntaxes(tmp_path_factory, data, source):
    folder = tmp_path_factory.mktemp("task")
    text = data.draw(mutations(source.read_text()))
    path = folder / source.name
    path.write_bytes(text.encode("utf-8", errors="surrogatepass"))
    before = snapshot(folder)
    for diagnostic in check_file(path):
        assert diagnostic.message
    assert snapshot(folder) == before


@FUZZ
@given(mutations(SCENE_YAML + "home: {position: [0.3, 0.0, 0.4], rpy_deg: [180, 0, 0]}\ngrasp_radius: 0.04\n"
                 "workspace: {min: [-1, -1, 0], max: [1, 1, 1.2]}\nwrench: [0, 0, 0, 0, 0, 0]\n"))
@bounded_example
def test_fuzz_scene_files(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("scene") / "scene.yaml"
    path.write_bytes(text.encode("utf-8", errors="surrogatepass"))
    try:
        KinematicRobot(path)
    except UserError:
        pass


OPTION_VALUES = ["sequence.task", "sequence.yaml", "scene.yaml", "out.txt", "sub/out.jsonl", "skills/reach",
                 "skills/reach/demos/demo_01.csv", "/dev/full", ".", "", "0", "-1", "inf", "nan", "1e999", "9" * 5000,
                 "box=1", "n=1e999", "dmp", "gmr", "n_basis=1e8", "dt=0", "a=b=c", "--", "-o", "é"]
COMMANDS = {
    "check": ["--no-import"],
    "fmt": ["--to", "-o"],
    "show": ["--format", "-o"],
    "run": ["--robot", "--scene", "--param", "--seed", "--trace", "--json", "--max-time", "--tick-hz"],
    "train": ["--encoder", "--set"],
    "reproduce": ["--encoder", "--plot", "--json", "--align"],
}
OUTPUT_OPTIONS = ("-o", "--output", "--trace", "--plot")


@st.composite
def command_lines(draw):
    command = draw(st.sampled_from(sorted(COMMANDS)))
    argv = [command, draw(st.sampled_from(OPTION_VALUES[:7]))]
    for _ in range(draw(st.integers(0, 4))):
        option = draw(st.sampled_from(COMMANDS[command]))
        argv.append(option)
        if option not in ("--json", "--no-import"):
            value = draw(st.sampled_from(OPTION_VALUES))
            if option == "--robot":
                value = "kinematic"  # the PyBullet cell is exercised by the interruption tests
            if option == "--encoder":
                value = draw(st.sampled_from(["dmp", "gmr", "nope", "all"]).filter(lambda v: v != "all"))
            argv.append(value)
    if command == "run" and "--robot" not in argv:
        argv += ["--robot", "kinematic"]
    return argv


@pytest.fixture(scope="module")
def cli_folder(tmp_path_factory):
    return command_folder(tmp_path_factory.mktemp("cli"))


def _named_outputs(argv: list[str], folder: Path) -> set[str]:
    named = {argv[i + 1] for i, a in enumerate(argv[:-1]) if a in OUTPUT_OPTIONS}
    return {str((folder / n).resolve().relative_to(folder.resolve())) for n in named
            if n and (folder / n).resolve().is_relative_to(folder.resolve())}


@settings(FUZZ, max_examples=max(1, EXAMPLES_PER_LOADER * 2 // 3))
@given(argv=command_lines())
@bounded_example
def test_fuzz_command_lines(cli_folder, monkeypatch, capsys, argv):
    monkeypatch.chdir(cli_folder)
    before = snapshot(cli_folder)
    try:
        code = main([*argv, "--max-time", "30"] if argv[0] == "run" else argv)
    except SystemExit as exit_:  # argparse's --help and usage errors before our handler
        code = exit_.code
    err = capsys.readouterr().err
    assert code in (0, 1, 2), (argv, err)
    assert "Traceback" not in err
    after = snapshot(cli_folder)
    changed = {name for name in set(before) | set(after) if before.get(name) != after.get(name)}
    allowed = _named_outputs(argv, cli_folder) | {n for n in changed if n.startswith("skills/reach/models/")}
    assert changed <= allowed, (argv, changed - allowed)
    for name in changed - set(after):
        assert name.startswith("skills/reach/models/"), (argv, name)  # nothing deleted but cached models
    for name, content in before.items():  # inputs intact
        if name.endswith((".task", ".yaml", ".csv")) and name not in allowed:
            assert after.get(name) == content, (argv, name)


PYBULLET_SCENE = """name: fuzzed
objects:
- {name: container, kind: cup, xy: [0.34, 0.16], yaw_deg: 0.0, marker_id: 1, particles: 4}
- {name: drop_box, kind: box, xy: [0.42, -0.14], yaw_deg: 30.0, marker_id: 2}
spots:
- {name: spot0, xy: [0.25, 0.33], marker_id: 10, yaw_deg: 0.0}
marker_size_m: 0.03
"""


@settings(FUZZ, max_examples=max(1, EXAMPLES_PER_LOADER // 3))
@given(mutations(PYBULLET_SCENE))
@bounded_example
def test_fuzz_pybullet_scene_files(tmp_path_factory, text):
    from skilldsl import api

    path = tmp_path_factory.mktemp("pybullet_scene") / "scene.yaml"
    path.write_bytes(text.encode("utf-8", errors="surrogatepass"))
    try:
        robot = api.make_robot("pybullet", scene=path)
    except UserError:
        return
    robot.close()


ROBOT_FILE = (Path(__file__).parents[2] / "skilldsl" / "robots" / "xarm6.yaml").read_text()


@settings(FUZZ, max_examples=max(1, EXAMPLES_PER_LOADER // 3))
@given(mutations(ROBOT_FILE))
@bounded_example
def test_fuzz_robot_files(tmp_path_factory, text):
    # a robot file is checked against its schema and its URDF (links, joints, limits, camera) on load
    from skilldsl.sim.description import load_robot

    path = tmp_path_factory.mktemp("robot_file") / "robot.yaml"
    path.write_bytes(text.encode("utf-8", errors="surrogatepass"))
    try:
        load_robot(path)
    except UserError:
        pass


#: `demos generate` and `eval` start long work when their arguments are valid: the values keep a valid run to
#: one demonstration, or one episode cut short
DEMOS_VALUES = {"--count": ["0", "-1", "x", "1.5", "nan", "", "9" * 5000, "1"], "--seed": ["0", "-3", "x", "1e999"],
                "--out": ["out", "sub/out", "/dev/full", "skills/reach/demos/demo_01.csv", "", "."],
                "--particles": ["-1", "0", "x", "1e999", "2"]}


@st.composite
def demos_command_lines(draw):
    argv = ["demos", "generate", draw(st.sampled_from(["pick", "place", "pour", "nope", "", "-1"]))]
    argv += ["--count", draw(st.sampled_from(DEMOS_VALUES["--count"]))]
    for option in draw(st.lists(st.sampled_from(["--seed", "--out", "--particles", "--json", "--quiet"]),
                                max_size=3, unique=True)):
        argv += [option] if option in ("--json", "--quiet") else [option, draw(st.sampled_from(DEMOS_VALUES[option]))]
    if "--out" not in argv:
        argv += ["--out", "out"]
    return argv


EVAL_VALUES = {"--campaign": ["all", "generalisation", "task", "wiping", "nope", ""],
               "--encoders": ["dmp", "dmp,dmp", "nope", ",", ""], "--trials": ["0", "1", "-1", "x", "9" * 5000],
               "--scenes": ["0", "-1", "x"], "--disturbed": ["0", "-2", "x"], "--workers": ["1", "0", "-1", "x"],
               "--seed": ["0", "x", "1e999"], "--split": ["dev", "test", "nope"], "--max-time": ["1", "0", "-1",
               "nan", "inf", "x"], "--out": ["out", "sub/out", "/dev/full", "sequence.task", "."],
               "--task": ["nope.task", "scene.yaml"], "--backend": ["local", "nope"],
               "--address": ["auto", "x"]}


@st.composite
def eval_command_lines(draw):
    argv = ["eval", draw(st.sampled_from(["sequence.task", "skills/reach", "scene.yaml", "nope", "", "."]))]
    for option in draw(st.lists(st.sampled_from(sorted(EVAL_VALUES)), max_size=4, unique=True)):
        argv += [option, draw(st.sampled_from(EVAL_VALUES[option]))]
    # unless drawn, no episode (a valid draw of --trials 1 runs one): other encoders train for minutes
    for option, short in (("--encoders", "dmp"), ("--trials", "0"), ("--scenes", "0"), ("--disturbed", "0"),
                          ("--max-time", "1"), ("--out", "out")):
        if option not in argv:
            argv += [option, short]
    return [*argv, "--no-progress"]


def _fuzz_cli(folder: Path, capsys, argv: list[str], outputs: set[str]) -> None:
    """Run ``argv`` in ``folder``: exit 0, 1 or 2, no traceback, nothing written but under ``outputs`` (and
    cached models), every input intact."""
    before = snapshot(folder)
    try:
        code = main(argv)
    except SystemExit as exit_:
        code = exit_.code
    err = capsys.readouterr().err
    assert code in (0, 1, 2), (argv, err)
    assert "Traceback" not in err
    after = snapshot(folder)
    changed = {name for name in set(before) | set(after) if before.get(name) != after.get(name)}
    allowed = {name for name in changed if name.startswith("skills/reach/models/")
               or any(name == out or name.startswith(out.rstrip("/") + "/") for out in outputs)}
    assert changed <= allowed, (argv, changed - allowed)
    for name, content in before.items():
        if name.endswith((".task", ".yaml", ".csv")) and name not in allowed:
            assert after.get(name) == content, (argv, name)


def _named_folders(argv: list[str], folder: Path, option: str = "--out") -> set[str]:
    named = {argv[i + 1] for i, a in enumerate(argv[:-1]) if a == option}
    return {str((folder / n).resolve().relative_to(folder.resolve())) for n in named
            if n and (folder / n).resolve().is_relative_to(folder.resolve())} - {"."}


@settings(FUZZ, max_examples=max(1, EXAMPLES_PER_LOADER // 4))
@given(argv=demos_command_lines())
@bounded_example
def test_fuzz_demos_generate_arguments(cli_folder, monkeypatch, capsys, argv):
    monkeypatch.chdir(cli_folder)
    _fuzz_cli(cli_folder, capsys, argv, _named_folders(argv, cli_folder))


@settings(FUZZ, max_examples=max(1, EXAMPLES_PER_LOADER // 4))
@given(argv=eval_command_lines())
@bounded_example
def test_fuzz_eval_arguments(cli_folder, monkeypatch, capsys, argv):
    monkeypatch.chdir(cli_folder)
    _fuzz_cli(cli_folder, capsys, argv, _named_folders(argv, cli_folder))


def test_the_bounds_catch_a_hang_and_a_large_allocation():
    with pytest.raises(Overtime), bounded(0.2, 1000):
        while True:
            pass
    with pytest.raises(AssertionError, match="over its bound of 64 MB"), bounded(10, 64):
        np.ones(2**24)       # 128 MB
    with bounded(10, 64):
        np.ones(2**20)       # 8 MB
