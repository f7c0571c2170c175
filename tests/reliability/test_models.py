"""Model files: written atomically inside the skill folder and never through a link, the same bytes when
retrained, and checked on load (encoder kind, hyperparameter types, shapes, finiteness, sizes)."""

from __future__ import annotations

import io
import json
import os
import shutil
import zipfile

import numpy as np
import pytest
from hostile_helpers import cli, example_copy

from skilldsl.encoders import load_encoder
from skilldsl.errors import ModelError
from skilldsl.skills.folder import Skill


@pytest.fixture
def reach(tmp_path):
    """The example reach skill (dmp), copied, with its model removed."""
    folder = example_copy(tmp_path) / "skills" / "reach"
    shutil.rmtree(folder / "models")
    return folder


def test_training_replaces_a_model_link_and_never_writes_through_it(reach, capsys):
    outside = reach.parents[2] / "precious.npz"
    outside.write_bytes(b"precious")
    (reach / "models").mkdir()
    (reach / "models" / "dmp.npz").symlink_to(outside)
    assert cli(capsys, "train", reach, "--encoder", "dmp").code == 0
    assert outside.read_bytes() == b"precious"
    model = reach / "models" / "dmp.npz"
    assert not model.is_symlink() and load_encoder(model, expected="dmp").name == "dmp"


def test_a_models_folder_linked_elsewhere_is_refused(reach, capsys):
    elsewhere = reach.parents[2] / "elsewhere"
    elsewhere.mkdir()
    (reach / "models").symlink_to(elsewhere)
    outcome = cli(capsys, "train", reach, "--encoder", "dmp")
    assert outcome.code == 2 and "symbolic link" in outcome.err
    assert list(elsewhere.iterdir()) == []


def test_models_that_is_a_file_or_a_model_that_is_a_folder_is_a_clear_error(reach, capsys):
    (reach / "models").write_text("not a folder")
    outcome = cli(capsys, "train", reach, "--encoder", "dmp")
    assert outcome.code == 2 and "models is not a folder" in outcome.err
    (reach / "models").unlink()
    (reach / "models" / "dmp.npz").mkdir(parents=True)
    outcome = cli(capsys, "train", reach, "--encoder", "dmp")
    assert outcome.code == 2 and "dmp.npz: error: output is a directory" in outcome.err


def test_retraining_gives_the_same_bytes(reach, capsys):
    assert cli(capsys, "train", reach, "--encoder", "dmp").code == 0
    first = (reach / "models" / "dmp.npz").read_bytes()
    os.utime(reach / "models" / "dmp.npz", (0, 0))
    assert cli(capsys, "train", reach, "--encoder", "dmp").code == 0
    assert (reach / "models" / "dmp.npz").read_bytes() == first


def test_a_model_of_another_encoder_is_not_loaded_as_the_one_asked_for(reach, capsys):
    skill = Skill.load(reach)
    skill.train("gmr")
    skill.train("dmp")
    shutil.copy(reach / "models" / "gmr.npz", reach / "models" / "dmp.npz")
    with pytest.raises(ModelError, match="model is of encoder 'gmr', not 'dmp'"):
        load_encoder(reach / "models" / "dmp.npz", expected="dmp")
    assert Skill.load(reach).encoder("dmp").name == "dmp"  # the cache is retrained, not used as dmp


def _rewrite(path, meta_change=None, arrays=None, raw=None):
    """Rewrite the archive at ``path`` with meta.json edited by ``meta_change(meta)``, arrays replaced or
    added (name -> array) and raw members (name -> bytes), bypassing skilldsl's writer."""
    with zipfile.ZipFile(path) as archive:
        members = {name: archive.read(name) for name in archive.namelist()}
    meta = json.loads(members["meta.json"])
    if meta_change:
        meta_change(meta)
    members["meta.json"] = json.dumps(meta).encode()
    for name, value in (arrays or {}).items():
        buffer = io.BytesIO()
        np.save(buffer, value, allow_pickle=False)
        members[f"{name}.npy"] = buffer.getvalue()
    members.update(raw or {})
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for name, data in members.items():
            archive.writestr(name, data)


def _npy_header_only(shape) -> bytes:
    buffer = io.BytesIO()
    np.lib.format.write_array_header_1_0(buffer, {"descr": "<f8", "fortran_order": False, "shape": shape})
    return buffer.getvalue()


