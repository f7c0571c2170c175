"""``skilldsl demos import`` and ``export``: small datasets made with each library's own writer (pyarrow, h5py,
rosbags), imported, compared with the trajectories they were made from, and trained on; the LeRobot export read
back the way LeRobot's code reads a dataset."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from analytic_demos import make_demos

from skilldsl.cli import main
from skilldsl.demos import load_demos

DEMOS = make_demos(3)


def _demos_of(folder: Path):
    return load_demos(folder / "demos")


def _assert_same(imported, original, atol):
    assert len(imported) == len(original)
    for a, b in zip(imported, original, strict=True):
        assert np.allclose(a.t, b.t - b.t[0], atol=1e-4)
        assert np.allclose(a.position, b.position, atol=atol)
        assert np.allclose(np.abs(np.sum(a.quaternion * b.quaternion, axis=1)), 1.0, atol=1e-5)
        assert np.allclose(a.gripper, b.gripper, atol=1e-3)


# ------------------------------------------------------------------------------------------------ LeRobot

def _lerobot_dataset(root: Path, fps: int = 100, version: str = "v3.0") -> Path:
    """A v3.0 dataset as LeRobot lays one out: a 7-joint-like state vector holding the TCP in millimetres, its
    quaternion in w-x-y-z order and the gripper's finger gap [m] (0.085 open)."""
    states, episode, frame = [], [], []
    for number, demo in enumerate(DEMOS):
        q = demo.quaternion[:, [3, 0, 1, 2]]
        states.append(np.column_stack([demo.position * 1000.0, q, demo.gripper * 0.085]))
        episode += [number] * len(demo)
        frame += list(range(len(demo)))
    state = np.vstack(states).astype(np.float32)
    n = len(state)
    table = pa.table({"observation.state": pa.FixedSizeListArray.from_arrays(pa.array(state.reshape(-1)), 8),
                      "timestamp": pa.array(np.array(frame) / fps, pa.float32()),
                      "frame_index": pa.array(frame, pa.int64()), "episode_index": pa.array(episode, pa.int64()),
                      "index": pa.array(range(n), pa.int64()), "task_index": pa.array([0] * n, pa.int64())})
    (root / "data" / "chunk-000").mkdir(parents=True)
    if version == "v3.0":                                           # episodes concatenated into files
        pq.write_table(table, root / "data" / "chunk-000" / "file-000.parquet")
    else:                                                           # v2.x: one file per episode
        for number in range(len(DEMOS)):
            rows = [i for i, e in enumerate(episode) if e == number]
            pq.write_table(table.take(rows), root / "data" / "chunk-000" / f"episode_{number:06d}.parquet")
    (root / "meta").mkdir()
    features = {"observation.state": {"dtype": "float32", "shape": [8], "names": None},
                "timestamp": {"dtype": "float32", "shape": [1], "names": None}}
    (root / "meta" / "info.json").write_text(json.dumps({"codebase_version": version, "fps": fps,
                                                          "features": features, "total_episodes": 3}, indent=2))
    return root


def test_a_lerobot_v2_dataset_reads_like_a_v3_one(tmp_path):
    dataset = _lerobot_dataset(tmp_path / "dataset", version="v2.1")
    flags = ["--position", "observation.state[0:3]", "--orientation", "observation.state[3:7]",
             "--orientation-format", "wxyz", "--units", "mm"]
    assert main(["demos", "import", "lerobot", str(dataset), "--into", str(tmp_path / "skill"), *flags]) == 0
    _assert_same(_demos_of(tmp_path / "skill"), [_with_gripper(d, 1.0) for d in DEMOS], atol=1e-4)
    info = json.loads((dataset / "meta" / "info.json").read_text())
    (dataset / "meta" / "info.json").write_text(json.dumps({**info, "codebase_version": "v1.6"}))
    assert main(["demos", "import", "lerobot", str(dataset), "--into", str(tmp_path / "other"), *flags]) == 2


