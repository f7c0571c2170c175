import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from skilldsl.demos import (
    COLUMNS,
    Trajectory,
    from_state,
    load_demo,
    load_demos,
    preprocess,
    resample,
    save_demo,
    smooth,
    to_state,
)
from skilldsl.errors import DemoError
from skilldsl.geometry import angle_between_deg


def make_demo(n=60, duration=3.0, jitter=0.0, seed=0):
    rng = np.random.default_rng(seed)
    t = np.linspace(0, duration, n) + np.r_[0, rng.uniform(0, jitter, n - 2), 0]
    t.sort()
    s = t / duration
    position = np.c_[0.3 * s, 0.1 * np.sin(np.pi * s), 0.2 + 0.05 * s]
    q = Rotation.from_euler("xyz", np.c_[np.pi + 0 * s, 0.3 * s, 1.5 * s]).as_quat()
    gripper = np.where(s < 0.8, 1.0, 0.0)
    return Trajectory(t, position, q, gripper)


def write_csv(path, rows, header=None):
    header = header or ",".join(COLUMNS)
    path.write_text(header + "\n" + "\n".join(rows) + "\n")
    return path


def good_rows(n=12):
    return [f"{0.1 * i},0,0,0,0,0,0,1,1" for i in range(n)]


def test_save_load_round_trip_is_exact(tmp_path):
    demo = make_demo()
    save_demo(demo, tmp_path / "d.csv")
    back = load_demo(tmp_path / "d.csv")
    for field in ("t", "position", "quaternion", "gripper"):
        assert np.array_equal(getattr(back, field), getattr(demo, field))


def test_load_demos_sorted_by_name(tmp_path):
    save_demo(make_demo(duration=2.0), tmp_path / "b.csv")
    save_demo(make_demo(duration=1.0), tmp_path / "a.csv")
    demos = load_demos(tmp_path)
    assert [d.duration for d in demos] == pytest.approx([1.0, 2.0])


def test_xarm_gripper_scale(tmp_path):
    rows = [f"{0.1 * i},0,0,0,0,0,0,1,{850 if i < 6 else 0}" for i in range(12)]
    demo = load_demo(write_csv(tmp_path / "x.csv", rows), gripper_scale="xarm")
    assert demo.gripper.max() == 1.0 and demo.gripper.min() == 0.0


@pytest.mark.parametrize(
    "header, rows, line, fragment",
    [
        ("t,x,y,z,qx,qy,qz,qw", [r.rsplit(",", 1)[0] for r in good_rows()], 1, "missing column(s) gripper"),
        ("t,x,y,z,qx,qy,qz,qw,gripper,force", [r + ",0" for r in good_rows()], 1, "unexpected column(s) force"),
        (None, good_rows()[:3] + ["0.3,abc,0,0,0,0,0,1,1"] + good_rows()[4:], 5, "'abc' is not a number"),
        (None, good_rows()[:3] + ["0.3,nan,0,0,0,0,0,1,1"] + good_rows()[4:], 5, "not finite"),
        (None, good_rows()[:4] + ["0.3,0,0,0,0,0,0,1,1"] + good_rows()[5:], 6, "not after"),
        (None, good_rows()[:2] + ["0.2,0,0,0,0,0,0,2,1"] + good_rows()[3:], 4, "quaternion norm"),
        (None, good_rows()[:2] + ["0.2,0,0,0,0,0,0,1,1.5"] + good_rows()[3:], 4, "gripper 1.5 is outside"),
        (None, good_rows()[:2] + ["0.2,0,0"] + good_rows()[3:], 4, "expected 9 values"),
    ],
)
def test_validation_errors_name_the_line(tmp_path, header, rows, line, fragment):
    path = write_csv(tmp_path / "bad.csv", rows, header or ",".join(COLUMNS))
    with pytest.raises(DemoError) as info:
        load_demo(path)
    assert info.value.line == line
    assert fragment in str(info.value)
    assert str(info.value).startswith(f"{path}:{line}: error: ")


def test_too_few_samples(tmp_path):
    with pytest.raises(DemoError, match="at least 10"):
        load_demo(write_csv(tmp_path / "short.csv", good_rows(5)))


def test_missing_file_and_folder(tmp_path):
    with pytest.raises(DemoError, match="not found"):
        load_demo(tmp_path / "nope.csv")
    with pytest.raises(DemoError, match="no demonstrations"):
        load_demos(tmp_path)


def test_resample_uniform_grid_keeps_end_points():
    demo = make_demo(jitter=0.03, seed=3)
    out = resample(demo, 0.02)
    assert np.allclose(np.diff(out.t)[:-1], 0.02)
    assert out.t[-1] == demo.t[-1]
    assert np.allclose(out.position[[0, -1]], demo.position[[0, -1]])
    assert angle_between_deg(out.quaternion[-1], demo.quaternion[-1]) < 1e-6


def test_resample_slerp_is_geodesic_between_samples():
    t = np.arange(10.0)
    q = Rotation.from_euler("z", np.radians(10 * t)[:, None]).as_quat()
    demo = Trajectory(t, np.zeros((10, 3)), q, np.ones(10))
    out = resample(demo, 0.25)
    angles = Rotation.from_quat(out.quaternion).as_euler("xyz", degrees=True)[:, 2]
    assert np.allclose(angles, 10 * out.t, atol=1e-6)


def test_preprocess_invariants():
    demo = make_demo()
    q = demo.quaternion.copy()
    q[::3] *= -1  # sign flips, same rotations
    noisy = Trajectory(demo.t, demo.position, q * 1.01, demo.gripper)
    out = preprocess(noisy, dt=0.02)
    assert np.allclose(np.linalg.norm(out.quaternion, axis=1), 1.0)
    assert np.all(np.einsum("ij,ij->i", out.quaternion[1:], out.quaternion[:-1]) > 0)
    assert out.t[0] == 0.0


def test_state_round_trip():
    demo = preprocess(make_demo())
    ref = demo.quaternion[0]
    state = to_state(demo, ref)
    back = from_state(demo.t, state, demo.gripper, ref)
    assert np.allclose(back.position, demo.position)
    assert np.all(angle_between_deg(back.quaternion, demo.quaternion) < 1e-6)


def test_smoothing_reduces_noise_and_keeps_ends():
    demo = preprocess(make_demo(n=200))
    rng = np.random.default_rng(1)
    noisy = Trajectory(demo.t, demo.position + rng.normal(0, 1e-3, demo.position.shape), demo.quaternion, demo.gripper)
    out = smooth(noisy, 0.05)
    assert np.abs(out.position - demo.position)[5:-5].std() < 0.5 * np.abs(noisy.position - demo.position).std()
    assert np.array_equal(out.position[[0, -1]], noisy.position[[0, -1]])
