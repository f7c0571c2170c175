"""Skill folders: skill.yaml validation with locations, demonstrations, cached models and retraining."""

import json

import numpy as np
import pytest
from analytic_demos import make_demos, write_skill

from skilldsl.demos import save_demo
from skilldsl.errors import DemoError, SkillError
from skilldsl.skills.folder import Skill, check_hyperparameter

FULL_YAML = """\
name: pick_cube
description: grasp a cube from above
encoder: gcbc
encoders:
  gcbc:
    epochs: 40
    hidden: [16, 16]
    learning_rate: 5e-4
    verbose: false
gripper_scale: xarm
demos: recordings
duration: 2.5
dt: 0.04
"""


def test_load_reads_every_setting(tmp_path):
    folder = tmp_path / "pick"
    folder.mkdir()
    (folder / "skill.yaml").write_text(FULL_YAML)
    for path in (folder, folder / "skill.yaml"):
        skill = Skill.load(path)
        assert (skill.name, skill.default_encoder) == ("pick_cube", "gcbc")
        assert skill.description == "grasp a cube from above"
        # 5e-4 is a number (YAML 1.2 style floats), not the string PyYAML's 1.1 rules would make of it
        assert skill.hyperparameters == {"gcbc": {"epochs": 40, "hidden": [16, 16], "learning_rate": 5e-4,
                                                  "verbose": False}}
        assert (skill.gripper_scale, skill.demos_folder, skill.duration, skill.dt) == ("xarm", "recordings", 2.5, 0.04)
        assert skill.folder == folder
        assert skill.model_path() == folder / "models" / "gcbc.npz"
        assert skill.model_path("dmp") == folder / "models" / "dmp.npz"


def test_defaults_and_name_from_the_folder(tmp_path):
    folder = tmp_path / "place"
    folder.mkdir()
    (folder / "skill.yaml").write_text("description: put it down\n")
    skill = Skill.load(folder)
    assert skill.name == "place" and skill.gripper_scale == "unit" and skill.demos_folder == "demos"
    assert skill.duration is None and skill.dt == 0.02 and skill.hyperparameters == {}


@pytest.mark.parametrize(
    ("text", "line", "column", "message"),
    [
        ("name: a\nencodr: gmr\n", 2, 1, "unknown key 'encodr'"),
        ("name: a\nencoder: lstm\n", 2, 10, "unknown encoder 'lstm'"),
        ("gripper_scale: percent\n", 1, 16, "gripper_scale must be one of"),
        ("dt: -0.02\n", 1, 5, "dt must be a positive number"),
        ("duration: fast\n", 1, 11, "duration must be a positive number"),
        ("name: [a, b]\n", 1, 7, "name must be a non-empty string"),
        ("encoders:\n  gcbc:\n    epochs: 10\n    layers: 3\n", 4, 5, "no hyperparameter 'layers'"),
        ("encoders:\n  gcbc:\n    epochs: many\n", 3, 13, "'epochs' of encoder 'gcbc' must be an integer"),
        ("encoders:\n  gcbc:\n    hidden: 64\n", 3, 13, "must be a list"),
        ("encoders:\n  nope: {a: 1}\n", 2, 3, "unknown encoder 'nope'"),
        ("encoders: [gcbc]\n", 1, 11, "encoders must map encoder names"),
        ("encoders:\n  gcbc: 3\n", 2, 9, "hyperparameters of 'gcbc' must be a mapping"),
        ("name: a\n  bad: indentation\n", 2, 6, "invalid YAML"),
        ("- just\n- a list\n", 1, 1, "must be a mapping"),
    ],
)
def test_invalid_skill_files_report_file_line_and_column(tmp_path, text, line, column, message):
    folder = tmp_path / "s"
    folder.mkdir()
    (folder / "skill.yaml").write_text(text)
    with pytest.raises(SkillError, match=message) as info:
        Skill.load(folder)
    assert (info.value.path, info.value.line, info.value.column) == (str(folder / "skill.yaml"), line, column)
    assert str(info.value).startswith(f"{folder / 'skill.yaml'}:{line}:{column}: error: ")


def test_missing_folder_and_missing_skill_file(tmp_path):
    with pytest.raises(SkillError, match="skill folder not found"):
        Skill.load(tmp_path / "nowhere")
    (tmp_path / "empty").mkdir()
    with pytest.raises(SkillError, match="no skill.yaml"):
        Skill.load(tmp_path / "empty")


def test_demos_are_loaded_with_the_skills_gripper_scale(tmp_path):
    demos = make_demos(2)
    folder = write_skill(tmp_path / "x", demos, "gripper_scale: xarm\n")
    for i, demo in enumerate(demos):  # rewrite in the xArm convention 0..850
        scaled = type(demo)(demo.t, demo.position, demo.quaternion, demo.gripper * 850.0)
        save_demo(scaled, folder / "demos" / f"demo_{i:02d}.csv")
    loaded = Skill.load(folder).demos()
    assert len(loaded) == 2
    np.testing.assert_allclose(loaded[1].gripper, demos[1].gripper, atol=1e-12)


