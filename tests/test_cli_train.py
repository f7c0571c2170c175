"""`skilldsl train` and `skilldsl reproduce`: models in the skill folder, the reproduction table, errors."""

import json

import numpy as np
import pytest
from analytic_demos import make_demos, write_skill

from skilldsl.cli import main
from skilldsl.encoders import available_encoders, encoder_class, load_encoder
from skilldsl.evaluation.metrics import hausdorff, jerk, rmse_orientation_deg, rmse_position
from skilldsl.skills.folder import Skill


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return code, out, err


def test_train_writes_the_model_into_the_skill_folder_and_says_where(skill_dir, capsys):
    code, out, _ = run(capsys, "train", skill_dir, "--encoder", "gcbc")
    path = skill_dir / "models" / "gcbc.npz"
    assert code == 0 and str(path) in out
    model = load_encoder(path)
    assert model.epochs == 60 and list(model.hidden) == [32, 32]


def test_train_uses_the_skills_default_encoder(skill_dir, capsys):
    code, out, _ = run(capsys, "train", skill_dir)
    assert code == 0 and "trained gcbc" in out


def test_set_values_are_yaml_scalars_and_override_the_skill(skill_dir, capsys):
    code, _, _ = run(capsys, "train", skill_dir, "--encoder", "gcbc", "--set", "epochs=25",
                     "--set", "hidden=[8, 8]", "--set", "gcbc.learning_rate=2e-3", "--set", "verbose=false")
    assert code == 0
    model = load_encoder(skill_dir / "models" / "gcbc.npz")
    assert (model.epochs, list(model.hidden), model.learning_rate, model.verbose) == (25, [8, 8], 2e-3, False)
    assert model.weights_[0].shape == (8, 6)   # the state relative to the goal


@pytest.mark.parametrize(
    ("setting", "message"),
    [
        ("epochs", "expected KEY=VALUE"),
        ("=3", "expected KEY=VALUE"),
        ("epochs=", "missing value"),
        ("epochs=[1,", "not valid YAML"),
        ("epochs=many", "must be an integer"),
        ("layers=3", "no selected encoder has a hyperparameter 'layers'"),
        ("dmp.n_basis=10", "encoder 'dmp' is not being trained"),
    ],
)
def test_bad_set_is_an_error_with_exit_code_2(skill_dir, capsys, setting, message):
    code, _, err = run(capsys, "train", skill_dir, "--encoder", "gcbc", "--set", setting)
    assert code == 2 and message in err
    assert not (skill_dir / "models").exists()


def test_unknown_encoder_missing_folder_and_bad_demos_exit_2(skill_dir, tmp_path, capsys):
    code, _, err = run(capsys, "train", skill_dir, "--encoder", "lstm")
    assert code == 2 and "unknown encoder 'lstm'" in err and "gcbc" in err
    code, _, err = run(capsys, "train", tmp_path / "missing")
    assert code == 2 and "skill folder not found" in err
    bad = skill_dir / "demos" / "demo_01.csv"
    lines = bad.read_text().splitlines()
    lines[5] = lines[5].replace(",", ",oops,", 1)
    bad.write_text("\n".join(lines) + "\n")
    code, _, err = run(capsys, "train", skill_dir, "--encoder", "gcbc")
    assert code == 2 and f"{bad}:6: error:" in err
    code, _, err = run(capsys, "reproduce", skill_dir)
    assert code == 2 and f"{bad}:6: error:" in err


def test_train_all_trains_every_registered_encoder(skill_dir, capsys):
    code, out, _ = run(capsys, "train", skill_dir, "--encoder", "all", "--set", "gcbc.epochs=10")
    assert code == 0
    for name in available_encoders():
        assert (skill_dir / "models" / f"{name}.npz").is_file(), name
        assert f"trained {name} " in out
    lacking = [n for n in available_encoders() if "epochs" not in encoder_class(n)._param_names()]
    if lacking:  # an unqualified key that some selected encoders lack must be qualified
        code, _, err = run(capsys, "train", skill_dir, "--encoder", "all", "--set", "epochs=10")
        assert code == 2 and "write ENCODER.epochs=VALUE" in err and lacking[0] in err