def _with_gripper(demo, opening: float):
    from skilldsl.demos import Trajectory

    return Trajectory(demo.t, demo.position, demo.quaternion, np.full(len(demo), opening))


def test_a_lerobot_dataset_imports_through_a_mapping_file_and_trains(tmp_path):
    dataset = _lerobot_dataset(tmp_path / "dataset")
    mapping = tmp_path / "mapping.yaml"
    mapping.write_text("position: observation.state[0:3]\norientation: observation.state[3:7]\n"
                       "orientation_format: wxyz\ngripper: observation.state[7]\ngripper_range: [0, 0.085]\n"
                       "units: mm\n")
    skill = tmp_path / "skills" / "lifted"
    assert main(["demos", "import", "lerobot", str(dataset), "--into", str(skill), "--mapping", str(mapping)]) == 0
    _assert_same(_demos_of(skill), DEMOS, atol=1e-4)            # float32 millimetres
    assert (skill / "skill.yaml").is_file()
    from skilldsl.skills.folder import Skill

    model = Skill.load(skill)
    demo = DEMOS[0]
    rollout = model.generate(demo.start, demo.goal, encoder="dmp")
    assert np.linalg.norm(rollout.position[-1] - demo.goal.position) < 0.01


def test_every_lerobot_mismatch_names_the_setting_and_the_dataset_line(tmp_path, capsys):
    dataset = _lerobot_dataset(tmp_path / "dataset")
    skill = str(tmp_path / "skill")
    mapping = tmp_path / "mapping.yaml"
    mapping.write_text("position: observation.stat[0:3]\norientation: observation.state[3:7]\n")
    assert main(["demos", "import", "lerobot", str(dataset), "--into", skill, "--mapping", str(mapping)]) == 2
    error = capsys.readouterr().err
    assert f"{dataset}/meta/info.json:4:" in error and f"({mapping}:1:11)" in error and "observation.stat" in error
    assert main(["demos", "import", "lerobot", str(dataset), "--into", skill, "--position", "observation.state[0:2]",
                 "--orientation", "observation.state[3:7]"]) == 2
    assert "(--position) takes 2 of the 8 components" in capsys.readouterr().err
    assert main(["demos", "import", "lerobot", str(dataset), "--into", skill, "--position", "observation.state[0:3]",
                 "--orientation", "observation.state[3:7]", "--gripper", "observation.state[7]",
                 "--gripper-range", "0", "0.01"]) == 2
    assert "outside the gripper range [0, 0.01] (--gripper-range)" in capsys.readouterr().err
    assert main(["demos", "import", "lerobot", str(dataset), "--into", skill, "--position", "observation.state[0:3]",
                 "--orientation", "observation.state[3:7]", "--orientation-format", "rotvec"]) == 2
    assert "orientation needs 3" in capsys.readouterr().err
    assert not (tmp_path / "skill" / "demos").exists()                  # nothing written on an error


