"""The encoder base: hyperparameters, gripper profile, model files (with a minimal encoder of the test's own)."""

import json
import zipfile

import numpy as np
import pytest

from skilldsl.demos import DEFAULT_DT, Trajectory
from skilldsl.encoders import Encoder, NotFittedError, Rollout, load_encoder, make_encoder, register_encoder
from skilldsl.errors import ModelError, UserError
from skilldsl.geometry import Pose


@register_encoder
class StraightLine(Encoder):
    """Mean demonstrated shape = straight line; enough to exercise the base class."""

    name = "test-line"
    generate_params = frozenset({"bend"})
    _learned = ("mean_offset_",)

    def __init__(self, scale=1.0, dt=DEFAULT_DT, smoothing_s=0.0):
        super().__init__(dt=dt, smoothing_s=smoothing_s)
        self.scale = scale

    def _fit(self, states, demos):
        self.mean_offset_ = np.mean([s[-1] - s[0] for s in states], axis=0)

    def _generate(self, start, goal, duration, dt, bend=0.0):
        duration = duration or self.mean_duration_
        t = np.arange(0, duration + 1e-9, dt)
        phase = t / duration
        state = start + np.outer(phase, goal - start) * self.scale
        state[:, 2] += bend * np.sin(np.pi * phase)
        return Rollout(t, state, phase)


def demos():
    t = np.linspace(0, 2, 50)
    gripper = np.where(t < 1.0, 1.0, 0.0)
    return [Trajectory(t, np.c_[t, 0 * t, 0 * t + k], np.tile([0, 0, 0, 1.0], (50, 1)), gripper) for k in range(3)]


def test_params_and_repr():
    enc = make_encoder("test-line", scale=2.0)
    assert enc.get_params() == {"scale": 2.0, "dt": DEFAULT_DT, "smoothing_s": 0.0}
    assert "scale=2.0" in repr(enc)
    with pytest.raises(UserError, match="no hyperparameter 'alpha'"):
        make_encoder("test-line", alpha=1)
    with pytest.raises(UserError, match="unknown encoder 'nope'"):
        make_encoder("nope")


def test_generate_adds_mean_gripper_profile():
    enc = make_encoder("test-line").fit(demos())
    out = enc.generate(Pose([0, 0, 0]), Pose([1, 0, 0]), duration=2.0)
    assert out.gripper[0] == pytest.approx(1.0) and out.gripper[-1] == pytest.approx(0.0)
    assert np.allclose(out.position[-1], [1, 0, 0])


def test_generate_rejects_unknown_params_and_unfitted():
    with pytest.raises(NotFittedError):
        make_encoder("test-line").generate(Pose([0, 0, 0]), Pose([1, 0, 0]))
    enc = make_encoder("test-line").fit(demos())
    with pytest.raises(UserError, match="does not take shape_scale"):
        enc.generate(Pose([0, 0, 0]), Pose([1, 0, 0]), shape_scale=(1, 2))
    with pytest.raises(UserError, match="duration must be positive"):
        enc.generate(Pose([0, 0, 0]), Pose([1, 0, 0]), duration=-1)


def test_save_load_round_trip(tmp_path):
    enc = make_encoder("test-line", scale=0.5).fit(demos())
    enc.save(tmp_path / "m.npz")
    back = load_encoder(tmp_path / "m.npz")
    assert back.get_params() == enc.get_params()
    a = enc.generate(Pose([0, 0, 0]), Pose([1, 1, 0]), bend=0.1)
    b = back.generate(Pose([0, 0, 0]), Pose([1, 1, 0]), bend=0.1)
    assert np.array_equal(a.position, b.position) and np.array_equal(a.gripper, b.gripper)


def test_corrupted_and_foreign_model_files(tmp_path):
    garbage = tmp_path / "garbage.npz"
    garbage.write_bytes(b"\x00\x01 not a zip")
    with pytest.raises(ModelError, match="not a skilldsl model file or corrupted"):
        load_encoder(garbage)
    foreign = tmp_path / "foreign.npz"
    with zipfile.ZipFile(foreign, "w") as archive:
        archive.writestr("meta.json", json.dumps({"format": "other"}))
    with pytest.raises(ModelError, match="not a skilldsl model file"):
        load_encoder(foreign)
    enc = make_encoder("test-line").fit(demos())
    enc.save(tmp_path / "ok.npz")
    future = tmp_path / "future.npz"
    with zipfile.ZipFile(tmp_path / "ok.npz") as src, zipfile.ZipFile(future, "w") as dst:
        for name in src.namelist():
            data = src.read(name)
            if name == "meta.json":
                meta = json.loads(data)
                meta["format_version"] = 99
                data = json.dumps(meta)
            if name != "mean_offset_.npy":
                dst.writestr(name, data)
    with pytest.raises(ModelError, match="version 99"):
        load_encoder(future)
    with pytest.raises(ModelError, match="not found"):
        load_encoder(tmp_path / "missing.npz")
    error = pytest.raises(ModelError, load_encoder, garbage).value
    assert str(error).startswith(f"{garbage}: error: ")


@pytest.mark.parametrize("name", ["dmp", "rdmp", "gmr", "tpgmm"])
def test_a_model_is_the_same_whatever_the_blas_thread_count_it_was_trained_with(name):
    """Trained with one BLAS thread and with two, the learned arrays are bit-identical: a threaded reduction
    would sum in another order (dmp and rdmp on the shipped PLACE differed by 1.4e-14 before training was
    pinned to one thread), and every run using the model would then depend on who trained it."""
    from threadpoolctl import threadpool_limits

    from skilldsl.shipped import SKILLS
    from skilldsl.skills.folder import Skill

    demos = Skill.find("place", [SKILLS]).demos()
    fitted = []
    for threads in (1, 2):
        with threadpool_limits(limits=threads):
            fitted.append(make_encoder(name).fit(demos)._learned_state())
    assert fitted[0].keys() == fitted[1].keys()
    for key in fitted[0]:
        assert np.array_equal(fitted[0][key], fitted[1][key]), key