def test_missing_demos_folder_is_a_demo_error(tmp_path):
    folder = tmp_path / "s"
    folder.mkdir()
    (folder / "skill.yaml").write_text("encoder: gcbc\n")
    with pytest.raises(DemoError, match="folder not found"):
        Skill.load(folder).demos()
    with pytest.raises(DemoError):
        Skill.load(folder).encoder()


def test_encoder_trains_on_first_use_then_loads_the_cached_model(skill_dir, analytic_demos):
    skill = Skill.load(skill_dir)
    with pytest.raises(SkillError, match="missing; run `skilldsl train"):
        skill.encoder(train_if_missing=False)
    encoder = skill.encoder()
    path = skill.model_path("gcbc")
    assert path.is_file() and path.with_suffix(".json").is_file()
    assert skill.encoder() is encoder  # memory cache
    record = json.loads(path.with_suffix(".json").read_text())
    assert record["demos"] == ["demo_00.csv", "demo_01.csv", "demo_02.csv"] and record["params"]["epochs"] == 60
    stamp = path.stat().st_mtime_ns
    fresh = Skill.load(skill_dir).encoder(train_if_missing=False)  # loaded from the folder, not retrained
    assert path.stat().st_mtime_ns == stamp
    demo = analytic_demos[3]
    a = encoder.generate(demo.start, demo.goal)
    b = fresh.generate(demo.start, demo.goal)
    np.testing.assert_array_equal(a.position, b.position)


def test_changed_demonstrations_make_the_model_out_of_date(skill_dir):
    Skill.load(skill_dir).encoder()
    save_demo(make_demos(4)[3], skill_dir / "demos" / "demo_03.csv")
    skill = Skill.load(skill_dir)
    with pytest.raises(SkillError, match="out of date"):
        skill.encoder(train_if_missing=False)
    before = skill.fingerprint()
    skill.encoder()
    assert skill.recorded("gcbc")["fingerprint"] == before
    assert skill.recorded("gcbc")["demos"][-1] == "demo_03.csv"


def test_changed_hyperparameters_retrain_but_verbosity_does_not(skill_dir):
    skill = Skill.load(skill_dir)
    base = skill.fingerprint()
    assert skill.fingerprint(overrides={"verbose": True}) == base
    assert skill.fingerprint(overrides={"epochs": 61}) != base
    assert skill.fingerprint(overrides={"seed": 1}) != base
    text = (skill_dir / "skill.yaml").read_text()
    skill.encoder()
    (skill_dir / "skill.yaml").write_text(text.replace("epochs: 60", "epochs: 50"))
    with pytest.raises(SkillError, match="out of date"):
        Skill.load(skill_dir).encoder(train_if_missing=False)


def test_training_overrides_stick_to_the_model(skill_dir):
    skill = Skill.load(skill_dir)
    trained, _ = skill.train("gcbc", {"epochs": 30})
    assert trained.epochs == 30
    again = Skill.load(skill_dir).encoder("gcbc", train_if_missing=False)  # no overrides: the recorded ones
    assert again.epochs == 30
    other = Skill.load(skill_dir).encoder("gcbc", overrides={"epochs": 20})
    assert other.epochs == 20


def test_corrupted_model_is_retrained_or_reported(skill_dir):
    skill = Skill.load(skill_dir)
    skill.encoder()
    skill.model_path().write_bytes(b"not a zip file")
    from skilldsl.errors import ModelError

    with pytest.raises(ModelError):
        Skill.load(skill_dir).encoder(train_if_missing=False)
    assert Skill.load(skill_dir).encoder().epochs == 60


def test_generate_uses_the_skills_default_timing(tmp_path):
    folder = write_skill(tmp_path / "s", make_demos(2),
                         "encoder: gcbc\nduration: 3.0\ndt: 0.05\nencoders:\n  gcbc: {epochs: 30, verbose: false}\n")
    demo = make_demos(1)[0]
    trajectory = Skill.load(folder).generate(demo.start, demo.goal)
    assert trajectory.t[-1] == pytest.approx(3.0)
    assert np.allclose(np.diff(trajectory.t)[:-1], 0.05)


def test_check_hyperparameter_types():
    check_hyperparameter("gcbc", "learning_rate", 1)  # an int is a number
    check_hyperparameter("gcbc", "hidden", [8, 8])
    check_hyperparameter("gmr", "n_components", "auto")  # annotated int | str
    check_hyperparameter("gmr", "n_components", 4)
    check_hyperparameter("dmp", "beta_z", None)  # annotated float | None
    with pytest.raises(Exception, match="an integer or a string"):
        check_hyperparameter("gmr", "n_components", 2.5)
    for key, value in [("epochs", 1.5), ("epochs", True), ("verbose", 1), ("activation", 3), ("nope", 1)]:
        with pytest.raises(Exception, match="gcbc"):
            check_hyperparameter("gcbc", key, value)


def test_find_looks_through_the_roots_in_order(tmp_path):
    write_skill(tmp_path / "b" / "pick", make_demos(1), "description: second\n")
    write_skill(tmp_path / "c" / "pick", make_demos(1), "description: third\n")
    roots = [tmp_path / "a", tmp_path / "b", tmp_path / "c"]
    assert Skill.find("pick", roots).description == "second"
    with pytest.raises(SkillError, match="skill 'pour' not found"):
        Skill.find("pour", roots)