CORRUPTIONS = {
    "wrong-typed hyperparameter": dict(meta_change=lambda m: m["params"].update(n_basis="many")),
    "huge hyperparameter": dict(meta_change=lambda m: m["params"].update(n_basis=10**8)),
    "params not a mapping": dict(meta_change=lambda m: m.update(params=[1, 2])),
    "scalar quaternion": dict(arrays={"reference_quaternion_": np.array(1.0)}),
    "zero quaternion": dict(arrays={"reference_quaternion_": np.zeros(4)}),
    "string array": dict(arrays={"weights_": np.array(["a", "b"])}),
    "NaN weights": dict(arrays={"weights_": np.full((100, 6), np.nan)}),
    "mis-shaped weights": dict(arrays={"weights_": np.ones((7, 3))}),
    "npy header claiming 6e12 values": dict(raw={"weights_.npy": _npy_header_only((6_000_000, 1_000_000))}),
}


@pytest.mark.parametrize("change", CORRUPTIONS.values(), ids=CORRUPTIONS.keys())
def test_a_corrupted_model_is_refused_naming_the_file(reach, change):
    skill = Skill.load(reach)
    skill.train("dmp")
    model = reach / "models" / "dmp.npz"
    _rewrite(model, **change)
    with pytest.raises(ModelError) as caught:
        load_encoder(model, expected="dmp")
    assert str(caught.value).startswith(f"{model}: error: ")
    assert Skill.load(reach).encoder("dmp").name == "dmp"  # and a skill retrains its cache


def test_a_member_larger_than_the_bound_is_refused_before_decompressing(reach, monkeypatch):
    import skilldsl.files.archive

    Skill.load(reach).train("dmp")
    model = reach / "models" / "dmp.npz"
    _rewrite(model, raw={"goal_.npy": _npy_header_only((2**18,)) + b"\0" * 2**21})  # 2 MB of zeros: 2 kB
    assert model.stat().st_size < 20_000
    monkeypatch.setattr(skilldsl.files.archive, "MAX_MEMBER_BYTES", 2**20)
    with pytest.raises(ModelError, match="goal_.npy is too large"):
        load_encoder(model)


def test_a_corrupted_model_is_retrained_by_run_not_a_traceback(tmp_path, capsys, monkeypatch):
    folder = example_copy(tmp_path)
    monkeypatch.chdir(folder)
    _rewrite(folder / "skills" / "reach" / "models" / "dmp.npz", arrays={"weights_": np.ones((7, 3))})
    outcome = cli(capsys, "run", "sequence.task", "--robot", "kinematic", "--scene", "scene.yaml")
    assert outcome.code == 0
    assert "skills/reach/models/dmp.npz is damaged (model file is incomplete or inconsistent" in outcome.err


def _without(path, member: str) -> None:
    with zipfile.ZipFile(path) as archive:
        members = {name: archive.read(name) for name in archive.namelist() if name != member}
    with zipfile.ZipFile(path, "w") as archive:
        for name, data in members.items():
            archive.writestr(name, data)


def _object_array() -> bytes:   # what np.save writes for an array of Python objects: a pickle inside
    buffer = io.BytesIO()
    np.save(buffer, np.array([{"a": 1}], dtype=object), allow_pickle=True)
    return buffer.getvalue()


DAMAGES = {
    "truncated": (lambda p: p.write_bytes(p.read_bytes()[: p.stat().st_size // 2]), "truncated zip file"),
    "not a zip file": (lambda p: p.write_bytes(b"not a model at all"), "not a zip file"),
    "a member missing": (lambda p: _without(p, "weights_.npy"), "member weights_.npy missing"),
    "meta.json missing": (lambda p: _without(p, "meta.json"), "member meta.json missing"),
    "a pickle inside": (lambda p: _rewrite(p, raw={"weights_.npy": _object_array()}),
                        "array weights_.npy has data type object; a model holds numbers only"),
}


@pytest.mark.parametrize("damage, reason", DAMAGES.values(), ids=DAMAGES.keys())
def test_a_damaged_model_is_said_and_retrained_or_refused(tmp_path, capsys, monkeypatch, damage, reason):
    folder = example_copy(tmp_path)
    monkeypatch.chdir(folder)
    model = folder / "skills" / "reach" / "models" / "dmp.npz"
    sidecar = model.with_suffix(".json").read_bytes()
    damage(model)
    damaged = model.read_bytes()
    run = ("run", "sequence.task", "--robot", "kinematic", "--scene", "scene.yaml")
    refused = cli(capsys, *run, "--no-train")
    assert refused.code == 2 and model.read_bytes() == damaged
    assert f"skills/reach/models/dmp.npz: error: model is damaged ({reason}); retrain it" in refused.err
    with pytest.raises(ModelError, match="model is damaged") as caught:
        Skill.load("skills/reach").encoder("dmp", train_if_missing=False)
    assert caught.value.reason == reason
    retrained = cli(capsys, *run)
    assert retrained.code == 0
    assert f"skilldsl: warning: skills/reach/models/dmp.npz is damaged ({reason}); retraining" in retrained.err
    assert "on first use" not in retrained.err
    assert load_encoder(model, expected="dmp").name == "dmp" and model.with_suffix(".json").read_bytes() == sidecar