def test_an_export_is_a_lerobot_dataset_as_lerobot_reads_one_and_imports_back(tmp_path):
    skill = tmp_path / "skill"
    (skill / "demos").mkdir(parents=True)
    (skill / "skill.yaml").write_text("name: skill\ndescription: lift and turn\n")
    from skilldsl.demos import save_demo

    for i, demo in enumerate(DEMOS):
        save_demo(demo, skill / "demos" / f"demo_{i + 1:02d}.csv")
    out = tmp_path / "exported"
    assert main(["demos", "export", str(skill), "--to", "lerobot", str(out), "--fps", "100"]) == 0
    info = json.loads((out / "meta" / "info.json").read_text())
    # LeRobot's DatasetInfo fields, and the data_path template it formats
    for key in ("codebase_version", "fps", "features", "total_episodes", "total_frames", "total_tasks", "chunks_size",
                "data_files_size_in_mb", "video_files_size_in_mb", "data_path", "video_path", "robot_type", "splits"):
        assert key in info
    assert info["codebase_version"] == "v3.0" and info["total_episodes"] == 3 and info["total_tasks"] == 1
    data_file = out / info["data_path"].format(chunk_index=0, file_index=0)
    data = pq.read_table(data_file)
    assert data.num_rows == info["total_frames"] == sum(len(d) for d in DEMOS)
    # every feature is a column of its dtype and shape (LeRobot's get_hf_features_from_features)
    for name, feature in info["features"].items():
        column = data.schema.field(name).type
        if feature["shape"] == [1]:
            assert str(column) == feature["dtype"].replace("float32", "float")
        else:
            assert column.list_size == feature["shape"][0] and str(column.value_type) == "float"
    assert pq.ParquetFile(data_file).num_row_groups == 3                                     # one row group per episode
    episodes = pq.read_table(out / "meta/episodes/chunk-000/file-000.parquet").to_pylist()
    frames = data.to_pydict()
    for number, episode in enumerate(episodes):
        rows = range(episode["dataset_from_index"], episode["dataset_to_index"])
        assert episode["episode_index"] == number and episode["length"] == len(rows) == len(DEMOS[number])
        assert {frames["episode_index"][i] for i in rows} == {number}
        t = np.array([frames["timestamp"][i] for i in rows])
        assert np.allclose(np.diff(t), 1 / info["fps"], atol=1e-4)      # LeRobot's timestamp tolerance
        assert episode["tasks"] == ["lift and turn"]
    tasks = pq.read_table(out / "meta" / "tasks.parquet")
    assert json.loads(tasks.schema.metadata[b"pandas"])["index_columns"] == ["task"]   # pandas: task text as index
    assert tasks.to_pydict() == {"task_index": [0], "task": ["lift and turn"]}
    stats = json.loads((out / "meta" / "stats.json").read_text())
    state = np.vstack([np.column_stack([d.position, d.quaternion, d.gripper]) for d in DEMOS])
    assert np.allclose(stats["observation.state"]["mean"], state.mean(axis=0), atol=1e-5)
    assert set(stats["action"]) == {"min", "max", "mean", "std", "count", "q01", "q10", "q50", "q90", "q99"}
    # and back: the exported dataset's own names give the mapping
    assert main(["demos", "import", "lerobot", str(out), "--into", str(tmp_path / "back")]) == 0
    _assert_same(_demos_of(tmp_path / "back"), DEMOS, atol=1e-6)
    assert main(["demos", "export", str(skill), "--to", "lerobot", str(out)]) == 2      # never over a dataset


def test_an_export_takes_run_recordings_as_episodes_of_their_task(tmp_path):
    root = Path(__file__).resolve().parents[2]
    recording = tmp_path / "run"
    assert main(["run", str(root / "tasks/examples/sequence.task"), "--robot", "kinematic", "--record",
                 str(recording)]) == 0
    skill = tmp_path / "skill"
    (skill / "demos").mkdir(parents=True)
    from skilldsl.demos import save_demo

    save_demo(DEMOS[0], skill / "demos" / "demo_01.csv")
    out = tmp_path / "exported"
    assert main(["demos", "export", str(skill), "--to", "lerobot", str(out), "--recording", str(recording)]) == 0
    episodes = pq.read_table(out / "meta/episodes/chunk-000/file-000.parquet").to_pydict()
    assert episodes["tasks"] == [["skill"], ["run of sequence_example"]]
    series = json.loads((recording / "series.json").read_text())
    run = np.array([episodes["length"][1]])
    assert run[0] == pytest.approx((series["t"][-1] - series["t"][0]) * 50 + 1, abs=1)    # resampled to 50 fps


# ---------------------------------------------------------------------------------------------- robomimic

def _robomimic_file(path: Path) -> Path:
    with h5py.File(path, "w") as f:
        data = f.create_group("data")
        data.attrs["env_args"] = json.dumps({"env_name": "Lift", "env_kwargs": {"control_freq": 100}})
        for i, demo in enumerate(DEMOS):
            group = data.create_group(f"demo_{i}")
            group.attrs["num_samples"] = len(demo)
            group.create_dataset("obs/robot0_eef_pos", data=demo.position)
            group.create_dataset("obs/robot0_eef_quat", data=demo.quaternion)
            group.create_dataset("obs/robot0_gripper_qpos", data=np.column_stack([demo.gripper * 0.04,
                                                                                   -demo.gripper * 0.04]))
            group.create_dataset("actions", data=np.zeros((len(demo), 7)))
    return path