def test_reproduce_prints_the_table_of_mean_metrics(skill_dir, capsys):
    code, out, _ = run(capsys, "reproduce", skill_dir, "--encoder", "gcbc")
    assert code == 0
    lines = out.splitlines()
    assert "mean over 3 demonstrations" in lines[0]
    assert lines[1].split() == ["Unit", "gcbc"]
    rows = {line.split()[0]: line.split() for line in lines[2:]}
    assert [rows[k][1] for k in ("RMSE_pos", "RMSE_ori", "d_H", "J")] == ["[m]", "[deg]", "[m]", "[m^2/s^5]"]
    # the numbers are the means of the metrics of each demonstration against its reproduction
    skill = Skill.load(skill_dir)
    encoder = skill.encoder("gcbc", train_if_missing=False)
    demos = skill.demos()
    generated = [encoder.generate(d.start, d.goal, duration=d.duration) for d in demos]
    expected = {
        "RMSE_pos": np.mean([rmse_position(d, g) for d, g in zip(demos, generated, strict=True)]),
        "RMSE_ori": np.mean([rmse_orientation_deg(d, g) for d, g in zip(demos, generated, strict=True)]),
        "d_H": np.mean([hausdorff(d, g) for d, g in zip(demos, generated, strict=True)]),
        "J": np.mean([jerk(g) for g in generated]),
    }
    for key, value in expected.items():
        assert float(rows[key][2]) == pytest.approx(value, abs=5e-5, rel=1e-3), key


def test_reproduce_json_and_plot(skill_dir, tmp_path, capsys):
    plot = tmp_path / "reproduction.png"
    code, out, err = run(capsys, "reproduce", skill_dir, "--encoder", "gcbc", "--json", "--plot", plot)
    assert code == 0 and str(plot) in err
    report = json.loads(out)
    assert report["align"] == "phase"
    assert report["skill"] == "pick" and report["demos"] == ["demo_00.csv", "demo_01.csv", "demo_02.csv"]
    assert report["units"] == {"rmse_pos": "m", "rmse_ori": "deg", "d_h": "m", "jerk": "m^2/s^5"}
    gcbc = report["encoders"]["gcbc"]
    assert [d["demo"] for d in gcbc["per_demo"]] == report["demos"]
    for key in ("rmse_pos", "rmse_ori", "d_h", "jerk"):
        assert gcbc["mean"][key] == pytest.approx(np.mean([d[key] for d in gcbc["per_demo"]]))
    # a reproduction by a model trained for 60 epochs stays close to the demonstrations
    assert gcbc["mean"]["d_h"] < 0.05
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and plot.stat().st_size > 10_000
    code, _, err = run(capsys, "reproduce", skill_dir, "--encoder", "gcbc", "--plot", tmp_path / "no" / "x.png")
    assert code == 2 and "does not exist" in err


def test_reproduce_all_covers_every_encoder(tmp_path, capsys):
    folder = write_skill(tmp_path / "pour", make_demos(2))
    code, out, _ = run(capsys, "reproduce", folder, "--encoder", "all", "--json")
    assert code == 0
    assert list(json.loads(out)["encoders"]) == available_encoders()


def test_reproduce_can_align_by_time(skill_dir, capsys):
    code, out, _ = run(capsys, "reproduce", skill_dir, "--encoder", "gcbc", "--align", "time", "--json")
    assert code == 0
    report = json.loads(out)
    skill = Skill.load(skill_dir)
    encoder = skill.encoder("gcbc", train_if_missing=False)
    demo = skill.demos()[0]
    generated = encoder.generate(demo.start, demo.goal, duration=demo.duration)
    first = report["encoders"]["gcbc"]["per_demo"][0]
    assert report["align"] == "time"
    assert first["rmse_pos"] == pytest.approx(rmse_position(demo, generated, align="time"))
    code, _, err = run(capsys, "reproduce", skill_dir, "--align", "arc")
    assert code == 2 and "invalid choice" in err