def test_a_robomimic_file_imports_with_robosuites_defaults_and_trains(tmp_path):
    source = _robomimic_file(tmp_path / "lift.hdf5")
    skill = tmp_path / "skills" / "lift"
    assert main(["demos", "import", "robomimic", str(source), "--into", str(skill)]) == 0
    imported = _demos_of(skill)
    _assert_same(imported, DEMOS, atol=1e-12)
    assert np.allclose(np.diff(imported[0].t), 0.01)                     # control_freq 100 from env_args
    from skilldsl.skills.folder import Skill

    rollout = Skill.load(skill).generate(DEMOS[1].start, DEMOS[1].goal, encoder="gmr")
    assert np.linalg.norm(rollout.position[-1] - DEMOS[1].goal.position) < 0.01


def test_a_robomimic_mismatch_names_the_group_and_the_datasets(tmp_path, capsys):
    source = _robomimic_file(tmp_path / "lift.hdf5")
    assert main(["demos", "import", "robomimic", str(source), "--into", str(tmp_path / "s"),
                 "--orientation", "obs/eef_quat"]) == 2
    error = capsys.readouterr().err
    assert f"{source}: error: data/demo_0 has no dataset 'obs/eef_quat'" in error and "obs/robot0_eef_quat" in error


# ----------------------------------------------------------------------------------------------- ROS 2 bag

def _bag(path: Path, demo, tf: bool = False) -> Path:
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.LATEST)
    types = store.types
    header = types["std_msgs/msg/Header"]
    stamp = types["builtin_interfaces/msg/Time"]
    with Writer(path, version=9) as writer:
        if tf:
            pose_topic = writer.add_connection("/tf", "tf2_msgs/msg/TFMessage", typestore=store)
        else:
            pose_topic = writer.add_connection("/tcp_pose", "geometry_msgs/msg/PoseStamped", typestore=store)
        joints = writer.add_connection("/gripper/joint_states", "sensor_msgs/msg/JointState", typestore=store)
        for i, t in enumerate(demo.t):
            ns = int(round((100.0 + t) * 1e9))
            head = header(stamp(ns // 10**9, ns % 10**9), "base_link")
            (x, y, z), (qx, qy, qz, qw) = demo.position[i], demo.quaternion[i]
            if tf:
                transform = types["geometry_msgs/msg/Transform"](types["geometry_msgs/msg/Vector3"](x, y, z),
                                                                  types["geometry_msgs/msg/Quaternion"](qx, qy, qz, qw))
                other = types["geometry_msgs/msg/TransformStamped"](head, "camera", transform)
                mine = types["geometry_msgs/msg/TransformStamped"](head, "tool0", transform)
                message = types["tf2_msgs/msg/TFMessage"]([other, mine])
            else:
                pose = types["geometry_msgs/msg/Pose"](types["geometry_msgs/msg/Point"](x, y, z),
                                                        types["geometry_msgs/msg/Quaternion"](qx, qy, qz, qw))
                message = types["geometry_msgs/msg/PoseStamped"](head, pose)
            writer.write(pose_topic, ns, store.serialize_cdr(message, pose_topic.msgtype))
            if i % 2 == 0:                                            # the gripper at half the rate
                state = types["sensor_msgs/msg/JointState"](head, ["finger"], np.array([demo.gripper[i] * 0.085]),
                                                            np.zeros(1), np.zeros(1))
                writer.write(joints, ns, store.serialize_cdr(state, joints.msgtype))
    return path


@pytest.mark.parametrize("tf", [False, True])
def test_ros2_bags_import_from_a_pose_topic_or_tf_with_a_gripper_topic_and_train(tmp_path, tf):
    bags = [_bag(tmp_path / f"bag{i}", demo, tf) for i, demo in enumerate(DEMOS)]
    skill = tmp_path / "skills" / "bagged"
    frames = ["--tf", "base_link", "tool0"] if tf else []
    assert main(["demos", "import", "rosbag", *map(str, bags), "--into", str(skill), *frames,
                 "--gripper", "/gripper/joint_states.position[0]", "--gripper-range", "0", "0.085"]) == 0
    _assert_same(_demos_of(skill), DEMOS, atol=1e-9)
    from skilldsl.skills.folder import Skill

    rollout = Skill.load(skill).generate(DEMOS[2].start, DEMOS[2].goal, encoder="dmp")
    assert np.linalg.norm(rollout.position[-1] - DEMOS[2].goal.position) < 0.01


def test_a_bag_with_a_vendors_gripper_message_reads_it_from_the_bags_own_definition(tmp_path):
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.LATEST)
    definition = "float64 width\nstring unit\n"
    store.register(get_types_from_msg(definition, "acme_msgs/msg/GripperWidth"))
    types, demo = store.types, DEMOS[0]
    header, stamp = types["std_msgs/msg/Header"], types["builtin_interfaces/msg/Time"]
    with Writer(tmp_path / "bag", version=9) as writer:
        poses = writer.add_connection("/tcp_pose", "geometry_msgs/msg/PoseStamped", typestore=store)
        width = writer.add_connection("/gripper/width", "acme_msgs/msg/GripperWidth", msgdef=definition,
                                      typestore=store)
        for i, t in enumerate(demo.t):
            ns = int(round((5.0 + t) * 1e9))
            head = header(stamp(ns // 10**9, ns % 10**9), "base_link")
            pose = types["geometry_msgs/msg/Pose"](types["geometry_msgs/msg/Point"](*demo.position[i]),
                                                    types["geometry_msgs/msg/Quaternion"](*demo.quaternion[i]))
            writer.write(poses, ns, store.serialize_cdr(types["geometry_msgs/msg/PoseStamped"](head, pose),
                                                        poses.msgtype))
            message = types["acme_msgs/msg/GripperWidth"](demo.gripper[i] * 0.1, "m")
            writer.write(width, ns, store.serialize_cdr(message, width.msgtype))
    skill = tmp_path / "skill"
    assert main(["demos", "import", "rosbag", str(tmp_path / "bag"), "--into", str(skill),
                 "--gripper", "/gripper/width.width", "--gripper-range", "0", "0.1"]) == 0
    _assert_same(_demos_of(skill), [demo], atol=1e-9)


def test_a_bag_mismatch_lists_the_topics(tmp_path, capsys):
    bag = _bag(tmp_path / "bag", DEMOS[0])
    assert main(["demos", "import", "rosbag", str(bag), "--into", str(tmp_path / "s"), "--pose-topic", "/tcp"]) == 2
    error = capsys.readouterr().err
    assert "pose_topic '/tcp' (--pose-topic): the bag has no such topic" in error and "/tcp_pose" in error
    assert main(["demos", "import", "rosbag", str(bag), "--into", str(tmp_path / "s"),
                 "--gripper", "/gripper/joint_states.effrt[0]"]) == 2
    assert "has no field 'effrt'" in capsys.readouterr().err


def test_a_missing_library_names_the_extra(tmp_path):
    code = ("import sys; sys.modules['pyarrow'] = None; sys.modules['pyarrow.parquet'] = None\n"
            "from skilldsl.cli import main\n"
            f"sys.exit(main(['demos', 'import', 'lerobot', {str(_lerobot_dataset(tmp_path / 'd'))!r}, '--into', 'x',"
            "'--position', 'observation.state[0:3]', '--orientation', 'observation.state[3:7]']))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, timeout=60)
    assert done.returncode == 2 and "pip install 'skilldsl[datasets]'" in done.stderr and "Traceback" not in done.stderr
